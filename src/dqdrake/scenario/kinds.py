"""Scenario kinds: what a YAML file's ``kind:`` selects, and how each kind is built and
reported.

A kind is one package under :mod:`dqdrake.kinds` that calls :func:`register_kind` when
imported; the registry imports every package there on first use. Its schema is a dataclass
loaded with ``yaml_load_typed``, with ``name``, ``description``, ``seed`` and ``simulation``
(a :class:`~dqdrake.scenario.simulation.Simulation`) fields, and optionally ``start_time``.
Its diagram holds the scenario's initial conditions in its default context and stops itself
(:class:`~dqdrake.systems.RunMonitor`), so ``Simulator(build_diagram(s))`` runs it.
"""

from __future__ import annotations

import dataclasses as dc
import importlib
import pkgutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

from dqdrake.scenario.fields import ScenarioError
from dqdrake.scenario.limits import check_run_length


@dc.dataclass(frozen=True)
class ScenarioKind:
    """One kind of scenario.

    name: the ``kind:`` value (``None`` for the closed loops, which carry no ``kind:``).
    schema: the dataclass the YAML is loaded into.
    required_keys: the top-level keys a file must give.
    validate(s) -> s: checks every field (raising ScenarioError), converting arrays; the
        registry adds :func:`~dqdrake.scenario.limits.check_run_length` to it.
    build_diagram(s) -> Diagram with ``log_<name>`` VectorLogSinks for what is reported, its
        initial conditions in its default context, and a RunMonitor for its stop conditions.
    metrics(s, logs, times) -> {name: float | None}; may add derived entries to ``logs``.
    write_outputs(result, s, out_dir, plots, replay): plots and replay (summary.json, log.npz
        and the diagram graph are written by the CLI for every kind).
    report(s, metrics) -> text printed after the metrics table (e.g. a table of the seed's
        shape), or None.
    required_keys_of(raw) -> the required keys given the raw mapping (default: required_keys).
    """

    name: str | None
    schema: type
    required_keys: tuple[str, ...]
    validate: Callable[[Any], Any]
    build_diagram: Callable[[Any], Any]
    metrics: Callable[[Any, dict, Any], dict]
    write_outputs: Callable[[Any, Any, Path, bool, bool], None]
    report: Callable[[Any, dict], str | None] | None = None
    required_keys_of: Callable[[dict], tuple[str, ...]] | None = None


_KINDS: dict[str | None, ScenarioKind] = {}
_discovered = False


def _validated_with_run_length(validate: Callable[[Any], Any]) -> Callable[[Any], Any]:
    def validate_scenario(scenario):
        scenario = validate(scenario)
        check_run_length(scenario)
        return scenario

    return validate_scenario


def register_kind(kind: ScenarioKind) -> ScenarioKind:
    """Register ``kind``; its ``validate`` also refuses runs that could never finish."""
    kind = dc.replace(kind, validate=_validated_with_run_length(kind.validate))
    _KINDS[kind.name] = kind
    return kind


def _discover() -> None:
    """Import every kind package under :mod:`dqdrake.kinds` (each registers itself)."""
    global _discovered
    if _discovered:
        return
    _discovered = True
    package = importlib.import_module("dqdrake.kinds")
    for module in pkgutil.iter_modules(package.__path__, package.__name__ + "."):
        importlib.import_module(module.name)


def registered_kinds() -> dict[str | None, ScenarioKind]:
    _discover()
    return dict(_KINDS)


def kind_named(name: str | None) -> ScenarioKind:
    """The registered kind for a ``kind:`` value."""
    kinds = registered_kinds()
    if name not in kinds:
        known = sorted(k for k in kinds if k is not None)
        raise ScenarioError(
            f"kind must be one of {', '.join(known)}, or absent for a closed loop, got {name!r}"
        )
    return kinds[name]


def kind_of(scenario) -> ScenarioKind:
    """The kind whose schema ``scenario`` is an instance of."""
    for kind in registered_kinds().values():
        if isinstance(scenario, kind.schema):
            return kind
    raise TypeError(f"{type(scenario).__name__} is not a registered scenario schema")
