"""The flight controller of §III as Drake systems: the attitude/position law (a LeafSystem on
:mod:`dqdrake.quadrotor.control`) followed by the yaw prefilter, the inverse of the mixing
matrix (Eq. 16), the rotor thrust limits and the thrust-to-duty map (Drake library systems).

Yaw prefilter. The yaw moment on the airframe is the drag reaction -sum s_j delta_j plus the
reaction of the rotors' acceleration, -I_r sum s_j omega_j' (the M_z^R = -I_r omega_r' of
Eq. 12). With Y = -sum s_j (omega_j - omega_0), the drag part is c n Y and the total is
c n (1 + k s) Y, k = I_r / (c n): a lead the roll and pitch moments (l n (omega_4 - omega_2),
...) do not have. Filtering the commanded yaw moment by 1 / (1 + k s) (a FirstOrderLowPass
with time constant k) cancels it, so that every axis moment follows its command through the
same motor lag: the equal axis dynamics the eigenaxis control needs (§III-D). With the
default parameters k = 0.15 s, several times the motor time constants.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import (
    AffineSystem,
    Demultiplexer,
    FirstOrderLowPassFilter,
    MatrixGain,
    Multiplexer,
    Saturation,
    ZeroOrderHold,
)

from dqdrake.quadrotor import control
from dqdrake.quadrotor.mixing import inverse_mixing_matrix
from dqdrake.quadrotor.motor import duty_for_thrust
from dqdrake.quadrotor.parameters import N_ROTORS, QuadrotorParameters
from dqdrake.quadrotor.plant import BODY_STATE_SIZE, body_state_parts

REFERENCE_SIZE = 10  # [r_ref (3), v_ref (3), a_ref (3), psi_ref]


@dc.dataclass(frozen=True)
class ControlLaw:
    """The choices and gains of one controller (SI; gains per axis, per unit inertia).

    attitude_error: "eigenaxis" (Eq. 32) or "euler" (Euler-angle differences, §III-B).
    composition: "tilt_first" or "heading_first" (Eq. 24).
    thrust_law: "magnitude" (Eq. 25) or "vertical" (Eq. 26).
    position_feedback: close the position loop (else t follows the reference's a_ref only).
    kp_position [1/s^2], kd_position [1/s]: the position loop.
    kp_attitude [1/s^2], kd_attitude [1/s]: the axis PD (omega'_c = kp a - kd omega).
    gyroscopic_compensation: cancel omega x (J omega + h_r) (Eqs. 2, 12).
    yaw_reaction_compensation: the yaw prefilter of this module's docstring.
    """

    attitude_error: str = "eigenaxis"
    composition: str = "tilt_first"
    thrust_law: str = "magnitude"
    position_feedback: bool = True
    kp_position: np.ndarray = dc.field(default_factory=lambda: np.full(3, 1.44))
    kd_position: np.ndarray = dc.field(default_factory=lambda: np.full(3, 2.4))
    kp_attitude: np.ndarray = dc.field(default_factory=lambda: np.full(3, 36.0))
    kd_attitude: np.ndarray = dc.field(default_factory=lambda: np.full(3, 12.0))
    gyroscopic_compensation: bool = True
    yaw_reaction_compensation: bool = True


class AttitudePositionControl(LeafSystem):
    """Position loop -> t (Eq. 21) -> Q_d (Eqs. 22-24), T_d (Eq. 25 or 26) -> error (Eq. 27,
    32, or Euler angles) -> axis PD -> commanded thrust and moments [T_d, M_x, M_y, M_z].

    .. pydrake_system::

        name: AttitudePositionControl
        input_ports:
        - body_state
        - reference
        - rotor_speed
        output_ports:
        - wrench_command
        - desired_attitude
        - attitude_error

    body_state: [q_BI, r_BI_I, omega_BI_B, v_BI_I] (13); reference: [r_ref (3) m, v_ref (3) m/s,
    a_ref (3) m/s^2, psi_ref rad] (10); rotor_speed: omega_j [rad/s] (4, for h_r);
    wrench_command: [T_d N, M (3) N m]; desired_attitude: Q_d (4); attitude_error: the
    three-axis error fed to the PD (rad).
    Parameters: a :class:`ControlLaw` and the :class:`QuadrotorParameters` it assumes.
    """

    def __init__(self, law: ControlLaw, p: QuadrotorParameters) -> None:
        super().__init__()
        self._law, self._p = law, p
        self._J = p.J
        self._state = self.DeclareVectorInputPort("body_state", BODY_STATE_SIZE)
        self._reference = self.DeclareVectorInputPort("reference", REFERENCE_SIZE)
        self._rotor_speed = self.DeclareVectorInputPort("rotor_speed", N_ROTORS)
        self.DeclareVectorOutputPort("wrench_command", 4, self._calc_wrench)
        self.DeclareVectorOutputPort("desired_attitude", 4, self._calc_desired)
        self.DeclareVectorOutputPort("attitude_error", 3, self._calc_error)

    def _target(self, context) -> tuple[np.ndarray, np.ndarray]:
        """(t, Q_d)."""
        law = self._law
        _, r, _, v = body_state_parts(self._state.Eval(context))
        ref = self._reference.Eval(context)
        if law.position_feedback:
            a = control.position_loop(
                r, v, ref[0:3], ref[3:6], ref[6:9], law.kp_position, law.kd_position
            )
        else:
            a = ref[6:9]
        t = control.target_acceleration_vector(a, self._p.g)
        return t, control.desired_attitude(t, float(ref[9]), law.composition)

    def _calc_desired(self, context, output) -> None:
        output.SetFromVector(self._target(context)[1])

    def _calc_error(self, context, output) -> None:
        q_BI = self._state.Eval(context)[0:4]
        output.SetFromVector(
            control.attitude_error(q_BI, self._target(context)[1], self._law.attitude_error)
        )

    def _calc_wrench(self, context, output) -> None:
        law, p = self._law, self._p
        q_BI, _, omega_B, _ = body_state_parts(self._state.Eval(context))
        t, Q_d = self._target(context)
        if law.thrust_law == "magnitude":
            T_d = control.thrust_magnitude(p.mass, t)
        else:
            T_d = control.thrust_vertical(p.mass, t, q_BI)
        error = control.attitude_error(q_BI, Q_d, law.attitude_error)
        omega_dot_c = control.axis_pd(error, omega_B, law.kp_attitude, law.kd_attitude)
        h_r = None
        if law.gyroscopic_compensation:
            h_r = control.rotor_angular_momentum(p.rotor_inertia, self._rotor_speed.Eval(context))
        M = control.moment_command(self._J, omega_dot_c, omega_B, h_r)
        output.SetFromVector(np.concatenate(([T_d], M)))


def add_wrench_to_duty(
    builder: DiagramBuilder,
    p: QuadrotorParameters,
    yaw_reaction_compensation: bool = True,
    control_rate_hz: float = 0.0,
):
    """Adds [yaw prefilter ->] inverse mixing (Eq. 16) -> thrust limits [0, T_max] -> duty
    [-> hold at control_rate_hz] to ``builder``; returns (the wrench [T, M_x, M_y, M_z] input
    port, the duty output port, the limited thrusts' output port)."""
    mixer = builder.AddNamedSystem(
        "inverse_mixing", MatrixGain(inverse_mixing_matrix(p.arm_length, p.c))
    )
    wrench = mixer.get_input_port()
    if yaw_reaction_compensation:
        split = builder.AddNamedSystem("wrench_split", Demultiplexer([3, 1]))
        prefilter = builder.AddNamedSystem(
            "yaw_prefilter", FirstOrderLowPassFilter(p.yaw_reaction_time_constant, 1)
        )
        join = builder.AddNamedSystem("wrench_join", Multiplexer([3, 1]))
        builder.Connect(split.get_output_port(0), join.get_input_port(0))
        builder.Connect(split.get_output_port(1), prefilter.get_input_port())
        builder.Connect(prefilter.get_output_port(), join.get_input_port(1))
        builder.Connect(join.get_output_port(), wrench)
        wrench = split.get_input_port()
    limits = builder.AddNamedSystem(
        "thrust_limits", Saturation(np.zeros(N_ROTORS), np.full(N_ROTORS, p.T_max))
    )
    u_at_zero = float(duty_for_thrust(p, 0.0))
    to_duty = builder.AddNamedSystem(
        "thrust_to_duty",
        AffineSystem(D=np.eye(N_ROTORS) / (p.n * p.omega_max), y0=np.full(N_ROTORS, u_at_zero)),
    )
    builder.Connect(mixer.get_output_port(), limits.get_input_port())
    builder.Connect(limits.get_output_port(), to_duty.get_input_port())
    duty = to_duty.get_output_port()
    if control_rate_hz > 0.0:
        hold = builder.AddNamedSystem("duty_hold", ZeroOrderHold(1.0 / control_rate_hz, N_ROTORS))
        builder.Connect(duty, hold.get_input_port())
        duty = hold.get_output_port()
    return wrench, duty, limits.get_output_port()


class FlightController(Diagram):
    """The flight controller: law -> [yaw prefilter] -> inverse mixing (Eq. 16) -> thrust
    limits [0, T_max] -> duty (inverse of Eq. 8 and the duty-to-speed map) -> [hold].

    .. pydrake_system::

        name: FlightController
        input_ports:
        - body_state
        - reference
        - rotor_speed
        output_ports:
        - duty
        - wrench_command
        - thrust_command
        - desired_attitude
        - attitude_error

    duty: u_j (4), held at ``control_rate_hz`` when it is positive; thrust_command: the
    limited rotor thrusts T_j [N] (4); the others as :class:`AttitudePositionControl`.
    Parameters: a :class:`ControlLaw`, the :class:`QuadrotorParameters`, control_rate_hz.
    """

    def __init__(self, law: ControlLaw, p: QuadrotorParameters, control_rate_hz: float = 0.0):
        super().__init__()
        builder = DiagramBuilder()
        law_system = builder.AddNamedSystem("law", AttitudePositionControl(law, p))
        wrench, duty, thrust_command = add_wrench_to_duty(
            builder, p, law.yaw_reaction_compensation, control_rate_hz
        )
        builder.Connect(law_system.GetOutputPort("wrench_command"), wrench)
        for name in ("body_state", "reference", "rotor_speed"):
            builder.ExportInput(law_system.GetInputPort(name), name)
        builder.ExportOutput(duty, "duty")
        builder.ExportOutput(law_system.GetOutputPort("wrench_command"), "wrench_command")
        builder.ExportOutput(thrust_command, "thrust_command")
        builder.ExportOutput(law_system.GetOutputPort("desired_attitude"), "desired_attitude")
        builder.ExportOutput(law_system.GetOutputPort("attitude_error"), "attitude_error")
        builder.BuildInto(self)
