"""The thruster LP (§6.4) against scipy's HiGHS on random instances, and the infeasibility
policies."""

import numpy as np
import pytest
from scipy.optimize import linprog

from dqdrake.algebra import quat_exp
from dqdrake.allocation.thruster_lp import ThrusterLp, allocation_matrix
from dqdrake.platform.parameters import PlatformParameters

P0 = PlatformParameters()
T_LP = 1.5 * P0.T_max


def make(policy="stop", solver="clp"):
    return ThrusterLp(
        P0.thruster_directions, P0.thruster_positions, T_LP, policy=policy, solver=solver
    )


def random_attitude(rng):
    # A 5-DOF-like attitude: yaw anywhere, roll and pitch within 30 deg.
    return quat_exp(np.array([*rng.uniform(-0.25, 0.25, 2), rng.uniform(-np.pi / 2, np.pi / 2)]))


@pytest.mark.parametrize("solver", ["clp", "clarabel"])
def test_random_feasible_instances_match_highs(solver):
    lp = make(solver=solver)
    programs = lp.programs()  # one workspace for every solve, as a system's context has
    rng = np.random.default_rng(0)
    n = 1000 if solver == "clp" else 200
    for _ in range(n):
        q = random_attitude(rng)
        P = allocation_matrix(P0.thruster_directions, P0.thruster_positions, q)
        u = P @ (rng.uniform(0, 1, 12) * T_LP)  # feasible by construction
        result = lp.solve(u, q, programs)
        assert result.feasible
        T = result.T
        tol = 1e-9 if solver == "clp" else 1e-7
        assert np.all(T >= -tol) and np.all(T <= T_LP + tol)
        np.testing.assert_allclose(P @ T, u, atol=tol * max(1.0, np.abs(u).max()))
        reference = linprog(
            np.ones(12),
            A_eq=P,
            b_eq=u,
            bounds=list(zip(np.zeros(12), T_LP, strict=True)),
            method="highs",
        )
        assert reference.status == 0
        assert T.sum() == pytest.approx(reference.fun, abs=1e-7 if solver == "clp" else 1e-5)


def test_infeasible_instances_take_the_policy_path():
    q = np.array([1.0, 0, 0, 0])
    u = np.array([100.0, 0, 0, 0, 0])  # 100 N: far beyond the thrusters
    stop = make("stop").solve(u, q)
    # No thrust: what is not produced is all of u.
    assert not stop.feasible and np.all(stop.T == 0.0) and stop.violation == 100.0
    least = make("least_violation").solve(u, q)
    assert not least.feasible
    P = allocation_matrix(P0.thruster_directions, P0.thruster_positions, q)
    # Reference: minimise the 1-norm of u - P T over the bounds (scipy, with explicit slacks).
    c = np.concatenate((np.zeros(12), np.ones(10)))
    A = np.hstack((P, np.eye(5), -np.eye(5)))
    bounds = list(zip(np.zeros(12), T_LP, strict=True)) + [(0, None)] * 10
    reference = linprog(c, A_eq=A, b_eq=u, bounds=bounds, method="highs")
    assert least.violation == pytest.approx(reference.fun, rel=1e-6)
    assert np.all(least.T >= 0.0) and np.all(least.T <= T_LP)
    # A pure +I_I force: thrusters 6 and 10 (+I_S) at full LP thrust, with the torque they
    # make cancelled as far as possible.
    assert least.T[5] + least.T[9] > 0.9 * (T_LP[5] + T_LP[9])


def test_bad_policy_is_named():
    with pytest.raises(ValueError, match="policy must be one of"):
        make("ignore")
