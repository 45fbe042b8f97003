"""Scenario kinds: what a YAML file's ``kind:`` selects, and how each kind is built and
reported.

A kind is a :class:`ScenarioKind` that a package names as an entry point in the group
``dqdrake.kinds`` (``[project.entry-points."dqdrake.kinds"]`` in its ``pyproject.toml``, the
entry point's name being the ``kind:`` value); the registry loads every such entry point on
first use, so a package of one's own adds a kind without editing dqdrake, and this module
imports none of them. :func:`register_kind` adds one from a script. Its schema is a dataclass
loaded with ``yaml_load_typed`` that extends :class:`~dqdrake.scenario.header.ScenarioHeader`
with its own sections, ``simulation`` (a
:class:`~dqdrake.scenario.simulation_config.Simulation`) among them. Its diagram holds the
scenario's initial conditions in its default context and stops itself
(:class:`~dqdrake.systems.RunMonitor`), so ``Simulator(build_diagram(s))`` runs it.
"""

from __future__ import annotations

import dataclasses as dc
import importlib
from collections.abc import Callable
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

from dqdrake.config import ConfigError
from dqdrake.scenario.limits import check_run_length


@dc.dataclass(frozen=True)
class ScenarioKind:
    """One kind of scenario.

    - name: the ``kind:`` value (and the name of its entry point).
    - schema: the dataclass the YAML is loaded into.
    - required_keys: the top-level keys a file must give.
    - validate(s) -> s: checks every field (raising ConfigError), converting arrays; the
      registry adds :func:`~dqdrake.scenario.limits.check_run_length` to it.
    - build_diagram(s) -> Diagram with its logs (:func:`~dqdrake.systems.add_logs`, or
      VectorLogSinks named ``log_<name>``, one per signal), its initial conditions in its
      default context, and a RunMonitor for its stop conditions.
    - metrics(s, logs, times) -> {name: float | None}; may add derived entries to ``logs``.
    - write_outputs(result, s, out_dir, plots, replay): plots and replay (summary.json, log.npz
      and the diagram graph are written by the CLI for every kind).
    - report(s, metrics) -> text printed after the metrics table (e.g. a table of the seed's
      shape), or None.
    - required_keys_of(raw) -> the required keys given the raw mapping (default: required_keys).
    - definitions: a :class:`~dqdrake.analysis.definitions.Definitions` of every metric and
      logged signal, shown beside the values in report.html and written to log_units.json
      (None: neither is described).
    """

    name: str
    schema: type
    required_keys: tuple[str, ...]
    validate: Callable[[Any], Any]
    build_diagram: Callable[[Any], Any]
    metrics: Callable[[Any, dict, Any], dict]
    write_outputs: Callable[[Any, Any, Path, bool, bool], None]
    report: Callable[[Any, dict], str | None] | None = None
    required_keys_of: Callable[[dict], tuple[str, ...]] | None = None
    definitions: Any = None


def imported_when_called(module: str, name: str) -> Callable:
    """``module.name``, imported when first called: a kind's outputs (plots, replays) import
    matplotlib and Meshcat helpers, which a run that writes none of them need not load."""

    def call(*args, **kwargs):
        return getattr(importlib.import_module(module), name)(*args, **kwargs)

    call.__name__ = call.__qualname__ = name
    return call


ENTRY_POINT_GROUP = "dqdrake.kinds"
_KINDS: dict[str, ScenarioKind] = {}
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
    """Register the kind of every entry point in the ``dqdrake.kinds`` group (once)."""
    global _discovered
    if _discovered:
        return
    _discovered = True
    for entry in entry_points(group=ENTRY_POINT_GROUP):
        kind = entry.load()
        if not isinstance(kind, ScenarioKind):
            raise TypeError(
                f"entry point {entry.name} = {entry.value} of group {ENTRY_POINT_GROUP} is a "
                f"{type(kind).__name__}, not a dqdrake.scenario.ScenarioKind"
            )
        if kind.name != entry.name:
            raise ValueError(
                f"entry point {entry.name} = {entry.value} names a kind called {kind.name!r}"
            )
        if kind.name not in _KINDS:
            register_kind(kind)


def registered_kinds() -> dict[str, ScenarioKind]:
    """Every kind: those of the entry points and those registered from scripts."""
    _discover()
    return dict(_KINDS)


def kind_named(name: str) -> ScenarioKind:
    """The registered kind for a ``kind:`` value."""
    kinds = registered_kinds()
    if not kinds:
        raise ConfigError(
            f"no scenario kind is registered (kind {name!r}): dqdrake's kinds are entry points "
            "of its installed package, so install it (pip install -e . in its folder)"
        )
    if name not in kinds:
        raise ConfigError(f"kind must be one of {', '.join(sorted(kinds))}, got {name!r}")
    return kinds[name]


def kind_of(scenario) -> ScenarioKind:
    """The kind whose schema ``scenario`` is an instance of."""
    for kind in registered_kinds().values():
        if isinstance(scenario, kind.schema):
            return kind
    raise TypeError(f"{type(scenario).__name__} is not a registered scenario schema")
