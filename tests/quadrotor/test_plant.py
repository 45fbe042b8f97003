"""The MultibodyPlant quadrotor against independent references: its composite mass
properties, the momentum balance under the wrench of Eq. (16), and the gyroscopic moments of
Eq. (12), which come out of the spinning rotor bodies without being modelled."""

import numpy as np
import pytest

from dqdrake.algebra import quat_to_rotation
from dqdrake.quadrotor import motor
from dqdrake.quadrotor.control_law import rotor_angular_momentum
from dqdrake.quadrotor.mixing import mixing_matrix
from dqdrake.quadrotor.parameters import SPIN_DIRECTIONS, QuadrotorParameters
from dqdrake.quadrotor.station import QuadrotorInitialState, QuadrotorStation

P = QuadrotorParameters()


def _plant_context(q_BI, omega_B, rotor_speed, duty):
    x0 = QuadrotorInitialState(
        r_BI_I=np.array([0.3, -0.2, 2.0]),
        q_BI=np.asarray(q_BI, dtype=float),
        omega_BI_B=np.asarray(omega_B, dtype=float),
        rotor_speed=rotor_speed,
    )
    quad = QuadrotorStation(P, x0)
    context = quad.CreateDefaultContext()
    quad.GetInputPort("duty").FixValue(context, duty)
    quad.ExecuteInitializationEvents(context)
    return quad, context


def _random_state(seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    omega_B = rng.normal(scale=2.0, size=3)
    rotor_speed = rng.uniform(400.0, 800.0, 4)
    duty = rng.uniform(0.3, 0.8, 4)
    return q, omega_B, rotor_speed, duty


def test_composite_mass_properties_are_the_vehicle_parameters():
    quad, context = _plant_context([1, 0, 0, 0], np.zeros(3), None, np.full(4, P.u_0))
    plant = quad.plant
    plant_context = plant.GetMyContextFromRoot(context)
    bodies = [
        plant.get_body(i) for i in plant.GetBodyIndices(plant.GetModelInstanceByName("airframe"))
    ]
    bodies += [j.child_body() for j in quad.rotor_joints]
    M = plant.CalcSpatialInertia(
        plant_context, quad.airframe.body_frame(), [b.index() for b in bodies]
    )
    assert M.get_mass() == pytest.approx(P.mass, rel=1e-12)
    np.testing.assert_allclose(M.get_com(), np.zeros(3), atol=1e-15)
    np.testing.assert_allclose(M.CalcRotationalInertia().CopyToFullMatrix3(), P.J, atol=1e-15)


@pytest.mark.parametrize("seed", range(4))
def test_body_state_angular_velocity_is_in_body_axes(seed):
    q, omega_B, rotor_speed, duty = _random_state(seed)
    quad, context = _plant_context(q, omega_B, rotor_speed, duty)
    x = quad.GetOutputPort("body_state").Eval(context)
    plant_context = quad.plant.GetMyContextFromRoot(context)
    V = quad.plant.EvalBodySpatialVelocityInWorld(plant_context, quad.airframe)
    np.testing.assert_allclose(x[0:4], q, atol=1e-14)
    np.testing.assert_allclose(x[7:10], omega_B, atol=1e-12)
    np.testing.assert_allclose(quat_to_rotation(q) @ x[7:10], V.rotational(), atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_momentum_balance_equals_the_eq_16_wrench_plus_gravity(seed):
    """d/dt of the total linear and angular momentum (about the vehicle's centre of mass, a
    point fixed in I at this instant as the state has v = 0) from the plant's body
    accelerations equals the external wrench: weight, plus the rotor thrusts and drag torques
    mapped by Eq. (16). Internal torques (motors) and the gyroscopic coupling cancel; the
    state is random (attitude, body rates, rotor speeds, duties)."""
    q, omega_B, rotor_speed, duty = _random_state(seed)
    quad, context = _plant_context(q, omega_B, rotor_speed, duty)
    plant = quad.plant
    plant_context = plant.GetMyContextFromRoot(context)
    bodies = [quad.airframe] + [j.child_body() for j in quad.rotor_joints]
    p_com = plant.CalcCenterOfMassPositionInWorld(plant_context)
    p_dot, L_dot = np.zeros(3), np.zeros(3)
    for body in bodies:
        X = plant.EvalBodyPoseInWorld(plant_context, body)
        V = plant.EvalBodySpatialVelocityInWorld(plant_context, body)
        A = plant.EvalBodySpatialAccelerationInWorld(plant_context, body)
        m = body.default_mass()
        R = X.rotation().matrix()
        I_W = R @ body.default_rotational_inertia().CopyToFullMatrix3() @ R.T
        w = V.rotational()
        p_dot += m * A.translational()
        L_dot += (
            I_W @ A.rotational()
            + np.cross(w, I_W @ w)
            + m * np.cross(X.translation() - p_com, A.translational())
        )
    T = motor.thrust(P, rotor_speed)
    wrench_B = mixing_matrix(P.arm_length, P.c) @ T
    R_IB = quat_to_rotation(q)
    np.testing.assert_allclose(
        p_dot, R_IB @ [0.0, 0.0, wrench_B[0]] + P.mass * np.array([0.0, 0.0, -P.g]), atol=1e-10
    )
    np.testing.assert_allclose(L_dot, R_IB @ wrench_B[1:], atol=1e-10)


def test_gyroscopic_moments_of_eq_12_appear():
    """Rolling at rate p with rotor 1 faster than the others (omega_r = sum s_j omega_j != 0)
    and the thrusts balanced in pitch: the plant's pitch acceleration is the rotors'
    gyroscopic moment I_r omega_r p / I_y of Eq. (12) (its roll and pitch components do not
    involve the rotors' acceleration, so this holds exactly)."""
    p_rate = 1.5
    rotor_speed = np.array([650.0, 560.0, 650.0, 560.0])
    quad, context = _plant_context([1, 0, 0, 0], [p_rate, 0.0, 0.0], rotor_speed, np.full(4, P.u_0))
    v_dot = quad.EvalTimeDerivatives(context).CopyToVector()
    plant = quad.plant
    # The airframe's angular acceleration is the first three generalized accelerations (in I,
    # which is B here).
    omega_dot = v_dot[plant.num_positions() : plant.num_positions() + 3]
    h_r = rotor_angular_momentum(P.rotor_inertia, rotor_speed)
    omega_r = SPIN_DIRECTIONS @ rotor_speed
    assert h_r[2] == pytest.approx(P.rotor_inertia * omega_r)
    # Eq. (12): M^R_y = I_r omega_r p; Euler's J-coupling is zero for omega = (p, 0, 0).
    assert omega_r != 0.0
    assert omega_dot[1] == pytest.approx(P.rotor_inertia * omega_r * p_rate / P.J[1, 1], rel=1e-9)
    assert omega_dot[0] == pytest.approx(0.0, abs=1e-9)
