"""The chaser station: the truth side of a closed loop (the chaser's MultibodyPlant, the
orbital environment and the pose sensor), whose input is what the on-board computer sends.

:class:`RelativeInitialState` is the station's initial-state configuration (a scenario's
``initial_state:`` section); this module is loaded by ``yaml_load_typed``, so its annotations
are real types.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, System
from pydrake.systems.primitives import Adder

from dqdrake.algebra import dq_from_pose, dq_mul, dq_translation_in_parent
from dqdrake.config import UNIT_TOLERANCE, ConfigError, unit_quaternion, vector
from dqdrake.control.pose_error import PoseError
from dqdrake.dynamics import desired_velocity_in_body, error_dual_quaternion
from dqdrake.dynamics.environment import R_EARTH
from dqdrake.orbit.chaser_plant import ChaserPlant, RigidBody
from dqdrake.orbit.environment_system import OrbitalEnvironment, OrbitalEnvironmentConfig
from dqdrake.sensors.pose_sensor import PoseSensor, PoseSensorConfig

POSE_SENSOR_STREAM = 0  # every branch of a scenario sees the same measurement noise


def _zeros3() -> np.ndarray:
    return np.zeros(3)


@dc.dataclass
class RelativeInitialState:
    """Initial pose and dual velocity of the body B relative to the desired frame D (§3.3.1):
    q_BD, r^B_B/D [m], omega^B_B/D [rad/s], v^B_B/D [m/s]."""

    q_BD: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_BD_B: np.ndarray = dc.field(default_factory=_zeros3)
    omega_BD_B: np.ndarray = dc.field(default_factory=_zeros3)
    v_BD_B: np.ndarray = dc.field(default_factory=_zeros3)

    def check(self, path: str = "initial_state") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid; makes the
        arrays numpy and q_BD unit."""
        self.q_BD = unit_quaternion(self.q_BD, f"{path}.q_BD")
        for field in ("r_BD_B", "omega_BD_B", "v_BD_B"):
            setattr(self, field, vector(getattr(self, field), 3, f"{path}.{field}"))


def reference_at_start(reference: System) -> tuple[np.ndarray, np.ndarray]:
    """(q_DI, w^D_D/I) of a reference system's ``pose`` and ``dual_velocity`` outputs in its
    default context (the start of a run)."""
    context = reference.CreateDefaultContext()
    return (
        reference.GetOutputPort("pose").Eval(context).copy(),
        reference.GetOutputPort("dual_velocity").Eval(context).copy(),
    )


def initial_body_state(
    initial_state: RelativeInitialState, q_DI: np.ndarray, w_DI_D: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(q_BI(0), w^B_B/I(0)) from the state relative to D and D's pose and dual velocity:
    q_BI = q_DI q_BD (Eq. 54) and w^B_B/I = w^B_B/D + q_BD* w^D_D/I q_BD (Eq. 55)."""
    s = initial_state
    q_BD = dq_from_pose(s.q_BD, r_B=s.r_BD_B)
    w_BD_B = np.concatenate((s.omega_BD_B, s.v_BD_B))
    return dq_mul(q_DI, q_BD), w_BD_B + desired_velocity_in_body(q_BD, w_DI_D)


def _check_unit_pose(q: np.ndarray, what: str) -> None:
    real = float(np.linalg.norm(q[:4]))
    orthogonal = float(q[:4] @ q[4:]) / max(1.0, float(np.linalg.norm(q[4:])))
    if not (np.all(np.isfinite(q)) and abs(real - 1.0) <= UNIT_TOLERANCE):
        raise ConfigError(f"{what} must be a unit dual quaternion, got |q_r| = {real:.6g}")
    if abs(orthogonal) > UNIT_TOLERANCE:
        raise ConfigError(f"{what} must be a unit dual quaternion, got q_r . q_d = {orthogonal}")


class ChaserStation(Diagram):
    """The chaser (a free rigid body in I), its environment and its pose sensor.

    .. pydrake_system::

        name: ChaserStation
        input_ports:
        - dual_force
        - reference_pose
        output_ports:
        - pose_measurement
        - attitude_position_measurement
        - pose
        - dual_velocity
        - environment_dual_force

    ``dual_force`` is the control dual force f_c = [f, tau] (6, body axes) the on-board
    computer commands; the plant is driven by f_c plus the environment's dual force (Eq. 72:
    gravity, J2, gravity gradient and the constant disturbance, each as configured) when there
    is an environment. ``pose`` q_BI (8) and ``dual_velocity`` w^B_B/I (6) are the truth;
    ``environment_dual_force`` (with an environment) is the environment's dual force on the
    chaser, which the Chapter 3 laws assume known.

    With a pose sensor, the relative-navigation sensor measures q_BD = q_DI* q_BI (§4.7) of the
    frame D given at ``reference_pose`` (q_DI, 8; this input exists only then and must be
    connected) and delivers ``pose_measurement`` [k, q_BD (8)] and
    ``attitude_position_measurement`` [k, q (4), r (3)] (the sensor's measurement-port
    convention); its noise is seeded by ``seed``. Without a pose sensor those three ports do
    not exist.

    The station starts in its own initial state: ``initial_state`` relative to the frame D of
    ``reference`` (its ``pose`` and ``dual_velocity`` outputs in its default context, i.e. at
    the start), turned into q_BI(0) and w^B_B/I(0) (Eqs. 54-55) and held by the plant's
    initialization event. A configuration that contradicts this state is refused: a reference
    pose that is not a unit dual quaternion, or an environment with gravity acting on a chaser
    that starts inside the Earth (the environment needs an orbital reference). The
    configurations are taken as checked (each one's ``check``, which loading a scenario runs).
    """

    def __init__(
        self,
        body: RigidBody,
        initial_state: RelativeInitialState,
        reference: System,
        environment: OrbitalEnvironmentConfig | None = None,
        pose_sensor: PoseSensorConfig | None = None,
        seed: int = 0,
        name: str = "station",
    ) -> None:
        super().__init__()
        q_DI_0, w_DI_D_0 = reference_at_start(reference)
        _check_unit_pose(q_DI_0, "the reference's pose at the start")
        q_BI_0, w_BI_B_0 = initial_body_state(initial_state, q_DI_0, w_DI_D_0)
        if environment is not None:
            r = float(np.linalg.norm(dq_translation_in_parent(q_BI_0)))
            gravitational = environment.gravity or environment.j2 or environment.gravity_gradient
            if gravitational and r <= R_EARTH:
                raise ConfigError(
                    f"environment: the chaser starts {r:.6g} m from the Earth's centre, inside "
                    f"the Earth (R_E = {R_EARTH:.0f} m); the environment's gravity needs an "
                    "orbital reference"
                )

        builder = DiagramBuilder()
        chaser = builder.AddNamedSystem(
            "chaser", ChaserPlant.from_config(body, "chaser", q_BI_0, w_BI_B_0)
        )
        builder.ExportOutput(chaser.GetOutputPort("pose"), "pose")
        builder.ExportOutput(chaser.GetOutputPort("dual_velocity"), "dual_velocity")
        if environment is None:
            builder.ExportInput(chaser.GetInputPort("dual_force"), "dual_force")
        else:
            env = builder.AddNamedSystem(
                "environment", OrbitalEnvironment.from_config(environment, body.mass, body.inertia)
            )
            total = builder.AddNamedSystem("total_force", Adder(2, 6))
            builder.Connect(chaser.GetOutputPort("pose"), env.get_input_port())
            builder.ExportInput(total.get_input_port(0), "dual_force")
            builder.Connect(env.get_output_port(), total.get_input_port(1))
            builder.Connect(total.get_output_port(), chaser.GetInputPort("dual_force"))
            builder.ExportOutput(env.get_output_port(), "environment_dual_force")
        if pose_sensor is not None:
            error = builder.AddNamedSystem("pose_error", PoseError())
            sensor = builder.AddNamedSystem(
                "pose_sensor", PoseSensor.from_config(pose_sensor, seed, POSE_SENSOR_STREAM)
            )
            builder.Connect(chaser.GetOutputPort("pose"), error.GetInputPort("pose"))
            builder.ExportInput(error.GetInputPort("reference_pose"), "reference_pose")
            builder.Connect(error.get_output_port(), sensor.get_input_port())
            for port in ("pose_measurement", "attitude_position_measurement"):
                builder.ExportOutput(sensor.GetOutputPort(port), port)
        builder.BuildInto(self)
        self.set_name(name)
        self.plant = chaser.plant
        # q_BD(0) from the station's own pose output at the start and the reference's pose.
        pose_0 = chaser.GetOutputPort("pose").Eval(chaser.CreateDefaultContext())
        self._q_BD_0 = error_dual_quaternion(pose_0, q_DI_0)

    def initial_relative_pose(self) -> np.ndarray:
        """q_BD(0) = q_DI(0)* q_BI(0) (Eq. 54) as the station's ``pose`` output and the
        reference give it at the start (what an on-board filter told the initial relative pose
        starts from)."""
        return self._q_BD_0.copy()
