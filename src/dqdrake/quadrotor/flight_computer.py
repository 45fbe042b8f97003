"""The quadrotor's flight computer (the second seed, §III): the attitude/position law
followed by the yaw prefilter, the inverse of the mixing matrix (Eq. 16), the rotor thrust
limits, the thrust-to-duty map and the hold at the control rate (Drake library systems).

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

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    AffineSystem,
    Demultiplexer,
    FirstOrderLowPassFilter,
    MatrixGain,
    Multiplexer,
    Saturation,
    ZeroOrderHold,
)

from dqdrake.quadrotor.controller import AttitudePositionControl, ControlLaw
from dqdrake.quadrotor.mixing import inverse_mixing_matrix
from dqdrake.quadrotor.motor import duty_for_thrust
from dqdrake.quadrotor.parameters import N_ROTORS, QuadrotorParameters


def add_wrench_to_duty(
    builder: DiagramBuilder,
    p: QuadrotorParameters,
    yaw_reaction_compensation: bool = True,
    control_rate_hz: float = 0.0,
):
    """Adds [yaw prefilter ->] inverse mixing (Eq. 16) -> thrust limits [0, T_max] -> duty
    [-> hold at control_rate_hz] to ``builder``; returns (the wrench [T, M_x, M_y, M_z] input
    port, the duty output port, the limited thrusts' output port).

    The hold starts from zero duty and takes its first sample at t = 0, before the first
    integration step."""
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


class QuadrotorFlightComputer(Diagram):
    """The on-board side of a quadrotor flight: law -> [yaw prefilter] -> inverse mixing
    (Eq. 16) -> thrust limits [0, T_max] -> duty (inverse of Eq. 8 and the duty-to-speed map)
    -> [hold at the control rate].

    .. pydrake_system::

        name: QuadrotorFlightComputer
        input_ports:
        - body_state
        - rotor_speed
        - reference
        output_ports:
        - duty
        - wrench_command
        - thrust_command
        - desired_attitude
        - attitude_error

    body_state and rotor_speed: the :class:`~dqdrake.quadrotor.QuadrotorStation` ports of the
    same names; reference: [r_ref (3) m, v_ref (3) m/s, a_ref (3) m/s^2, psi_ref rad] (10);
    duty: u_j (4) for the station's duty input, held at ``control_rate_hz`` when it is
    positive; thrust_command: the limited rotor thrusts T_j [N] (4); wrench_command,
    desired_attitude, attitude_error: as
    :class:`~dqdrake.quadrotor.controller.AttitudePositionControl`.
    Parameters: a :class:`~dqdrake.quadrotor.ControlLaw`, the
    :class:`~dqdrake.quadrotor.QuadrotorParameters` it assumes, control_rate_hz (0: the
    duty follows the law continuously), position_feedback (close the position loop; else
    the thrust vector follows the reference's a_ref only).
    """

    def __init__(
        self,
        law: ControlLaw,
        vehicle: QuadrotorParameters,
        control_rate_hz: float = 0.0,
        position_feedback: bool = True,
    ) -> None:
        super().__init__()
        builder = DiagramBuilder()
        law_system = builder.AddNamedSystem(
            "law", AttitudePositionControl(law, vehicle, position_feedback)
        )
        wrench, duty, thrust_command = add_wrench_to_duty(
            builder, vehicle, law.yaw_reaction_compensation, control_rate_hz
        )
        builder.Connect(law_system.GetOutputPort("wrench_command"), wrench)
        for name in ("body_state", "rotor_speed", "reference"):
            builder.ExportInput(law_system.GetInputPort(name), name)
        builder.ExportOutput(duty, "duty")
        builder.ExportOutput(law_system.GetOutputPort("wrench_command"), "wrench_command")
        builder.ExportOutput(thrust_command, "thrust_command")
        for name in ("desired_attitude", "attitude_error"):
            builder.ExportOutput(law_system.GetOutputPort(name), name)
        builder.BuildInto(self)
