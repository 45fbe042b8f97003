"""Drake framework helpers shared by every station and scenario kind: the base of every Python
system (its witness query kept in C++), initial conditions held by the diagram itself, a
constant source its consumers compute once, a run monitor that stops a run from inside the
diagram, and loggers."""

from dqdrake.systems.constant_source import ConstantSource
from dqdrake.systems.initial_conditions import hold_first_sample, set_initial_plant_state
from dqdrake.systems.lean_leaf_system import LeanLeafSystem, LeanLeafSystem_
from dqdrake.systems.logs import LoggedSignals, add_logs, collect_logs, logged_names
from dqdrake.systems.run_monitor import RunMonitor, add_log_monitor, add_run_monitor

__all__ = [
    "ConstantSource",
    "LeanLeafSystem",
    "LeanLeafSystem_",
    "LoggedSignals",
    "RunMonitor",
    "add_log_monitor",
    "add_logs",
    "add_run_monitor",
    "collect_logs",
    "hold_first_sample",
    "logged_names",
    "set_initial_plant_state",
]
