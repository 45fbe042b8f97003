"""Every shipped scenario runs with Drake's own Simulator from its diagram's default context
(only the scenario's SimulatorConfig applied), giving the logs of ``simulate()`` bit for bit,
and again from a fresh context of the same diagram."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator

from dqdrake.scenario import build_diagram, load_scenario, simulate, simulator_config, start_time
from dqdrake.systems import collect_logs

SCENARIOS = sorted((Path(__file__).parents[2] / "scenarios").glob("*.yaml"))
DURATION = 0.6  # [s]: past the first samples of every sensor and on-board cycle, or
LOG_PERIODS = 2.5  # this many log periods where those are longer (five samples)


def plain_run(diagram, scenario, duration):
    """What a script does: nothing but the scenario's simulator config and start time."""
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(scenario), simulator)
    t0 = start_time(scenario)
    simulator.get_mutable_context().SetTime(t0)
    simulator.AdvanceTo(t0 + duration)
    return collect_logs(diagram, simulator.get_context())


def assert_same_logs(a, b):
    (t_a, logs_a), (t_b, logs_b) = a, b
    np.testing.assert_array_equal(t_a, t_b)
    assert logs_a.keys() == logs_b.keys()
    for name in logs_a:
        np.testing.assert_array_equal(logs_a[name], logs_b[name], err_msg=name)


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_plain_simulator_reproduces_simulate(path):
    scenario = load_scenario(path)
    duration = max(DURATION, LOG_PERIODS * scenario.simulation.log_period)
    result = simulate(scenario, duration=duration)
    assert result.status == "completed", result.reason
    diagram = build_diagram(scenario)
    first = plain_run(diagram, scenario, duration)
    assert len(first[0]) > 2
    # simulate() adds derived entries (tracking errors) to its logs: compare the logged ones.
    logged = {k: result.logs[k] for k in first[1]}
    assert_same_logs(first, (result.times, logged))
    assert_same_logs(plain_run(diagram, scenario, duration), first)
