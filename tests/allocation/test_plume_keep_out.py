"""The plume keep-out (beyond the seed, its future-work item 9): the cone test in closed form,
the LP with thrusters held at zero against scipy's HiGHS on random instances (warm-started
along a drifting sequence, where the blocked set changes), and the field checks."""

import numpy as np
import pytest
from scipy.optimize import linprog

from dqdrake.algebra import euler321_to_quat, quat_exp
from dqdrake.config import ConfigError
from dqdrake.platform.allocation.plume import PlumeKeepOut, plume_hits
from dqdrake.platform.allocation.thruster_lp import ThrusterLp, allocation_matrix
from dqdrake.platform.parameters import PlatformParameters

P0 = PlatformParameters()
T_LP = 1.5 * P0.T_max
LEVEL = np.array([1.0, 0.0, 0.0, 0.0])


def test_the_target_straight_down_an_exhaust_is_hit_within_range_only():
    # Thruster 4 (index 3) pushes along -x_S: its exhaust leaves along +x_S from (0.077, 0.483).
    nozzle = P0.thruster_positions[3]
    for distance, hit in ((0.5, True), (1.49, True), (1.51, False)):
        keep_out = PlumeKeepOut(nozzle + np.array([distance, 0.0, 0.0]), 15.0, 1.5)
        hits = plume_hits(np.zeros(3), LEVEL, P0.thruster_positions, P0.thruster_directions,
                          keep_out)  # fmt: skip
        assert hits[3] == hit, distance
        # Thruster 6 (index 5) pushes along +x_S: the target is behind its exhaust.
        assert not hits[5]


@pytest.mark.parametrize("angle_deg, hit", [(14.9, True), (15.1, False)])
def test_the_cone_half_angle_is_the_edge(angle_deg, hit):
    nozzle = P0.thruster_positions[3]
    a = np.radians(angle_deg)
    keep_out = PlumeKeepOut(nozzle + np.array([np.cos(a), np.sin(a), 0.0]), 15.0, 1.5)
    assert plume_hits(np.zeros(3), LEVEL, P0.thruster_positions, P0.thruster_directions,
                      keep_out)[3] == hit  # fmt: skip


def test_the_cones_move_with_the_platform():
    # Turned 90 deg in yaw and moved: thruster 4's exhaust now leaves along +y_I.
    q_SI = euler321_to_quat(np.pi / 2, 0.0, 0.0)
    r_CR = np.array([2.0, 1.0, -1.0])
    R_IS = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    nozzle_I = r_CR + R_IS @ P0.thruster_positions[3]
    keep_out = PlumeKeepOut(nozzle_I + np.array([0.0, 1.0, 0.0]), 15.0, 1.5)
    hits = plume_hits(r_CR, q_SI, P0.thruster_positions, P0.thruster_directions, keep_out)
    assert np.flatnonzero(hits).tolist() == [3]


def highs(P, u, upper):
    """(feasible, optimal cost) by HiGHS with the bounds [0, upper]; if infeasible the
    least-violation LP's cost |u - P T|_1 + 1e-6 w^T T."""
    bounds = list(zip(np.zeros(12), upper, strict=True))
    lp = linprog(np.ones(12), A_eq=P, b_eq=u, bounds=bounds, method="highs")
    if lp.status == 0:
        return True, lp.fun
    assert lp.status == 2
    c = np.concatenate((np.full(12, 1e-6), np.ones(10)))
    A = np.hstack((P, np.eye(5), -np.eye(5)))
    return False, linprog(c, A_eq=A, b_eq=u, bounds=bounds + [(0, None)] * 10).fun


def test_the_lp_with_blocked_thrusters_matches_highs_and_never_fires_them():
    lp = ThrusterLp(P0.thruster_directions, P0.thruster_positions, T_LP, policy="least_violation")
    programs = lp.programs()
    rng = np.random.default_rng(7)
    basis, feasible, blocked_counts = None, [], []
    angles = np.array([0.05, -0.05, 0.3])
    T_star = rng.uniform(0.0, 0.5, 12) * T_LP
    blocked = np.zeros(12, bool)
    for _ in range(600):
        angles += rng.normal(0.0, [0.002, 0.002, 0.01])
        T_star = np.clip(T_star + rng.normal(0.0, 0.03, 12) * T_LP, 0.0, T_LP)
        if rng.random() < 0.1:  # the blocked set changes now and then, as the platform moves
            blocked = rng.random(12) < 0.25
        q = quat_exp(angles)
        P = allocation_matrix(P0.thruster_directions, P0.thruster_positions, q)
        u = P @ T_star
        upper = np.where(blocked, 0.0, T_LP)
        result = lp.solve(u, q, programs, basis, upper)
        ok, cost = highs(P, u, upper)
        assert result.feasible == ok
        assert np.all(result.T[blocked] == 0.0)
        assert np.all(result.T >= 0.0) and np.all(result.T <= upper)
        if ok:
            np.testing.assert_allclose(P @ result.T, u, rtol=0.0, atol=1e-9)
            assert result.T.sum() == pytest.approx(cost, rel=1e-9, abs=1e-12)
        else:
            assert result.violation + 1e-6 * result.T.sum() == pytest.approx(cost, rel=1e-9)
        basis = result.basis
        feasible.append(ok)
        blocked_counts.append(blocked.sum())
    assert 0.2 < np.mean(feasible) < 0.95  # both kinds occur
    assert max(blocked_counts) >= 3


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("half_angle_deg", 0.0, r"actuators.keep_out.half_angle_deg must be in \(0, 90\)"),
        ("half_angle_deg", 90.0, r"half_angle_deg must be in \(0, 90\)"),
        ("range_m", -1.0, r"actuators.keep_out.range_m must be positive"),
        ("target_r_I", [1.0, 2.0], r"actuators.keep_out.target_r_I must be 3 finite numbers"),
    ],
)
def test_bad_keep_out_fields_are_named(field, value, message):
    keep_out = PlumeKeepOut()
    setattr(keep_out, field, value)
    with pytest.raises(ConfigError, match=message):
        keep_out.check("actuators.keep_out")
