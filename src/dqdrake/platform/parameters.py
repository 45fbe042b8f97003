"""Parameters of the ASTROS 5-DOF platform (seed §6.1, §6.2, §6.4.2, §6.7.1), and the mass
properties of the model's bodies derived from them.

Frames (§6.1.2): I with K_I down (along gravity); S (upper stage) with origin at the centre of
rotation CR, I_S toward VSCMG 1 and J_S toward VSCMG 2; L (lower stage) with origin at CR and
K_L down the column; Gi (gimbal i) with I_Gi the gimbal axis, J_Gi the spin axis, K_Gi = I_Gi x
J_Gi; Wi (wheel i) spinning about J_Gi.

Two facts the seed leaves open, chosen here and configurable:

- VSCMG geometry (A_g0, A_s0, A_t0 and the unit positions; the seed's Fig. 48 is not in the
  text). Unit i sits on the +I_S, +J_S, -I_S, -J_S side at ``vscmg_radius`` and height
  ``vscmg_height`` (along K_S); its gimbal axis I_Gi is radial (outward), raised by
  ``vscmg_elevation_deg`` above the I_S-J_S plane (toward -K_S); at gamma = 0 its spin axis
  J_Gi is in the plane of I_Gi and K_S, +K_S at zero elevation, and K_Gi0 = I_Gi x J_Gi is
  horizontal and tangential. The default, zero elevation, is a box cluster. The VSCMG
  scenarios use -35.26 deg, Wie's pyramid (skew 54.74 deg) with the gimbal axes lowered: with
  units 1-3 only, the box's gimbal axes 1 and 3 are collinear, so the gimbals can exchange
  momentum along I_S through unit 2 alone (docs, results: the ASTROS platform).
  The unit masses are not in the seed either (``wheel_mass``, ``gimbal_mass``); they only move
  mass between the bus and the units, since the upper stage's totals are fixed.
- The lower stage's CR inertia diag(20, 20, 10) kg m^2 with its centre of mass 1 m below CR
  and m_l = 276 kg is not a rigid body's (its inertia about the centre of mass would have
  negative roll and pitch moments). The floor lets the lower stage yaw only, about K_L, which
  passes through its centre of mass, so only I_zz = 10 acts; the model keeps it and uses
  ``lower_stage_inertia_com`` = diag(20, 20, 10) about the centre of mass for the others.

The bus (body f) gets the mass, centre of mass and inertia that make the upper stage's totals
(bus + gimbals + wheels, at gamma = 0) equal to m_s, r^S_{s/CR} and the seed's
CR_I^S_{f+mci} + A_g I_cg A_g^T + A_s I_cs A_s^T + A_t I_ct A_t^T (Eq. 192).
"""

import dataclasses as dc

import numpy as np

from dqdrake.algebra import check_mass_properties, skew
from dqdrake.config import ConfigError
from dqdrake.units import RPM

# §6.4.2 (Fig. 47) and §6.7.1: thruster i's force direction in S and position r^S_{Ti/CR} [m].
THRUSTER_DIRECTIONS = np.array(
    [
        [0, 1, 0],
        [0, 0, 1],
        [0, -1, 0],
        [-1, 0, 0],
        [0, 0, 1],
        [1, 0, 0],
        [0, -1, 0],
        [0, 0, 1],
        [0, 1, 0],
        [1, 0, 0],
        [0, 0, 1],
        [-1, 0, 0],
    ],
    dtype=float,
)
THRUSTER_POSITIONS = np.array(
    [
        [0.482, -0.078, -0.017],
        [0.483, 0.002, -0.106],
        [0.484, 0.080, -0.018],
        [0.077, 0.483, -0.015],
        [-0.001, 0.483, -0.107],
        [-0.080, 0.482, -0.013],
        [-0.481, 0.081, -0.022],
        [-0.483, -0.002, -0.116],
        [-0.486, -0.091, -0.035],
        [-0.078, -0.484, -0.026],
        [0.001, -0.483, -0.117],
        [0.086, -0.485, -0.036],
    ]
)


BALANCE_MASS_RADIUS = 0.02  # [m], the balance masses' size (not in the seed)


@dc.dataclass
class PlatformParameters:
    """The platform's physical parameters, SI units (the seed's §6.7.1 values by default)."""

    g: float = 9.8  # §6.2 item 3
    m_t: float = 410.0  # total mass [kg]
    m_s: float = 134.0  # upper stage with the VSCMGs [kg]
    # Centres of mass of the upper stage (in S) and the lower stage (in L) from CR [m].
    r_s_CR_S: np.ndarray = dc.field(default_factory=lambda: np.array([5e-6, 5e-6, 0.0]))
    r_l_CR_L: np.ndarray = dc.field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    # CR_I^S_{f+mci} of Eq. (192) [kg m^2].
    I_f_mci_CR_S: np.ndarray = dc.field(
        default_factory=lambda: np.array(
            [[12.2012, -0.0899, -0.0469], [-0.0899, 12.9943, -0.4187], [-0.0469, -0.4187, 16.2764]]
        )
    )
    # The lower stage's principal moments about its own centre of mass [kg m^2] (see above).
    lower_stage_inertia_com: np.ndarray = dc.field(
        default_factory=lambda: np.array([20.0, 20.0, 10.0])
    )
    # Per VSCMG [kg m^2]: the wheel about its spin axis; gimbal + wheel about the spin, gimbal
    # and transverse axes.
    I_ws: np.ndarray = dc.field(default_factory=lambda: np.full(4, 0.004224))
    I_cs: np.ndarray = dc.field(default_factory=lambda: np.full(4, 0.01456))
    I_cg: np.ndarray = dc.field(default_factory=lambda: np.full(4, 0.0082))
    I_ct: np.ndarray = dc.field(default_factory=lambda: np.full(4, 0.0121))
    wheel_transverse_fraction: float = 0.6  # wheel transverse / spin moment (axisymmetric)
    wheel_mass: float = 1.5  # [kg], not in the seed
    gimbal_mass: float = 1.0  # [kg], not in the seed
    vscmg_radius: float = 0.3  # [m] from K_S, not in the seed
    vscmg_height: float = -0.1  # [m] along K_S (negative: above CR), not in the seed
    vscmg_elevation_deg: float = 0.0  # gimbal axes above the I_S-J_S plane [deg], not in the seed
    r_A_CR_S: np.ndarray = dc.field(default_factory=lambda: np.array([0.113, -0.016, -0.089]))
    thruster_directions: np.ndarray = dc.field(default_factory=lambda: THRUSTER_DIRECTIONS.copy())
    thruster_positions: np.ndarray = dc.field(default_factory=lambda: THRUSTER_POSITIONS.copy())
    T_max: np.ndarray = dc.field(  # measured maximum thrusts [N] (§6.7.1)
        default_factory=lambda: np.array(
            [3.65, 1.10, 3.86, 4.99, 1.00, 4.68, 2.32, 0.97, 3.11, 3.04, 0.88, 5.23]
        )
    )
    thrust_factor: float = 1.1  # §6.2 item 10: actual maximum thrust / measured
    valve_time_constants: np.ndarray = dc.field(  # §6.2 item 1 [s]
        default_factory=lambda: (
            1e-3 * np.array([6.7, 20.0, 6.7, 6.7, 13.3, 6.7, 6.7, 33.3, 6.7, 6.7, 6.7, 6.7])
        )
    )
    gimbal_rate_deadzone: float = np.radians(4.0)  # §6.2 item 9 [rad/s]
    gimbal_rate_limit: float = np.radians(25.0)  # §6.3.2 [rad/s]
    wheel_acceleration_limit: float = 74.0  # §6.3.2 [rad/s^2]
    wheel_speed_limit: float = 3500.0 * RPM  # §6.3.2: the run stops here [rad/s]
    # Automatic-balancing hardware, not in the seed (0 kg: none, the seed's platform): three
    # masses on lead-screw slides along I_S, J_S, K_S, homed at the rows of
    # balance_mass_positions (in S from CR [m]), each within +-balance_travel of home and
    # driven at up to balance_speed_limit [m/s].
    balance_mass: float = 0.0
    balance_mass_positions: np.ndarray = dc.field(
        default_factory=lambda: np.array([[0.0, 0.2, -0.25], [-0.2, 0.0, -0.25], [0.2, 0.2, 0.0]])
    )
    balance_travel: float = 0.05
    balance_speed_limit: float = 0.005

    @property
    def m_l(self) -> float:
        return self.m_t - self.m_s

    @property
    def has_balance_masses(self) -> bool:
        return self.balance_mass > 0.0

    def balance_mass_inertia(self) -> float:
        """Each balance mass's moment about its own centre [kg m^2]: a solid sphere of
        BALANCE_MASS_RADIUS."""
        return 0.4 * self.balance_mass * BALANCE_MASS_RADIUS**2

    def unit_directions(self) -> np.ndarray:
        """u_i (4x3): the sides +I_S, +J_S, -I_S, -J_S the units sit on."""
        return np.array([[1.0, 0, 0], [0, 1.0, 0], [-1.0, 0, 0], [0, -1.0, 0]])

    def vscmg_axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(A_g0, A_s0, A_t0), 3x4 each: gimbal, spin and transverse axes in S at gamma = 0."""
        u = self.unit_directions()
        e, K_S = np.radians(self.vscmg_elevation_deg), np.array([0.0, 0.0, 1.0])
        A_g0 = (np.cos(e) * u - np.sin(e) * K_S).T
        A_s0 = (np.sin(e) * u + np.cos(e) * K_S).T
        A_t0 = np.cross(A_g0.T, A_s0.T).T
        return A_g0, A_s0, A_t0

    def vscmg_positions(self) -> np.ndarray:
        """r^S_{ci/CR} (4x3): the gimbal + wheel centres of mass."""
        return self.vscmg_radius * self.unit_directions() + [0.0, 0.0, self.vscmg_height]

    def wheel_inertia(self, i: int) -> np.ndarray:
        """The wheel's principal moments in Gi (about I_Gi, J_Gi, K_Gi): axisymmetric."""
        spin = self.I_ws[i]
        transverse = self.wheel_transverse_fraction * spin
        return np.array([transverse, spin, transverse])

    def gimbal_inertia(self, i: int) -> np.ndarray:
        """The gimbal's principal moments in Gi about the common centre of mass: the seed's
        gimbal + wheel moments (I_cg, I_cs, I_ct) less the wheel's."""
        return np.array([self.I_cg[i], self.I_cs[i], self.I_ct[i]]) - self.wheel_inertia(i)

    def upper_stage_inertia(self, gamma: np.ndarray) -> np.ndarray:
        """CR_I^S_s(gamma) of Eq. (192) with Eqs. (195)-(197)."""
        A_g, A_s, A_t = vscmg_axes_at(self.vscmg_axes(), gamma)
        return (
            self.I_f_mci_CR_S
            + A_g @ np.diag(self.I_cg) @ A_g.T
            + A_s @ np.diag(self.I_cs) @ A_s.T
            + A_t @ np.diag(self.I_ct) @ A_t.T
        )

    def bus_mass_properties(self) -> tuple[float, np.ndarray, np.ndarray]:
        """(m_f, r^S_{f/CR}, inertia of the bus about its own centre of mass in S). The
        balance masses at home are point masses taken out of the bus like the VSCMG units, so
        the upper stage's totals do not depend on whether it has them."""
        m_c, m_b = self.wheel_mass + self.gimbal_mass, self.balance_mass
        r_c, r_b = self.vscmg_positions(), np.asarray(self.balance_mass_positions, float)
        m_f = self.m_s - 4 * m_c - 3 * m_b
        r_f = (self.m_s * self.r_s_CR_S - m_c * r_c.sum(axis=0) - m_b * r_b.sum(axis=0)) / m_f
        # CR_I_{f+mci} = CR_I_f + sum m_ci (-[r_ci]^2): the bus about CR, then about its CoM.
        I_f_CR = self.I_f_mci_CR_S + sum(m_c * skew(r) @ skew(r) for r in r_c)
        I_f_CR = I_f_CR + sum(m_b * skew(r) @ skew(r) for r in r_b)
        I_f_CR = I_f_CR - 3 * self.balance_mass_inertia() * np.eye(3)
        I_f = I_f_CR + m_f * skew(r_f) @ skew(r_f)
        return m_f, r_f, I_f

    def centre_of_mass_offset(self, d) -> np.ndarray:
        """r^S_{s/CR} with the balance masses moved by ``d`` (3, or N x 3 for N samples) from
        home along I_S, J_S, K_S."""
        return self.r_s_CR_S + self.balance_mass * np.asarray(d, float) / self.m_s

    def check(self, path: str = "platform") -> None:
        """Check shapes and physics; the error names the field. Arrays become numpy."""
        for name, shape in _VECTOR_SIZES.items():
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != shape or not np.all(np.isfinite(value)):
                raise ConfigError(
                    f"{path}.{name} must be finite numbers of shape {shape}, got {value.shape}"
                )
            setattr(self, name, value)
        if not self.g >= 0.0:
            raise ConfigError(f"{path}.g must be non-negative (0: gravity off), got {self.g}")
        for name in ("m_t", "m_s", "wheel_mass", "gimbal_mass", "thrust_factor"):
            if not getattr(self, name) > 0.0:
                raise ConfigError(f"{path}.{name} must be positive, got {getattr(self, name)}")
        if not abs(self.vscmg_elevation_deg) < 90.0:
            raise ConfigError(
                f"{path}.vscmg_elevation_deg must be within (-90, 90) deg (at +-90 every gimbal "
                f"axis is K_S), got {self.vscmg_elevation_deg}"
            )
        if not self.balance_mass >= 0.0:
            raise ConfigError(
                f"{path}.balance_mass must be non-negative (0: none), got {self.balance_mass}"
            )
        for name in ("balance_travel", "balance_speed_limit"):
            if not getattr(self, name) > 0.0:
                raise ConfigError(f"{path}.{name} must be positive, got {getattr(self, name)}")
        if np.any(self.T_max <= 0.0) or np.any(self.valve_time_constants <= 0.0):
            raise ConfigError(f"{path}.T_max and {path}.valve_time_constants must be positive")
        if not np.allclose(np.linalg.norm(self.thruster_directions, axis=1), 1.0):
            raise ConfigError(f"{path}.thruster_directions must be unit vectors")
        if not self.m_l > 0.0:
            raise ConfigError(
                f"{path}: m_s = {self.m_s} kg leaves no mass for the lower stage (m_t = {self.m_t})"
            )
        m_f, _, I_f = self.bus_mass_properties()
        if not m_f > 0.0:
            raise ConfigError(
                f"{path}: the VSCMG units ({4 * (self.wheel_mass + self.gimbal_mass)} kg) and "
                f"balance masses ({3 * self.balance_mass} kg) outweigh the upper stage "
                f"(m_s = {self.m_s} kg)"
            )
        try:
            check_mass_properties(m_f, I_f, name=f"{path}: the bus inertia implied by I_f_mci_CR_S")
            check_mass_properties(
                self.m_l, np.diag(self.lower_stage_inertia_com), f"{path}.lower_stage_inertia_com"
            )
            for i in range(4):
                check_mass_properties(
                    self.wheel_mass,
                    np.diag(self.wheel_inertia(i)),
                    f"{path}: wheel {i + 1} inertia",
                )
                check_mass_properties(
                    self.gimbal_mass, np.diag(self.gimbal_inertia(i)),
                    f"{path}: gimbal {i + 1} inertia (I_cg, I_cs, I_ct less the wheel's)",
                )  # fmt: skip
        except ValueError as error:
            raise ConfigError(str(error)) from None


def vscmg_axes_at(axes_0, gamma: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A_g, A_s(gamma), A_t(gamma)) of Eqs. (195)-(197)."""
    A_g0, A_s0, A_t0 = axes_0
    c, s = np.diag(np.cos(gamma)), np.diag(np.sin(gamma))
    return A_g0, A_s0 @ c + A_t0 @ s, A_t0 @ c - A_s0 @ s


_VECTOR_SIZES = {
    "r_s_CR_S": (3,),
    "r_l_CR_L": (3,),
    "I_f_mci_CR_S": (3, 3),
    "lower_stage_inertia_com": (3,),
    "I_ws": (4,),
    "I_cs": (4,),
    "I_cg": (4,),
    "I_ct": (4,),
    "r_A_CR_S": (3,),
    "thruster_directions": (12, 3),
    "thruster_positions": (12, 3),
    "T_max": (12,),
    "valve_time_constants": (12,),
    "balance_mass_positions": (3, 3),
}
