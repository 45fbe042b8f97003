"""A system that ends a run from inside the diagram: on a non-finite input, or when a stop
condition of the scenario holds (a wheel over speed, an infeasible allocation)."""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
from pydrake.systems.framework import Context, DiagramBuilder, EventStatus, OutputPort

import dqdrake.compiled as compiled
from dqdrake.compiled import kernel
from dqdrake.systems.lean_leaf_system import LeanLeafSystem

StopCondition = Callable[[Mapping[str, np.ndarray], float], "str | None"]


@kernel
def _all_finite(x: np.ndarray) -> bool:
    """np.isfinite(x).all() of a float vector, compiled."""
    for v in x:
        if not np.isfinite(v):
            return False
    return True


def all_finite(x: np.ndarray) -> bool:
    """Whether every entry of the float vector x is finite (neither inf nor NaN)."""
    return _all_finite(x) if compiled.ENABLED else bool(np.isfinite(x).all())


class RunMonitor(LeanLeafSystem):
    """Checks its inputs periodically and asks the Simulator to stop the run.

    .. pydrake_system::

        name: RunMonitor
        input_ports:
        - <one port per monitored signal>

    Every ``period`` (from t = 0) the monitor evaluates its inputs; a non-finite value ends the
    run ("non-finite <signal>"; ``parts`` names the signals side by side in an input, as
    :func:`add_log_monitor` gives them, so that the first non-finite one is named), and so does
    ``stop(values, t)`` returning a reason. The run ends through
    ``EventStatus.ReachedTermination``: ``Simulator.AdvanceTo`` returns early with that message,
    whoever runs the diagram. Give it the same period as the loggers (or a divisor of every
    event period of the diagram), so that it adds no step boundaries to an error-controlled
    integrator.
    """

    def __init__(
        self,
        sizes: Mapping[str, int],
        period: float,
        stop: StopCondition | None = None,
        parts: Mapping[str, tuple[tuple[str, int], ...]] | None = None,
    ) -> None:
        super().__init__()
        if not period > 0.0:
            raise ValueError(f"period must be positive, got {period}")
        self._ports = {
            name: self.DeclareVectorInputPort(name, size) for name, size in sizes.items()
        }
        self._stop = stop
        self._parts = dict(parts or {})
        for name, layout in self._parts.items():
            if sum(size for _, size in layout) != sizes[name]:
                raise ValueError(f"the parts of {name} do not add up to its size {sizes[name]}")
        self.DeclarePeriodicPublishEvent(period, 0.0, self._check)

    def monitored(self) -> list[str]:
        """The signals it checks for non-finite values: its inputs, each input that carries
        several signals by their names."""
        names = []
        for name in self._ports:
            names += [part for part, _ in self._parts[name]] if name in self._parts else [name]
        return names

    def _non_finite(self, name: str, value: np.ndarray) -> str:
        """The signal to name for a non-finite ``value`` of input ``name``: its first
        non-finite part when the input carries several signals, else the input."""
        start = 0
        for part, size in self._parts.get(name, ()):
            if not all_finite(value[start : start + size]):
                return part
            start += size
        return name

    def _check(self, context: Context) -> EventStatus | None:
        """ReachedTermination with the reason, or None: the event succeeded."""
        values = {name: port.Eval(context) for name, port in self._ports.items()}
        for name, value in values.items():
            if not all_finite(value):
                return EventStatus.ReachedTermination(
                    self, f"non-finite {self._non_finite(name, value)}"
                )
        if self._stop is not None:
            reason = self._stop(values, context.get_time())
            if reason is not None:
                return EventStatus.ReachedTermination(self, reason)
        return None


def add_log_monitor(
    builder: DiagramBuilder, logged, period: float, name: str = "run_monitor"
) -> RunMonitor:
    """A :class:`RunMonitor` named ``name`` ending the run on a non-finite value of any signal
    of ``logged`` (what :func:`~dqdrake.systems.logs.add_logs` returned), naming that signal."""
    monitor = builder.AddNamedSystem(
        name, RunMonitor({"logged": logged.port.size()}, period, parts={"logged": logged.layout})
    )
    builder.Connect(logged.port, monitor.GetInputPort("logged"))
    return monitor


def add_run_monitor(
    builder: DiagramBuilder,
    signals: Mapping[str, OutputPort],
    period: float,
    stop: StopCondition | None = None,
    name: str = "run_monitor",
) -> RunMonitor:
    """A :class:`RunMonitor` named ``name`` reading ``signals`` (vector output ports)."""
    monitor = builder.AddNamedSystem(
        name, RunMonitor({k: p.size() for k, p in signals.items()}, period, stop)
    )
    for signal, port in signals.items():
        builder.Connect(port, monitor.GetInputPort(signal))
    return monitor
