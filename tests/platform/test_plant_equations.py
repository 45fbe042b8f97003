"""The platform MultibodyPlant against the seed's hand-derived equations of motion (§6.1).

At random states, gimbal and wheel accelerations and thrusts, the seed's equations give the
unknown accelerations (the upper stage's angular acceleration, CR's acceleration, the lower
stage's yaw acceleration); MultibodyPlant's inverse dynamics at those accelerations must then
need no generalized force on the unactuated joints (the air bearing and the floor): the plant
and the seed describe the same motion. The seed's equations use the model's own mass
properties, read from the plant.
"""

import numpy as np
import pytest
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.tree import MultibodyForces
from seed_equations import (
    UpperStage,
    five_dof_residual,
    solve_linear,
    three_dof_residual,
    two_plus_one_residual,
)

from dqdrake.platform.multibody import N_VSCMG, make_platform_plant
from dqdrake.platform.parameters import PlatformParameters, vscmg_axes_at

PARAMS = PlatformParameters()
N_STATES = 100


def model_upper_stage(model, context, gamma):
    """J(gamma) about CR in S, m_s and r_s from the plant's bodies; the VSCMG axes in S from
    the plant's frames; the VSCMG inertias from the parameters."""
    plant = model.plant
    S = model.upper_stage.body_frame()
    bodies = [model.upper_stage.index()] + [b.index() for b in model.gimbals + model.wheels]
    M = plant.CalcSpatialInertia(context, S, bodies)
    J = M.CalcRotationalInertia().CopyToFullMatrix3()
    A_g, A_s, A_t = (np.zeros((3, N_VSCMG)) for _ in range(3))
    for i, gimbal in enumerate(model.gimbals):
        R_SG = plant.CalcRelativeRotationMatrix(context, S, gimbal.body_frame()).matrix()
        A_g[:, i], A_s[:, i], A_t[:, i] = R_SG[:, 0], R_SG[:, 1], R_SG[:, 2]
    p = model.parameters
    return UpperStage(J, M.get_mass(), M.get_com(), A_g, A_s, A_t, p.I_ws, p.I_cs, p.I_cg, p.I_ct)


def random_state(model, context, rng):
    plant = model.plant
    q = np.zeros(plant.num_positions())
    v = np.zeros(plant.num_velocities())
    if model.has_floor:
        floor = plant.GetJointByName("floor")
        q[floor.position_start() : floor.position_start() + 3] = [
            *rng.uniform(-2, 2, 2),
            rng.uniform(-3, 3),
        ]
        v[floor.velocity_start() : floor.velocity_start() + 3] = rng.normal(scale=0.1, size=3)
    if model.has_ball:
        ball = plant.GetJointByName("air_bearing")
        q[ball.position_start() : ball.position_start() + 3] = rng.uniform(-0.5, 0.5, 3)
        v[ball.velocity_start() : ball.velocity_start() + 3] = rng.normal(scale=0.2, size=3)
    for gimbal, wheel in zip(model.gimbal_joints, model.wheel_joints, strict=True):
        q[gimbal.position_start()] = rng.uniform(0, 2 * np.pi)
        v[gimbal.velocity_start()] = rng.normal(scale=0.4)
        q[wheel.position_start()] = rng.uniform(0, 2 * np.pi)
        v[wheel.velocity_start()] = rng.uniform(-300, 300)
    plant.SetPositions(context, q)
    plant.SetVelocities(context, v)


def thrust_forces(model, context, T):
    """MultibodyForces with gravity and the 12 thrusts T along their S directions at their
    S positions; also returns the total thrust force and torque about CR in S."""
    plant = model.plant
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(context, forces)
    S = model.upper_stage.body_frame()
    p = model.parameters
    f_S = p.thruster_directions.T @ T
    tau_S = sum(
        np.cross(r, d * t)
        for r, d, t in zip(p.thruster_positions, p.thruster_directions, T, strict=True)
    )
    for r, d, t in zip(p.thruster_positions, p.thruster_directions, T, strict=True):
        model.upper_stage.AddInForce(context, r, SpatialForce(np.zeros(3), d * t), S, forces)
    return forces, f_S, tau_S


def check_inverse_dynamics(model, context, v_dot, forces):
    """The generalized forces inverse dynamics needs on the unactuated joints, relative to the
    size of the inertial and applied generalized forces."""
    plant = model.plant
    tau = plant.CalcInverseDynamics(context, v_dot, forces)
    scale = np.linalg.norm(plant.CalcMassMatrix(context) @ v_dot) + np.linalg.norm(
        plant.CalcBiasTerm(context)
    )
    unactuated = []
    for name in ("floor", "air_bearing"):
        joint = plant.GetJointByName(name)
        if joint.num_velocities():
            unactuated += model.joint_velocity_indices(name)
    return np.abs(tau[unactuated]).max() / scale


def vscmg_accelerations(model, rng):
    return rng.normal(scale=1.0, size=N_VSCMG), rng.normal(scale=50.0, size=N_VSCMG)


def joint_values(model, context):
    plant = model.plant
    q, v = plant.GetPositions(context), plant.GetVelocities(context)
    gamma = np.array([q[j.position_start()] for j in model.gimbal_joints])
    gamma_dot = np.array([v[j.velocity_start()] for j in model.gimbal_joints])
    Omega = np.array([v[j.velocity_start()] for j in model.wheel_joints])
    return gamma, gamma_dot, Omega


def frames(model, context):
    R_IS = model.upper_stage.EvalPoseInWorld(context).rotation().matrix()
    R_IL = model.lower_stage.EvalPoseInWorld(context).rotation().matrix()
    V_S = model.upper_stage.EvalSpatialVelocityInWorld(context)
    V_L = model.lower_stage.EvalSpatialVelocityInWorld(context)
    return R_IS, R_IL, R_IS.T @ V_S.rotational(), V_L


def fill_vscmg(model, v_dot, gamma_ddot, Omega_dot):
    for i in range(N_VSCMG):
        v_dot[model.gimbal_joints[i].velocity_start()] = gamma_ddot[i]
        v_dot[model.wheel_joints[i].velocity_start()] = Omega_dot[i]


def test_the_plant_upper_stage_inertia_is_eq_192():
    model = make_platform_plant(PARAMS, "3dof", time_step=0.0)
    context = model.plant.CreateDefaultContext()
    rng = np.random.default_rng(0)
    random_state(model, context, rng)
    gamma, _, _ = joint_values(model, context)
    u = model_upper_stage(model, context, gamma)
    np.testing.assert_allclose(u.J, PARAMS.upper_stage_inertia(gamma), atol=1e-12)
    assert u.m_s == pytest.approx(PARAMS.m_s, rel=1e-14)
    np.testing.assert_allclose(u.r_s, PARAMS.r_s_CR_S, atol=1e-15)
    A = vscmg_axes_at(PARAMS.vscmg_axes(), gamma)
    for got, want in zip((u.A_g, u.A_s, u.A_t), A, strict=True):
        np.testing.assert_allclose(got, want, atol=1e-15)


def test_3dof_accelerations_satisfy_eq_193():
    model = make_platform_plant(PARAMS, "3dof", time_step=0.0)
    plant, context = model.plant, model.plant.CreateDefaultContext()
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(N_STATES):
        random_state(model, context, rng)
        gamma, gamma_dot, Omega = joint_values(model, context)
        gamma_ddot, Omega_dot = vscmg_accelerations(model, rng)
        T = rng.uniform(0, 5, 12)
        forces, _, tau_S = thrust_forces(model, context, T)
        u = model_upper_stage(model, context, gamma)
        R_IS, _, w_S, _ = frames(model, context)
        g_S = R_IS.T @ [0, 0, PARAMS.g]
        vs = (gamma_dot, gamma_ddot, Omega, Omega_dot)
        w_dot = solve_linear(three_dof_residual, 3, u, w_S, vs, g_S, tau_S)
        v_dot = np.zeros(plant.num_velocities())
        # The ball joint's velocities are w_S/L in L = I here: d/dt (R_IS w^S) = R_IS dw^S/dt.
        v_dot[model.joint_velocity_indices("air_bearing")] = R_IS @ w_dot
        fill_vscmg(model, v_dot, gamma_ddot, Omega_dot)
        worst = max(worst, check_inverse_dynamics(model, context, v_dot, forces))
    assert worst < 1e-9, worst


def floor_case(model, context, rng, I_l_CR):
    """A random state, VSCMG accelerations and thrusts with the seed's variables for the
    configurations with a floor joint: (upper stage, state dict, forces, R_I<-L)."""
    random_state(model, context, rng)
    gamma, gamma_dot, Omega = joint_values(model, context)
    gamma_ddot, Omega_dot = vscmg_accelerations(model, rng)
    forces, f_S, tau_S = thrust_forces(model, context, rng.uniform(0, 5, 12))
    u = model_upper_stage(model, context, gamma)
    R_IS, R_IL, w_S, V_L = frames(model, context)
    s = {
        "R_SL": R_IS.T @ R_IL, "r_L": V_L.rotational()[2],
        "v_CR_L": R_IL.T @ V_L.translational(), "w_S": w_S,
        "vscmg": (gamma_dot, gamma_ddot, Omega, Omega_dot),
        "g_S": R_IS.T @ [0, 0, PARAMS.g], "g_L": R_IL.T @ [0, 0, PARAMS.g],
        "thrust_torque_S": tau_S, "thrust_force_S": f_S,
        "I_l_CR": I_l_CR, "m_l": PARAMS.m_l, "r_l": PARAMS.r_l_CR_L, "m_t": PARAMS.m_t,
    }  # fmt: skip
    return u, s, forces, R_IL


def test_5dof_accelerations_satisfy_eqs_202_203_206():
    model = make_platform_plant(PARAMS, "5dof", time_step=0.0)
    plant, context = model.plant, model.plant.CreateDefaultContext()
    rng = np.random.default_rng(2)
    I_l_CR = model.lower_stage.default_spatial_inertia().CalcRotationalInertia().CopyToFullMatrix3()
    worst = 0.0
    for _ in range(N_STATES):
        u, s, forces, R_IL = floor_case(model, context, rng, I_l_CR)
        x = solve_linear(five_dof_residual, 6, u, s)
        w_dot, uv_dot, r_dot = x[:3], x[3:5], x[5]
        w_L = np.array([0.0, 0.0, s["r_L"]])
        a_CR_I = R_IL @ (np.array([*uv_dot, 0.0]) + np.cross(w_L, s["v_CR_L"]))
        v_dot = np.zeros(plant.num_velocities())
        v_dot[model.joint_velocity_indices("floor")] = [a_CR_I[0], a_CR_I[1], r_dot]
        # Ball joint velocities: w^L_S/L = R_LS w^S - [0, 0, r_L]; their derivative.
        R_SL, w_S = s["R_SL"], s["w_S"]
        w_SL_S = w_S - R_SL @ w_L
        v_dot[model.joint_velocity_indices("air_bearing")] = R_SL.T @ (
            np.cross(w_SL_S, w_S) + w_dot
        ) - np.array([0, 0, r_dot])
        fill_vscmg(model, v_dot, *s["vscmg"][1::2])
        worst = max(worst, check_inverse_dynamics(model, context, v_dot, forces))
    assert worst < 1e-9, worst


def test_2plus1dof_accelerations_satisfy_eqs_211_213():
    model = make_platform_plant(PARAMS, "2+1dof", time_step=0.0)
    plant, context = model.plant, model.plant.CreateDefaultContext()
    rng = np.random.default_rng(3)
    I_l_CR = model.lower_stage.default_spatial_inertia().CalcRotationalInertia().CopyToFullMatrix3()
    worst = 0.0
    for _ in range(N_STATES):
        u, s, forces, R_IL = floor_case(model, context, rng, I_l_CR)
        x = solve_linear(two_plus_one_residual, 3, u, s)
        w_L = np.array([0.0, 0.0, s["r_L"]])
        a_CR_I = R_IL @ (np.array([*x[:2], 0.0]) + np.cross(w_L, s["v_CR_L"]))
        v_dot = np.zeros(plant.num_velocities())
        v_dot[model.joint_velocity_indices("floor")] = [a_CR_I[0], a_CR_I[1], x[2]]
        fill_vscmg(model, v_dot, *s["vscmg"][1::2])
        worst = max(worst, check_inverse_dynamics(model, context, v_dot, forces))
    assert worst < 1e-9, worst
