"""Linear analysis of the §3.3.1 loop (the velocity-feedback law of Theorem 1 around a free
rigid body) through Drake's AutoDiffXd, and the scalar conversion it rests on.

The poles, by hand. With a constant reference (w^D_D/I = 0, its derivative 0) the
feedforward of Eq. (79) vanishes and the law is

    f^B = -kp vec(q_BD* (q_BD^s - 1^s)) - kd (w^B_B/D)^s,

where, for a unit q_BD = q_r + eps 1/2 q_r r^B (r^B = r^B_B/D), vec(q_BD* (q_BD^s - 1^s)) is
the six-vector [1/2 r^B, vec(q_r)] and (w^B_B/D)^s = [v^B, omega^B]: force f = -kp/2 r^B - kd
v^B, torque tau = -kp vec(q_r) - kd omega^B. About the converged state q_BD = 1, w^B_B/D = 0
(the chaser at rest at the reference's pose), to first order:

- rotation: vec(q_r) = theta/2 for the small rotation vector theta, so d/dt vec(q_r) =
  omega/2 (Eq. 51 at q_r = 1), and Euler's equation I omega' = tau - omega x I omega loses
  its gyroscopic term (second order). Per principal axis i, with x_i = vec(q_r)_i:
  I_i (2 x_i'') = -kp x_i - kd (2 x_i'), i.e. I_i s^2 + kd s + kp/2 = 0. The factor 1/2 is
  the vector part's theta/2: the proportional gain acts on half the angle.
- translation: r^B' = v^B - omega x r^B = v^B to first order (omega x r is second order at
  r = 0) and m v^B' = f - omega x m v^B = f, so per axis m r'' = -kp/2 r - kd r', i.e.
  m s^2 + kd s + kp/2 = 0. The factor 1/2 is that of Eq. (44)'s dual part q_d = 1/2 q_r r.
- coupling: none to first order. The terms that couple rotation and translation (omega x r,
  omega x m v, omega x I omega, the rotation of f into the inertial frame) are products of
  two quantities that vanish at the equilibrium; the body axes are principal, so the three
  rotational axes decouple too.

So the 12 poles are the roots of prod_i (I_i s^2 + kd s + kp/2) (m s^2 + kd s + kp/2)^3. With
the §3.3.1 numbers (m = 1 kg, I = diag(1, 0.63, 0.85) kg m^2, kp = 0.2, kd = 0.4):
-0.2 +- 0.24495j (four times: the three translational axes and the rotation about x, I = 1),
-0.31746 +- 0.24073j (I = 0.63) and -0.23529 +- 0.24957j (I = 0.85).

The linearised loop has 21 states: the reference's q_DI (8), which integrates the zero dual
velocity and is driven by nothing (8 eigenvalues 0, rows of A that are zero), and the chaser's
MultibodyPlant state [q_WB (4), p_WB (3), w_WB_W (3), v_WB_W (3)]. That is 13 states for 12
degrees of freedom: the extra one is the norm of q_WB. The plant integrates four quaternion
components and every system reads q_WB / |q_WB|, so scaling q_WB changes nothing the loop sees
and, at rest (omega = 0), nothing of q_WB' = 1/2 q_WB omega: the direction e = [q_WB, 0] is an
eigenvector with eigenvalue exactly 0 (A e = 0). It is excluded by taking the eigenvalues of
the block on the 12 directions orthogonal to e, which are the other 12 eigenvalues exactly
(the block is triangular in the basis [e, Q]).

Theorem 2, by hand. With a constant reference, Eq. (82) is f^B = -kp vec(q_BD* (q_BD^s -
1^s)) - 2 vec(q_BD* z^s), and the filter of Remark 3 x_p' = kf (q_BD - x_p), z = kd x_p' =
kd kf (q_BD - x_p). At the converged state q_BD = 1, x_p = 1 and z = 0. To first order z is
small, so vec(q_BD* z^s) = vec(z^s): the force reads z's dual vector part, the torque its
real vector part. Along one axis, with x the entry of vec(q_r) (theta/2) or of q_BD's dual
vector part (r/2, Eq. 44) and w the filter state's entry there, the rigid body gives, as
above, 2 J x'' = -kp x - 2 kd kf (x - w) (J the moment of inertia or the mass), and the
filter w' = kf (x - w). So w = kf/(s + kf) x, x - w = s/(s + kf) x, and

    (2 J s^2 + kp)(s + kf) + 2 kd kf s = 0,

three poles for each of the six axes. The filter's two scalar entries see the scalar parts
of q_BD, which are 1 and 0 to first order, and feed nothing back (the law reads vector
parts): w' = -kf w, two poles at -kf. The loop has 29 states (8 more: x_p) and 20 poles.
With kp = 0.2, kd = 0.4 (§3.3.1) and kf = 1 or 10 they are all in the open left half-plane.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, ExtractValue, InitializeAutoDiff
from section_3_3_1 import PROFILE

from dqdrake.algebra import (
    DualQuaternion,
    Quaternion,
    dq_conj,
    dq_cross,
    dq_cross_matrix,
    dq_dot,
    dq_from_pose,
    dq_from_vector_parts,
    dq_left_matrix,
    dq_mul,
    dq_normalize,
    dq_sc,
    dq_swap,
    dq_to_six,
    dq_translation_in_body,
    dq_translation_in_parent,
    dq_vec,
    dual_inertia_matrix,
    dual_vector_in_child,
    quat_cross_matrix,
    quat_mul,
    quat_to_rotation,
    six_to_dq,
)
from dqdrake.control import DualVelocityReference, PoseError
from dqdrake.control.laws import velocity_feedback_dual_force, zoh_velocity_free_filter_matrices
from dqdrake.control.velocity_feedback import (
    VelocityFeedbackPoseTracker,
    velocity_feedback_dual_force_any_scalar,
)
from dqdrake.control.velocity_free import SampledVelocityFreeFilter, VelocityFreePoseTrackingLaw
from dqdrake.dynamics import error_dual_quaternion, relative_dual_velocity
from dqdrake.orbit.chaser_plant import ChaserPlant
from dqdrake.orbit.linear_analysis import (
    build_linear_analysis_loop,
    chaser_block,
    equilibrium_context,
    linearize_loop,
    loop_poles,
    quaternion_norm_direction,
    tangent_poles,
)
from dqdrake.orbit.linear_analysis import hand_derived_poles as analysis_hand_derived_poles
from dqdrake.scenario import load_scenario

ROOT = Path(__file__).parents[2]
SECTION_331 = ROOT / "scenarios" / "rigid_body_sinusoidal_tracking.yaml"
MASS, INERTIA = 1.0, np.diag([1.0, 0.63, 0.85])
RNG_SEEDS = range(3)


def autodiff(x: np.ndarray, start: int, total: int) -> np.ndarray:
    """x as AutoDiffXd with derivatives d x_k / d z_(start + k) among ``total``."""
    return InitializeAutoDiff(np.asarray(x, dtype=float), total, start).reshape(-1)


def central_jacobian(f, x: np.ndarray, h: float = 1e-6) -> np.ndarray:
    return np.column_stack(
        [(np.asarray(f(x + h * e)) - np.asarray(f(x - h * e))) / (2 * h) for e in np.eye(x.size)]
    )


def random_pose(rng) -> np.ndarray:
    q = rng.normal(size=4)
    return dq_from_pose(q / np.linalg.norm(q), r_I=rng.uniform(-3.0, 3.0, 3))


SCENARIOS = {
    "theorem_1": SECTION_331,
    "theorem_2_kf1": ROOT / "scenarios" / "rigid_body_sinusoidal_tracking_velocity_free_kf1.yaml",
    "theorem_2_kf10": ROOT / "scenarios" / "rigid_body_sinusoidal_tracking_velocity_free_kf10.yaml",
}


def constant_reference_scenario(
    q_DI_0=(1.0, 0.0, 0.0, 0.0), r_DI_I_0=(0.0, 0.0, 0.0), path: Path = SECTION_331
):
    """§3.3.1 with its gains, mass, inertia and initial state, the reference held still."""
    s = load_scenario(path)
    s.reference.omega_amplitude = np.zeros(3)
    s.reference.v_amplitude = np.zeros(3)
    s.reference.q_DI_0 = np.asarray(q_DI_0, dtype=float) / np.linalg.norm(q_DI_0)
    s.reference.r_DI_I_0 = np.asarray(r_DI_I_0, dtype=float)
    return s


def hand_derived_poles(mass: float, inertia_diagonal, kp: float, kd: float) -> np.ndarray:
    """Roots of prod_i (I_i s^2 + kd s + kp/2) (m s^2 + kd s + kp/2)^3 (module docstring)."""
    moments = [*inertia_diagonal, mass, mass, mass]
    return np.concatenate([np.roots([J, kd, kp / 2.0]) for J in moments])


def hand_derived_velocity_free_poles(
    mass: float, inertia_diagonal, kp: float, kd: float, kf: float
) -> np.ndarray:
    """Roots of prod_J [(2 J s^2 + kp)(s + kf) + 2 kd kf s] (s + kf)^2 over the three moments
    of inertia and the mass three times (module docstring)."""
    factors = [
        np.polyadd(np.polymul([2.0 * J, 0.0, kp], [1.0, kf]), [2.0 * kd * kf, 0.0])
        for J in [*inertia_diagonal, mass, mass, mass]
    ]
    return np.concatenate([*(np.roots(f) for f in factors), np.roots([1.0, 2.0 * kf, kf * kf])])


def expected_poles(s) -> np.ndarray:
    inertia = np.diag(s.body.inertia)
    c = s.controller
    if "velocity_free" in s.name:
        return hand_derived_velocity_free_poles(s.body.mass, inertia, c.kp, c.kd, c.kf)
    return hand_derived_poles(s.body.mass, inertia, c.kp, c.kd)


def match(found: np.ndarray, expected: np.ndarray) -> float:
    """The largest distance pairing each expected value with its nearest unused found one."""
    remaining = list(found)
    worst = 0.0
    for value in expected:
        k = int(np.argmin([abs(f - value) for f in remaining]))
        worst = max(worst, abs(remaining.pop(k) - value))
    assert not remaining
    return worst


REFERENCES = {
    "section_331": ((1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
    "rotated_and_offset": ((0.8, -0.3, 0.4, 0.2), (3.0, -2.0, 1.5)),
}


@pytest.fixture(
    scope="module",
    params=[(law, ref) for law in sorted(SCENARIOS) for ref in sorted(REFERENCES)],
    ids=lambda p: f"{p[0]}-{p[1]}",
)
def linearised(request):
    law, reference = request.param
    s = constant_reference_scenario(*REFERENCES[reference], path=SCENARIOS[law])
    diagram = build_linear_analysis_loop(s)
    context = equilibrium_context(diagram)
    return s, diagram, context, linearize_loop(diagram, context).A()


def test_the_equilibrium_context_is_an_equilibrium(linearised):
    _, diagram, context, _ = linearised
    xdot = diagram.EvalTimeDerivatives(context).CopyToVector()
    assert np.abs(xdot).max() <= 1e-14


def test_eigenvalues_of_the_linearised_loop_are_the_roots_of_the_hand_derived_polynomial(
    linearised,
):
    s, diagram, context, A = linearised
    chaser = chaser_block(diagram)
    filter_states = 8 if "velocity_free" in s.name else 0  # x_p of Remark 3's filter
    assert A.shape == (21 + filter_states,) * 2
    assert chaser == slice(8, 21 + filter_states)
    # The reference's q_DI integrates w = 0 and reads nothing: 8 eigenvalues 0.
    assert np.all(A[:8, :] == 0.0)
    A_cc = A[chaser, chaser]
    e = quaternion_norm_direction(context, diagram)
    assert np.linalg.norm(A_cc @ e) <= 1e-14  # the quaternion's norm: eigenvalue 0
    poles = tangent_poles(A_cc, e)
    expected = expected_poles(s)
    assert poles.size == expected.size == 12 + filter_states
    assert match(poles, expected) <= 1e-9
    # The module's loop_poles (its own block and norm direction) against the hand-derived
    # poles too, not against tangent_poles of the same block (that would repeat its body).
    assert match(loop_poles(diagram, context, A), expected) <= 1e-9
    # The characteristic polynomial itself, coefficient by coefficient (kf = 10 makes them
    # up to 6e8).
    np.testing.assert_allclose(np.poly(poles), np.poly(expected), rtol=1e-12, atol=1e-12)
    # All of them: the reference's 8 zeros, the norm's 0 and the loop's poles.
    everything = np.linalg.eigvals(A)
    assert match(everything, np.concatenate((np.zeros(9), expected))) <= 1e-7


def test_the_modules_hand_derived_poles_are_the_tests(linearised):
    s = linearised[0]
    found = np.concatenate(list(analysis_hand_derived_poles(s).values()))
    assert match(found, expected_poles(s)) <= 1e-12


def test_the_autodiff_linearisation_matches_finite_differences_of_the_float_loop(linearised):
    """The same A from central differences of the float diagram's derivatives (the float
    law, the float plant systems): the AutoDiffXd path differentiates the float path."""
    _, diagram, context, A = linearised
    x0 = context.get_continuous_state_vector().CopyToVector()
    probe = context.Clone()

    def xdot(x):
        probe.SetContinuousState(x)
        return diagram.EvalTimeDerivatives(probe).CopyToVector()

    # Central differences of smooth O(1) dynamics: truncation ~1e-12, round-off ~1e-10.
    np.testing.assert_allclose(A, central_jacobian(xdot, x0), rtol=0.0, atol=1e-8)


@pytest.mark.parametrize("law", ["theorem_1", "theorem_2_kf1"])
def test_the_poles_do_not_depend_on_the_gains_alone(law):
    """A heavier body and other gains move the poles where the polynomial says."""
    s = constant_reference_scenario(path=SCENARIOS[law])
    s.body.mass = 3.0
    s.body.inertia = np.diag([2.0, 1.5, 1.0])
    s.controller.kp, s.controller.kd = 1.3, 0.7
    if law != "theorem_1":
        s.controller.kf = 4.0
    diagram = build_linear_analysis_loop(s)
    context = equilibrium_context(diagram)
    poles = loop_poles(diagram, context, linearize_loop(diagram, context).A())
    if law == "theorem_1":
        expected = hand_derived_poles(3.0, [2.0, 1.5, 1.0], 1.3, 0.7)
    else:
        expected = hand_derived_velocity_free_poles(3.0, [2.0, 1.5, 1.0], 1.3, 0.7, 4.0)
    assert match(poles, expected) <= 1e-9


def test_the_builder_refuses_loops_that_do_not_convert():
    s = load_scenario(SCENARIOS["theorem_2_kf1"])
    s.controller.filter = "zoh"
    with pytest.raises(ValueError, match="zoh velocity-free filter"):
        build_linear_analysis_loop(s)
    s = load_scenario(SECTION_331)
    s.control_rate_hz = 10.0
    with pytest.raises(ValueError, match="control_rate_hz"):
        build_linear_analysis_loop(s)
    s = load_scenario(ROOT / "scenarios" / "orbit_molniya_approach_circumnavigate_dock.yaml")
    with pytest.raises(ValueError, match=r"OrbitalReference.*environment.*controller !InertiaFree"):
        build_linear_analysis_loop(s)


def test_a_moving_reference_has_no_equilibrium_context():
    diagram = build_linear_analysis_loop(load_scenario(SECTION_331))
    with pytest.raises(ValueError, match="moves"):
        equilibrium_context(diagram)


# The scalar conversion of each system of the loop.


@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_the_any_scalar_law_is_the_float_law_on_floats(seed):
    rng = np.random.default_rng(seed)
    M = dual_inertia_matrix(MASS, INERTIA)
    q_BI, q_DI = random_pose(rng), random_pose(rng)
    w_BI, w_DI, wdot_DI = rng.normal(size=6), rng.normal(size=6), rng.normal(size=6)
    q_BD = error_dual_quaternion(q_BI, q_DI)
    w_BD = relative_dual_velocity(q_BD, w_BI, w_DI)
    expected = velocity_feedback_dual_force(M, 0.2, 0.4, q_BD, w_BD, w_DI, wdot_DI)
    found = velocity_feedback_dual_force_any_scalar(M, 0.2, 0.4, q_BI, w_BI, q_DI, w_DI, wdot_DI)
    np.testing.assert_allclose(found, expected, rtol=0.0, atol=1e-13 * np.abs(expected).max())


def _fix(system, context, values: dict) -> None:
    for name, value in values.items():
        system.GetInputPort(name).FixValue(context, value)


def assert_autodiff_dual_force_is_the_float_one_and_its_jacobian(system, inputs, z0):
    """``system``'s ``dual_force`` on AutoDiffXd at inputs(z0), seeded with z0: its value is
    the float system's (1e-13) and its gradient the float output's central differences
    (truncation ~1e-12 x the third derivatives, round-off ~1e-10)."""

    def float_output(z):
        context = system.CreateDefaultContext()
        _fix(system, context, inputs(z))
        return system.GetOutputPort("dual_force").Eval(context).copy()

    system_ad = system.ToAutoDiffXd()
    context = system_ad.CreateDefaultContext()
    _fix(system_ad, context, inputs(autodiff(z0, 0, z0.size)))
    out = system_ad.GetOutputPort("dual_force").Eval(context)
    np.testing.assert_allclose(ExtractValue(out).ravel(), float_output(z0), rtol=0.0, atol=1e-13)
    np.testing.assert_allclose(
        ExtractGradient(out), central_jacobian(float_output, z0), rtol=0.0, atol=1e-8
    )


@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_the_autodiff_tracker_is_the_float_tracker_and_its_jacobian(seed):
    """Poses vary on the unit dual quaternions, q = q_0 dq(z) with dq of the six vector parts
    z (Eq. 47): off them the float law (Lemma 59 on the rotation matrix) and the products of
    the AutoDiffXd path are different extensions, equal on unit poses."""
    rng = np.random.default_rng(seed)
    tracker = VelocityFeedbackPoseTracker(MASS, INERTIA, kp=0.2, kd=0.4)
    q_BI_0, q_DI_0 = random_pose(rng), random_pose(rng)
    z0 = np.concatenate((np.zeros(6), rng.normal(size=6), np.zeros(6), rng.normal(size=12)))

    def inputs(z):
        return {
            "pose": dq_mul(q_BI_0, dq_from_vector_parts(z[0:6])),
            "dual_velocity": z[6:12],
            "reference_pose": dq_mul(q_DI_0, dq_from_vector_parts(z[12:18])),
            "reference_dual_velocity": z[18:24],
            "reference_dual_acceleration": z[24:30],
        }

    assert_autodiff_dual_force_is_the_float_one_and_its_jacobian(tracker, inputs, z0)


@pytest.mark.parametrize("matrix_gain", [False, True], ids=["scalar_kp", "matrix_kp"])
@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_the_autodiff_velocity_free_law_is_the_float_law_and_its_jacobian(seed, matrix_gain):
    """Eq. (82) on AutoDiffXd: the float law's value and its Jacobian (central differences)
    in q_BD (on the unit dual quaternions), z and the reference, for kp and an 8x8 K_p."""
    rng = np.random.default_rng(seed)
    kp = 0.2
    if matrix_gain:
        kp = np.diag([1.0, 0.4, 0.5, 0.6, 0.3, 0.2, 0.7, 0.25])
        kp[4:, 4:] += 0.05 * np.ones((4, 4))
    law = VelocityFreePoseTrackingLaw(MASS, INERTIA, kp)
    q_BD_0 = random_pose(rng)
    z0 = np.concatenate((np.zeros(6), rng.normal(size=8 + 12)))

    def inputs(z):
        return {
            "pose_error": dq_mul(q_BD_0, dq_from_vector_parts(z[0:6])),
            "filter_output": z[6:14],
            "reference_dual_velocity": z[14:20],
            "reference_dual_acceleration": z[20:26],
        }

    assert_autodiff_dual_force_is_the_float_one_and_its_jacobian(law, inputs, z0)


def test_the_autodiff_pose_error_is_the_left_product_with_the_conjugate_reference():
    """d(q_DI* q_BI)/dq_BI = [q_DI*]^L exactly (a bilinear product), and the value is the
    float system's."""
    rng = np.random.default_rng(5)
    q_BI, q_DI = random_pose(rng), random_pose(rng)
    error, error_ad = PoseError(), PoseError().ToAutoDiffXd()
    context, context_ad = error.CreateDefaultContext(), error_ad.CreateDefaultContext()
    _fix(error, context, {"pose": q_BI, "reference_pose": q_DI})
    _fix(error_ad, context_ad, {"pose": autodiff(q_BI, 0, 8), "reference_pose": q_DI})
    out = error_ad.get_output_port().Eval(context_ad)
    np.testing.assert_array_equal(ExtractValue(out).ravel(), error.get_output_port().Eval(context))
    np.testing.assert_array_equal(ExtractGradient(out), dq_left_matrix(dq_conj(q_DI)))


@pytest.mark.parametrize("kd", [0.4, np.diag(np.linspace(0.2, 0.9, 8))], ids=["kd", "K_d"])
def test_the_autodiff_sampled_filter_steps_with_the_zoh_matrices(kd):
    """One periodic update of the sampled filter on AutoDiffXd: its Jacobian in [x_p, z] and
    q_BD is [[Phi, 0, Gamma], [C_bar, 0, D_bar]] exactly (z is only an output), and its value
    is the float filter's."""
    kf, period = 10.0, 0.1
    Phi, Gamma, C_bar, D_bar = zoh_velocity_free_filter_matrices(kf, kd, period)
    rng = np.random.default_rng(3)
    x, q_BD = rng.normal(size=16), random_pose(rng)
    sampled = SampledVelocityFreeFilter(kf, kd, period)
    sampled_ad = sampled.ToAutoDiffXd()
    context, context_ad = sampled.CreateDefaultContext(), sampled_ad.CreateDefaultContext()
    context.SetDiscreteState(x)
    sampled.get_input_port().FixValue(context, q_BD)
    context_ad.SetDiscreteState(autodiff(x, 0, 24))
    sampled_ad.get_input_port().FixValue(context_ad, autodiff(q_BD, 16, 24))
    step = sampled_ad.EvalUniquePeriodicDiscreteUpdate(context_ad).get_vector(0).CopyToVector()
    np.testing.assert_array_equal(
        ExtractValue(step).ravel(),
        sampled.EvalUniquePeriodicDiscreteUpdate(context).get_vector(0).CopyToVector(),
    )
    zeros = np.zeros((8, 8))
    np.testing.assert_array_equal(
        ExtractGradient(step), np.block([[Phi, zeros, Gamma], [C_bar, zeros, D_bar]])
    )


def test_the_autodiff_reference_is_the_float_reference():
    q0 = DualQuaternion.from_pose(Quaternion.from_euler321(0.3, -0.2, 0.1), r_I=[1, 2, 3])
    reference = DualVelocityReference(PROFILE, q0.as_array())
    reference_ad = reference.ToAutoDiffXd()
    q = random_pose(np.random.default_rng(7))
    t = 3.7
    context = reference.CreateDefaultContext()
    context.SetTime(t)
    context.SetContinuousState(q)
    context_ad = reference_ad.CreateDefaultContext()
    context_ad.SetTime(AutoDiffXd(t, [1.0] + [0.0] * 8))
    context_ad.SetContinuousState(autodiff(q, 1, 9))
    np.testing.assert_array_equal(
        ExtractValue(context_ad.get_continuous_state_vector().CopyToVector()).ravel(),
        q,
    )
    for port in ("dual_velocity", "dual_acceleration"):
        out = reference_ad.GetOutputPort(port).Eval(context_ad)
        np.testing.assert_array_equal(
            ExtractValue(out).ravel(), reference.GetOutputPort(port).Eval(context)
        )
    # d(dual velocity)/dt is the dual acceleration output.
    np.testing.assert_allclose(
        ExtractGradient(reference_ad.GetOutputPort("dual_velocity").Eval(context_ad))[:, 0],
        PROFILE.dual_acceleration(t),
        rtol=0.0,
        atol=1e-15,
    )
    xdot = reference_ad.EvalTimeDerivatives(context_ad).CopyToVector()
    np.testing.assert_array_equal(
        ExtractValue(xdot).ravel(), reference.EvalTimeDerivatives(context).CopyToVector()
    )
    # dq'/dq = 1/2 [.]^R of the dual velocity: the Jacobian of the bilinear Eq. (51).
    w = PROFILE.dual_velocity(t)
    np.testing.assert_allclose(
        ExtractGradient(xdot)[:, 1:],
        central_jacobian(lambda x: 0.5 * dq_mul(x, six_to_dq(w)), q),
        rtol=0.0,
        atol=1e-9,
    )


@pytest.mark.parametrize("seed", RNG_SEEDS)
def test_the_autodiff_chaser_plant_is_the_float_plant(seed):
    """The plant's diagram (MultibodyPlant, the dual-quaternion state and the force
    conversion) converted: same pose, dual velocity and state derivative, and the
    derivative's Jacobian in the state and the dual force that central differences give."""
    rng = np.random.default_rng(seed)
    plant = ChaserPlant(MASS, INERTIA)
    plant_ad = plant.ToAutoDiffXd()
    q = rng.normal(size=4)
    x = np.concatenate((q / np.linalg.norm(q), rng.normal(size=9)))
    f = rng.normal(size=6)

    def float_eval(z):
        context = plant.CreateDefaultContext()
        context.SetContinuousState(z[:13])
        plant.GetInputPort("dual_force").FixValue(context, z[13:])
        return (
            plant.EvalTimeDerivatives(context).CopyToVector(),
            plant.GetOutputPort("pose").Eval(context).copy(),
            plant.GetOutputPort("dual_velocity").Eval(context).copy(),
        )

    z0 = np.concatenate((x, f))
    context = plant_ad.CreateDefaultContext()
    context.SetContinuousState(autodiff(x, 0, 19))
    plant_ad.GetInputPort("dual_force").FixValue(context, autodiff(f, 13, 19))
    xdot = plant_ad.EvalTimeDerivatives(context).CopyToVector()
    outputs = [xdot] + [plant_ad.GetOutputPort(p).Eval(context) for p in ("pose", "dual_velocity")]
    for k, (found, expected) in enumerate(zip(outputs, float_eval(z0), strict=True)):
        np.testing.assert_allclose(ExtractValue(found).ravel(), expected, rtol=0.0, atol=1e-14)
        fd = central_jacobian(lambda z, k=k: float_eval(z)[k], z0)
        np.testing.assert_allclose(ExtractGradient(found), fd, rtol=0.0, atol=1e-8)


# The algebra on AutoDiffXd arrays: the float values, and the derivatives.

UNARY = {
    "dq_conj": dq_conj,
    "dq_swap": dq_swap,
    "dq_sc": dq_sc,
    "dq_vec": dq_vec,
    "dq_to_six": dq_to_six,
    "dq_normalize": dq_normalize,
    "dq_translation_in_parent": dq_translation_in_parent,
    "dq_translation_in_body": dq_translation_in_body,
    "dq_left_matrix": lambda a: dq_left_matrix(a).ravel(),
    "dq_cross_matrix": lambda a: dq_cross_matrix(a).ravel(),
    "quat_cross_matrix": lambda a: quat_cross_matrix(a[:4]).ravel(),
    "quat_to_rotation": lambda a: quat_to_rotation(a[:4]).ravel(),
    "six_to_dq": lambda a: six_to_dq(a[:6]),
    "dq_from_vector_parts": lambda a: dq_from_vector_parts(0.3 * a[:6]),
    "dq_from_pose_r_I": lambda a: dq_from_pose(a[:4], r_I=a[4:7]),
    "dq_from_pose_r_B": lambda a: dq_from_pose(a[:4], r_B=a[4:7]),
}
BINARY = {
    "dq_mul": dq_mul,
    "dq_dot": dq_dot,
    "dq_cross": dq_cross,
    "quat_mul": lambda a, b: quat_mul(a[:4], b[:4]),
    "dual_vector_in_child": lambda a, b: dual_vector_in_child(a, b[:6]),
}


@pytest.mark.parametrize("name", sorted(UNARY))
def test_unary_algebra_on_autodiff_keeps_values_and_differentiates(name):
    f = UNARY[name]
    a = random_pose(np.random.default_rng(11))
    expected = f(a)
    assert expected.dtype == np.float64  # the float path stays float
    out = f(autodiff(a, 0, 8))
    np.testing.assert_array_equal(ExtractValue(out).ravel(), expected)
    np.testing.assert_allclose(ExtractGradient(out), central_jacobian(f, a), rtol=0.0, atol=1e-8)


@pytest.mark.parametrize("name", sorted(BINARY))
def test_binary_algebra_on_autodiff_keeps_values_and_differentiates(name):
    f = BINARY[name]
    rng = np.random.default_rng(12)
    a, b = random_pose(rng), rng.normal(size=8)
    expected = f(a, b)
    assert expected.dtype == np.float64
    out = f(autodiff(a, 0, 16), autodiff(b, 8, 16))
    np.testing.assert_array_equal(ExtractValue(out).ravel(), expected)
    fd = central_jacobian(lambda z: f(z[:8], z[8:]), np.concatenate((a, b)))
    np.testing.assert_allclose(ExtractGradient(out), fd, rtol=0.0, atol=1e-8)


def test_the_product_jacobian_is_the_left_matrix_exactly():
    """d(a b)/db = [a]^L (Eq. 38): the product is bilinear, so AutoDiffXd gives it exactly."""
    rng = np.random.default_rng(13)
    a, b = random_pose(rng), rng.normal(size=8)
    out = dq_mul(a, autodiff(b, 0, 8))
    np.testing.assert_array_equal(ExtractGradient(out), dq_left_matrix(a))


def test_a_converted_loop_is_independent_of_the_original():
    """ToAutoDiffXd copies the systems: the float loop still runs as before afterwards."""
    s = constant_reference_scenario()
    diagram = build_linear_analysis_loop(s)
    context = equilibrium_context(diagram)
    before = diagram.EvalTimeDerivatives(context).CopyToVector()
    diagram.ToAutoDiffXd()
    np.testing.assert_array_equal(diagram.EvalTimeDerivatives(context).CopyToVector(), before)


def test_the_diagram_script_linearises_the_converged_loop(capsys):
    """diagrams/linearize_closed_loop.py, shortened to 120 s (the slowest pole decays as
    exp(-0.2 t): the simulated state is ~1e-9 from the equilibrium)."""
    spec = importlib.util.spec_from_file_location(
        "linearize_closed_loop", ROOT / "diagrams" / "linearize_closed_loop.py"
    )
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    poles = script.main(["--duration", "120"])
    out = capsys.readouterr().out
    assert "rotation y (I = 0.63 kg m^2)" in out and "translation z (m = 1 kg)" in out
    expected = hand_derived_poles(MASS, np.diag(INERTIA), 0.2, 0.4)
    assert match(poles["hand"], expected) <= 1e-15
    assert match(poles["linearize"], expected) <= 1e-9
    # A first-order Taylor expansion ~1e-9 away from the equilibrium: poles within ~1e-8.
    assert match(poles["taylor"], expected) <= 1e-6


def test_the_diagram_script_linearises_the_converged_velocity_free_loop(capsys):
    """The same script on Eq. (82) with kf = 1, shortened to 120 s (the slowest pole decays
    as exp(-0.265 t))."""
    spec = importlib.util.spec_from_file_location(
        "linearize_closed_loop", ROOT / "diagrams" / "linearize_closed_loop.py"
    )
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    poles = script.main(["--duration", "120", "--scenario", str(SCENARIOS["theorem_2_kf1"])])
    out = capsys.readouterr().out
    assert "kf = 1.0" in out and "filter scalar entries" in out
    expected = hand_derived_velocity_free_poles(MASS, np.diag(INERTIA), 0.2, 0.4, 1.0)
    assert match(poles["hand"], expected) <= 1e-12
    assert match(poles["linearize"], expected) <= 1e-9
    assert match(poles["taylor"], expected) <= 1e-6
