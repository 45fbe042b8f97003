"""The allocators as 100 Hz Drake systems around the cores of ``vscmg`` and ``thruster_lp``."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, Context, ValueProducer

from dqdrake.algebra import dq_translation_in_parent, quat_to_rotation
from dqdrake.platform.allocation.plume import PlumeKeepOut, plume_hits
from dqdrake.platform.allocation.thruster_lp import ThrusterAllocation, ThrusterLp
from dqdrake.platform.allocation.vscmg import (
    MODES,
    Cluster,
    VscmgAllocation,
    allocate,
    deadzone_pulses,
    torque_for_two_plus_one,
)
from dqdrake.platform.multibody import CONFIGURATIONS
from dqdrake.systems.lean_leaf_system import LeanLeafSystem


class VscmgAllocator(LeanLeafSystem):
    """Control torque to gimbal-rate and wheel-acceleration commands (§6.3) at the
    configuration's rate, held between updates.

    .. pydrake_system::

        name: VscmgAllocator
        input_ports:
        - torque_command
        - gamma
        - Omega
        - omega_SI_S
        - q_SI
        output_ports:
        - gimbal_rate_command
        - wheel_acceleration_command
        - diagnostics

    ``torque_command``: tau^S_c (3); ``q_SI`` is read only with ``two_plus_one`` (§6.3.4: the
    first two inertial torque coordinates are zeroed). ``diagnostics``: [sigma_c = cond(C),
    cond(D), mode index in ``MODES``]. With ``config.deadzone_compensation_deg_s`` > 0 the
    gimbal-rate commands pass through :func:`deadzone_pulses`, whose owed angles are discrete
    state. (The spin-up fields of ``config`` are :class:`dqdrake.platform.WheelSpinUp`'s.)
    """

    @classmethod
    def from_config(
        cls, config: VscmgAllocation, parameters, configuration: str = "3dof"
    ) -> VscmgAllocator:
        """The steering law of a checked scenario's ``actuators`` section on the cluster of a
        platform of ``parameters``, in its ``configuration``."""
        return cls(Cluster.from_parameters(parameters), config, configuration == "2+1dof")

    def __init__(
        self,
        cluster: Cluster,
        config: VscmgAllocation | None = None,
        two_plus_one: bool = False,
    ) -> None:
        super().__init__()
        self._cluster = cluster
        self._config = config or VscmgAllocation()
        self._compensation = float(np.radians(self._config.deadzone_compensation_deg_s))
        period = 1.0 / self._config.rate_hz
        self._two_plus_one = two_plus_one
        self._tau = self.DeclareVectorInputPort("torque_command", 3)
        self._gamma = self.DeclareVectorInputPort("gamma", 4)
        self._Omega = self.DeclareVectorInputPort("Omega", 4)
        self._omega = self.DeclareVectorInputPort("omega_SI_S", 3)
        self._q = self.DeclareVectorInputPort("q_SI", 4)
        # [gamma_dot (4), Omega_dot (4), diagnostics (3), owed gimbal angles (4)]
        self._x = self.DeclareDiscreteState(15)
        self._period = period
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareForcedDiscreteUpdateEvent(self._update)  # a test steps it alone
        state = {self.discrete_state_ticket(self._x)}
        for name, part in (
            ("gimbal_rate_command", slice(0, 4)),
            ("wheel_acceleration_command", slice(4, 8)),
            ("diagnostics", slice(8, 11)),
        ):
            self.DeclareVectorOutputPort(
                name,
                part.stop - part.start,
                lambda context, out, part=part: out.SetFromVector(
                    context.get_discrete_state(self._x).get_value()[part]
                ),
                prerequisites_of_calc=state,
            )

    def _update(self, context: Context, state) -> None:
        tau = self._tau.Eval(context)
        if self._two_plus_one:
            tau = torque_for_two_plus_one(tau, quat_to_rotation(self._q.Eval(context)))
        a = allocate(
            self._cluster,
            self._config,
            self._gamma.Eval(context),
            self._Omega.Eval(context),
            self._omega.Eval(context),
            tau,
            t=context.get_time(),
        )
        mode = float(MODES.index(self._config.mode))
        gamma_dot, owed = a.gamma_dot, np.zeros(4)
        if self._compensation > 0.0:
            owed_before = context.get_discrete_state(self._x).get_value()[11:]
            gamma_dot, owed = deadzone_pulses(
                gamma_dot, owed_before, self._compensation, self._period
            )
        state.get_mutable_vector(self._x).SetFromVector(
            np.concatenate((gamma_dot, a.Omega_dot, [a.sigma_c, a.cond_D, mode], owed))
        )


class ThrusterAllocator(LeanLeafSystem):
    """Control force and torque to thruster thrusts by the LP of §6.4, every ``period``
    seconds, held between updates.

    .. pydrake_system::

        name: ThrusterAllocator
        input_ports:
        - force_torque_command
        - q_SI
        - pose (with a keep-out)
        output_ports:
        - thrust_command
        - lp_status
        - first_infeasible_time
        - plume_hits (with a keep-out)

    ``force_torque_command``: u = [f^I_c,1, f^I_c,2, tau^S_c] (5). ``configuration``: "5dof"
    uses u as given; "3dof" zeroes the force (§6.4.4); "2+1dof" zeroes the first two inertial
    torque coordinates (§6.4.3). ``lp_status``: [1 if u was produced exactly, |u - P T|_1,
    the number of infeasible updates so far]; ``first_infeasible_time``: when the first
    infeasible update was [s] (-1: none yet). With the ``stop`` policy an infeasible update
    commands no thrust and :func:`lp_stop_reason` says why the run must end. Each update
    starts the LP from the basis of the last one (discrete state: 12 statuses, see
    :meth:`ThrusterLp.dual_simplex`; at first ``lp.default_basis``); the LP solver's programs
    are a per-context workspace (a cache entry), not the system's.

    ``keep_out`` (:class:`PlumeKeepOut`): each update, the thrusters whose plume would hit the
    target at the on-board ``pose`` (8, q_SI with r^I_CR/OI) get an upper bound of zero;
    ``plume_hits`` holds them (12 flags, 1 blocked).
    """

    @classmethod
    def from_config(
        cls, config: ThrusterAllocation, parameters, configuration: str = "5dof"
    ) -> ThrusterAllocator:
        """The allocator of a checked scenario's ``actuators`` section (its LP, rate and, if
        enforced, plume keep-out) on a platform of ``parameters``."""
        k = config.keep_out
        return cls(ThrusterLp.from_config(config, parameters), 1.0 / config.rate_hz,
                   configuration, k if k is not None and k.enforce else None)  # fmt: skip

    def __init__(
        self,
        lp: ThrusterLp,
        period: float = 0.01,
        configuration: str = "5dof",
        keep_out: PlumeKeepOut | None = None,
    ) -> None:
        super().__init__()
        if configuration not in CONFIGURATIONS:
            raise ValueError(
                f"configuration must be one of {', '.join(CONFIGURATIONS)}, got {configuration!r}"
            )
        self._lp, self._configuration = lp, configuration
        self._programs = self.DeclareCacheEntry(
            "lp_programs",
            ValueProducer(
                allocate=lambda: AbstractValue.Make(lp.programs()),
                calc=lambda context, value: None,
            ),
            prerequisites_of_calc={self.nothing_ticket()},
        )
        self._u = self.DeclareVectorInputPort("force_torque_command", 5)
        self._q = self.DeclareVectorInputPort("q_SI", 4)
        # The thrusts, the LP's warm-start basis, [feasible, violation, infeasible count] and
        # the time of the first infeasible update (-1: none yet); the outputs are state ports.
        self._T = self.DeclareDiscreteState(12)
        self._basis = self.DeclareDiscreteState(BasicVector(lp.default_basis))
        self._status = self.DeclareDiscreteState(BasicVector([1.0, 0.0, 0.0]))
        self._first = self.DeclareDiscreteState(BasicVector([-1.0]))
        self._keep_out = keep_out
        self._geometry, self._T_max_lp = lp.geometry, lp.T_max_lp
        if keep_out is not None:
            self._pose = self.DeclareVectorInputPort("pose", 8)
            self._hits = self.DeclareDiscreteState(12)
            self.DeclareStateOutputPort("plume_hits", self._hits)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareForcedDiscreteUpdateEvent(self._update)  # a test steps it alone
        self.DeclareStateOutputPort("thrust_command", self._T)
        self.DeclareStateOutputPort("lp_status", self._status)
        self.DeclareStateOutputPort("first_infeasible_time", self._first)

    @property
    def policy(self) -> str:
        return self._lp.policy

    def _update(self, context: Context, state) -> None:
        u = self._u.Eval(context).copy()
        q = self._q.Eval(context)
        if self._configuration == "3dof":
            u[:2] = 0.0
        elif self._configuration == "2+1dof":
            u[2:] = torque_for_two_plus_one(u[2:], quat_to_rotation(q))
        basis = context.get_discrete_state(self._basis).get_value()
        T_upper = None
        if self._keep_out is not None:
            directions, positions = self._geometry
            r_I = dq_translation_in_parent(self._pose.Eval(context))
            hits = plume_hits(r_I, q, positions, directions, self._keep_out)
            T_upper = np.where(hits, 0.0, self._T_max_lp)
            state.get_mutable_vector(self._hits).SetFromVector(hits.astype(float))
        result = self._lp.solve(u, q, self._programs.Eval(context), basis, T_upper)
        # The update starts from the current state: only the groups that change are written.
        status = context.get_discrete_state(self._status).get_value()
        feasible = float(result.feasible)
        if not result.feasible or status[0] != feasible or status[1] != result.violation:
            status = np.array([feasible, result.violation, status[2] + (not result.feasible)])
            state.get_mutable_vector(self._status).SetFromVector(status)
        if not result.feasible and context.get_discrete_state(self._first).get_value()[0] < 0.0:
            state.get_mutable_vector(self._first).SetFromVector([context.get_time()])
        state.get_mutable_vector(self._T).SetFromVector(result.T)
        state.get_mutable_vector(self._basis).SetFromVector(result.basis)

    def stop_reason(self, context: Context) -> str | None:
        """Why the run must end (an infeasible LP under the ``stop`` policy), or None."""
        status = context.get_discrete_state(self._status).get_value()
        first = context.get_discrete_state(self._first).get_value()[0]
        return lp_stop_reason(self._lp.policy, status, first)


def lp_stop_reason(policy: str, lp_status: np.ndarray, first_infeasible_time: float) -> str | None:
    """Why a run must end (an infeasible LP under the ``stop`` policy), or None, from
    :class:`ThrusterAllocator`'s ``lp_status`` and ``first_infeasible_time``."""
    if policy == "stop" and lp_status[2] > 0:
        return f"thruster LP infeasible at t={float(first_infeasible_time):.2f} s"
    return None
