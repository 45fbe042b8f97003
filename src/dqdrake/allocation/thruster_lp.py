"""Thruster allocation by linear programming (seed §6.4).

    minimise w^T T  subject to  0 <= T_i <= T_i,max,LP = 1.5 T_i,max,  u = P T   (Eqs. 238-240)

with u = [f^I_c,1, f^I_c,2, tau^S_c] (5), P = [P_f; P_tau]: P_f the first two rows of R_I<-S
times the thrusters' unit directions (Eqs. 241-242), P_tau their moments r_i x d_i about CR
(Eqs. 243-244). The program is built once with Drake's MathematicalProgram; each solve updates
the equality coefficients and calls the LP solver directly (Clp by default).

When u cannot be produced, the policy decides: ``stop`` commands no thrust and reports it (the
run ends with the reason), ``least_violation`` solves a second LP with slacks, minimising
|u - P T|_1 (then w^T T), and reports the violation.

The programs are a workspace: :meth:`ThrusterLp.programs` builds a fresh pair, each solve
overwrites their coefficients, and nothing carries from one solve to the next. A Drake system
keeps one pair per context (:class:`dqdrake.allocation.ThrusterAllocator`). (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads ThrusterAllocation's
real types.)
"""

import dataclasses as dc
from collections.abc import Callable

import numpy as np
from pydrake.solvers import ClarabelSolver, ClpSolver, MathematicalProgram

from dqdrake.algebra import quat_to_rotation

POLICIES = ("stop", "least_violation")
SOLVERS = {"clp": ClpSolver, "clarabel": ClarabelSolver}
# The slack LP's thrust cost is scaled down so that it only breaks ties between equally small
# violations.
_TIE_BREAK = 1e-6


@dc.dataclass
class ThrusterAllocation:
    """The thrusters' chain on the on-board computer (§6.4-§6.5): the LP's weights w (12; the
    seed used ones), its bounds T_max,LP = ``lp_margin`` T_max, the infeasible-LP policy
    (``POLICIES``), the solver (``SOLVERS``) and the rate [Hz]; the PWM carrier [Hz] and the
    Schmitt trigger's thresholds T_on, T_off [N]."""

    weights: np.ndarray = dc.field(default_factory=lambda: np.ones(12))
    lp_margin: float = 1.5
    policy: str = "least_violation"
    solver: str = "clp"
    rate_hz: float = 100.0
    carrier_hz: float = 10.0
    T_on: float = 0.1
    T_off: float = 0.075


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
        self._d, self._r = np.array(directions, float), np.array(positions, float)
        self._T_max = np.array(T_max_lp, float)
        self._w = np.ones(12) if weights is None else np.array(weights, float)
        self.policy = policy
        self._solver = SOLVERS[solver]()

    def programs(self) -> "LpPrograms":
        """A fresh workspace: the LP and its slack form, with placeholder coefficients."""
        prog = MathematicalProgram()
        T = prog.NewContinuousVariables(12, "T")
        prog.AddBoundingBoxConstraint(np.zeros(12), self._T_max, T)
        equality = prog.AddLinearEqualityConstraint(np.zeros((5, 12)), np.zeros(5), T)
        prog.AddLinearCost(self._w, 0.0, T)
        # The slack program: P T + s_plus - s_minus = u, s >= 0.
        slack = MathematicalProgram()
        Ts = slack.NewContinuousVariables(12, "T")
        s = slack.NewContinuousVariables(10, "s")
        slack.AddBoundingBoxConstraint(np.zeros(12), self._T_max, Ts)
        slack.AddBoundingBoxConstraint(np.zeros(10), np.full(10, np.inf), s)
        slack_equality = slack.AddLinearEqualityConstraint(
            np.zeros((5, 22)), np.zeros(5), np.concatenate((Ts, s))
        )
        slack.AddLinearCost(
            np.concatenate((_TIE_BREAK * self._w, np.ones(10))), 0.0, np.concatenate((Ts, s))
        )
        return LpPrograms(prog, T, equality, slack, Ts, slack_equality, self.programs)

    def solve(self, u: np.ndarray, q_SI: np.ndarray, programs: "LpPrograms | None" = None):
        """Thrusts for u = [f^I_c,1, f^I_c,2, tau^S_c] at the attitude q_SI, solved in
        ``programs`` (default: a fresh workspace). Under ``stop`` an infeasible u gets no
        thrust, and the violation is then |u|_1."""
        w = programs or self.programs()
        u = np.asarray(u, float)
        P = allocation_matrix(self._d, self._r, q_SI)
        w.equality.evaluator().UpdateCoefficients(P, u)
        result = self._solver.Solve(w.prog)
        if result.is_success():
            T = np.clip(result.GetSolution(w.T), 0.0, self._T_max)
            return LpResult(T, True, float(np.abs(u - P @ T).sum()))
        if self.policy == "stop":
            return LpResult(np.zeros(12), False, float(np.abs(u).sum()))
        A = np.hstack((P, np.eye(5), -np.eye(5)))
        w.slack_equality.evaluator().UpdateCoefficients(A, u)
        result = self._solver.Solve(w.slack)
        if not result.is_success():
            raise RuntimeError(f"the least-violation LP failed: {result.get_solution_result()}")
        T = np.clip(result.GetSolution(w.Ts), 0.0, self._T_max)
        return LpResult(T, False, float(np.abs(u - P @ T).sum()))


@dc.dataclass(frozen=True)
class LpPrograms:
    """The LP's workspace (see :meth:`ThrusterLp.programs`). A copy is a fresh workspace
    (``make``): nothing in it is worth copying, and Drake's bindings cannot be."""

    prog: MathematicalProgram
    T: np.ndarray
    equality: object
    slack: MathematicalProgram
    Ts: np.ndarray
    slack_equality: object
    make: Callable[[], "LpPrograms"]

    def __copy__(self) -> "LpPrograms":
        return self.make()

    def __deepcopy__(self, memo) -> "LpPrograms":
        return self.make()
