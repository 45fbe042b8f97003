"""The logs of a run: one logger for every signal, split back by name exactly as loggers of
their own record them; the log monitor names the first non-finite signal."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import BasicVector, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput

from dqdrake.systems import add_log_monitor, add_logs, collect_logs, logged_names
from dqdrake.systems.logs import LOG_PREFIX


class Signals(LeafSystem):
    """Outputs a (2), b (3) and c (1), functions of time; b turns NaN from t = 0.35 on."""

    def __init__(self) -> None:
        super().__init__()
        for name, size, f in (
            ("a", 2, lambda t: [np.sin(t), t * t]),
            ("b", 3, lambda t: [t, np.nan if t >= 0.35 else 1.0, -t]),
            ("c", 1, lambda t: [np.exp(t)]),
        ):
            self.DeclareVectorOutputPort(
                name,
                BasicVector(size),
                lambda context, out, f=f: out.SetFromVector(f(context.get_time())),
                prerequisites_of_calc={self.time_ticket()},
            )


def run(t_final: float, monitor: bool):
    builder = DiagramBuilder()
    signals = builder.AddNamedSystem("signals", Signals())
    ports = {name: signals.GetOutputPort(name) for name in ("a", "b", "c")}
    logged = add_logs(builder, ports, 0.1)
    own = {}
    for name, port in ports.items():  # a logger of its own per signal, as a reference
        own[name] = LogVectorOutput(port, builder, 0.1)
        own[name].set_name(f"reference_{name}")
    if monitor:
        add_log_monitor(builder, logged, 0.1)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    status = simulator.AdvanceTo(t_final)
    return diagram, simulator.get_context(), own, status


def test_each_signal_gets_back_exactly_what_a_logger_of_its_own_records():
    diagram, context, own, _ = run(0.3, monitor=False)
    times, logs = collect_logs(diagram, context)
    assert list(logs) == logged_names(diagram) == ["a", "b", "c"]
    for name, logger in own.items():
        np.testing.assert_array_equal(logs[name], logger.FindLog(context).data().T)
        np.testing.assert_array_equal(times, logger.FindLog(context).sample_times())
    assert logs["b"].shape == (3, 3) and logs["b"].flags["C_CONTIGUOUS"]


def test_the_log_monitor_names_the_first_non_finite_signal():
    _, _, _, status = run(1.0, monitor=True)
    assert status.return_time() == pytest.approx(0.4)
    assert status.message() == "non-finite b"


def test_loggers_named_per_signal_are_read_too():
    builder = DiagramBuilder()
    signals = builder.AddNamedSystem("signals", Signals())
    LogVectorOutput(signals.GetOutputPort("c"), builder, 0.1).set_name(LOG_PREFIX + "c")
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.2)
    _, logs = collect_logs(diagram, simulator.get_context())
    assert logged_names(diagram) == ["c"]
    np.testing.assert_array_equal(logs["c"][:, 0], np.exp([0.0, 0.1, 0.2]))


def test_a_second_call_logs_beside_the_first():
    builder = DiagramBuilder()
    signals = builder.AddNamedSystem("signals", Signals())
    add_logs(builder, {"a": signals.GetOutputPort("a")}, 0.1)
    add_logs(builder, {"c": signals.GetOutputPort("c")}, 0.1)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(0.2)
    _, logs = collect_logs(diagram, simulator.get_context())
    assert sorted(logged_names(diagram)) == ["a", "c"]
    np.testing.assert_array_equal(logs["c"][:, 0], np.exp([0.0, 0.1, 0.2]))
