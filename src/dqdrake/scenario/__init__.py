"""Scenarios: loading and field checks, the kind registry, the shared header and simulation
settings, and simulation.

The kinds themselves (schemas, diagrams, metrics, outputs) live with their testbeds (e.g.
:mod:`dqdrake.platform.scenario`), found through the ``dqdrake.kinds`` entry points.
"""

from dqdrake.scenario.header import ScenarioHeader
from dqdrake.scenario.loading import load_scenario, parse_scenario
from dqdrake.scenario.registry import ScenarioKind, kind_of, register_kind
from dqdrake.scenario.run import SimulationResult, simulate
from dqdrake.scenario.simulation_config import Simulation, simulator_config, start_time


def build_diagram(scenario):
    """The Diagram of a scenario of any kind: named subsystems, ``log_*`` loggers, the
    scenario's initial conditions in its default context."""
    return kind_of(scenario).build_diagram(scenario)


__all__ = [
    "ScenarioHeader",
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
