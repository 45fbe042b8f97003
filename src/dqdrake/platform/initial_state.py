"""The platform's state at the start of a run, in the scenario's terms, and the plant state
[q; v] it stands for.

The state fixes where CR is: the floor plane passes through CR's height, and on the 3-DOF
platform the lower stage stays where it starts. A configuration that cannot hold the state
(a 3-DOF platform moving, a (2+1)-DOF platform tilted) is refused, never offset. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc

import numpy as np

from dqdrake.algebra import euler321_to_quat, quat_to_rotation
from dqdrake.config import ConfigError
from dqdrake.platform.multibody import CR_AT_REST, N_VSCMG, PlatformModel
from dqdrake.units import DEG, RPM


@dc.dataclass
class PlatformInitialState:
    """The platform at the start: 3-2-1 angles [psi, theta, phi] of S relative to I [deg],
    omega^S_S/I [deg/s], r^I_CR/OI (its z is the height of CR: K_I is down) and v^I_CR/I [m,
    m/s], gimbal angles [deg] and wheel speeds [rpm] (units 1-4), and the balance slides'
    displacements from home [m] (x, y, z; zero on a platform without them)."""

    euler_deg: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    omega_deg_s: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    r_CR_OI_I: np.ndarray = dc.field(default_factory=lambda: np.array(CR_AT_REST))
    v_CR_I_I: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    gamma_deg: np.ndarray = dc.field(default_factory=lambda: np.zeros(N_VSCMG))
    Omega_rpm: np.ndarray = dc.field(default_factory=lambda: np.zeros(N_VSCMG))
    balance_mass_position_m: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))

    def check(self, configuration: str, path: str = "initial_state") -> None:
        """Shapes (arrays become numpy) and what ``configuration`` can hold; the ConfigError names
        the field."""
        for name, size in SIZES.items():
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (size,) or not np.all(np.isfinite(value)):
                raise ConfigError(
                    f"{path}.{name} must be a list of {size} finite numbers, got {value.tolist()}"
                )
            setattr(self, name, value)
        for name, limit, unit in BOUNDS:
            value = getattr(self, name)
            if np.any(np.abs(value) > limit):
                raise ConfigError(
                    f"{path}.{name} must be within ±{limit:g} {unit} (an air-bearing testbed), "
                    f"got {value.tolist()}"
                )
        moving = {
            # The lower stage is fixed: CR cannot move.
            "3dof": (("v_CR_I_I", slice(0, 3), "the 3-DOF platform's CR is fixed"),),
            # The floor is a plane at CR's height.
            "5dof": (("v_CR_I_I", slice(2, 3), "CR moves in the floor plane (z fixed)"),),
            # The upper stage is welded level to the lower stage, which turns about K_I only.
            "2+1dof": (
                ("v_CR_I_I", slice(2, 3), "CR moves in the floor plane (z fixed)"),
                ("euler_deg", slice(1, 3), "the (2+1)-DOF upper stage is level (no pitch, roll)"),
                ("omega_deg_s", slice(0, 2), "the (2+1)-DOF platform turns about K_S only"),
            ),
        }
        for name, part, why in moving.get(configuration, ()):
            value = getattr(self, name)[part]
            if np.any(value != 0.0):
                which = (f"entry {part.start}" if part.stop - part.start == 1
                         else f"entries {part.start}-{part.stop - 1}")  # fmt: skip
                raise ConfigError(
                    f"{path}.{name} must be zero in {which} on the {configuration} platform "
                    f"({why}), got {getattr(self, name).tolist()}"
                )


SIZES = {
    "euler_deg": 3,
    "omega_deg_s": 3,
    "r_CR_OI_I": 3,
    "v_CR_I_I": 3,
    "gamma_deg": N_VSCMG,
    "Omega_rpm": N_VSCMG,
    "balance_mass_position_m": 3,
}


# Far beyond any air-bearing experiment, and small enough that the plant's step stays finite.
BOUNDS = (
    ("omega_deg_s", 360.0, "deg/s"),
    ("r_CR_OI_I", 100.0, "m"),
    ("v_CR_I_I", 10.0, "m/s"),
)


def initial_plant_state(model: PlatformModel, state: PlatformInitialState) -> np.ndarray:
    """x0 = [q; v] of ``model``'s plant for ``state`` (checked with
    :meth:`PlatformInitialState.check`): the joints set one by one on a context of the plant."""
    plant = model.plant
    context = plant.CreateDefaultContext()
    euler = state.euler_deg * DEG
    R_IS = quat_to_rotation(euler321_to_quat(*euler))
    if model.has_floor:
        floor = plant.GetJointByName("floor")
        floor.set_translation(context, state.r_CR_OI_I[:2])
        # (2+1)-DOF: the lower stage carries the yaw; 5-DOF: the lower stage starts at zero yaw.
        floor.set_rotation(context, 0.0 if model.has_ball else euler[0])
        floor.set_translational_velocity(context, state.v_CR_I_I[:2])
        if not model.has_ball:
            floor.set_angular_velocity(context, state.omega_deg_s[2] * DEG)
    if model.has_ball:
        ball = plant.GetJointByName("air_bearing")
        # With the lower stage at zero yaw, the ball's roll-pitch-yaw are S's 3-2-1 angles
        # and its velocity is omega^S_S/I in I.
        ball.set_angles(context, euler[::-1])
        ball.set_angular_velocity(context, R_IS @ (state.omega_deg_s * DEG))
    q, v = plant.GetPositions(context), plant.GetVelocities(context)
    gamma, Omega = state.gamma_deg * DEG, state.Omega_rpm * RPM
    for i, (g, w) in enumerate(zip(model.gimbal_joints, model.wheel_joints, strict=True)):
        q[g.position_start()] = gamma[i]
        v[g.velocity_start()] = 0.0
        v[w.velocity_start()] = Omega[i]
    if np.any(state.balance_mass_position_m != 0.0) and not model.balance_joints:
        raise ValueError(
            "initial_state.balance_mass_position_m must be zero on a platform without balance "
            "masses (platform.balance_mass 0)"
        )
    travel = model.parameters.balance_travel
    if np.any(np.abs(state.balance_mass_position_m) > travel):
        raise ValueError(
            f"initial_state.balance_mass_position_m must be within the slides' travel "
            f"±{travel:g} m, got {np.asarray(state.balance_mass_position_m).tolist()}"
        )
    for joint, d in zip(model.balance_joints, state.balance_mass_position_m, strict=False):
        q[joint.position_start()] = d
    return np.concatenate((q, v))


def servo_reference(state: PlatformInitialState) -> np.ndarray:
    """The VSCMG servo's initial references [gamma_ref (4), Omega_ref (4)]: the state's."""
    return np.concatenate((state.gamma_deg * DEG, state.Omega_rpm * RPM))
