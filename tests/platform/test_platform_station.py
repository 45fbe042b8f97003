"""The platform station: it starts at its initial state from a default context (plant, servo,
IMU filters), derives where CR is from that state and refuses a configuration that cannot
hold it; the kinematics outputs declare what they read."""

import numpy as np
import pytest
from pydrake.math import RotationMatrix
from pydrake.systems.analysis import Simulator

from dqdrake.algebra import euler321_to_quat
from dqdrake.config import ConfigError
from dqdrake.platform import (
    PlatformInitialState,
    PlatformKinematics,
    PlatformStation,
    make_platform_plant,
)
from dqdrake.platform.plant import KINEMATICS
from dqdrake.platform.sensors import CrossbowImu, steady_state
from dqdrake.platform.station import SENSOR_PORTS
from dqdrake.sensors.sampling import sample_count
from dqdrake.units import DEG, RPM
from tests.kernel_paths import kernels

# §6.7.4 at 17.50 s, with the §6.7.1 gimbal angles and wheel speeds.
START = PlatformInitialState(
    euler_deg=np.array([-90.4911, 1.4355, -0.3164]),
    omega_deg_s=np.array([0.3462, 0.1096, 0.1624]),
    r_CR_OI_I=np.array([3.0043, 2.1512, -1.0060]),
    gamma_deg=np.array([183.25, 359.37, 124.90, 0.0]),
    Omega_rpm=np.array([1797.0, 1775.0, 1791.0, 0.0]),
)
T0 = 17.5


def initialised(station):
    """A simulator at T0 with no command: valves closed, the VSCMG servo holding."""
    simulator = Simulator(station)
    context = simulator.get_mutable_context()
    for name in ("valve_command", "gimbal_rate_command", "wheel_acceleration_command"):
        port = station.GetInputPort(name)
        port.FixValue(context, np.zeros(port.size()))
    context.SetTime(T0)
    simulator.Initialize()
    return simulator


@pytest.mark.parametrize("configuration", ["5dof", "3dof"])
def test_the_station_starts_at_its_initial_state_from_a_default_context(configuration):
    station = PlatformStation(configuration, START, start_time=T0)
    simulator = initialised(station)

    def out(name, context=None):
        return station.GetOutputPort(name).Eval(context or simulator.get_context())

    # CR where the state puts it (not at a default height): the floor plane through its z,
    # the 3-DOF lower stage welded there.
    np.testing.assert_array_equal(out("r_CR_OI_I"), START.r_CR_OI_I)
    q = euler321_to_quat(*(START.euler_deg * DEG))
    np.testing.assert_allclose(out("q_SI") * np.sign(out("q_SI")[0]), q, atol=1e-12)
    np.testing.assert_allclose(out("omega_SI_S"), START.omega_deg_s * DEG, atol=1e-12)
    np.testing.assert_array_equal(out("gamma"), START.gamma_deg * DEG)
    np.testing.assert_array_equal(out("Omega"), START.Omega_rpm * RPM)
    # The servo's references are the initial gimbal angles and wheel speeds: with no command
    # the units hold them, to the gyroscopic torques' small deflection (a zero reference would
    # drive the gimbals to 0 within 0.1 s).
    simulator.AdvanceTo(T0 + 0.2)
    np.testing.assert_allclose(out("gamma"), START.gamma_deg * DEG, atol=1e-3)
    np.testing.assert_allclose(out("Omega"), START.Omega_rpm * RPM, atol=0.05)
    # A run from a fresh default context starts there again (nothing was left behind).
    np.testing.assert_array_equal(
        out("state", initialised(station).get_context()),
        out("state", initialised(station).get_context()),
    )


def test_imu_filters_default_to_the_steady_state_of_the_first_sample():
    station = PlatformStation("5dof", START, start_time=T0)
    imu = station.GetSubsystemByName("imu")
    rate, attitude = (imu.GetSubsystemByName(n) for n in ("rate_filter", "attitude_filter"))
    simulator = initialised(station)
    context = simulator.get_context()
    imu_context = imu.GetMyContextFromRoot(context)
    k_0 = sample_count(T0, 100.0)  # sample 1751, taken at the start
    z = imu.raw_sample(imu_context, k_0)
    # The filters' default state (before any event) is the steady state of that sample ...
    default = station.CreateDefaultContext()
    for system, part in ((rate, z[:3]), (attitude, z[3:7])):
        x = system.GetMyContextFromRoot(default).get_discrete_state_vector().CopyToVector()
        np.testing.assert_array_equal(x, steady_state(system, part))
    # ... so at the start the filtered outputs equal the sample (unit DC gain), where filters
    # starting from zero would give a few per cent of it.
    w = station.GetOutputPort("imu_angular_velocity_measurement").Eval(context)
    q = station.GetOutputPort("imu_attitude_measurement").Eval(context)
    assert w[0] == q[0] == k_0
    np.testing.assert_allclose(w[1:], z[:3], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(q[1:], z[3:7], rtol=1e-12, atol=1e-15)


def test_the_imu_builds_only_the_outputs_asked_for():
    # The specific force alone: no filters run, and the same samples come out.
    full = PlatformStation("5dof", START, start_time=T0)
    lean = PlatformStation(
        "5dof", START, start_time=T0, measurements=("imu_specific_force_measurement",)
    )
    names = {s.get_name() for s in lean.GetSubsystemByName("imu").GetSystems()}
    assert names == {"samples", "split", "specific_force_measurement_mux"}
    assert not any(
        lean.HasOutputPort(f"imu_{p}_measurement") for p in ("angular_velocity", "attitude")
    )
    port = "imu_specific_force_measurement"
    out = [s.GetOutputPort(port).Eval(initialised(s).get_context()) for s in (full, lean)]
    np.testing.assert_array_equal(out[0], out[1])
    with pytest.raises(ValueError, match="unknown IMU outputs"):
        CrossbowImu(outputs=("magnetometer_measurement",))


@pytest.mark.parametrize(
    "configuration, field, value, message",
    [
        ("3dof", "v_CR_I_I", [0.01, 0.0, 0.0], "the 3-DOF platform's CR is fixed"),
        ("5dof", "v_CR_I_I", [0.0, 0.0, 0.01], "CR moves in the floor plane"),
        ("2+1dof", "euler_deg", [10.0, 0.0, 2.0], "upper stage is level"),
        ("2+1dof", "omega_deg_s", [0.1, 0.0, 1.0], "turns about K_S only"),
    ],
)
def test_a_state_the_configuration_cannot_hold_is_refused(configuration, field, value, message):
    start = PlatformInitialState(**{field: np.array(value)})
    with pytest.raises(ConfigError, match=rf"initial_state\.{field} must be zero .*{message}"):
        start.check(configuration)


def test_the_two_plus_one_station_takes_the_initial_yaw_and_yaw_rate():
    start = PlatformInitialState(
        euler_deg=np.array([30.0, 0, 0]), omega_deg_s=np.array([0, 0, 2.0])
    )
    station = PlatformStation("2+1dof", start)
    context = initialised(station).get_context()
    q = station.GetOutputPort("q_SI").Eval(context)
    np.testing.assert_allclose(q, euler321_to_quat(30 * DEG, 0.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(
        station.GetOutputPort("omega_SI_S").Eval(context), [0, 0, 2 * DEG], atol=1e-12
    )


@pytest.mark.parametrize("output", ["omega_SI_S", "dual_velocity"])
def test_kinematics_outputs_that_rotate_velocities_into_S_depend_on_the_attitude(output):
    # omega^S = R_IS^T omega^I: with the rates unchanged and only the upper stage's yaw
    # turned, the output must change (a stale cache would return the old value).
    model = make_platform_plant(configuration="5dof", time_step=0.0)
    plant = model.plant
    kinematics = PlatformKinematics(model)
    context = kinematics.CreateDefaultContext()
    bearing = plant.GetJointByName("air_bearing")
    nq = plant.num_positions()

    def with_yaw(yaw: float) -> np.ndarray:
        x = np.zeros(nq + plant.num_velocities())
        x[bearing.position_start() + 2] = yaw
        x[nq + bearing.velocity_start() : nq + bearing.velocity_start() + 3] = [0.1, -0.2, 0.3]
        kinematics.get_input_port().FixValue(context, x)
        start = list(KINEMATICS).index(output)
        start = sum(list(KINEMATICS.values())[:start])
        return kinematics.GetOutputPort("kinematics").Eval(context)[start:].copy()

    level, turned = with_yaw(0.0), with_yaw(np.pi / 2)
    np.testing.assert_allclose(level[:3], [0.1, -0.2, 0.3])
    np.testing.assert_allclose(turned[:3], [-0.2, -0.1, 0.3], atol=1e-15)  # R_z(90)^T omega


def random_plant_states(model, rng, n):
    """n random [q; v] of the plant, every angle over a full turn."""
    plant = model.plant
    nq = plant.num_positions()
    for _ in range(n):
        x = rng.normal(size=nq + plant.num_velocities())
        x[:nq] += rng.uniform(-np.pi, np.pi, nq)
        yield x


@pytest.mark.parametrize("configuration", ["5dof", "3dof", "2+1dof"])
def test_the_kinematics_are_the_plants_body_poses_and_velocities_bit_for_bit(configuration):
    # platform_motion against MultibodyPlant's own composition at random states; the output
    # against the seed's variables of the plant's R_I<-S, r^I, omega^I and v^I.
    from dqdrake.algebra import dq_from_pose, rotation_to_quat
    from dqdrake.platform.plant import platform_motion

    model = make_platform_plant(
        configuration=configuration, time_step=0.0, r_CR_OI_I=np.array([1.3, 2.1, -1.2])
    )
    plant = model.plant
    plant_context = plant.CreateDefaultContext()
    kinematics = PlatformKinematics(model)
    context = kinematics.CreateDefaultContext()
    for x in random_plant_states(model, np.random.default_rng(3), 200):
        plant.SetPositionsAndVelocities(plant_context, x)
        X_IS = plant.EvalBodyPoseInWorld(plant_context, model.upper_stage)
        r_I = plant.EvalBodyPoseInWorld(plant_context, model.lower_stage).translation()
        omega_I = plant.EvalBodySpatialVelocityInWorld(plant_context, model.upper_stage)
        v_I = plant.EvalBodySpatialVelocityInWorld(plant_context, model.lower_stage)
        R_z, R_rpy, omega, r, v = platform_motion(x.tolist(), *kinematics._joints.tolist(),
                                                  *kinematics._r_0.tolist())  # fmt: skip
        R_IS = X_IS.rotation().matrix()
        np.testing.assert_array_equal(
            (
                RotationMatrix(np.reshape(R_z, (3, 3))) @ RotationMatrix(np.reshape(R_rpy, (3, 3)))
            ).matrix(),
            R_IS,
        )
        np.testing.assert_array_equal(omega, omega_I.rotational())
        np.testing.assert_array_equal(r, r_I)
        np.testing.assert_array_equal(v, v_I.translational())
        kinematics.get_input_port().FixValue(context, x)
        with kernels(True):
            out = kinematics.get_output_port().Eval(context).copy()
        q_SI = rotation_to_quat(R_IS)
        omega_S = R_IS.T @ omega_I.rotational()
        expected = np.concatenate((q_SI, omega_S, r_I, v_I.translational(),
                                   dq_from_pose(q_SI, r_I=r_I), omega_S,
                                   R_IS.T @ v_I.translational()))  # fmt: skip
        np.testing.assert_array_equal(out, expected)


def test_the_station_builds_the_sensors_of_the_measurements_asked_for_with_their_own_noise():
    every = PlatformStation("5dof", START, start_time=T0)
    gyros_only = PlatformStation("5dof", START, start_time=T0, measurements=["gyro_measurement"])
    names = {gyros_only.get_output_port(i).get_name() for i in range(gyros_only.num_output_ports())}
    assert {n for n in names if n.endswith("_measurement")} == {"gyro_measurement"}
    sensors = {"imu", "rate_gyros", "vicon", "vision", "gamma_sensor", "Omega_sensor"}
    assert {s.get_name() for s in gyros_only.GetSystems()} & sensors == {"rate_gyros"}
    assert {s.get_name() for s in every.GetSystems()} >= sensors
    # The gyros' samples do not depend on which other sensors exist (streams of their own).
    readings = []
    for station in (every, gyros_only):
        simulator = initialised(station)
        simulator.AdvanceTo(T0 + 0.5)
        readings.append(station.GetOutputPort("gyro_measurement").Eval(simulator.get_context()))
    assert readings[0][0] == sample_count(T0 + 0.5, 100.0)
    np.testing.assert_array_equal(readings[0], readings[1])


def test_an_unknown_measurement_port_is_named():
    with pytest.raises(ValueError, match=r"unknown measurement ports \['lidar_measurement'\]"):
        PlatformStation("5dof", START, start_time=T0, measurements=["lidar_measurement"])


def test_a_scenario_station_carries_the_sensors_its_flight_computer_reads():
    from pathlib import Path

    from dqdrake.scenario import build_diagram, load_scenario

    scenarios = Path(__file__).resolve().parents[2] / "scenarios"
    built = {}
    for name in (
        "platform_5dof_thrusters_pose_tracking",
        "platform_3dof_vscmg_imu_attitude_tracking",
    ):
        diagram = build_diagram(load_scenario(scenarios / f"{name}.yaml"))
        station = diagram.GetSubsystemByName("station")
        flight = diagram.GetSubsystemByName("flight_computer")
        ports = {station.get_output_port(i).get_name() for i in range(station.num_output_ports())}
        built[name] = {s.get_name() for s in station.GetSystems()} & set(SENSOR_PORTS)
        assert set(flight.measurements) <= ports
        for sensor in built[name]:  # each one read by the flight computer
            assert set(SENSOR_PORTS[sensor]) & set(flight.measurements), sensor
    assert built["platform_5dof_thrusters_pose_tracking"] == {"imu", "rate_gyros", "vicon"}
    assert "gamma_sensor" in built["platform_3dof_vscmg_imu_attitude_tracking"]


def test_the_kinematics_kernel_follows_the_numpy_path():
    # Random plant states (every branch of Shepperd's method: the trace and each diagonal
    # entry largest), through the system's port on both paths.
    model = make_platform_plant(configuration="5dof", time_step=0.0)
    kinematics = PlatformKinematics(model)
    context = kinematics.CreateDefaultContext()
    branches = set()
    for x in random_plant_states(model, np.random.default_rng(11), 400):
        outputs = []
        for enabled in (False, True):
            kinematics.get_input_port().FixValue(context, x)
            with kernels(enabled):
                outputs.append(kinematics.GetOutputPort("kinematics").Eval(context).copy())
        # numpy's dot and matrix-vector product against scipy's (the same bits where their
        # OpenBLAS builds run the same compute kernels, as on the development machine).
        np.testing.assert_allclose(outputs[1], outputs[0], rtol=1e-15, atol=1e-15)
        q = outputs[0][:4]
        branches.add(int(np.argmax([q[0] ** 2, q[1] ** 2, q[2] ** 2, q[3] ** 2])))
    assert branches == {0, 1, 2, 3}
