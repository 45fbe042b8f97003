"""Thruster allocation by linear programming (seed §6.4).

    minimise w^T T  subject to  0 <= T_i <= T_i,max,LP = 1.5 T_i,max,  u = P T   (Eqs. 238-240)

with u = [f^I_c,1, f^I_c,2, tau^S_c] (5), P = [P_f; P_tau]: P_f the first two rows of R_I<-S
times the thrusters' unit directions (Eqs. 241-242), P_tau their moments r_i x d_i about CR
(Eqs. 243-244).

Each solve starts from a basis (:meth:`ThrusterLp.dual_simplex`): five basic thrusters, the
others at 0 or at T_max,LP, a status per thruster (``AT_LOWER``, ``AT_UPPER``, ``BASIC``), e.g.
the last optimal one. Nonbasic thrusters whose reduced costs have the wrong sign move to their
other bound (dual feasibility), then dual simplex pivots run until the basic solution is within
the bounds: primal and dual feasible, hence optimal. When that fails (no entering thruster: u is
out of reach; too many pivots; a singular basis), the LP is solved by the LP solver (Clp by
default) on a program built once with Drake's MathematicalProgram, and the basis of its vertex
is recovered for the next solve.

When u cannot be produced, the policy decides: ``stop`` commands no thrust and reports it (the
run ends with the reason), ``least_violation`` solves a second LP with slacks, minimising
|u - P T|_1 (then w^T T), and reports the violation.

The programs are a workspace: :meth:`ThrusterLp.programs` builds a fresh pair, each solve
overwrites their coefficients, and nothing carries from one solve to the next but the basis the
caller passes. A Drake system keeps one pair per context (a cache entry) and the basis as
discrete state (:class:`dqdrake.platform.allocation.ThrusterAllocator`). (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads ThrusterAllocation's
real types.)
"""

import dataclasses as dc
from collections.abc import Callable
from operator import sub

import numpy as np
from pydrake.solvers import ClarabelSolver, ClpSolver, MathematicalProgram
from scipy.linalg import qr
from scipy.linalg.lapack import dgesv

import dqdrake.compiled as compiled
from dqdrake.algebra import quat_to_rotation
from dqdrake.compiled import inlinable, kernel
from dqdrake.compiled.lapack import gemm, gemv, gesv
from dqdrake.config import ConfigError, one_of, positive, vector
from dqdrake.platform.allocation.plume import PlumeKeepOut

POLICIES = ("stop", "least_violation")
SOLVERS = {"clp": ClpSolver, "clarabel": ClarabelSolver}
# The slack LP's thrust cost is scaled down so that it only breaks ties between equally small
# violations.
_TIE_BREAK = 1e-6
# A thruster's status in a basis.
AT_LOWER, AT_UPPER, BASIC = 0.0, 1.0, 2.0
_STATUSES = {AT_LOWER, AT_UPPER, BASIC}
# A basic solution is accepted within _PRIMAL_TOL [N] of the bounds (then clipped to them) and
# reduced costs within _DUAL_TOL of their sign: its cost is then within 12 _DUAL_TOL max(T_max)
# + 5 _PRIMAL_TOL (1e-10 N) of the optimum. The rounding errors are ~1e-15.
_PRIMAL_TOL = 1e-11
_DUAL_TOL = 1e-12
_PIVOT_TOL = 1e-9
# A basis whose LU pivots span more than 1/_SINGULAR is too near singular to certify a solution.
_SINGULAR = 1e-9
# |u - P T|_1 accepted of a solution [N, N m].
_RESIDUAL_TOL = 1e-9
MAX_PIVOTS = 25


@dc.dataclass
class ThrusterAllocation:
    """The thrusters' chain on the on-board computer (§6.4-§6.5): the LP's weights w (12; the
    seed used ones), its bounds T_max,LP = ``lp_margin`` T_max, the infeasible-LP policy
    (``POLICIES``), the solver (``SOLVERS``) and the rate [Hz]; the PWM carrier [Hz] and the
    Schmitt trigger's thresholds T_on, T_off [N]; ``keep_out``: a target no plume may hit
    (:class:`dqdrake.platform.allocation.plume.PlumeKeepOut`; None, the seed's LP: off)."""

    weights: np.ndarray = dc.field(default_factory=lambda: np.ones(12))
    lp_margin: float = 1.5
    policy: str = "least_violation"
    solver: str = "clp"
    rate_hz: float = 100.0
    carrier_hz: float = 10.0
    T_on: float = 0.1
    T_off: float = 0.075
    keep_out: PlumeKeepOut | None = None

    def check(self, path: str = "actuators") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        self.weights = vector(self.weights, 12, f"{path}.weights")
        if np.any(self.weights < 0.0):
            raise ConfigError(f"{path}.weights must be non-negative")
        if not self.lp_margin >= 1.0:
            raise ConfigError(f"{path}.lp_margin must be at least 1, got {self.lp_margin}")
        one_of(self.policy, POLICIES, f"{path}.policy")
        one_of(self.solver, SOLVERS, f"{path}.solver")
        for name in ("rate_hz", "carrier_hz"):
            positive(getattr(self, name), f"{path}.{name}")
        if not 0.0 <= self.T_off <= self.T_on:
            raise ConfigError(f"{path}: need 0 <= T_off <= T_on")
        if self.keep_out is not None:
            self.keep_out.check(f"{path}.keep_out")


@dc.dataclass(frozen=True)
class LpResult:
    """Thrusts T (12), whether u is produced exactly (feasible), |u - P T|_1, the basis of T
    (12 statuses; the given one when u is infeasible) to start the next solve from, and the
    dual simplex pivots taken from the given basis (-1: solved by the LP solver)."""

    T: np.ndarray
    feasible: bool
    violation: float
    basis: np.ndarray
    pivots: int


def allocation_matrix(directions: np.ndarray, positions: np.ndarray, q_SI: np.ndarray):
    """P (5 x 12) of Eqs. (241)-(244) at the attitude q_SI."""
    R_IS = quat_to_rotation(np.asarray(q_SI, float) / np.linalg.norm(q_SI))
    P_f = (R_IS @ directions.T)[:2]
    P_tau = np.cross(positions, directions).T
    return np.vstack((P_f, P_tau))


def vertex_basis(P: np.ndarray, T: np.ndarray, T_max: np.ndarray, tol: float = 1e-9):
    """A basis of the vertex T of {P T = u, 0 <= T <= T_max}: the thrusters strictly within
    their bounds, completed to five by the at-bound ones that keep B's rank (pivoted QR of what
    the within ones do not span); None when T is not a vertex."""
    within = np.flatnonzero((T > tol) & (T < T_max - tol))
    if len(within) > 5:
        return None
    rest = np.setdiff1d(np.arange(12), within)
    C = P[:, rest]
    if len(within):
        Q = np.linalg.qr(P[:, within])[0]
        C = C - Q @ (Q.T @ C)
    pivoted = qr(C, pivoting=True, mode="r")[1]
    basic = np.concatenate((within, rest[pivoted[: 5 - len(within)]]))
    if np.linalg.cond(P[:, basic]) > 1e8:
        return None
    basis = np.where(T > 0.5 * T_max, AT_UPPER, AT_LOWER)
    basis[basic] = BASIC
    return basis


class ThrusterLp:
    """The LP of Eqs. (238)-(240), built once. ``T_max_lp`` (12): upper bounds; ``weights``:
    w (the seed used ones); ``max_pivots``: the dual simplex pivots a solve takes before the
    LP solver takes over. ``default_basis``: the basis a solve without one starts from."""

    @classmethod
    def from_config(cls, config: "ThrusterAllocation", parameters) -> "ThrusterLp":
        """The LP of a checked scenario's ``actuators`` section on a platform of
        ``parameters`` (a :class:`~dqdrake.platform.PlatformParameters`): its thrusters, the
        bounds ``lp_margin`` T_max, the weights, the policy and the solver."""
        T_max = np.asarray(parameters.T_max, float)
        return cls(parameters.thruster_directions, parameters.thruster_positions,
                   config.lp_margin * T_max, weights=config.weights, policy=config.policy,
                   solver=config.solver)  # fmt: skip

    def __init__(
        self,
        directions: np.ndarray,
        positions: np.ndarray,
        T_max_lp: np.ndarray,
        weights: np.ndarray | None = None,
        policy: str = "stop",
        solver: str = "clp",
        max_pivots: int = MAX_PIVOTS,
    ) -> None:
        if policy not in POLICIES:
            raise ValueError(f"policy must be one of {', '.join(POLICIES)}, got {policy!r}")
        if solver not in SOLVERS:
            raise ValueError(f"solver must be one of {', '.join(SOLVERS)}, got {solver!r}")
        self._d, self._r = np.array(directions, float), np.array(positions, float)
        self._T_max = np.array(T_max_lp, float)
        self._w = np.ones(12) if weights is None else np.array(weights, float)
        self.policy = policy
        self._solver = SOLVERS[solver]()
        self.max_pivots = max_pivots
        # What every solve reuses: the bordered matrix (below) with P_tau (Eqs. 243-244) and w
        # in place, and the bounds and their negatives as lists.
        self._A = np.zeros((6, 14))
        self._A[2:5, :12] = np.cross(self._r, self._d).T
        self._A[5, :12], self._A[5, 13] = self._w, -1.0
        self._bound = self._T_max.tolist()
        self._minus_bound = [-b for b in self._bound]
        P = allocation_matrix(self._d, self._r, [1.0, 0.0, 0.0, 0.0])
        self.default_basis = np.full(12, AT_LOWER)
        self.default_basis[qr(P, pivoting=True, mode="r")[1][:5]] = BASIC

    @property
    def T_max_lp(self) -> np.ndarray:
        """The LP's upper bounds T_max,LP (12) [N]."""
        return self._T_max.copy()

    @property
    def geometry(self) -> tuple[np.ndarray, np.ndarray]:
        """(directions, positions): the thrusters' unit directions and their positions from CR
        in S (12 x 3 each)."""
        return self._d.copy(), self._r.copy()

    def bordered(self, u: np.ndarray, q_SI: np.ndarray) -> np.ndarray:
        """A = [[P, u, 0], [w^T, 0, -1]] (6 x 14) at the attitude q_SI: P_f, the first two rows
        of R_I<-S times the directions (Eqs. 241-242), over the constant P_tau. A basis B of P
        borders to [[B, 0], [w_B^T, -1]], and A solved by it gives B^-1 [P, u] over the
        reduced costs' negatives (see :meth:`dual_simplex`)."""
        R_IS_12 = np.array(_horizontal_rows(*np.asarray(q_SI, float).tolist()))
        A = self._A.copy()
        A[:2, :12] = R_IS_12 @ self._d.T
        A[:5, 12] = u
        return A

    def dual_simplex(self, A: np.ndarray, basis: np.ndarray, T_upper: np.ndarray | None = None):
        """The LP with the bordered matrix A (:meth:`bordered`) from ``basis`` (12 statuses,
        five ``BASIC``) and the upper bounds ``T_upper`` (default T_max,LP; a 0 keeps a
        thruster off): (T, its basis, pivots), or None when no thruster can enter (u is out
        of reach), after ``max_pivots`` pivots, or for a (near) singular final basis.

        A nonbasic T_j is dual feasible when its reduced cost d_j = w_j - y^T P_j, y = B^-T w_B,
        is >= 0 at 0 and <= 0 at T_max; every T being bounded, the ones that are not move to
        their other bound. The dual simplex keeps that, and pivots out the basic thruster
        farthest out of its bounds until the basic solution x_B = B^-1 (u - N x_N) is within
        them: primal and dual feasible, hence optimal by LP duality. (Python lists for the
        12-element logic: numpy's cost per call dominates at this size.)"""
        status = basis.tolist()
        basic = [j for j, s in enumerate(status) if s == BASIC]
        if len(basic) != 5 or not set(status) <= _STATUSES:
            raise ValueError(f"basis must be 12 statuses, five of them BASIC, got {basis}")
        if T_upper is None:
            bound, minus_bound = self._bound, self._minus_bound
        else:
            bound = np.asarray(T_upper, float).tolist()
            minus_bound = [-b for b in bound]
        for pivots in range(self.max_pivots + 1):
            # [[B, 0], [w_B^T, -1]] Z = A: Z = [[B^-1 P, B^-1 u, 0], [-d^T, w_B^T B^-1 u, 1]].
            lu, _, Z, info = dgesv(A.take([*basic, 13], axis=1), A)
            if info != 0:
                return None
            *alpha, minus_d = Z.tolist()
            for j, s in enumerate(status):
                if s == AT_LOWER:
                    if minus_d[j] > _DUAL_TOL:
                        status[j] = AT_UPPER
                elif s == AT_UPPER and minus_d[j] < -_DUAL_TOL:
                    status[j] = AT_LOWER
            minus_x_N = [
                m if s == AT_UPPER else 0.0 for m, s in zip(minus_bound, status, strict=True)
            ]
            x_B = (Z[:5] @ [*minus_x_N, 1.0, 0.0]).tolist()  # B^-1 (u - N x_N)
            bound_B = [bound[j] for j in basic]
            if min(x_B) >= -_PRIMAL_TOL and max(map(sub, x_B, bound_B)) <= _PRIMAL_TOL:
                U_ii = list(map(abs, lu.diagonal().tolist()))
                if min(U_ii) < _SINGULAR * max(U_ii):
                    return None
                T = [-m for m in minus_x_N]
                for x, j, b in zip(x_B, basic, bound_B, strict=True):
                    T[j] = min(max(x, 0.0), b)
                return np.array(T), np.array(status), pivots
            if pivots == self.max_pivots:
                return None
            # Ratio test: the entering T_q moves x_B[r] towards its violated bound and keeps
            # every reduced cost's sign (min |d_j| / g_j); ties go to the largest pivot g_q.
            infeasibility = [max(-x, x - b) for x, b in zip(x_B, bound_B, strict=True)]
            r = infeasibility.index(max(infeasibility))
            below = x_B[r] < 0.0
            ratio, q, pivot = np.inf, -1, 0.0
            for j, (a, s) in enumerate(zip(alpha[r], status, strict=False)):
                g = -a if (s == AT_UPPER) != below else a
                if s == BASIC or g <= _PIVOT_TOL:
                    continue
                ratio_j = max(minus_d[j] if s == AT_UPPER else -minus_d[j], 0.0) / g
                if ratio_j < ratio - _DUAL_TOL or (ratio_j <= ratio + _DUAL_TOL and g > pivot):
                    ratio, q, pivot = min(ratio, ratio_j), j, g
            if q < 0:
                return None
            status[basic[r]] = AT_LOWER if below else AT_UPPER
            status[q] = BASIC
            basic[r] = q
        return None

    def programs(self) -> "LpPrograms":
        """A fresh workspace: the LP and its slack form, with placeholder coefficients."""
        prog = MathematicalProgram()
        T = prog.NewContinuousVariables(12, "T")
        bounds = prog.AddBoundingBoxConstraint(np.zeros(12), self._T_max, T)
        equality = prog.AddLinearEqualityConstraint(np.zeros((5, 12)), np.zeros(5), T)
        prog.AddLinearCost(self._w, 0.0, T)
        # The slack program: P T + s_plus - s_minus = u, s >= 0.
        slack = MathematicalProgram()
        Ts = slack.NewContinuousVariables(12, "T")
        s = slack.NewContinuousVariables(10, "s")
        slack_bounds = slack.AddBoundingBoxConstraint(np.zeros(12), self._T_max, Ts)
        slack.AddBoundingBoxConstraint(np.zeros(10), np.full(10, np.inf), s)
        slack_equality = slack.AddLinearEqualityConstraint(
            np.zeros((5, 22)), np.zeros(5), np.concatenate((Ts, s))
        )
        slack.AddLinearCost(
            np.concatenate((_TIE_BREAK * self._w, np.ones(10))), 0.0, np.concatenate((Ts, s))
        )
        return LpPrograms(
            prog, T, equality, bounds, slack, Ts, slack_equality, slack_bounds, self.programs
        )

    def solve(
        self,
        u: np.ndarray,
        q_SI: np.ndarray,
        programs: "LpPrograms | None" = None,
        basis: np.ndarray | None = None,
        T_upper: np.ndarray | None = None,
    ) -> LpResult:
        """Thrusts for u = [f^I_c,1, f^I_c,2, tau^S_c] at the attitude q_SI, by
        :meth:`dual_simplex` from ``basis`` (default: ``default_basis``), else by the LP solver
        in ``programs`` (default: a fresh workspace). ``T_upper``: this solve's upper bounds
        (default T_max,LP; e.g. 0 for a thruster whose plume must not fire, see
        :mod:`dqdrake.platform.allocation.plume`). Under ``stop`` an infeasible u gets no
        thrust, and the violation is then |u|_1."""
        u = np.asarray(u, float)
        basis = self.default_basis if basis is None else np.asarray(basis, float)
        upper = self._T_max if T_upper is None else np.asarray(T_upper, float)
        if compiled.ENABLED:
            found, T, optimal, pivots, violation = _simplex_kernel(
                self._A, self._d, upper, u, np.asarray(q_SI, float), basis, self.max_pivots
            )
            if found < 0:
                raise ValueError(f"basis must be 12 statuses, five of them BASIC, got {basis}")
            if found and violation <= _RESIDUAL_TOL:
                return LpResult(T, True, violation, optimal, pivots)
            A = self.bordered(u, q_SI)
        else:
            A = self.bordered(u, q_SI)
            simplex = self.dual_simplex(A, basis, T_upper)
            if simplex is not None:
                T, optimal, pivots = simplex
                violation = sum(map(abs, (A[:5, :12] @ T - u).tolist()))
                if violation <= _RESIDUAL_TOL:
                    return LpResult(T, True, violation, optimal, pivots)
        return self._solve_by_solver(u, A[:5, :12], programs or self.programs(), basis, upper)

    def _solve_by_solver(self, u, P, w: "LpPrograms", basis, upper: np.ndarray) -> LpResult:
        w.equality.evaluator().UpdateCoefficients(P, u)
        w.bounds.evaluator().set_bounds(np.zeros(12), upper)
        w.slack_bounds.evaluator().set_bounds(np.zeros(12), upper)
        result = self._solver.Solve(w.prog)
        if result.is_success():
            T = np.clip(result.GetSolution(w.T), 0.0, upper)
            vertex = vertex_basis(P, T, upper)
            basis = basis if vertex is None else vertex
            return LpResult(T, True, float(np.abs(u - P @ T).sum()), basis, -1)
        if self.policy == "stop":
            return LpResult(np.zeros(12), False, float(np.abs(u).sum()), basis, -1)
        A = np.hstack((P, np.eye(5), -np.eye(5)))
        w.slack_equality.evaluator().UpdateCoefficients(A, u)
        result = self._solver.Solve(w.slack)
        if not result.is_success():
            raise RuntimeError(f"the least-violation LP failed: {result.get_solution_result()}")
        T = np.clip(result.GetSolution(w.Ts), 0.0, upper)
        return LpResult(T, False, float(np.abs(u - P @ T).sum()), basis, -1)


@inlinable
def _horizontal_rows(q0, q1, q2, q3):
    """The first two rows of R_I<-S of the quaternion q_SI, normalised on the way."""
    s = 2.0 / (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    return (
        (1.0 - s * (q2 * q2 + q3 * q3), s * (q1 * q2 - q0 * q3), s * (q1 * q3 + q0 * q2)),
        (s * (q1 * q2 + q0 * q3), 1.0 - s * (q1 * q1 + q3 * q3), s * (q2 * q3 - q0 * q1)),
    )


@inlinable
def _max(a: float, b: float) -> float:
    """Python's max(a, b) (a unless b > a)."""
    return b if b > a else a


@inlinable
def _min(a: float, b: float) -> float:
    """Python's min(a, b) (a unless b < a)."""
    return b if b < a else a


@kernel
def _simplex_kernel(A_0, d, bound, u, q_SI, basis, max_pivots):
    """:meth:`ThrusterLp.bordered`, :meth:`ThrusterLp.dual_simplex` and the residual
    |u - P T|_1 of :meth:`ThrusterLp.solve`, compiled: the same arithmetic, BLAS and LAPACK
    calls on the same operands. (found, T, basis, pivots, violation); found: 1 for a
    solution, 0 where dual_simplex returns None, -1 for a basis that is not 12 statuses with
    five BASIC (A_0: the bordered matrix's constant part; d: the directions; bound:
    T_upper)."""
    status = basis.copy()
    T = np.zeros(12)
    basic = [j for j in range(12) if status[j] == BASIC]
    for s in status:
        if s != AT_LOWER and s != AT_UPPER and s != BASIC:
            return -1, T, status, 0, 0.0
    if len(basic) != 5:
        return -1, T, status, 0, 0.0
    R_IS_12 = np.array(_horizontal_rows(q_SI[0], q_SI[1], q_SI[2], q_SI[3]))
    A = A_0.copy()
    A[:2, :12] = gemm(1.0, d.T, R_IS_12.T, 0.0, np.empty((2, 12)).T, trans_a=True).T
    A[:5, 12] = u
    lu, Z, pivot_rows = np.empty((6, 6)).T, np.empty((14, 6)).T, np.empty(6, np.int32)
    minus_x_N, x_B = np.zeros(14), np.empty(5)
    minus_x_N[12] = 1.0
    for pivots in range(max_pivots + 1):
        # [[B, 0], [w_B^T, -1]] Z = A: Z = [[B^-1 P, B^-1 u, 0], [-d^T, w_B^T B^-1 u, 1]].
        for k in range(5):
            lu[:, k] = A[:, basic[k]]
        lu[:, 5] = A[:, 13]
        Z[:, :] = A
        if gesv(lu, Z, pivot_rows) != 0:
            return 0, T, status, pivots, 0.0
        for j in range(12):
            if status[j] == AT_LOWER:
                if Z[5, j] > _DUAL_TOL:
                    status[j] = AT_UPPER
            elif status[j] == AT_UPPER and Z[5, j] < -_DUAL_TOL:
                status[j] = AT_LOWER
            minus_x_N[j] = -bound[j] if status[j] == AT_UPPER else 0.0
        gemv(1.0, np.asfortranarray(Z[:5]), minus_x_N, 0.0, x_B)  # B^-1 (u - N x_N)
        lowest, farthest = x_B[0], x_B[0] - bound[basic[0]]
        for k in range(1, 5):
            lowest = _min(lowest, x_B[k])
            farthest = _max(farthest, x_B[k] - bound[basic[k]])
        if lowest >= -_PRIMAL_TOL and farthest <= _PRIMAL_TOL:
            U_min = U_max = abs(lu[0, 0])
            for k in range(1, 6):
                U_min, U_max = _min(U_min, abs(lu[k, k])), _max(U_max, abs(lu[k, k]))
            if U_min < _SINGULAR * U_max:
                return 0, T, status, pivots, 0.0
            for j in range(12):
                T[j] = -minus_x_N[j]
            for k in range(5):
                T[basic[k]] = _min(_max(x_B[k], 0.0), bound[basic[k]])
            residual = gemv(1.0, np.ascontiguousarray(A[:5, :12]).T, T, 0.0, np.empty(5), True)
            violation = 0.0
            for k in range(5):
                violation += abs(residual[k] - u[k])
            return 1, T, status, pivots, violation
        if pivots == max_pivots:
            return 0, T, status, pivots, 0.0
        # The ratio test of dual_simplex.
        r, worst = 0, _max(-x_B[0], x_B[0] - bound[basic[0]])
        for k in range(1, 5):
            infeasibility = _max(-x_B[k], x_B[k] - bound[basic[k]])
            if infeasibility > worst:
                r, worst = k, infeasibility
        below = x_B[r] < 0.0
        ratio, q, pivot = np.inf, -1, 0.0
        for j in range(12):
            a = Z[r, j]
            g = -a if (status[j] == AT_UPPER) != below else a
            if status[j] == BASIC or g <= _PIVOT_TOL:
                continue
            ratio_j = _max(Z[5, j] if status[j] == AT_UPPER else -Z[5, j], 0.0) / g
            if ratio_j < ratio - _DUAL_TOL or (ratio_j <= ratio + _DUAL_TOL and g > pivot):
                ratio, q, pivot = _min(ratio, ratio_j), j, g
        if q < 0:
            return 0, T, status, pivots, 0.0
        status[basic[r]] = AT_LOWER if below else AT_UPPER
        status[q] = BASIC
        basic[r] = q
    return 0, T, status, max_pivots, 0.0


@dc.dataclass(frozen=True)
class LpPrograms:
    """The LP's workspace (see :meth:`ThrusterLp.programs`). A copy is a fresh workspace
    (``make``): nothing in it is worth copying, and Drake's bindings cannot be."""

    prog: MathematicalProgram
    T: np.ndarray
    equality: object
    bounds: object
    slack: MathematicalProgram
    Ts: np.ndarray
    slack_equality: object
    slack_bounds: object
    make: Callable[[], "LpPrograms"]

    def __copy__(self) -> "LpPrograms":
        return self.make()

    def __deepcopy__(self, memo) -> "LpPrograms":
        return self.make()
