"""The InertiaFreePoseTracker system against its functional core (Eqs. 158-161)."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Integrator

from dqdrake.algebra import (
    DualQuaternion,
    Quaternion,
    dq_from_pose,
    dual_inertia_from_vector,
    quat_exp,
)
from dqdrake.control.inertia_free import (
    EnvironmentModel,
    InertiaFreeGains,
    adaptation_rates,
    disturbance_rate_from_floats,
    dual_force_from_floats,
    gravity_free_dual_force,
    gravity_free_rates,
    gravity_free_terms,
    inertia_free_dual_force,
    mass_inertia_rate_from_floats,
    tracking_floats,
)
from dqdrake.control.inertia_free_tracker import (
    InertiaFreePoseTracker,
    SampledInertiaFreePoseTracker,
)
from dqdrake.dynamics import error_dual_quaternion
from dqdrake.orbit.elements import MOLNIYA
from tests.override_lookups import counting_lookups

I3 = np.eye(3)
GAINS = InertiaFreeGains(0.1 * I3, 0.25 * I3, 15 * I3, 15 * I3, 100 * np.eye(7), 0.8 * I3, 0.8 * I3)
r_I, _ = MOLNIYA.to_state()
Q_BI = DualQuaternion.from_pose(Quaternion.from_euler321(0.2, 0.3, -0.4), r_I=r_I).as_array()
Q_DI = DualQuaternion.from_pose(
    Quaternion.from_euler321(-0.1, 0.2, 0.1), r_I=r_I + np.array([3.0, -2.0, 1.0])
).as_array()
W_BI = np.array([0.01, -0.02, 0.005, 100.0, 1500.0, -300.0])
W_DI = np.array([0.0, 0.0, 1e-4, 100.1, 1499.0, -300.2])
WDOT_DI = np.array([0.0, 1e-7, 0.0, 0.3, -0.2, 0.1])
V_M_0 = np.array([10.0, 0.1, 0.2, 12.0, 0.3, 11.0, 50.0])
F_D_0 = np.full(6, 0.001)


def _tracker(**kwargs):
    tracker = InertiaFreePoseTracker(GAINS, EnvironmentModel(), V_M_0, F_D_0, **kwargs)
    context = tracker.CreateDefaultContext()
    for name, value in [
        ("pose", Q_BI),
        ("dual_velocity", W_BI),
        ("reference_pose", Q_DI),
        ("reference_dual_velocity", W_DI),
        ("reference_dual_acceleration", WDOT_DI),
    ]:
        tracker.GetInputPort(name).FixValue(context, value)
    return tracker, context


def test_tracker_wires_eq_158_and_the_adaptation_laws():
    tracker, context = _tracker()
    args = (error_dual_quaternion(Q_BI, Q_DI), W_BI, W_DI, WDOT_DI, Q_BI[:4], r_I)
    expected_force = inertia_free_dual_force(
        dual_inertia_from_vector(V_M_0), F_D_0, GAINS, EnvironmentModel(), *args
    )
    np.testing.assert_allclose(
        tracker.GetOutputPort("dual_force").Eval(context), expected_force, rtol=1e-12
    )
    dv, df = adaptation_rates(GAINS, EnvironmentModel(), *args)
    np.testing.assert_allclose(
        tracker.EvalTimeDerivatives(context).CopyToVector(), np.concatenate((dv, df)), rtol=1e-12
    )
    np.testing.assert_array_equal(
        tracker.GetOutputPort("mass_inertia_estimate").Eval(context), V_M_0
    )


def test_nonadaptive_and_frozen_trackers_hold_their_estimates():
    for kwargs in ({"adaptive": False}, {"freeze_until": 10.0}):
        tracker, context = _tracker(**kwargs)
        np.testing.assert_array_equal(tracker.EvalTimeDerivatives(context).CopyToVector(), 0.0)
    tracker, context = _tracker(freeze_until=10.0)
    context.SetTime(10.0)
    assert np.any(tracker.EvalTimeDerivatives(context).CopyToVector() != 0.0)


def _rates():
    """d/dt [v(M_hat), f_d_hat] of Eqs. (160)-(161) from the core, for the fixed inputs."""
    args = (error_dual_quaternion(Q_BI, Q_DI), W_BI, W_DI, WDOT_DI, Q_BI[:4], r_I)
    dv, df = adaptation_rates(GAINS, EnvironmentModel(), *args)
    return np.concatenate((dv, df))


def test_discrete_tracker_advances_the_estimates_by_one_period_of_the_rates():
    # period > 0: the estimates are discrete state and each tick adds period x the rates of the
    # held inputs (the exact integral over the cycle, the rates not depending on the estimates).
    tracker, context = _tracker(period=0.01)
    assert context.num_continuous_states() == 0 and context.num_discrete_state_groups() == 1
    x0 = np.concatenate((V_M_0, F_D_0))
    rates = _rates()
    assert np.all(rates != 0.0)  # every estimate moves
    update = tracker.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector()
    np.testing.assert_allclose(update, x0 + 0.01 * rates, rtol=1e-14)
    context.SetDiscreteState(update)
    np.testing.assert_array_equal(
        tracker.GetOutputPort("mass_inertia_estimate").Eval(context), update[:7]
    )
    np.testing.assert_array_equal(
        tracker.GetOutputPort("disturbance_estimate").Eval(context), update[7:]
    )
    args = (error_dual_quaternion(Q_BI, Q_DI), W_BI, W_DI, WDOT_DI, Q_BI[:4], r_I)
    np.testing.assert_allclose(
        tracker.GetOutputPort("dual_force").Eval(context),
        inertia_free_dual_force(
            dual_inertia_from_vector(update[:7]), update[7:], GAINS, EnvironmentModel(), *args
        ),
        rtol=1e-12,
    )


def test_discrete_tracker_holds_what_the_continuous_one_holds():
    # A known disturbance is not adapted; before freeze_until nothing is.
    tracker, context = _tracker(period=0.01, adapt_disturbance=False)
    update = tracker.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector()
    np.testing.assert_allclose(update[:7], V_M_0 + 0.01 * _rates()[:7], rtol=1e-14)
    np.testing.assert_array_equal(update[7:], F_D_0)
    tracker, context = _tracker(period=0.01, freeze_until=10.0)
    update = tracker.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector()
    np.testing.assert_array_equal(update, np.concatenate((V_M_0, F_D_0)))


def test_discrete_tracker_leads_the_continuous_one_by_the_rest_of_the_cycle():
    # Inputs held: the continuous estimates are x0 + t rates; the discrete ones, ticked at
    # 0, 0.01, ..., are x0 + (k + 1) 0.01 rates on [k 0.01, (k + 1) 0.01): equal at the ticks
    # (AdvanceTo(0.05) runs the ticks before 0.05), one cycle's remainder ahead between them.
    rates = _rates()
    x0 = np.concatenate((V_M_0, F_D_0))
    for t, lead in ((0.05, 0.0), (0.045, 0.005)):
        estimates = []
        for period in (0.0, 0.01):
            tracker, context = _tracker(period=period)
            simulator = Simulator(tracker, context)
            simulator.AdvanceTo(t)
            estimates.append(
                np.concatenate(
                    [
                        tracker.GetOutputPort(p).Eval(context)
                        for p in ("mass_inertia_estimate", "disturbance_estimate")
                    ]
                )
            )
        continuous, discrete = estimates
        np.testing.assert_allclose(continuous, x0 + t * rates, rtol=1e-12)
        scale = np.abs(continuous).max()  # the mass estimate, 2.4e5 (its rate is 4.8e6 /s)
        np.testing.assert_allclose(
            discrete - continuous, lead * rates, rtol=1e-6, atol=1e-12 * scale
        )


def test_platform_tick_matches_the_product_form_along_a_sequence():
    # The platform's tracker (§6.7.4 gains, no gravitational terms, f_d held), ticked at 100 Hz
    # on seeded 5-DOF inputs near the reference; the product form of the law (a verbatim copy
    # of it) on the same inputs and estimates gives the update and the force to 1e-12.
    import inertia_free_reference as ref
    from inertia_free_states import platform_state

    from dqdrake.algebra import dq_translation_in_parent
    from dqdrake.platform.control_law import make_inertia_free_tracker, platform_law

    law = dc.replace(platform_law(), K_r=0.74, K_q=0.2, K_v=84.37, K_omega=15.0, K_i=500.0)
    law.check()
    tracker = make_inertia_free_tracker(law, on_after=0.5)
    g = tracker._gains
    gains = ref.InertiaFreeGains(g.K_r, g.K_q, g.K_v, g.K_omega, g.K_i, g.K_f, g.K_tau)
    model = ref.EnvironmentModel(False, False, False)
    context = tracker.CreateDefaultContext()
    names = ("pose", "reference_pose", "dual_velocity", "reference_dual_velocity",
             "reference_dual_acceleration")  # fmt: skip
    rng = np.random.default_rng(5)
    x = context.get_discrete_state_vector().CopyToVector()
    for k in range(300):
        context.SetTime(0.01 * k)
        q_BI, q_DI, w_BI, w_DI, wdot_DI, *_ = platform_state(rng)
        for name, value in zip(names, (q_BI, q_DI, w_BI, w_DI, wdot_DI), strict=True):
            tracker.GetInputPort(name).FixValue(context, value)
        args = (error_dual_quaternion(q_BI, q_DI), w_BI, w_DI, wdot_DI, q_BI[:4],
                dq_translation_in_parent(q_BI))  # fmt: skip
        terms = ref.tracking_terms(gains, model, *args)
        expected = x.copy()
        if 0.01 * k >= 0.5:  # adapting after on_after; f_d_hat held
            expected[:7] += 0.01 * ref.adaptation_rates_from_terms(gains, model, terms)[0]
        update = tracker.EvalUniquePeriodicDiscreteUpdate(context).get_vector().CopyToVector()
        np.testing.assert_allclose(update, expected, rtol=1e-12, atol=1e-12)
        context.SetDiscreteState(update)
        x = update
        force = ref.dual_force_from_terms(dual_inertia_from_vector(x[:7]), x[7:], gains, model,
                                          terms)  # fmt: skip
        np.testing.assert_allclose(
            tracker.GetOutputPort("dual_force").Eval(context),
            force,
            rtol=0,
            atol=1e-12 * max(1.0, np.abs(force).max()),
        )
    assert np.abs(x[:7]).max() > 1.0  # the estimates moved


def test_orbit_tracker_matches_the_product_form():
    # Continuous adaptation with every gravitational term (the orbit scenarios' tracker): the
    # derivatives and the force against the product form.
    import inertia_free_reference as ref

    from dqdrake.algebra import dq_translation_in_parent

    tracker, context = _tracker()
    gains = ref.InertiaFreeGains(*(getattr(GAINS, n) for n in ("K_r", "K_q", "K_v", "K_omega",
                                                               "K_i", "K_f", "K_tau")))  # fmt: skip
    model = ref.EnvironmentModel()
    args = (error_dual_quaternion(Q_BI, Q_DI), W_BI, W_DI, WDOT_DI, Q_BI[:4],
            dq_translation_in_parent(Q_BI))  # fmt: skip
    terms = ref.tracking_terms(gains, model, *args)
    force = ref.dual_force_from_terms(dual_inertia_from_vector(V_M_0), F_D_0, gains, model, terms)
    np.testing.assert_allclose(
        tracker.GetOutputPort("dual_force").Eval(context),
        force,
        rtol=0,
        atol=1e-12 * np.abs(force).max(),
    )
    dv, df = ref.adaptation_rates_from_terms(gains, model, terms)
    derivatives = tracker.EvalTimeDerivatives(context).CopyToVector()
    np.testing.assert_allclose(derivatives[:7], dv, rtol=0, atol=1e-12 * np.abs(dv).max())
    np.testing.assert_allclose(derivatives[7:], df, rtol=0, atol=1e-12 * np.abs(df).max())


def _derivative_lookups(cls, **kwargs) -> int:
    """How often pybind11 looks DoCalcTimeDerivatives up on a tracker of class ``cls`` over 20
    derivative evaluations of a diagram with continuous state (an Integrator beside it)."""

    Counting = counting_lookups(cls, "DoCalcTimeDerivatives")
    builder = DiagramBuilder()
    tracker = builder.AddSystem(Counting(GAINS, EnvironmentModel(), V_M_0, F_D_0, **kwargs))
    integrator = builder.AddSystem(Integrator(1))
    builder.Connect(builder.AddSystem(ConstantVectorSource([1.0])).get_output_port(),
                    integrator.get_input_port())  # fmt: skip
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    tracker_context = tracker.GetMyMutableContextFromRoot(context)
    inputs = (Q_BI, W_BI, Q_DI, W_DI, WDOT_DI)  # in the tracker's port order
    for index, value in enumerate(inputs):
        tracker.get_input_port(index).FixValue(tracker_context, value)
    derivatives = diagram.AllocateTimeDerivatives()
    for _ in range(20):
        diagram.CalcTimeDerivatives(context, derivatives)
    return Counting.lookups


def test_a_sampled_tracker_is_not_asked_for_time_derivatives_in_python():
    assert type(InertiaFreePoseTracker(GAINS, EnvironmentModel(), V_M_0, F_D_0, period=0.01)) is (
        SampledInertiaFreePoseTracker
    )
    assert type(InertiaFreePoseTracker(GAINS, EnvironmentModel(), V_M_0, F_D_0)) is (
        InertiaFreePoseTracker
    )
    assert _derivative_lookups(SampledInertiaFreePoseTracker, period=0.01) <= 1
    assert _derivative_lookups(InertiaFreePoseTracker) >= 20  # the continuous one is asked


@pytest.mark.parametrize("diagonal", [True, False], ids=["diagonal_gains", "full_gains"])
def test_the_gravity_free_kernels_are_the_float_path_bit_for_bit(diagonal):
    # Scalar arithmetic only (no BLAS): the same bits on any machine.
    rng = np.random.default_rng(16)
    model = EnvironmentModel(False, False, False)

    def gain():
        if diagonal:
            return np.diag(rng.uniform(0.5, 2.0, 3))
        A = rng.normal(size=(3, 3))
        return A @ A.T + np.eye(3)

    for _ in range(200):
        g = InertiaFreeGains(gain(), gain(), gain(), gain(), np.diag(rng.uniform(0.1, 1.0, 7)),
                             gain(), gain())  # fmt: skip
        q_BI, q_DI = (dq_from_pose(quat_exp(rng.normal(size=3)), r_I=rng.normal(size=3))
                      for _ in range(2))  # fmt: skip
        w, w_D, wdot_D, v_M, f_d = (rng.normal(size=n) for n in (6, 6, 6, 7, 6))
        t = tracking_floats(g, model, q_BI, q_DI, w, w_D, wdot_D)
        terms = gravity_free_terms(q_BI, q_DI, w, w_D, wdot_D, g._K_q, g._K_r)
        expected = [t.w_BI_B, t.w_DI_B, t.w_BD_B, t.s, t.wdot_DI_B, t.rate, t.pose_feedback,
                    t.feedforward]  # fmt: skip
        assert np.array_equal(terms, np.concatenate(expected))
        assert np.array_equal(
            gravity_free_dual_force(terms, v_M, f_d, g._K_v, g._K_omega),
            dual_force_from_floats(v_M, f_d, g, model, t),
        )
        dv, df = gravity_free_rates(terms, g._K_i, g._K_f, g._K_tau)
        assert np.array_equal(dv, mass_inertia_rate_from_floats(g, model, t))
        assert np.array_equal(df, disturbance_rate_from_floats(g, t))
