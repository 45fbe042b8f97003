"""The ASTROS platform as a hardware station (seed §6.1-§6.2): the plant with its actuators,
its sensors (every one on or around it, or those giving the measurements asked for) and the
vision target; inputs are what the on-board computer sends, outputs the raw measurements it
reads and the truth.

The sensor noise streams are fixed per sensor (rate gyros 10, encoders 11, Hall 12, VICON 13,
vision 14, IMU 15), each seeded from the station's ``seed``. (No
``from __future__ import annotations`` here: ``yaml_load_typed`` reads the real types.)
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import BasicVector, Context, Diagram, DiagramBuilder

from dqdrake.algebra import dq_conj, dq_mul
from dqdrake.config import positive
from dqdrake.dynamics import desired_velocity_in_body
from dqdrake.platform.actuators import ServoGains, ValveFault
from dqdrake.platform.floor import FloorConfig
from dqdrake.platform.initial_state import PlatformInitialState
from dqdrake.platform.parameters import PlatformParameters
from dqdrake.platform.plant import PlatformPlant
from dqdrake.platform.reference import PlatformReference, SteppedAttitude
from dqdrake.platform.sensors import (
    IMU_OUTPUTS,
    CrossbowImu,
    ImuConfig,
    RateGyroConfig,
    ViconConfig,
    VisionConfig,
    gimbal_encoders,
    hall_sensors,
    rate_gyros,
    vicon,
    vision,
)
from dqdrake.sensors.sampling import sample_count
from dqdrake.systems import ConstantSource
from dqdrake.systems.lean_leaf_system import LeanLeafSystem
from dqdrake.units import DEG, RPM

COMMANDS = ("valve_command", "gimbal_rate_command", "wheel_acceleration_command")
TRUTH = ("q_SI", "omega_SI_S", "r_CR_OI_I", "v_CR_I_I", "psi_L", "gamma", "gamma_dot", "Omega",
         "pose", "dual_velocity", "thrust", "thruster_force_torque_S",
         "gimbal_rate_command_applied", "state", "query_object")  # fmt: skip
# Each sensor of the station and the measurement ports it gives.
SENSOR_PORTS = {
    "imu": tuple(f"imu_{port}" for port in IMU_OUTPUTS),
    "rate_gyros": ("gyro_measurement",),
    "vicon": ("vicon_pose_measurement", "vicon_attitude_position_measurement"),
    "vision": ("vision_pose_measurement", "vision_attitude_position_measurement"),
    "gamma_sensor": ("gamma_measurement",),
    "Omega_sensor": ("Omega_measurement",),
}  # fmt: skip
MEASUREMENTS = tuple(port for ports in SENSOR_PORTS.values() for port in ports)


def sensors_for(measurements) -> set[str]:
    """The sensors giving ``measurements`` (port names; None: every sensor)."""
    if measurements is None:
        return set(SENSOR_PORTS)
    unknown = sorted(set(measurements) - set(MEASUREMENTS))
    if unknown:
        raise ValueError(f"unknown measurement ports {unknown}; the station has {MEASUREMENTS}")
    return {name for name, ports in SENSOR_PORTS.items() if set(ports) & set(measurements)}


@dc.dataclass
class PlatformSensorsConfig:
    """Every sensor of the platform (§6.2): the IMU, the rate gyros, VICON, the camera and its
    target, and the noise sigma of the gimbal encoders [deg] and the Hall sensors [rpm]."""

    imu: ImuConfig = dc.field(default_factory=ImuConfig)
    rate_gyros: RateGyroConfig = dc.field(default_factory=RateGyroConfig)
    vicon: ViconConfig = dc.field(default_factory=ViconConfig)
    vision: VisionConfig = dc.field(default_factory=VisionConfig)
    encoder_sigma_deg: float = 0.3
    hall_sigma_rpm: float = 5.0

    def check(self, path: str = "sensors") -> None:
        """Raise ConfigError naming ``<path>.<field>``; arrays become numpy."""
        self.imu.check(f"{path}.imu")
        self.rate_gyros.check(f"{path}.rate_gyros")
        self.vicon.check(f"{path}.vicon")
        self.vision.check(f"{path}.vision")
        positive(self.encoder_sigma_deg, f"{path}.encoder_sigma_deg", allow_zero=True)
        positive(self.hall_sigma_rpm, f"{path}.hall_sigma_rpm", allow_zero=True)


def target_profile(config: VisionConfig) -> SteppedAttitude:
    """The vision target T's motion relative to I (§6.7.2: turned by hand three times)."""
    return SteppedAttitude(
        np.asarray(config.target_euler_deg, float) * DEG,
        tuple(config.rotation_times),
        tuple(DEG * np.asarray(config.rotations_deg, float).reshape(-1, 3)),
        config.rotation_duration,
        config.r_OT_OI_I,
    )


class RelativePose(LeanLeafSystem):
    """The platform's pose and dual velocity relative to a moving frame T.

    .. pydrake_system::

        name: RelativePose
        input_ports:
        - pose
        - dual_velocity
        - target_pose
        - target_dual_velocity
        output_ports:
        - pose
        - dual_velocity

    q_ST = q_TI* q_SI (8) and w^S_S/T = w^S_S/I - q_ST* w^T_T/I q_ST (6, Eq. 55).
    """

    def __init__(self) -> None:
        super().__init__()
        self._q = self.DeclareVectorInputPort("pose", 8)
        self._w = self.DeclareVectorInputPort("dual_velocity", 6)
        self._q_T = self.DeclareVectorInputPort("target_pose", 8)
        self._w_T = self.DeclareVectorInputPort("target_dual_velocity", 6)
        poses = {self._q.ticket(), self._q_T.ticket()}
        self.DeclareVectorOutputPort("pose", 8, self._calc_pose, prerequisites_of_calc=poses)
        self.DeclareVectorOutputPort(
            "dual_velocity",
            6,
            self._calc_velocity,
            prerequisites_of_calc=poses | {self._w.ticket(), self._w_T.ticket()},
        )

    def _q_ST(self, context: Context) -> np.ndarray:
        return dq_mul(dq_conj(self._q_T.Eval(context)), self._q.Eval(context))

    def _calc_pose(self, context: Context, out: BasicVector) -> None:
        out.SetFromVector(self._q_ST(context))

    def _calc_velocity(self, context: Context, out: BasicVector) -> None:
        w_T = desired_velocity_in_body(self._q_ST(context), self._w_T.Eval(context))
        out.SetFromVector(self._w.Eval(context) - w_T)


class PlatformStation(Diagram):
    """The platform (:class:`PlatformPlant`), its sensors and the vision target.

    .. pydrake_system::

        name: PlatformStation
        input_ports:
        - valve_command
        - gimbal_rate_command (optional)
        - wheel_acceleration_command (optional)
        output_ports:
        - imu_angular_velocity_measurement
        - imu_attitude_measurement
        - imu_specific_force_measurement
        - gyro_measurement
        - vicon_pose_measurement
        - vicon_attitude_position_measurement
        - vision_pose_measurement
        - vision_attitude_position_measurement
        - gamma_measurement
        - Omega_measurement
        - q_SI
        - omega_SI_S
        - r_CR_OI_I
        - v_CR_I_I
        - psi_L
        - gamma
        - gamma_dot
        - Omega
        - pose
        - dual_velocity
        - thrust
        - thruster_force_torque_S
        - gimbal_rate_command_applied
        - state
        - query_object
        - target_pose (with the vision sensor)
        - target_dual_velocity (with the vision sensor)
        - relative_pose (with the vision sensor)
        - relative_dual_velocity (with the vision sensor)

    Inputs, what the on-board computer sends: the valve commands (12; the open fraction of
    each plant step; to be connected or fixed), the gimbal-rate commands [rad/s] and the wheel
    acceleration commands [rad/s^2] (4 each; unconnected, zero); an experiment without
    thrusters or without VSCMGs can feed zeros (:func:`connect_unused_commands`). ``time_step`` and
    ``integration``: the plant step and how the plant moves over it (:class:`PlatformPlant`).

    Outputs ending in ``_measurement`` are the sensors' raw ``[k, z]`` ports: the IMU's
    filtered angular velocity (3) and attitude (4) and its specific force (3) (the AHRS
    filters are the unit's own), the rate gyros' omega_m (3, unfiltered), VICON's and the
    camera's pose (8) and attitude + position (7), the gimbal encoders' gamma (4) and the Hall
    sensors' Omega (4). The camera measures the pose relative to the target T. The others are
    truth: the plant's outputs (see :class:`PlatformPlant`) and, with the vision sensor, the
    target's pose q_TI and dual velocity and the platform's relative to it (q_ST, w^S_S/T).

    The station starts at ``initial_state`` at ``start_time`` [s] from its default context:
    the plant and the servo hold it (:class:`PlatformPlant`), and the IMU's filters start in
    the steady state of the sample taken then. ``operational``: the VSCMG units that take
    commands (the others are held by their servo, and their encoders and Hall sensors read
    exactly). With ``parameters.balance_mass`` > 0 the station also has the balance slides'
    command ``balance_mass_command`` (3, displacements from home [m]; connect it, or hold it
    with :func:`connect_unused_commands`) and their truth ``balance_mass_position`` (3).
    ``measurements``: the measurement ports to give (None: every sensor's); a sensor none of
    whose ports is asked for is not built, so it costs nothing (its noise stream is its own:
    the others' noise does not change); nor is an IMU filter whose output is not asked for.
    """

    def __init__(
        self,
        configuration: str = "5dof",
        initial_state: PlatformInitialState | None = None,
        sensors: PlatformSensorsConfig | None = None,
        parameters: PlatformParameters | None = None,
        time_step: float = 1e-3,
        floor: FloorConfig | None = None,
        thruster_health=None,
        operational=(True, True, True, True),
        seed: int = 1,
        start_time: float = 0.0,
        servo: ServoGains | None = None,
        valve_faults: list[ValveFault] = (),
        integration: str = "discrete",
        measurements=None,
    ) -> None:
        super().__init__()
        built = sensors_for(measurements)
        sensors = sensors or PlatformSensorsConfig()
        parameters = parameters or PlatformParameters()
        builder = DiagramBuilder()
        plant = builder.AddNamedSystem(
            "platform",
            PlatformPlant(
                parameters,
                configuration,
                time_step,
                initial_state=initial_state,
                servo=servo,
                operational=operational,
                valve_faults=valve_faults,
                floor=floor,
                thruster_health=thruster_health,
                integration=integration,
            ),
        )
        self.plant = plant
        for name in COMMANDS:
            builder.ExportInput(plant.GetInputPort(name), name)
        for name in TRUTH:
            builder.ExportOutput(plant.GetOutputPort(name), name)
        # Where the slides start, and stay unless commanded (:func:`connect_unused_commands`).
        self.balance_mass_position_0 = np.asarray(
            (initial_state or PlatformInitialState()).balance_mass_position_m, float
        )
        if plant.HasInputPort("balance_mass_command"):
            builder.ExportInput(plant.GetInputPort("balance_mass_command"), "balance_mass_command")
            builder.ExportOutput(
                plant.GetOutputPort("balance_mass_position"), "balance_mass_position"
            )

        imu = None
        if "imu" in built:
            outputs = [
                port
                for port in IMU_OUTPUTS
                if measurements is None or f"imu_{port}" in measurements
            ]
            imu = builder.AddNamedSystem(
                "imu", CrossbowImu(sensors.imu, parameters.g, seed=seed, outputs=outputs)
            )
            for port, source in (("q_SI", "q_SI"), ("omega_SI_S", "omega_SI_S"),
                                 ("acceleration_A_S", "imu_acceleration")):  # fmt: skip
                builder.Connect(plant.GetOutputPort(source), imu.GetInputPort(port))
            for port in outputs:
                builder.ExportOutput(imu.GetOutputPort(port), f"imu_{port}")

        if "rate_gyros" in built:
            gyros = builder.AddNamedSystem("rate_gyros", rate_gyros(seed, sensors.rate_gyros))
            builder.Connect(plant.GetOutputPort("omega_SI_S"), gyros.get_input_port())
            builder.ExportOutput(gyros.get_output_port(), "gyro_measurement")

        truths = {"vicon": plant.GetOutputPort("pose")}
        if "vision" in built:  # the target and the truth relative to it
            target = builder.AddNamedSystem(
                "target", PlatformReference(target_profile(sensors.vision))
            )
            relative = builder.AddNamedSystem("relative_pose", RelativePose())
            for port in ("pose", "dual_velocity"):
                builder.Connect(plant.GetOutputPort(port), relative.GetInputPort(port))
                builder.Connect(target.GetOutputPort(port), relative.GetInputPort(f"target_{port}"))
                builder.ExportOutput(target.GetOutputPort(port), f"target_{port}")
                builder.ExportOutput(relative.GetOutputPort(port), f"relative_{port}")
            truths["vision"] = relative.GetOutputPort("pose")
        for name, make in (("vicon", vicon), ("vision", vision)):
            if name not in built:
                continue
            camera = builder.AddNamedSystem(name, make(seed, getattr(sensors, name)))
            builder.Connect(truths[name], camera.get_input_port())
            for port in ("pose", "attitude_position"):
                builder.ExportOutput(camera.GetOutputPort(f"{port}_measurement"),
                                     f"{name}_{port}_measurement")  # fmt: skip

        on = np.asarray(operational, dtype=float)
        encoders = ("gamma", gimbal_encoders, DEG * sensors.encoder_sigma_deg)
        hall = ("Omega", hall_sensors, RPM * sensors.hall_sigma_rpm)
        for port, make, sigma in (encoders, hall):
            if f"{port}_sensor" not in built:
                continue
            sensor = builder.AddNamedSystem(f"{port}_sensor", make(seed=seed, sigma=sigma * on))
            builder.Connect(plant.GetOutputPort(port), sensor.get_input_port())
            builder.ExportOutput(sensor.get_output_port(), f"{port}_measurement")
        builder.BuildInto(self)

        # The IMU's filters start in the steady state of the sample taken at the start: that
        # sample, from the station initialised at start_time, made their default state.
        if imu is None:
            return
        context = self.CreateDefaultContext()
        context.SetTime(start_time)
        if self.HasInputPort("balance_mass_command"):  # a continuous plant's IMU reads them
            self.GetInputPort("balance_mass_command").FixValue(
                context, self.balance_mass_position_0
            )
        self.ExecuteInitializationEvents(context)
        k_0 = sample_count(start_time, sensors.imu.rate_hz)
        imu.start_filters_at(imu.raw_sample(imu.GetMyContextFromRoot(context), k_0))


def connect_unused_commands(builder: DiagramBuilder, station, driven) -> None:
    """Zeros (a :class:`ConstantSource`) into the valve commands when they are not in
    ``driven``: the valves of an experiment without thrusters stay closed (the valve chain is
    library systems, which cannot read an unconnected port). The VSCMG commands need nothing:
    unconnected they read zero, so the servo of an experiment without VSCMGs holds the gimbals
    and wheels. Balance slides not driven are held where they start (``balance_mass_hold``)."""
    if "valve_command" not in driven:
        zeros = builder.AddNamedSystem("no_valve_command", ConstantSource(np.zeros(12)))
        builder.Connect(zeros.get_output_port(), station.GetInputPort("valve_command"))
    if station.HasInputPort("balance_mass_command") and "balance_mass_command" not in driven:
        hold = builder.AddNamedSystem(
            "balance_mass_hold", ConstantSource(station.balance_mass_position_0)
        )
        builder.Connect(hold.get_output_port(), station.GetInputPort("balance_mass_command"))
