"""The logs of a run: one ``VectorLogSink`` named ``log_<signal>`` per reported signal."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from pydrake.systems.framework import Context, Diagram, DiagramBuilder, OutputPort
from pydrake.systems.primitives import LogVectorOutput, VectorLogSink

LOG_PREFIX = "log_"


def add_logs(builder: DiagramBuilder, signals: Mapping[str, OutputPort], period: float) -> None:
    """A logger ``log_<name>`` sampling each port every ``period`` seconds."""
    for name, port in signals.items():
        LogVectorOutput(port, builder, period).set_name(LOG_PREFIX + name)


def _loggers(diagram: Diagram):
    for system in diagram.GetSystems():
        if isinstance(system, VectorLogSink) and system.get_name().startswith(LOG_PREFIX):
            yield system


def log_final_sample(diagram: Diagram, context: Context) -> None:
    """Add to every ``log_*`` logger a sample at the context's time (where a run stopped
    between two log periods), unless it already ends there."""
    t = context.get_time()
    for system in _loggers(diagram):
        sub = system.GetMyContextFromRoot(context)
        log = system.FindMutableLog(context)
        times = log.sample_times()
        if len(times) and times[-1] >= t:
            continue
        log.AddData(t, system.get_input_port().Eval(sub))


def finite_prefix_length(logs: Mapping[str, np.ndarray]) -> int:
    """How many leading samples every log holds with every value finite (loggers may end one
    sample apart when a run fails inside a publish)."""
    n = min((len(v) for v in logs.values()), default=0)
    if n == 0:
        return 0
    rows = np.hstack([np.asarray(v[:n], dtype=float).reshape(n, -1) for v in logs.values()])
    finite = np.all(np.isfinite(rows), axis=1)
    return n if finite.all() else int(np.argmin(finite))


def collect_logs(diagram: Diagram, context: Context) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(times (N,), {signal: data (N, n)}) from every ``log_*`` logger of ``diagram``."""
    times = np.zeros(0)
    logs: dict[str, np.ndarray] = {}
    for system in _loggers(diagram):
        log = system.FindLog(context)
        times = log.sample_times().copy()
        logs[system.get_name()[len(LOG_PREFIX) :]] = log.data().T.copy()
    return times, logs
