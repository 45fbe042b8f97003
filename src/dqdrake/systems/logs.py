"""The logs of a run: the reported signals side by side in one ``VectorLogSink`` (``log_all``,
behind the Multiplexer ``log_signals``), or ``VectorLogSink`` systems named ``log_<signal>``,
one per signal (a kind may build either; :func:`collect_logs` reads both). One logger costs
the simulator one system at every plant step where one per signal costs one each."""

from __future__ import annotations

import dataclasses as dc
from collections.abc import Mapping

import numpy as np
from pydrake.systems.framework import Context, Diagram, DiagramBuilder, OutputPort
from pydrake.systems.primitives import Multiplexer, VectorLogSink

LOG_PREFIX = "log_"
LOGGER, SIGNALS = "log_all", "log_signals"


@dc.dataclass(frozen=True)
class LoggedSignals:
    """What :func:`add_logs` logs: the Multiplexer's output (every signal side by side) and its
    layout, (name, size) per signal in that order."""

    port: OutputPort
    layout: tuple[tuple[str, int], ...]


def add_logs(
    builder: DiagramBuilder, signals: Mapping[str, OutputPort], period: float
) -> LoggedSignals:
    """The logger ``log_all`` sampling every ``period`` seconds all ``signals`` (vector output
    ports, by name) through the Multiplexer ``log_signals`` (``log_all_2`` and ``log_signals_2``
    for a second call, ...); :func:`collect_logs` gives each signal's columns back under its
    name."""
    if not signals:
        raise ValueError("no signals to log")
    layout = tuple((name, port.size()) for name, port in signals.items())
    suffix, n = "", 1
    while builder.HasSubsystemNamed(LOGGER + suffix):  # a second call: log_all_2, ...
        n += 1
        suffix = f"_{n}"
    mux = builder.AddNamedSystem(SIGNALS + suffix, Multiplexer([size for _, size in layout]))
    for i, port in enumerate(signals.values()):
        builder.Connect(port, mux.get_input_port(i))
    logger = builder.AddNamedSystem(
        LOGGER + suffix, VectorLogSink(mux.get_output_port().size(), period)
    )
    builder.Connect(mux.get_output_port(), logger.get_input_port())
    logger.layout = layout  # read back by collect_logs from the built diagram
    return LoggedSignals(mux.get_output_port(), layout)


def _loggers(diagram: Diagram):
    for system in diagram.GetSystems():
        if isinstance(system, VectorLogSink) and system.get_name().startswith(LOG_PREFIX):
            yield system


def logged_names(diagram: Diagram) -> list[str]:
    """The names of the signals ``diagram`` logs, in order."""
    names = []
    for system in _loggers(diagram):
        layout = getattr(system, "layout", None)
        if layout is None:
            names.append(system.get_name()[len(LOG_PREFIX) :])
        else:
            names += [name for name, _ in layout]
    return names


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
        data = log.data().T
        layout = getattr(system, "layout", None)
        if layout is None:
            logs[system.get_name()[len(LOG_PREFIX) :]] = data.copy()
            continue
        start = 0
        for name, size in layout:
            logs[name] = data[:, start : start + size].copy()
            start += size
    return times, logs
