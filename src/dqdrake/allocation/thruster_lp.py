"""Thruster allocation by linear programming (seed §6.4).

    minimise w^T T  subject to  0 <= T_i <= T_i,max,LP = 1.5 T_i,max,  u = P T   (Eqs. 238-240)

with u = [f^I_c,1, f^I_c,2, tau^S_c] (5), P = [P_f; P_tau]: P_f the first two rows of R_I<-S
times the thrusters' unit directions (Eqs. 241-242), P_tau their moments r_i x d_i about CR
(Eqs. 243-244). The program is built once with Drake's MathematicalProgram; each solve updates
the equality coefficients and calls the LP solver directly (Clp by default).

When u cannot be produced, the policy decides: ``stop`` reports it (the run ends with the
reason), ``least_violation`` solves a second LP with slacks, minimising |u - P T|_1 (then
w^T T), and reports the violation.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.solvers import ClarabelSolver, ClpSolver, MathematicalProgram

from dqdrake.algebra import quat_to_rotation

POLICIES = ("stop", "least_violation")
SOLVERS = {"clp": ClpSolver, "clarabel": ClarabelSolver}
# The slack LP's thrust cost is scaled down so that it only breaks ties between equally small
# violations.
_TIE_BREAK = 1e-6


@dc.dataclass(frozen=True)
class LpResult:
    """Thrusts T (12), whether u is produced exactly (feasible), and |u - P T|_1."""

    T: np.ndarray
    feasible: bool
    violation: float


def allocation_matrix(directions: np.ndarray, positions: np.ndarray, q_SI: np.ndarray):
    """P (5 x 12) of Eqs. (241)-(244) at the attitude q_SI."""
    R_IS = quat_to_rotation(np.asarray(q_SI, float) / np.linalg.norm(q_SI))
    P_f = (R_IS @ directions.T)[:2]
    P_tau = np.cross(positions, directions).T
    return np.vstack((P_f, P_tau))


class ThrusterLp:
    """The LP of Eqs. (238)-(240), built once. ``T_max_lp`` (12): upper bounds; ``weights``:
    w (the seed used ones)."""

    def __init__(
        self,
        directions: np.ndarray,
        positions: np.ndarray,
        T_max_lp: np.ndarray,
        weights: np.ndarray | None = None,
        policy: str = "stop",
        solver: str = "clp",
    ) -> None:
        if policy not in POLICIES:
            raise ValueError(f"policy must be one of {', '.join(POLICIES)}, got {policy!r}")
        if solver not in SOLVERS:
            raise ValueError(f"solver must be one of {', '.join(SOLVERS)}, got {solver!r}")
        self._d, self._r = np.asarray(directions, float), np.asarray(positions, float)
        self._T_max = np.asarray(T_max_lp, float)
        self._w = np.ones(12) if weights is None else np.asarray(weights, float)
        self.policy = policy
        self._solver = SOLVERS[solver]()
        self._prog = MathematicalProgram()
        T = self._prog.NewContinuousVariables(12, "T")
        self._T = T
        self._prog.AddBoundingBoxConstraint(np.zeros(12), self._T_max, T)
        self._equality = self._prog.AddLinearEqualityConstraint(np.zeros((5, 12)), np.zeros(5), T)
        self._prog.AddLinearCost(self._w, 0.0, T)
        # The slack program: P T + s_plus - s_minus = u, s >= 0.
        self._slack_prog = MathematicalProgram()
        Ts = self._slack_prog.NewContinuousVariables(12, "T")
        s = self._slack_prog.NewContinuousVariables(10, "s")
        self._Ts, self._s = Ts, s
        self._slack_prog.AddBoundingBoxConstraint(np.zeros(12), self._T_max, Ts)
        self._slack_prog.AddBoundingBoxConstraint(np.zeros(10), np.full(10, np.inf), s)
        self._slack_equality = self._slack_prog.AddLinearEqualityConstraint(
            np.zeros((5, 22)), np.zeros(5), np.concatenate((Ts, s))
        )
        self._slack_prog.AddLinearCost(
            np.concatenate((_TIE_BREAK * self._w, np.ones(10))), 0.0, np.concatenate((Ts, s))
        )

    def solve(self, u: np.ndarray, q_SI: np.ndarray) -> LpResult:
        """Thrusts for u = [f^I_c,1, f^I_c,2, tau^S_c] at the attitude q_SI."""
        u = np.asarray(u, float)
        P = allocation_matrix(self._d, self._r, q_SI)
        self._equality.evaluator().UpdateCoefficients(P, u)
        result = self._solver.Solve(self._prog)
        if result.is_success():
            T = np.clip(result.GetSolution(self._T), 0.0, self._T_max)
            return LpResult(T, True, float(np.abs(u - P @ T).sum()))
        if self.policy == "stop":
            return LpResult(np.zeros(12), False, float("nan"))
        A = np.hstack((P, np.eye(5), -np.eye(5)))
        self._slack_equality.evaluator().UpdateCoefficients(A, u)
        result = self._solver.Solve(self._slack_prog)
        if not result.is_success():
            raise RuntimeError(f"the least-violation LP failed: {result.get_solution_result()}")
        T = np.clip(result.GetSolution(self._Ts), 0.0, self._T_max)
        return LpResult(T, False, float(np.abs(u - P @ T).sum()))
