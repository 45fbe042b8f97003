"""Scenarios: the kind registry, loading and field validation, and simulation.

The kinds themselves (schemas, diagrams, metrics, outputs) live in :mod:`dqdrake.kinds`.
"""

from dqdrake.config import ConfigError
from dqdrake.scenario.loading import load_scenario, parse_scenario
from dqdrake.scenario.registry import ScenarioKind, kind_of, register_kind
from dqdrake.scenario.simulate import SimulationResult, simulate
from dqdrake.scenario.simulation_config import Simulation, simulator_config, start_time


def build_diagram(scenario):
    """The Diagram of a scenario of any kind: named subsystems, ``log_*`` loggers, the
    scenario's initial conditions in its default context."""
    return kind_of(scenario).build_diagram(scenario)


__all__ = [
    "ConfigError",
    "ScenarioKind",
    "Simulation",
    "SimulationResult",
    "build_diagram",
    "kind_of",
    "load_scenario",
    "parse_scenario",
    "register_kind",
    "simulate",
    "simulator_config",
    "start_time",
]
