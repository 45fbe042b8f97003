"""The disturbance estimate on the platform (beyond the seed's platform code, its §7.1 item
10.3): on a constant floor slope, holding a pose, f_d_hat converges to the closed-form steady
state and takes the position offset the seed's law leaves (about 3 cm) away."""

import copy
import dataclasses as dc
from pathlib import Path

import numpy as np
import pytest

from dqdrake.algebra import quat_to_rotation
from dqdrake.config import ConfigError
from dqdrake.platform.floor import floor_force_I
from dqdrake.scenario import load_scenario, simulate
from dqdrake.scenario.registry import kind_of

ROOT = Path(__file__).parents[2]
BASE = load_scenario(ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml")


def test_on_a_constant_slope_f_d_hat_converges_to_the_slope_force_over_the_thrust_factor():
    # Zero tracking error and velocity at the steady state leave the law's force -f_d_hat,
    # which the thrusters deliver times thrust_factor (the actual thrust over the measured
    # T_max the LP uses), against the slope's force F_S: f_d_hat = F_S / thrust_factor.
    s = copy.deepcopy(BASE)
    s.reference = dc.replace(s.reference, hold=1000.0)  # hold the first pose throughout
    s.controller = dc.replace(s.controller, adapt_disturbance=True, K_f=5.0, K_tau=0.01)
    result = simulate(s, duration=120.0)
    p = s.platform
    # The LP delivers the law's force in the floor's plane, [f^I_1, f^I_2] (with tau^S_3): the
    # balance holds for R_IS f_hat in I's plane, whatever the stage's small tilt.
    R_IS = quat_to_rotation(result.logs["truth_pose"][-1, :4])
    F_I = floor_force_I(s.floor, p.m_t, p.g, 0.0, 0.0)
    f_hat = result.logs["disturbance_estimate"][-1, :3]
    # Measured after 120 s: within 1.3% in the plane (still creeping up), 0.007 N along K_S.
    np.testing.assert_allclose((R_IS @ f_hat)[:2], F_I[:2] / p.thrust_factor, rtol=0.03)
    assert abs(f_hat[2]) < 0.02
    assert result.metrics["final_position_error_cm"] < 0.1  # the seed's law: 3.9 cm


def test_the_disturbance_gains_must_be_positive():
    s = copy.deepcopy(BASE)
    s.controller = dc.replace(s.controller, adapt_disturbance=True, K_f=0.0)
    with pytest.raises(ConfigError, match=r"controller\.K_f"):
        kind_of(s).validate(s)
