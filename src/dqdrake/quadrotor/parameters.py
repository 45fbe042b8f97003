"""Physical parameters of the quadrotor of the second seed (rigid body + four BLDC
motor/propellers).

Frames: I is Drake's world frame with K_I up (gravity [0, 0, -g]), so that the target
acceleration vector t = [x'', y'', g + z''] of Eq. (21) and the "unit vector pointing up"
[0, 0, 1] read literally (the seed calls its inertial frame NED but writes Eqs. 21-22 with z
up). B is the airframe at the vehicle's centre of mass, K_B along the thrust. Rotor j sits at
``rotor_positions()[j]`` in B and spins about ``spin_directions()[j] K_B``: the layout that
makes the moments of Eq. (15) (M_x = l (T_4 - T_2), M_y = l (T_1 - T_3), M_z = delta_1 -
delta_2 + delta_3 - delta_4) right-handed about the axes of B: rotor 1 on -I_B, 2 on -J_B,
3 on +I_B, 4 on +J_B; rotors 1 and 3 spin clockwise seen from above (about -K_B), 2 and 4
anticlockwise, so each drag torque's reaction on the airframe gives the signs of M_z.

The paper gives no legible numbers except g = 9.81 m/s^2 (its figures and table are unreadable);
the defaults are a plausible 1.2 kg, 0.23 m-arm quadrotor with 10-inch propellers, chosen
here: hover at omega_0 = 560 rad/s with n = 2 T_0 / omega_0 (the slope of a quadratic thrust
curve T = k omega^2 through the hover point), c = 0.016 m (a typical drag-to-thrust ratio of
such propellers), and the asymmetric motor time constants tau_up = 40 ms, tau_down = 70 ms.
"""

import dataclasses as dc

import numpy as np

from dqdrake.algebra import check_mass_properties
from dqdrake.config import ConfigError, positive, vector

N_ROTORS = 4
# Rotor j (1-4) on -I_B, -J_B, +I_B, +J_B (unit vectors; times the arm length l).
ROTOR_DIRECTIONS = np.array([[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
# Spin axis of rotor j along s_j K_B: 1 and 3 clockwise seen from above, 2 and 4 anticlockwise.
SPIN_DIRECTIONS = np.array([-1.0, 1.0, -1.0, 1.0])


@dc.dataclass
class QuadrotorParameters:
    """The vehicle, SI units.

    - mass, inertia: the whole vehicle's (airframe + rotors), inertia about the centre of mass in
      B axes (three principal moments, I_x, I_y, I_z of §II-A).
    - arm_length: l of Eqs. (15)-(16), centre of mass to each rotor axis.
    - rotor_mass, rotor_inertia: the spinning part of one motor/propeller (I_r of Eq. 7, about its
      spin axis; the transverse moments are I_r / 2, a thin disk).
    - omega_0: hover rotor speed (the operating point of Eq. 8, where the four thrusts sum to m g).
    - n: thrust slope dT/domega at omega_0 [N s/rad] (Eq. 8: T_j = T_0 + n (omega_j - omega_0)).
    - c: drag constant [m] (delta_j = c T_j, Eq. 16).
    - omega_max: steady rotor speed at full duty (the duty-to-speed map is omega_max u).
    - tau_up, tau_down: first-order time constants of the rotor speed when accelerating and when
      decelerating (the asymmetric step response of §II-B, f_1 of Eq. 5).
    - g: gravitational acceleration.
    """

    mass: float = 1.2
    inertia: np.ndarray = dc.field(default_factory=lambda: np.array([0.013, 0.013, 0.023]))
    arm_length: float = 0.23
    rotor_mass: float = 0.035
    rotor_inertia: float = 2.5e-5
    omega_0: float = 560.0
    n: float = 0.0105
    c: float = 0.016
    omega_max: float = 1100.0
    tau_up: float = 0.040
    tau_down: float = 0.070
    g: float = 9.81

    @property
    def J(self) -> np.ndarray:
        """The vehicle inertia as a 3x3 matrix."""
        return np.diag(np.asarray(self.inertia, dtype=float))

    @property
    def T_0(self) -> float:
        """Hover thrust of one rotor, m g / 4 (Eq. 8's operating point)."""
        return self.mass * self.g / N_ROTORS

    @property
    def u_0(self) -> float:
        """Hover duty: omega_max u_0 = omega_0."""
        return self.omega_0 / self.omega_max

    @property
    def T_max(self) -> float:
        """Thrust of one rotor at full duty (linearised, Eq. 8)."""
        return self.T_0 + self.n * (self.omega_max - self.omega_0)

    @property
    def omega_min(self) -> float:
        """The rotor speed at which the linearised thrust of Eq. (8) is zero."""
        return self.omega_0 - self.T_0 / self.n

    @property
    def yaw_reaction_time_constant(self) -> float:
        """I_r / (c n): the lead of the yaw moment caused by the rotors' acceleration (see
        :mod:`dqdrake.quadrotor.controller`)."""
        return self.rotor_inertia / (self.c * self.n)

    def rotor_positions(self) -> np.ndarray:
        """(4, 3): rotor j's centre in B [m]."""
        return self.arm_length * ROTOR_DIRECTIONS

    def airframe_mass_properties(self) -> tuple[float, np.ndarray]:
        """(mass, inertia about the centre of mass) of the airframe without the four rotors,
        such that airframe + rotors has ``mass`` and ``inertia``."""
        m_r, I_r = self.rotor_mass, self.rotor_inertia
        rotor_central = np.diag([I_r / 2.0, I_r / 2.0, I_r])
        J_rotors = np.zeros((3, 3))
        for r in self.rotor_positions():
            J_rotors += rotor_central + m_r * (r @ r * np.eye(3) - np.outer(r, r))
        return self.mass - N_ROTORS * m_r, self.J - J_rotors

    def check(self, path: str = "vehicle") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless the vehicle is physical: every
        number positive, the inertia of the whole vehicle and of the airframe without its
        rotors physical, hover below full speed, the linearised thrust vanishing at a
        non-negative speed; makes the inertia a numpy array."""
        for field in dc.fields(self):
            if field.name != "inertia":
                positive(getattr(self, field.name), f"{path}.{field.name}")
        self.inertia = vector(self.inertia, 3, f"{path}.inertia")
        try:
            check_mass_properties(self.mass, self.J, name=f"{path}.inertia")
        except ValueError as error:
            raise ConfigError(str(error)) from None
        if not self.omega_max > self.omega_0:
            raise ConfigError(
                f"{path}.omega_max must exceed the hover speed omega_0 = {self.omega_0} rad/s, "
                f"got {self.omega_max}"
            )
        if self.omega_min < 0.0:
            raise ConfigError(
                f"{path}.n must be at least T_0 / omega_0 = {self.T_0 / self.omega_0:.4g} N s/rad "
                f"(the linearised thrust of Eq. 8 must vanish at a non-negative speed), got "
                f"{self.n}"
            )
        m_a, J_a = self.airframe_mass_properties()
        if m_a <= 0.0:
            raise ConfigError(
                f"{path}.rotor_mass: four rotors of {self.rotor_mass} kg leave no mass for the "
                f"airframe of a {self.mass} kg vehicle"
            )
        try:
            check_mass_properties(m_a, J_a, name=f"{path}.inertia minus the rotors")
        except ValueError as error:
            raise ConfigError(
                f"{error} ({path}.inertia is the whole vehicle's; it must exceed the rotors' "
                "contribution)"
            ) from None
