"""The attitude/position law of §III as a Drake system (a LeafSystem on
:mod:`dqdrake.quadrotor.control_law`), with its configuration. The flight computer that adds the
yaw prefilter, the inverse mixing and the thrust-to-duty map is
:class:`dqdrake.quadrotor.flight_computer.QuadrotorFlightComputer`.
"""

import copy
import dataclasses as dc

import numpy as np

from dqdrake.config import ConfigError, one_of, vector
from dqdrake.quadrotor.control_law import (
    ATTITUDE_ERRORS,
    COMPOSITIONS,
    THRUST_LAWS,
    attitude_error,
    axis_pd,
    desired_attitude,
    moment_command,
    position_loop,
    rotor_angular_momentum,
    target_acceleration_vector,
    thrust_magnitude,
    thrust_vertical,
)
from dqdrake.quadrotor.parameters import N_ROTORS, QuadrotorParameters
from dqdrake.quadrotor.plant import BODY_STATE_SIZE, body_state_parts
from dqdrake.systems.lean_leaf_system import LeanLeafSystem

REFERENCE_SIZE = 10  # [r_ref (3), v_ref (3), a_ref (3), psi_ref]


@dc.dataclass
class ControlLaw:
    """The choices and gains of one controller (SI; gains per axis [x, y, z], per unit
    inertia for the attitude).

    - name: a label (a scenario comparing controllers prefixes each one's logs and metrics
      with it).
    - attitude_error: "eigenaxis" (Eq. 32) or "euler" (Euler-angle differences, §III-B).
    - composition: "tilt_first" or "heading_first" (Eq. 24).
    - thrust_law: "magnitude" (Eq. 25) or "vertical" (Eq. 26).
    - kp_position [1/s^2], kd_position [1/s]: the position loop.
    - kp_attitude [1/s^2], kd_attitude [1/s]: the axis PD (omega'_c = kp a - kd omega).
    - gyroscopic_compensation: cancel omega x (J omega + h_r) (Eqs. 2, 12).
    - yaw_reaction_compensation: the yaw prefilter of
      :mod:`dqdrake.quadrotor.flight_computer` (equal motor lag on every axis).
    """

    name: str = ""
    attitude_error: str = "eigenaxis"
    composition: str = "tilt_first"
    thrust_law: str = "magnitude"
    kp_position: np.ndarray = dc.field(default_factory=lambda: np.full(3, 1.44))
    kd_position: np.ndarray = dc.field(default_factory=lambda: np.full(3, 2.4))
    kp_attitude: np.ndarray = dc.field(default_factory=lambda: np.full(3, 36.0))
    kd_attitude: np.ndarray = dc.field(default_factory=lambda: np.full(3, 12.0))
    gyroscopic_compensation: bool = True
    yaw_reaction_compensation: bool = True

    def check(self, path: str = "controller") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every choice is known and every
        gain three positive numbers; makes the gains numpy arrays. (The name: the schema's,
        which knows whether there are several controllers.)"""
        one_of(self.attitude_error, ATTITUDE_ERRORS, f"{path}.attitude_error")
        one_of(self.composition, COMPOSITIONS, f"{path}.composition")
        one_of(self.thrust_law, THRUST_LAWS, f"{path}.thrust_law")
        for field in ("kp_position", "kd_position", "kp_attitude", "kd_attitude"):
            gain = vector(getattr(self, field), 3, f"{path}.{field}")
            if np.any(gain <= 0.0):
                raise ConfigError(
                    f"{path}.{field} must be three positive gains, got {gain.tolist()}"
                )
            setattr(self, field, gain)


class AttitudePositionControl(LeanLeafSystem):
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
    Parameters: a :class:`ControlLaw`, the :class:`QuadrotorParameters` it assumes, and
    ``position_feedback``: close the position loop on r_ref, v_ref (else t follows the
    reference's a_ref only).
    """

    def __init__(
        self, law: ControlLaw, p: QuadrotorParameters, position_feedback: bool = True
    ) -> None:
        super().__init__()
        self._law, self._p = copy.deepcopy(law), copy.deepcopy(p)
        self._position_feedback = position_feedback
        self._J = p.J
        self._state = self.DeclareVectorInputPort("body_state", BODY_STATE_SIZE)
        self._reference = self.DeclareVectorInputPort("reference", REFERENCE_SIZE)
        self._rotor_speed = self.DeclareVectorInputPort("rotor_speed", N_ROTORS)
        inputs = {self.all_input_ports_ticket()}
        target = {self._state.ticket(), self._reference.ticket()}
        self.DeclareVectorOutputPort("wrench_command", 4, self._calc_wrench, inputs)
        self.DeclareVectorOutputPort("desired_attitude", 4, self._calc_desired, target)
        self.DeclareVectorOutputPort("attitude_error", 3, self._calc_error, target)

    def _target(self, context) -> tuple[np.ndarray, np.ndarray]:
        """(t, Q_d)."""
        law = self._law
        _, r, _, v = body_state_parts(self._state.Eval(context))
        ref = self._reference.Eval(context)
        if self._position_feedback:
            a = position_loop(r, v, ref[0:3], ref[3:6], ref[6:9], law.kp_position, law.kd_position)
        else:
            a = ref[6:9]
        t = target_acceleration_vector(a, self._p.g)
        return t, desired_attitude(t, float(ref[9]), law.composition)

    def _calc_desired(self, context, output) -> None:
        output.SetFromVector(self._target(context)[1])

    def _calc_error(self, context, output) -> None:
        q_BI = self._state.Eval(context)[0:4]
        output.SetFromVector(
            attitude_error(q_BI, self._target(context)[1], self._law.attitude_error)
        )

    def _calc_wrench(self, context, output) -> None:
        law, p = self._law, self._p
        q_BI, _, omega_B, _ = body_state_parts(self._state.Eval(context))
        t, Q_d = self._target(context)
        if law.thrust_law == "magnitude":
            T_d = thrust_magnitude(p.mass, t)
        else:
            T_d = thrust_vertical(p.mass, t, q_BI)
        error = attitude_error(q_BI, Q_d, law.attitude_error)
        omega_dot_c = axis_pd(error, omega_B, law.kp_attitude, law.kd_attitude)
        h_r = None
        if law.gyroscopic_compensation:
            h_r = rotor_angular_momentum(p.rotor_inertia, self._rotor_speed.Eval(context))
        M = moment_command(self._J, omega_dot_c, omega_B, h_r)
        output.SetFromVector(np.concatenate(([T_d], M)))
