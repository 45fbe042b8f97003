"""PWM + Schmitt trigger (§6.5): mean thrust, exact edges, hysteresis, saturation."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Integrator

from dqdrake.platform.allocation.pwm import PwmSchmitt, duty_cycle, schmitt
from dqdrake.platform.parameters import PlatformParameters
from tests.kernel_paths import kernels

T_MAX = PlatformParameters().T_max


def open_time(T, duration, T_max=T_MAX, initial_on=None):
    """Integral of each valve command over [0, duration] (Drake's Integrator), with the
    commanded thrusts held."""
    builder = DiagramBuilder()
    pwm = builder.AddSystem(PwmSchmitt(T_max))
    source = builder.AddSystem(ConstantVectorSource(np.asarray(T, float)))
    integral = builder.AddSystem(Integrator(12))
    builder.Connect(source.get_output_port(), pwm.get_input_port())
    builder.Connect(pwm.GetOutputPort("valve_command"), integral.get_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    context.SetAccuracy(1e-12)
    if initial_on is not None:
        x = pwm.GetMyContextFromRoot(context).get_discrete_state_vector().CopyToVector()
        x[:12] = initial_on  # the trigger's state
        pwm.GetMyMutableContextFromRoot(context).SetDiscreteState(x)
    simulator = Simulator(diagram, context)
    simulator.AdvanceTo(duration)
    return integral.GetMyContextFromRoot(context).get_continuous_state_vector().CopyToVector()


def test_mean_thrust_over_whole_periods_equals_the_command():
    rng = np.random.default_rng(0)
    T = rng.uniform(0.11, 1.0, 12) * T_MAX  # all above T_on = 0.1 N (T_max >= 0.88 N)
    T = np.maximum(T, 0.11)
    mean = open_time(T, 1.0) / 1.0 * T_MAX  # ten whole periods
    np.testing.assert_allclose(mean, T, atol=1e-9)


def test_full_thrust_opens_the_valve_for_the_whole_period():
    T = 1.2 * T_MAX  # between T_max and T_max,LP = 1.5 T_max: duty 100%
    np.testing.assert_allclose(open_time(T, 0.5), 0.5, atol=1e-12)


def test_hysteresis_between_t_off_and_t_on():
    T = np.full(12, 0.09)  # between T_off = 0.075 and T_on = 0.1
    assert np.all(open_time(T, 0.5) == 0.0)  # starting off: stays off
    on = open_time(T, 0.5, initial_on=np.ones(12))  # starting on: stays on
    np.testing.assert_allclose(on, 0.5 * 0.09 / T_MAX, atol=1e-12)
    np.testing.assert_array_equal(
        schmitt(np.array([True, False]), np.array([0.05, 0.2]), 0.1, 0.075), [False, True]
    )


def test_edges_are_exact():
    # One thruster at 30% duty: the valve closes at 0.03 s into each period, to the isolation
    # accuracy, whatever the integrator would otherwise step.
    T = np.zeros(12)
    T[0] = 0.3 * T_MAX[0]
    t = open_time(T, 0.35)  # 3 whole periods + 0.05 s of the 4th (valve closed after 0.03)
    assert t[0] == pytest.approx(4 * 0.03, abs=1e-10)


def test_duty_cycle_is_clipped():
    np.testing.assert_allclose(
        duty_cycle(np.array([-1.0, 0.5, 2.0]), np.ones(3), np.ones(3, bool)), [0.0, 0.5, 1.0]
    )


def test_bad_thresholds_are_named():
    with pytest.raises(ValueError, match="T_off <= T_on"):
        PwmSchmitt(T_MAX, T_on=0.05, T_off=0.075)


def sampled_fractions(T, duration, step=1e-3):
    """The step-mode command at every step start over [0, duration), with the thrusts held:
    what a consumer sampling every ``step`` seconds reads (Drake's discrete update order)."""
    builder = DiagramBuilder()
    pwm = builder.AddSystem(PwmSchmitt(T_MAX, step=step))
    source = builder.AddSystem(ConstantVectorSource(np.asarray(T, float)))
    builder.Connect(source.get_output_port(), pwm.get_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    simulator = Simulator(diagram, context)
    pwm_context = pwm.GetMyContextFromRoot(context)
    rows = []
    for n in range(round(duration / step)):
        simulator.AdvanceTo(n * step)
        rows.append(pwm.GetOutputPort("valve_command").Eval(pwm_context).copy())
    return np.array(rows)


def test_step_mode_carries_each_closing_edge_in_the_fraction_of_its_step():
    # 30.5% duty: the valve closes 0.5 step into step 30 of each 100-step period.
    T = np.zeros(12)
    T[0] = 0.305 * T_MAX[0]
    T[3] = 1.2 * T_MAX[3]  # saturated: open throughout
    f = sampled_fractions(T, 0.2)
    np.testing.assert_allclose(f[:30, 0], 1.0)
    assert f[30, 0] == pytest.approx(0.5, abs=1e-9)
    np.testing.assert_allclose(f[31:100, 0], 0.0)
    np.testing.assert_allclose(f[100:130, 0], 1.0)  # the next period, from its first instant
    np.testing.assert_allclose(f[:, 3], 1.0)
    np.testing.assert_allclose(f[:, [1, 2, 4]], 0.0)
    # Whole periods: the open time is the duty cycle times the period, to rounding.
    assert f[:, 0].sum() * 1e-3 == pytest.approx(2 * 0.0305, abs=1e-12)


def test_step_mode_needs_a_step_that_divides_the_period():
    with pytest.raises(ValueError, match="divide the carrier period"):
        PwmSchmitt(T_MAX, step=0.003)


def step_fractions(enabled: bool) -> np.ndarray:
    """PwmSchmitt's open fraction of every 2 ms step over 1 s, a thrust command per 10 ms
    crossing the trigger's thresholds and saturating, with its kernel ``enabled`` or not."""
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    h, rng = 2e-3, np.random.default_rng(7)
    t = np.arange(101)[:, None] * 0.01
    rows = 0.7 * (1 + np.sin(2 * np.pi * 1.7 * t + rng.uniform(0, 6, 12))) * T_MAX
    rows = np.clip(rows + rng.normal(0.0, 0.05, rows.shape), 0.0, None)
    builder = DiagramBuilder()
    source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(t[:, 0], rows.T)))
    pwm = builder.AddSystem(PwmSchmitt(T_MAX, step=h))
    builder.Connect(source.get_output_port(), pwm.get_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    simulator = Simulator(diagram, context)
    port, pwm_context = pwm.GetOutputPort("valve_command"), pwm.GetMyContextFromRoot(context)
    fractions = []
    with kernels(enabled):
        for n in range(round(1.0 / h)):
            simulator.AdvanceTo(n * h)
            fractions.append(port.Eval(pwm_context).copy())
    return np.array(fractions)


def test_the_step_fractions_kernel_is_the_numpy_path_on_a_recorded_sequence():
    # At every step, the periods' first instants too (where the output forms the new period
    # from the command before the PWM's own event has run): the same arithmetic, bit for bit.
    compiled, numpy = step_fractions(True), step_fractions(False)
    assert ((numpy > 0.0) & (numpy < 1.0)).sum() > 50  # closing edges inside steps
    assert (numpy == 1.0).sum() > 500 and (numpy == 0.0).sum() > 500
    np.testing.assert_array_equal(compiled, numpy)
