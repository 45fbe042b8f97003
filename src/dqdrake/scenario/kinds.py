"""Scenario kinds: what a YAML file's ``kind:`` selects, and how each kind is built, run and
reported.

A kind is a schema dataclass (loaded with ``yaml_load_typed``) with ``name``, ``description``,
``seed`` and ``simulation`` (a :class:`~dqdrake.scenario.schema.Simulation`) fields, plus the
functions below. The closed loops of Chapters 3-4 (no ``kind:``) and the filter bench
(``kind: filter_bench``) are registered by :mod:`dqdrake.scenario`; other packages register
theirs with :func:`register_kind` when imported (see ``KIND_MODULES``).
"""

from __future__ import annotations

import dataclasses as dc
import importlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

from dqdrake.scenario.schema import ScenarioError


@dc.dataclass(frozen=True)
class ScenarioKind:
    """One kind of scenario.

    name: the ``kind:`` value (``None`` for the closed loops, which carry no ``kind:``).
    schema: the dataclass the YAML is loaded into.
    required_keys: the top-level keys a file must give.
    validate(s) -> s: checks every field (raising ScenarioError), converting arrays.
    build_diagram(s) -> Diagram, with ``log_<name>`` VectorLogSinks for what is reported.
    create_context(s, diagram) -> Context holding the initial conditions.
    metrics(s, logs, times) -> {name: float | None}; may add derived entries to ``logs``.
    write_outputs(result, s, out_dir, plots, replay): plots and replay (summary.json, log.npz
        and the diagram graph are written by the CLI for every kind).
    stop_check(diagram) -> (context -> reason or None): an extra stop condition checked by the
        simulator's monitor after every step (limits, infeasible allocations), or None.
    required_keys_of(raw) -> the required keys given the raw mapping (default: required_keys).
    """

    name: str | None
    schema: type
    required_keys: tuple[str, ...]
    validate: Callable[[Any], Any]
    build_diagram: Callable[[Any], Any]
    create_context: Callable[[Any, Any], Any]
    metrics: Callable[[Any, dict, Any], dict]
    write_outputs: Callable[[Any, Any, Path, bool, bool], None]
    stop_check: Callable[[Any], Callable[[Any], str | None]] | None = None
    required_keys_of: Callable[[dict], tuple[str, ...]] | None = None


_KINDS: dict[str | None, ScenarioKind] = {}

# Kinds defined outside dqdrake.scenario, imported on first use (so that importing the scenario
# package does not import every plant).
KIND_MODULES = {
    "platform": "dqdrake.platform.experiment",
    "quadrotor": "dqdrake.quadrotor.scenario",
}


def register_kind(kind: ScenarioKind) -> ScenarioKind:
    _KINDS[kind.name] = kind
    return kind


def kind_named(name: str | None) -> ScenarioKind:
    """The registered kind for a ``kind:`` value."""
    if name not in _KINDS and name in KIND_MODULES:
        importlib.import_module(KIND_MODULES[name])
    if name not in _KINDS:
        known = sorted(k for k in {*_KINDS, *KIND_MODULES} if k is not None)
        raise ScenarioError(
            f"kind must be one of {', '.join(known)}, or absent for a closed loop, got {name!r}"
        )
    return _KINDS[name]


def kind_of(scenario) -> ScenarioKind:
    """The kind whose schema ``scenario`` is an instance of."""
    for kind in _KINDS.values():
        if isinstance(scenario, kind.schema):
            return kind
    raise TypeError(f"{type(scenario).__name__} is not a registered scenario schema")
