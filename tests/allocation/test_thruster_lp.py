"""The thruster LP (§6.4): the dual simplex from a given basis against scipy's HiGHS and the
previous Clp-from-scratch solve (today_thruster_lp) on random and recorded instances, the
warm path's use, the solver fallback, and the infeasibility policies."""

from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog
from today_thruster_lp import TodayThrusterLp

from dqdrake.algebra import quat_exp
from dqdrake.platform.allocation.thruster_lp import (
    AT_LOWER,
    AT_UPPER,
    BASIC,
    ThrusterLp,
    allocation_matrix,
    vertex_basis,
)
from dqdrake.platform.parameters import PlatformParameters
from tests.kernel_paths import kernels

P0 = PlatformParameters()
T_LP = 1.5 * P0.T_max
DATA = Path(__file__).parent / "data" / "thruster_lp_sequence.npz"
# The optimal costs agree to 1e-9 relative (measured: 3e-15), on a floor of 1e-12 N for the
# costs near zero; a solution's P T = u to 1e-9 N and its bounds to 1e-12 N.
COST_RTOL, COST_FLOOR, RESIDUAL_TOL = 1e-9, 1e-12, 1e-9


def make(policy="least_violation", solver="clp"):
    return ThrusterLp(
        P0.thruster_directions, P0.thruster_positions, T_LP, policy=policy, solver=solver
    )


def today(policy="least_violation"):
    return TodayThrusterLp(P0.thruster_directions, P0.thruster_positions, T_LP, None, policy)


def matrix(q):
    return allocation_matrix(P0.thruster_directions, P0.thruster_positions, q)


def random_attitude(rng):
    # A 5-DOF-like attitude: yaw anywhere, roll and pitch within 15 deg.
    return quat_exp(np.array([*rng.uniform(-0.13, 0.13, 2), rng.uniform(-np.pi / 2, np.pi / 2)]))


def random_basis(rng):
    basis = np.where(rng.random(12) < 0.5, AT_UPPER, AT_LOWER)
    basis[rng.choice(12, 5, replace=False)] = BASIC
    return basis


def highs(P, u):
    """(feasible, optimal cost) by HiGHS; if infeasible, the least-violation LP's optimal
    cost: |u - P T|_1 + 1e-6 w^T T (its thrust cost breaks ties), the slacks explicit."""
    bounds = list(zip(np.zeros(12), T_LP, strict=True))
    lp = linprog(np.ones(12), A_eq=P, b_eq=u, bounds=bounds, method="highs")
    if lp.status == 0:
        return True, lp.fun
    assert lp.status == 2  # infeasible
    c = np.concatenate((np.full(12, 1e-6), np.ones(10)))
    A = np.hstack((P, np.eye(5), -np.eye(5)))
    slack = linprog(c, A_eq=A, b_eq=u, bounds=bounds + [(0, None)] * 10, method="highs")
    return False, slack.fun


def check_against_references(result, P, u, reference, old):
    """``result`` against HiGHS (feasible, cost or least violation) and the Clp solve."""
    feasible, value = reference
    T = result.T
    assert result.feasible == feasible == old[1]
    assert np.all(T >= 0.0) and np.all(T <= T_LP)
    if feasible:
        np.testing.assert_allclose(P @ T, u, rtol=0.0, atol=RESIDUAL_TOL)
        for cost in (value, old[0].sum()):
            assert T.sum() == pytest.approx(cost, rel=COST_RTOL, abs=COST_FLOOR)
    else:
        assert result.violation + 1e-6 * T.sum() == pytest.approx(value, rel=COST_RTOL)
        assert result.violation == pytest.approx(old[2], rel=COST_RTOL, abs=COST_FLOOR)
        assert result.pivots == -1  # the LP solver decided


def drifting_instances(rng, n):
    """Attitude and u drifting smoothly: yaw, roll, pitch and a thrust pattern T* as random
    walks (u = s P T*), the scale s at times above 1 so that u leaves the thrusters' reach."""
    angles = np.array([0.05, -0.05, 0.3])
    T_star = rng.uniform(0.0, 0.6, 12) * T_LP
    for k in range(n):
        angles += rng.normal(0.0, [0.002, 0.002, 0.01])
        angles[:2] = np.clip(angles[:2], -0.2, 0.2)
        T_star = np.clip(T_star + rng.normal(0.0, 0.03, 12) * T_LP, 0.0, T_LP)
        q = quat_exp(angles)
        scale = 1.0 + 1.5 * max(0.0, np.sin(2 * np.pi * k / 300.0)) ** 4
        yield scale * matrix(q) @ T_star, q


def test_warm_starts_along_a_drifting_sequence_match_highs_and_clp():
    lp, old = make(), today()
    programs = lp.programs()
    basis, pivots, feasible = None, [], []
    for u, q in drifting_instances(np.random.default_rng(1), 1000):
        result = lp.solve(u, q, programs, basis)
        P = matrix(q)
        check_against_references(result, P, u, highs(P, u), old.solve(u, q))
        basis = result.basis
        pivots.append(result.pivots)
        feasible.append(result.feasible)
    pivots, feasible = np.array(pivots), np.array(feasible)
    assert 0.1 < feasible.mean() < 0.9, feasible.mean()  # both kinds of instance occur
    # From the previous basis: few pivots, the solver only where u is out of reach.
    assert np.all(pivots[feasible] >= 0) and np.median(pivots[feasible]) <= 2


def test_starts_from_random_unrelated_bases_match_highs_and_clp():
    lp, old = make(), today()
    programs = lp.programs()
    rng = np.random.default_rng(2)
    pivots = []
    for k in range(1000):
        q = random_attitude(rng)
        P = matrix(q)
        u = P @ (rng.uniform(0, 1, 12) * T_LP) * (1.0 if k % 3 else 2.5)
        result = lp.solve(u, q, programs, random_basis(rng))
        check_against_references(result, P, u, highs(P, u), old.solve(u, q))
        pivots.append(result.pivots)
    pivots = np.array(pivots)
    # Most feasible instances are solved by pivots from the random basis (singular bases
    # go to the solver).
    assert np.mean(pivots[np.arange(1000) % 3 != 0] > 0) > 0.9


def test_stop_policy_instances_match_the_clp_solve():
    lp, old = make("stop"), today("stop")
    rng = np.random.default_rng(3)
    basis = None
    for k in range(300):
        q = random_attitude(rng)
        u = matrix(q) @ (rng.uniform(0, 1, 12) * T_LP) * (1.0 if k % 2 else 3.0)
        result = lp.solve(u, q, None, basis)
        T, feasible, violation = old.solve(u, q)
        assert result.feasible == feasible
        if feasible:
            assert result.T.sum() == pytest.approx(T.sum(), rel=COST_RTOL, abs=COST_FLOOR)
        else:
            # No thrust: what is not produced is all of u; the basis is kept.
            assert np.all(result.T == 0.0) and result.violation == violation
            kept = lp.default_basis if basis is None else basis
            np.testing.assert_array_equal(result.basis, kept)
        basis = result.basis


def test_the_warm_path_is_taken_on_the_recorded_closed_loop_sequence():
    # u and q_SI at the 100 Hz updates of §6.7.4 (20-45 s), recorded by
    # record_thruster_lp_sequence.py beside this file.
    recorded = np.load(DATA)
    lp, old = make(), today()
    basis, pivots, differs = None, [], 0
    for u, q in zip(recorded["u"], recorded["q_SI"], strict=True):
        result = lp.solve(u, q, None, basis)
        T, feasible, _ = old.solve(u, q)
        assert result.feasible and feasible
        assert result.T.sum() == pytest.approx(T.sum(), rel=COST_RTOL, abs=COST_FLOOR)
        differs += np.abs(result.T - T).max() > 1e-9
        basis = result.basis
        pivots.append(result.pivots)
    pivots = np.array(pivots)
    # Measured: 72% of the updates keep the last basis (0 pivots), 99.7% need <= 3, none the
    # solver; and every T is Clp's (no tied optimum met here).
    assert np.mean(pivots == 0) > 0.6 and np.mean(pivots <= 3) > 0.95
    assert np.all(pivots >= 0)
    assert differs == 0


def test_the_vertex_basis_of_a_solver_solution_is_optimal():
    lp, old = make(), today()
    rng = np.random.default_rng(4)
    for _ in range(200):
        q = random_attitude(rng)
        P = matrix(q)
        u = P @ (rng.uniform(0, 1, 12) * T_LP)
        T, feasible, _ = old.solve(u, q)
        basis = vertex_basis(P, T, T_LP)
        assert feasible and np.count_nonzero(basis == BASIC) == 5
        result = lp.dual_simplex(lp.bordered(u, q), basis)
        assert result is not None and result[2] == 0  # no pivot: it is optimal as it is
        np.testing.assert_allclose(result[0], T, atol=1e-9)


@pytest.mark.parametrize("solver", ["clp", "clarabel"])
def test_the_solver_takes_over_after_max_pivots(solver):
    # max_pivots = 0: any basis that is not optimal as it is goes to the LP solver.
    lp = ThrusterLp(P0.thruster_directions, P0.thruster_positions, T_LP, solver=solver,
                    max_pivots=0)  # fmt: skip
    rng = np.random.default_rng(5)
    tol = 1e-9 if solver == "clp" else 1e-7
    by_solver = 0
    for _ in range(100):
        q = random_attitude(rng)
        P = matrix(q)
        u = P @ (rng.uniform(0, 1, 12) * T_LP)
        result = lp.solve(u, q, None, random_basis(rng))
        assert result.feasible and result.pivots in (0, -1)
        by_solver += result.pivots == -1
        assert np.all(result.T >= 0.0) and np.all(result.T <= T_LP)
        np.testing.assert_allclose(P @ result.T, u, atol=tol)
        assert result.T.sum() == pytest.approx(highs(P, u)[1], rel=tol)
        if solver == "clp":
            # The basis recovered from the solver's vertex is optimal as it is.
            assert lp.dual_simplex(lp.bordered(u, q), result.basis)[2] == 0
    assert by_solver > 90


def test_a_singular_basis_still_gives_the_optimum():
    # The four +K_S thrusters (2, 5, 8, 11) share their force row and make no torque about
    # K_S: with any fifth one, B is singular (numerically: pivots of 1e-17).
    basis = np.full(12, AT_LOWER)
    basis[[0, 1, 4, 7, 10]] = BASIC
    lp = make()
    rng = np.random.default_rng(6)
    for _ in range(100):
        q = random_attitude(rng)
        P = matrix(q)
        u = P @ (rng.uniform(0, 1, 12) * T_LP)
        result = lp.solve(u, q, None, basis)
        assert result.feasible
        np.testing.assert_allclose(P @ result.T, u, atol=RESIDUAL_TOL)
        assert result.T.sum() == pytest.approx(highs(P, u)[1], rel=COST_RTOL)


def test_infeasible_instances_take_the_policy_path():
    q = np.array([1.0, 0, 0, 0])
    u = np.array([100.0, 0, 0, 0, 0])  # 100 N: far beyond the thrusters
    stop = make("stop").solve(u, q)
    # No thrust: what is not produced is all of u.
    assert not stop.feasible and np.all(stop.T == 0.0) and stop.violation == 100.0
    least = make("least_violation").solve(u, q)
    assert not least.feasible
    assert least.violation + 1e-6 * least.T.sum() == pytest.approx(highs(matrix(q), u)[1])
    assert np.all(least.T >= 0.0) and np.all(least.T <= T_LP)
    # A pure +I_I force: thrusters 6 and 10 (+I_S) at full LP thrust, with the torque they
    # make cancelled as far as possible.
    assert least.T[5] + least.T[9] > 0.9 * (T_LP[5] + T_LP[9])


def test_bad_policy_and_basis_are_named():
    with pytest.raises(ValueError, match="policy must be one of"):
        make("ignore")
    with pytest.raises(ValueError, match="basis must be 12 statuses, five of them BASIC"):
        make().solve(np.zeros(5), [1.0, 0, 0, 0], basis=np.zeros(12))


def solve_on_both_paths(lp, *args):
    """(numpy path's result, compiled path's result) of lp.solve(*args)."""
    results = []
    for enabled in (False, True):
        with kernels(enabled):
            results.append(lp.solve(*args))
    return results


def assert_same_result(a, b):
    """The same decisions, and thrusts to 1e-12 N: the numpy path's products run numpy's
    OpenBLAS, the kernel's scipy's (bit for bit the same where both run the same compute
    kernels, as measured on the development machine)."""
    assert (a.feasible, a.pivots) == (b.feasible, b.pivots)
    assert np.array_equal(a.basis, b.basis)
    np.testing.assert_allclose(b.T, a.T, rtol=0.0, atol=1e-12)
    assert b.violation == pytest.approx(a.violation, rel=1e-9, abs=1e-15)


def test_the_kernel_is_the_numpy_path_bit_for_bit():
    # The recorded §6.7.4 sequence warm-started, random bases (singular ones among them), out
    # of reach instances, thrusters held off (T_upper 0) and max_pivots reached.
    lp, capped = make(), ThrusterLp(P0.thruster_directions, P0.thruster_positions, T_LP,
                                    max_pivots=1)  # fmt: skip
    recorded = np.load(DATA)
    basis, pivots = None, set()
    for u, q in zip(recorded["u"][:400], recorded["q_SI"][:400], strict=True):
        a, b = solve_on_both_paths(lp, u, q, None, basis)
        assert_same_result(a, b)
        basis = a.basis
        pivots.add(a.pivots)
    rng = np.random.default_rng(7)
    for k in range(600):
        q = random_attitude(rng)
        u = matrix(q) @ (rng.uniform(0, 1, 12) * T_LP) * (1.0 if k % 3 else 2.5)
        upper = T_LP * (rng.random(12) > 0.2) if k % 4 == 0 else None
        for problem in (lp, capped):
            a, b = solve_on_both_paths(problem, u, q, None, random_basis(rng), upper)
            assert_same_result(a, b)
            pivots.add(a.pivots)
    assert {-1, 0, 1, 2} <= pivots
