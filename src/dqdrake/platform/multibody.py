"""The ASTROS platform as a MultibodyPlant (seed §6.1): lower stage on a frictionless floor,
upper stage on the hemispherical air bearing at CR, four VSCMGs (gimbal + wheel) on the upper
stage.

Bodies ``lower_stage``, ``upper_stage`` (the bus, frame S at CR), ``gimbal_i`` (frame Gi at the
unit's centre of mass) and ``wheel_i`` (frame Wi, same origin); joints ``floor`` (planar, in the
horizontal plane through CR), ``air_bearing`` (ball at CR), ``gimbal_i_joint`` (revolute about
I_Gi), ``wheel_i_joint`` (revolute about J_Gi), each revolute joint with an actuator of the same
name. With ``balance_mass`` > 0, also ``balance_mass_x|y|z`` (point masses) on
``balance_x|y|z_joint`` (prismatic along I_S, J_S, K_S from their home positions, each with an
actuator). Configurations:

- ``3dof``: the lower stage welded to the world (attitude only, §6.1.6);
- ``5dof``: planar floor joint + ball (§6.1.7);
- ``2+1dof``: planar floor joint, the upper stage welded to the lower stage (§6.1.8).

Drake's world frame is I (K_I down): gravity is [0, 0, +g].
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.geometry import Box, Cylinder, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.multibody.tree import (
    BallRpyJoint,
    FixedOffsetFrame,
    PlanarJoint,
    PrismaticJoint,
    RevoluteJoint,
    RigidBody,
    RotationalInertia,
    SpatialInertia,
    WeldJoint,
)
from pydrake.systems.framework import DiagramBuilder

from dqdrake.platform.parameters import (
    BALANCE_MASS_RADIUS,
    PlatformParameters,
)

CONFIGURATIONS = ("3dof", "5dof", "2+1dof")
N_VSCMG = 4
CR_AT_REST = (0.0, 0.0, -1.2)  # r^I_CR/OI of the platform at rest [m] (K_I down: 1.2 m up)
BALANCE_AXES = ("x", "y", "z")


@dc.dataclass(frozen=True)
class PlatformModel:
    """Handles on a finalized platform plant."""

    plant: MultibodyPlant
    configuration: str
    parameters: PlatformParameters
    lower_stage: RigidBody
    upper_stage: RigidBody
    gimbals: tuple
    wheels: tuple
    gimbal_joints: tuple
    wheel_joints: tuple
    balance_joints: tuple = ()

    @property
    def has_ball(self) -> bool:
        return self.configuration in ("3dof", "5dof")

    @property
    def has_floor(self) -> bool:
        return self.configuration in ("5dof", "2+1dof")

    def gimbal_velocity_indices(self) -> list[int]:
        return [j.velocity_start() for j in self.gimbal_joints]

    def wheel_velocity_indices(self) -> list[int]:
        return [j.velocity_start() for j in self.wheel_joints]

    def balance_position_indices(self) -> list[int]:
        """The balance slides' displacements d in [q; v] (empty without balance masses)."""
        return [j.position_start() for j in self.balance_joints]

    def balance_velocity_indices(self) -> list[int]:
        return [j.velocity_start() for j in self.balance_joints]

    def joint_velocity_indices(self, name: str) -> list[int]:
        joint = self.plant.GetJointByName(name)
        return list(range(joint.velocity_start(), joint.velocity_start() + joint.num_velocities()))


def add_platform_bodies(
    plant: MultibodyPlant, p: PlatformParameters, configuration: str, r_CR_OI_I=CR_AT_REST
):
    """Adds the bodies, joints, actuators and visual geometry to ``plant`` (not finalized).
    ``r_CR_OI_I`` places CR: the floor plane passes through its height; on the 3-DOF
    platform the lower stage is welded there."""
    if configuration not in CONFIGURATIONS:
        raise ValueError(
            f"configuration must be one of {', '.join(CONFIGURATIONS)}, got {configuration!r}"
        )
    I_l = p.lower_stage_inertia_com
    lower = plant.AddRigidBody(
        "lower_stage",
        SpatialInertia.MakeFromCentralInertia(
            p.m_l, p.r_l_CR_L, RotationalInertia(I_l[0], I_l[1], I_l[2])
        ),
    )
    m_f, r_f, I_f = p.bus_mass_properties()
    upper = plant.AddRigidBody(
        "upper_stage",
        SpatialInertia.MakeFromCentralInertia(
            m_f,
            r_f,
            RotationalInertia(I_f[0, 0], I_f[1, 1], I_f[2, 2], I_f[0, 1], I_f[0, 2], I_f[1, 2]),
        ),
    )
    world = plant.world_frame()
    r_CR = np.asarray(r_CR_OI_I, dtype=float)
    if configuration == "3dof":
        plant.AddJoint(WeldJoint("floor", world, lower.body_frame(), RigidTransform(r_CR)))
    else:
        plane = plant.AddFrame(
            FixedOffsetFrame("floor_plane", world, RigidTransform([0.0, 0.0, r_CR[2]]))
        )
        plant.AddJoint(PlanarJoint("floor", plane, lower.body_frame()))
    if configuration == "2+1dof":
        plant.AddJoint(
            WeldJoint("air_bearing", lower.body_frame(), upper.body_frame(), RigidTransform())
        )
    else:
        plant.AddJoint(BallRpyJoint("air_bearing", lower.body_frame(), upper.body_frame()))

    A_g0, A_s0, A_t0 = p.vscmg_axes()
    r_c = p.vscmg_positions()
    gimbals, wheels, gimbal_joints, wheel_joints = [], [], [], []
    for i in range(N_VSCMG):
        n = i + 1
        R_SG = RotationMatrix(np.column_stack((A_g0[:, i], A_s0[:, i], A_t0[:, i])))
        I_g, I_w = p.gimbal_inertia(i), p.wheel_inertia(i)
        gimbal = plant.AddRigidBody(
            f"gimbal_{n}",
            SpatialInertia.MakeFromCentralInertia(
                p.gimbal_mass, np.zeros(3), RotationalInertia(*I_g)
            ),
        )
        wheel = plant.AddRigidBody(
            f"wheel_{n}",
            SpatialInertia.MakeFromCentralInertia(
                p.wheel_mass, np.zeros(3), RotationalInertia(*I_w)
            ),
        )
        mount = plant.AddFrame(
            FixedOffsetFrame(f"gimbal_{n}_mount", upper.body_frame(), RigidTransform(R_SG, r_c[i]))
        )
        gimbal_joint = plant.AddJoint(
            RevoluteJoint(f"gimbal_{n}_joint", mount, gimbal.body_frame(), [1.0, 0.0, 0.0])
        )
        wheel_joint = plant.AddJoint(
            RevoluteJoint(
                f"wheel_{n}_joint", gimbal.body_frame(), wheel.body_frame(), [0.0, 1.0, 0.0]
            )
        )
        for joint in (gimbal_joint, wheel_joint):
            plant.AddJointActuator(joint.name(), joint)
        gimbals.append(gimbal)
        wheels.append(wheel)
        gimbal_joints.append(gimbal_joint)
        wheel_joints.append(wheel_joint)
    balance = _add_balance_masses(plant, p, upper) if p.has_balance_masses else ()
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, p.g])
    if plant.geometry_source_is_registered():
        _add_visuals(plant, p, lower, upper, gimbals, wheels)
    return (lower, upper, tuple(gimbals), tuple(wheels), tuple(gimbal_joints),
            tuple(wheel_joints), balance)  # fmt: skip


def _add_balance_masses(plant: MultibodyPlant, p: PlatformParameters, upper) -> tuple:
    """The three balance slides: a small solid sphere each, prismatic along its S axis,
    actuated."""
    joints = []
    inertia = RotationalInertia(*(3 * [p.balance_mass_inertia()]))
    for axis, (name, home) in enumerate(zip(BALANCE_AXES, p.balance_mass_positions, strict=True)):
        body = plant.AddRigidBody(
            f"balance_mass_{name}",
            SpatialInertia.MakeFromCentralInertia(p.balance_mass, np.zeros(3), inertia),
        )
        mount = plant.AddFrame(
            FixedOffsetFrame(f"balance_{name}_home", upper.body_frame(), RigidTransform(home))
        )
        joint = plant.AddJoint(
            PrismaticJoint(f"balance_{name}_joint", mount, body.body_frame(), np.eye(3)[axis])
        )
        plant.AddJointActuator(joint.name(), joint)
        if plant.geometry_source_is_registered():
            plant.RegisterVisualGeometry(
                body, RigidTransform(), Sphere(BALANCE_MASS_RADIUS), f"balance_mass_{name}",
                np.array([0.8, 0.2, 0.2, 1.0]),
            )  # fmt: skip
        joints.append(joint)
    return tuple(joints)


def _add_visuals(plant, p: PlatformParameters, lower, upper, gimbals, wheels) -> None:
    """Illustration geometry: the column and base, the bus, gimbals, wheels, thruster nozzles."""
    grey, blue = np.array([0.6, 0.6, 0.6, 1.0]), np.array([0.3, 0.4, 0.8, 1.0])
    gold, dark = np.array([0.8, 0.7, 0.2, 1.0]), np.array([0.2, 0.2, 0.2, 1.0])
    plant.RegisterVisualGeometry(
        lower, RigidTransform([0, 0, 0.6]), Cylinder(0.06, 1.1), "column", grey
    )
    plant.RegisterVisualGeometry(
        lower, RigidTransform([0, 0, 1.15]), Cylinder(0.45, 0.1), "base", grey
    )
    plant.RegisterVisualGeometry(upper, RigidTransform(), Sphere(0.1), "air_bearing", dark)
    plant.RegisterVisualGeometry(
        upper, RigidTransform([0, 0, -0.2]), Box(0.9, 0.9, 0.12), "bus", blue
    )
    for k, (r, d) in enumerate(zip(p.thruster_positions, p.thruster_directions, strict=True)):
        # A nozzle exhausts opposite to the force it produces.
        R = RotationMatrix.MakeFromOneVector(-d, 2)
        plant.RegisterVisualGeometry(
            upper, RigidTransform(R, r - 0.02 * d), Cylinder(0.012, 0.04), f"nozzle_{k + 1}", dark
        )
    for i, (gimbal, wheel) in enumerate(zip(gimbals, wheels, strict=True)):
        plant.RegisterVisualGeometry(
            gimbal, RigidTransform(), Box(0.04, 0.2, 0.2), f"gimbal_{i + 1}_frame", gold
        )
        R_WC = RotationMatrix.MakeXRotation(np.pi / 2)  # the cylinder's axis along J_Gi
        plant.RegisterVisualGeometry(
            wheel,
            RigidTransform(R_WC, [0, 0, 0]),
            Cylinder(0.075, 0.03),
            f"wheel_{i + 1}_disk",
            dark,
        )


def make_platform_plant(
    parameters: PlatformParameters | None = None,
    configuration: str = "5dof",
    time_step: float = 1e-3,
    builder: DiagramBuilder | None = None,
    r_CR_OI_I=CR_AT_REST,
) -> PlatformModel:
    """A finalized platform plant: with ``builder``, added to it with a SceneGraph (for
    visualisation); otherwise a standalone plant (for unit tests). ``time_step`` 0 gives the
    continuous plant; ``r_CR_OI_I`` places CR (see :func:`add_platform_bodies`)."""
    p = parameters or PlatformParameters()
    if not time_step >= 0.0:
        raise ValueError(f"time_step must be non-negative, got {time_step}")
    if builder is not None:
        plant, _ = AddMultibodyPlantSceneGraph(builder, time_step)
    else:
        plant = MultibodyPlant(time_step)
    handles = add_platform_bodies(plant, p, configuration, r_CR_OI_I)
    plant.Finalize()
    return PlatformModel(plant, configuration, p, *handles)
