"""Sampled sensors: [k, z] timing, noise statistics and reproducibility, and the specific
force of a rigid body in closed form."""

import numpy as np
import pytest

from dqdrake.algebra import dq_from_pose, dq_translation_in_parent
from dqdrake.estimation import ImuModel
from dqdrake.sensors import PoseSensor, RigidBodyImu
from dqdrake.sensors.sampling import sample_count

Q = np.array([0.7987, -0.0221, -0.0195, 0.6009]) / np.linalg.norm(
    [0.7987, -0.0221, -0.0195, 0.6009]
)
POSE = dq_from_pose(Q, r_I=[-0.5, 2.0, -1.0])


def measure(sensor, t, pose=POSE, port="attitude_position_measurement"):
    context = sensor.CreateDefaultContext()
    context.SetTime(t)
    sensor.get_input_port().FixValue(context, pose)
    return sensor.GetOutputPort(port).Eval(context)


def test_sample_count_at_and_between_instants():
    # 0.1 * 3 is 0.30000000000000004 in floating point: the sample instants must not slip.
    assert [sample_count(t, 10.0) for t in (0.0, 0.05, 0.1, 0.3, 0.1 * 3, 0.35)] == [
        1,
        1,
        2,
        4,
        4,
        4,
    ]


def test_pose_noise_has_the_stated_standard_deviation_and_is_reproducible():
    sensor = PoseSensor(10.0, sigma_q=1e-3, sigma_r=2e-3, seed=5)
    z = np.array([measure(sensor, 0.1 * k) for k in range(2000)])
    assert np.array_equal(z[:, 0], np.arange(1, 2001))
    np.testing.assert_allclose(np.linalg.norm(z[:, 1:5], axis=1), 1.0, atol=1e-15)
    r_noise = z[:, 5:8] - dq_translation_in_parent(POSE)
    # 2000 samples: the sample standard deviation is within 5% (3.2 sigma of its spread).
    np.testing.assert_allclose(r_noise.std(axis=0), 2e-3, rtol=0.05)
    assert abs(np.mean(r_noise)) < 3 * 2e-3 / np.sqrt(6000)
    np.testing.assert_array_equal(measure(sensor, 0.3), measure(sensor, 0.3))
    other = PoseSensor(10.0, sigma_q=1e-3, sigma_r=2e-3, seed=6)
    assert not np.allclose(measure(sensor, 0.3), measure(other, 0.3))


def test_pose_measurement_is_the_dual_quaternion_of_the_noisy_attitude_and_position():
    sensor = PoseSensor(10.0, sigma_q=1e-3, sigma_r=2e-3, seed=5)
    z7 = measure(sensor, 0.2)
    z8 = measure(sensor, 0.2, port="pose_measurement")
    np.testing.assert_allclose(z8[1:], dq_from_pose(z7[1:5], r_I=z7[5:8]), atol=1e-15)
    body = PoseSensor(10.0, sigma_q=0.0, sigma_r=0.0, seed=5, position_frame="body")
    np.testing.assert_allclose(measure(body, 0.2)[5:8], dq_translation_in_parent(POSE), atol=1e-15)


def test_bad_sensor_parameters_are_named():
    with pytest.raises(ValueError, match="rate_hz"):
        PoseSensor(0.0, 1e-3, 1e-3, seed=1)
    with pytest.raises(ValueError, match="sigma_r"):
        PoseSensor(10.0, 1e-3, -1.0, seed=1)
    with pytest.raises(ValueError, match="position_frame"):
        PoseSensor(10.0, 1e-3, 1e-3, seed=1, position_frame="world")


def test_specific_force_of_a_spinning_body_in_closed_form():
    # Spin at w about z_B with the accelerometer at r_A, body level and at rest otherwise: the
    # point A accelerates centripetally, -w^2 r_A (in-plane part), and the accelerometer reads
    # that minus gravity, divided by c.
    imu = ImuModel(c=9.8, r_AB_B=np.array([0.113, -0.016, -0.089]), g_I=np.array([0, 0, 9.81]))
    sensor = RigidBodyImu(imu, 100.0, 0.0, np.zeros(3), 0.0, np.zeros(3), seed=1)
    w = 0.7
    context = sensor.CreateDefaultContext()
    sensor.GetInputPort("pose").FixValue(context, dq_from_pose([1, 0, 0, 0], r_I=[1, 2, 3]))
    sensor.GetInputPort("dual_velocity").FixValue(context, [0, 0, w, 0, 0, 0])
    sensor.GetInputPort("dual_acceleration").FixValue(context, np.zeros(6))
    r = imu.r_AB_B
    expected = (np.array([-(w**2) * r[0], -(w**2) * r[1], 0.0]) - imu.g_I) / imu.c
    n = sensor.GetOutputPort("specific_force_measurement").Eval(context)
    np.testing.assert_allclose(n, expected, atol=1e-15)
    np.testing.assert_allclose(sensor.GetOutputPort("gyro_measurement").Eval(context), [0, 0, w])
