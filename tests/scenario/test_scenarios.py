"""The shipped §3.3.1 scenarios: each of the three cases converges (seed Figures 7-9)."""

import re
from pathlib import Path

import numpy as np
import pytest

from dqdrake.scenario import load_scenario, simulate

SCENARIOS = Path(__file__).parents[2] / "scenarios"
CASES = [
    "rigid_body_sinusoidal_tracking",
    "rigid_body_sinusoidal_tracking_velocity_free_kf1",
    "rigid_body_sinusoidal_tracking_velocity_free_kf10",
]
METRICS = {
    "final_position_error_m",
    "final_attitude_error_deg",
    "final_linear_velocity_error_m_s",
    "final_angular_velocity_error_deg_s",
    "max_control_force_n",
    "max_control_torque_n_m",
    "delta_v_m_s",
}


@pytest.mark.long
@pytest.mark.parametrize("name", CASES)
def test_case_converges_by_300_s(name):
    result = simulate(load_scenario(SCENARIOS / f"{name}.yaml"))
    assert result.status == "completed"
    assert result.times[-1] == pytest.approx(300.0)
    m = result.metrics
    # Bars: position < 1e-3 m and attitude < 0.05 deg at t = 300 s (measured ~5e-6 m,
    # ~1e-4 deg).
    assert m["final_position_error_m"] < 1e-3
    assert m["final_attitude_error_deg"] < 0.05
    assert m["final_linear_velocity_error_m_s"] < 1e-4
    assert m["final_angular_velocity_error_deg_s"] < 1e-2


@pytest.mark.parametrize("name", CASES)
def test_case_short_run(name):
    # The shortened form of the long run: same wiring, 15 s, the error must be shrinking.
    result = simulate(load_scenario(SCENARIOS / f"{name}.yaml"), duration=15.0)
    assert result.status == "completed" and result.reason is None
    assert set(result.metrics) == METRICS
    r = np.linalg.norm(result.logs["error_r_BD_B"], axis=1)
    # Measured r(15 s) / r(0): 0.04 (velocity feedback), 0.31 (kf = 1), 0.48 (kf = 10); the
    # trajectories themselves are checked against an independent integration in
    # test_closed_loop.py.
    assert r[-1] < 0.6 * r[0]
    assert result.metrics["max_control_force_n"] > 0.0


def test_same_scenario_same_result():
    scenario = load_scenario(SCENARIOS / f"{CASES[1]}.yaml")
    a = simulate(scenario, duration=3.0)
    b = simulate(scenario, duration=3.0)
    for key in a.logs:
        np.testing.assert_array_equal(a.logs[key], b.logs[key])


def test_velocity_free_peak_force_grows_with_filter_bandwidth():
    # Seed Figure 9: at t = 0 the filter output is z = kd kf q_BD(0), so the kf = 10 controller
    # starts with a much larger dual force than kf = 1.
    peaks = [
        simulate(load_scenario(SCENARIOS / f"{name}.yaml"), duration=2.0).metrics[
            "max_control_force_n"
        ]
        for name in CASES[1:]
    ]
    assert peaks[1] > 3.0 * peaks[0]


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # the blow-up is the point
def test_divergent_run_stops_cleanly_with_reason_and_partial_logs():
    # Explicit Euler at 0.1 s on a kf = 1000 filter is unstable (|1 - kf h| = 99): the state
    # overflows, the monitor stops the run, and what was logged before is kept.
    scenario = load_scenario(SCENARIOS / f"{CASES[2]}.yaml")
    scenario.controller.kf = 1000.0
    scenario.simulation.integrator = "explicit_euler"
    result = simulate(scenario, duration=20.0)
    assert result.status == "stopped"
    # Either the monitor sees the non-finite state or the plant refuses the NaN force first.
    assert re.search(r"at t=\d+\.\d+ s: .*(non-finite|NaN)", result.reason), result.reason
    assert 0.0 < result.sim_time_s < 20.0
    assert len(result.times) > 0 and np.all(np.isfinite(result.logs["pose"]))
    assert set(result.metrics) == METRICS


def test_delta_v_is_the_integral_of_the_control_force_over_mass():
    scenario = load_scenario(SCENARIOS / f"{CASES[0]}.yaml")
    scenario.simulation.log_period = 0.01
    result = simulate(scenario, duration=20.0)
    f = np.linalg.norm(result.logs["dual_force"][:, :3], axis=1) / scenario.body.mass
    trapezoid = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(result.times)))
    # The integrator-held state vs the trapezoid rule on 10 ms samples of a smooth force.
    assert result.metrics["delta_v_m_s"] == pytest.approx(trapezoid, rel=1e-3)


def test_an_arithmetic_error_inside_a_system_stops_the_run_cleanly(monkeypatch):
    # A Python system that overflows (e.g. |r|**5 on a runaway trial step) raises
    # OverflowError, not RuntimeError: the run must still end "stopped" with its logs.
    import dqdrake.control.velocity_feedback as module

    law = module.velocity_feedback_dual_force
    calls = []

    def overflowing(*args):
        calls.append(None)
        if len(calls) > 200:
            raise OverflowError("(34, 'Numerical result out of range')")
        return law(*args)

    monkeypatch.setattr(module, "velocity_feedback_dual_force", overflowing)
    result = simulate(load_scenario(SCENARIOS / f"{CASES[0]}.yaml"), duration=5.0)
    assert result.status == "stopped"
    assert "Numerical result out of range" in result.reason
    assert len(result.times) > 0
