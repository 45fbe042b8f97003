"""The plume keep-out on the platform (beyond the seed, its future-work item 9), on the logs of
a run: the §6.7.4 experiment with a target inside the circle, 17.5 s to 72.5 s of the
experiment's clock (the target enters the plumes after about 57 s). With the keep-out the LP
never commands a thruster it has blocked and, from the true pose, no firing thruster has the
target in its plume; the seed's LP, in the same window, fires into it."""

from pathlib import Path

import numpy as np
import pytest

from dqdrake.scenario import load_scenario, simulate

ROOT = Path(__file__).parents[2]
DURATION = 55.0


@pytest.fixture(scope="module")
def runs():
    return {
        name: simulate(load_scenario(ROOT / "scenarios" / f"{name}.yaml"), duration=DURATION)
        for name in (
            "platform_5dof_thrusters_plume_keep_out",
            "platform_5dof_thrusters_plume_target",
        )
    }


def test_the_keep_out_never_fires_a_thruster_whose_plume_holds_the_target(runs):
    result = runs["platform_5dof_thrusters_plume_keep_out"]
    assert result.status == "completed"
    blocked = result.logs["plume_hits"] > 0.5
    assert blocked.any()  # the target is in a plume during the run
    assert np.all(result.logs["thrust_command"][blocked] == 0.0)
    assert result.metrics["max_thrust_command_of_blocked_thrusters_n"] == 0.0
    assert result.metrics["fraction_of_time_plume_on_target"] == 0.0


def test_the_seed_lp_fires_into_the_target_in_the_same_window(runs):
    seed = runs["platform_5dof_thrusters_plume_target"]
    assert "plume_hits" not in seed.logs  # not enforced: the seed's allocation
    # Measured 0.0047 of the window (13 of 2750 logged instants, all after 57 s).
    assert seed.metrics["fraction_of_time_plume_on_target"] > 0.002
