"""Scenarios: schema, loading and validation, diagram builders, and simulation."""

from dqdrake.scenario import registered as _registered  # noqa: F401  (the built-in kinds)
from dqdrake.scenario.builders import build_diagram, create_initial_context, initial_body_state
from dqdrake.scenario.loading import load_scenario, parse_scenario
from dqdrake.scenario.schema import Scenario, ScenarioError, validate
from dqdrake.scenario.simulate import SimulationResult, simulate

__all__ = [
    "Scenario",
    "ScenarioError",
    "SimulationResult",
    "build_diagram",
    "create_initial_context",
    "initial_body_state",
    "load_scenario",
    "parse_scenario",
    "simulate",
    "validate",
]
