"""The thruster LP as it was solved before the warm-started dual simplex (every solve by the LP
solver, from scratch): the reference of the tests."""

import numpy as np
from pydrake.solvers import ClpSolver, MathematicalProgram

from dqdrake.platform.allocation.thruster_lp import allocation_matrix

_TIE_BREAK = 1e-6


class TodayThrusterLp:
    """Eqs. (238)-(240) by Clp, and the least-violation LP when u is out of reach."""

    def __init__(self, directions, positions, T_max_lp, weights=None, policy="stop"):
        self._d, self._r = np.array(directions, float), np.array(positions, float)
        self._T_max = np.array(T_max_lp, float)
        self._w = np.ones(12) if weights is None else np.array(weights, float)
        self.policy = policy
        self._solver = ClpSolver()
        self.prog = MathematicalProgram()
        self.T = self.prog.NewContinuousVariables(12, "T")
        self.prog.AddBoundingBoxConstraint(np.zeros(12), self._T_max, self.T)
        self.equality = self.prog.AddLinearEqualityConstraint(
            np.zeros((5, 12)), np.zeros(5), self.T
        )
        self.prog.AddLinearCost(self._w, 0.0, self.T)
        self.slack = MathematicalProgram()
        self.Ts = self.slack.NewContinuousVariables(12, "T")
        s = self.slack.NewContinuousVariables(10, "s")
        self.slack.AddBoundingBoxConstraint(np.zeros(12), self._T_max, self.Ts)
        self.slack.AddBoundingBoxConstraint(np.zeros(10), np.full(10, np.inf), s)
        self.slack_equality = self.slack.AddLinearEqualityConstraint(
            np.zeros((5, 22)), np.zeros(5), np.concatenate((self.Ts, s))
        )
        self.slack.AddLinearCost(
            np.concatenate((_TIE_BREAK * self._w, np.ones(10))), 0.0, np.concatenate((self.Ts, s))
        )

    def solve(self, u, q_SI):
        """(T, feasible, |u - P T|_1)."""
        u = np.asarray(u, float)
        P = allocation_matrix(self._d, self._r, q_SI)
        self.equality.evaluator().UpdateCoefficients(P, u)
        result = self._solver.Solve(self.prog)
        if result.is_success():
            T = np.clip(result.GetSolution(self.T), 0.0, self._T_max)
            return T, True, float(np.abs(u - P @ T).sum())
        if self.policy == "stop":
            return np.zeros(12), False, float(np.abs(u).sum())
        A = np.hstack((P, np.eye(5), -np.eye(5)))
        self.slack_equality.evaluator().UpdateCoefficients(A, u)
        result = self._solver.Solve(self.slack)
        if not result.is_success():
            raise RuntimeError(f"the least-violation LP failed: {result.get_solution_result()}")
        T = np.clip(result.GetSolution(self.Ts), 0.0, self._T_max)
        return T, False, float(np.abs(u - P @ T).sum())
