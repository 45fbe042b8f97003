"""Deprecated: the core names some kinds still import from here. Import them from
:mod:`dqdrake.scenario.fields` and :mod:`dqdrake.scenario.simulation`; the closed-loop and
filter-bench schemas are :mod:`dqdrake.kinds.closed_loop.schema` and
:mod:`dqdrake.kinds.filter_bench.schema`."""

from dqdrake.scenario.fields import ScenarioError, validate_header
from dqdrake.scenario.fields import positive as _positive
from dqdrake.scenario.fields import unit_quaternion as _unit_quaternion
from dqdrake.scenario.fields import vector as _vector
from dqdrake.scenario.simulation import Simulation
from dqdrake.scenario.simulation import validate_simulation as _validate_simulation

__all__ = [
    "ScenarioError",
    "Simulation",
    "_positive",
    "_unit_quaternion",
    "_validate_simulation",
    "_vector",
    "validate_header",
]
