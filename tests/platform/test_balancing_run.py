"""The shipped balancing scenario: each iteration's estimate holds the true offset within its
own 3 sigma, the offset falls below the dissertation's manual balance, and the §6.7.1 run
after balancing starts where this run leaves the slides."""

from pathlib import Path

import numpy as np
import pytest

from dqdrake.config import ConfigError
from dqdrake.platform.balancing.scenario.outputs import balancing_report
from dqdrake.scenario import load_scenario, simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
AXES = ("x", "y", "z")
# The dissertation's simulation of §6.7.1: r_s/CR = [5e-6, 5e-6, 0] m after the manual balance.
MANUAL_OFFSET_UM = np.hypot(5.0, 5.0)


@pytest.fixture(scope="module")
def run():
    return simulate(load_scenario(SCENARIOS / "platform_3dof_balancing.yaml"))


def test_every_estimate_holds_the_true_offset_within_its_three_sigma(run):
    m = run.metrics
    assert run.status == "completed" and m["balancing_time_s"] is not None
    for k in range(1, 5):
        for a in AXES:
            error = (
                m[f"iteration_{k}_estimated_offset_{a}_um"] - m[f"iteration_{k}_true_offset_{a}_um"]
            )
            assert abs(error) <= m[f"iteration_{k}_three_sigma_{a}_um"], (k, a)


def test_the_offset_ends_below_the_manual_balance(run):
    """From 27 um to under a tenth of the manual balance's 7.1 um, within the wheels'
    momentum (the run would stop at a wheel over its speed limit)."""
    m = run.metrics
    assert m["initial_offset_um"] == pytest.approx(np.linalg.norm([20.0, -15.0, 10.0]))
    assert m["final_residual_offset_um"] < 0.1 * MANUAL_OFFSET_UM
    assert m["iteration_1_residual_offset_um"] < m["initial_offset_um"]
    assert m["max_wheel_speed_rpm"] < 3500.0


def test_the_balanced_6_7_1_scenario_starts_where_this_run_leaves_the_slides(run):
    balanced = load_scenario(SCENARIOS / "platform_3dof_vscmg_imu_attitude_tracking_balanced.yaml")
    d = [run.metrics[f"final_balance_mass_command_{a}_mm"] * 1e-3 for a in AXES]
    np.testing.assert_allclose(balanced.initial_state.balance_mass_position_m, d, atol=1e-11)
    np.testing.assert_array_equal(balanced.platform.r_s_CR_S, [20e-6, -15e-6, 10e-6])


@pytest.mark.parametrize(
    "change, message",
    [
        (("configuration: 3dof", "configuration: 5dof"), "configuration must be 3dof"),
        (("balance_mass: 1.0", "balance_mass: 0.0"), "platform.balance_mass must be positive"),
        (("  iterations: 4", "  iterations: 0"), "balancing.iterations must be a positive"),
        (("  tilt_deg: 10.0", "  tilt_deg: 45.0"), "balancing.tilt_deg must be below 30"),
    ],
)
def test_bad_fields_are_named(tmp_path, change, message):
    text = (SCENARIOS / "platform_3dof_balancing.yaml").read_text()
    assert change[0] in text
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace(change[0], change[1]))
    with pytest.raises(ConfigError, match=message):
        load_scenario(path)


def test_no_correction_of_the_shipped_run_reaches_the_slides_travel(run):
    assert [run.metrics[f"iteration_{k}_slides_at_travel"] for k in range(1, 5)] == [0.0] * 4


def test_a_correction_beyond_the_slides_travel_is_reported():
    """With a 0.1 mm travel the 1 kg masses move the centre of mass by at most 0.75 um per
    axis, far from the 27 um offset: the first correction leaves all three slides at their
    end stop, and the status and the report say so."""
    s = load_scenario(SCENARIOS / "platform_3dof_balancing.yaml")
    s.platform.balance_travel = 1e-4
    s.balancing.iterations = 1
    s.simulation.duration = 37.0  # iteration 1 ends at 35.4 s
    result = simulate(s)
    assert result.metrics["iteration_1_slides_at_travel"] == 3.0
    np.testing.assert_allclose(
        np.abs([result.metrics[f"final_balance_mass_command_{a}_mm"] for a in AXES]), 0.1
    )
    assert result.metrics["final_residual_offset_um"] > 0.9 * result.metrics["initial_offset_um"]
    assert "iteration 1: 3 slide(s) at their travel (±0.1 mm)" in balancing_report(
        s, result.metrics
    )
