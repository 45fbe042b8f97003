"""The platform's actuators: VSCMG servo tracking, deadzone and limits, non-operational
units, thruster valves and forces, faults, the floor slope, the wheel speed limit, and the
kinematic and IMU outputs; the plant starts at its initial state from a default context."""

import dataclasses as dc
import itertools
from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, Sine

from dqdrake.config import ConfigError
from dqdrake.platform import (
    FloorConfig,
    PlatformInitialState,
    PlatformParameters,
    PlatformPlant,
    ServoGains,
    ValveFault,
    wheel_over_speed,
)
from dqdrake.platform.floor import floor_force_I, floor_slope
from dqdrake.scenario import load_scenario, parse_scenario
from dqdrake.units import RPM
from tests.kernel_paths import kernels

SCENARIOS = Path(__file__).parents[2] / "scenarios"

OMEGA_0_RPM = np.array([1797.0, 1775.0, 1791.0, 0.0])  # §6.7.1
OMEGA_0 = OMEGA_0_RPM * RPM
GAMMA_0 = np.radians([183.25, 359.37, 124.90, 0.0])
INITIAL = PlatformInitialState(gamma_deg=np.degrees(GAMMA_0), Omega_rpm=OMEGA_0_RPM)


def make(configuration="3dof", rate=None, accel=None, valves=None, **kw):
    """The plant at the §6.7.1 gimbal angles and wheel speeds, its commands fixed, and a
    Simulator of it (its context starts at the initial state once initialised)."""
    platform = PlatformPlant(configuration=configuration, initial_state=INITIAL, **kw)
    simulator = Simulator(platform)
    context = simulator.get_mutable_context()
    inputs = {"gimbal_rate_command": rate, "wheel_acceleration_command": accel}
    for name, value in inputs.items():
        platform.GetInputPort(name).FixValue(context, np.zeros(4) if value is None else value)
    platform.GetInputPort("valve_command").FixValue(
        context, np.zeros(12) if valves is None else valves
    )
    simulator.Initialize()
    return platform, simulator


def run(simulator, t):
    simulator.AdvanceTo(t)
    return simulator.get_context()


def test_gimbal_rate_step_is_tracked_at_the_servo_bandwidth():
    # A 10 deg/s step on gimbals 1-3: second-order response with omega_b = 2 pi 10 rad/s and
    # zeta = 0.7 settles (2%) in about 4 / (zeta omega_b) = 0.09 s; the wheels' gyroscopic
    # torques on the gimbals are rejected by the loop.
    command = np.radians([10.0, -10.0, 10.0, 0.0])
    platform, simulator = make(rate=command)
    early = platform.GetOutputPort("gamma_dot").Eval(run(simulator, 0.01)).copy()
    context = run(simulator, 0.5)
    late = platform.GetOutputPort("gamma_dot").Eval(context)
    assert np.all(np.abs(early[:3]) < 0.8 * np.abs(command[:3]))  # finite bandwidth
    np.testing.assert_allclose(late[:3], command[:3], rtol=0.01)
    np.testing.assert_allclose(
        platform.GetOutputPort("gimbal_rate_command_applied").Eval(context), command
    )


@pytest.mark.parametrize("frequency_hz, low, high", [(1.0, 0.95, 1.05), (40.0, 0.25, 0.45)])
def test_gimbal_rate_sinusoid_inside_and_beyond_the_bandwidth(frequency_hz, low, high):
    # H(s) = (kd s + kp) / (s^2 + kd s + kp) from the commanded to the achieved rate: flat well
    # inside f_b = 10 Hz, rolling off as 2 zeta f_b / f above it (0.35 at 40 Hz; measured 0.36).
    builder = DiagramBuilder()
    platform = builder.AddSystem(PlatformPlant(configuration="3dof", initial_state=INITIAL))
    amplitude = np.radians([20.0, 0.0, 0.0, 0.0])
    sine = builder.AddSystem(Sine(amplitude, np.full(4, 2 * np.pi * frequency_hz), np.zeros(4)))
    builder.Connect(sine.get_output_port(0), platform.GetInputPort("gimbal_rate_command"))
    log = LogVectorOutput(platform.GetOutputPort("gamma_dot"), builder, 1e-3)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    sub = platform.GetMyMutableContextFromRoot(context)
    platform.GetInputPort("wheel_acceleration_command").FixValue(sub, np.zeros(4))
    platform.GetInputPort("valve_command").FixValue(sub, np.zeros(12))
    Simulator(diagram, context).AdvanceTo(2.0)
    data = log.FindLog(context)
    t, rate = data.sample_times(), data.data()[0]
    late = t > 1.0
    # The deadzone removes |command| < 4 deg/s, so compare peak amplitudes only.
    ratio = np.abs(rate[late]).max() / amplitude[0]
    assert low < ratio < high, ratio


def test_deadzone_limits_and_a_non_operational_unit():
    platform, simulator = make(
        rate=np.radians([3.0, 40.0, -10.0, 10.0]),
        accel=np.array([100.0, -100.0, 10.0, 10.0]),
        operational=(True, True, True, False),
    )
    context = simulator.get_context()
    applied = platform.GetOutputPort("gimbal_rate_command_applied").Eval(context)
    np.testing.assert_allclose(applied, np.radians([0.0, 25.0, -10.0, 0.0]))
    run(simulator, 1.0)
    rate = platform.GetOutputPort("gamma_dot").Eval(context)
    Omega = platform.GetOutputPort("Omega").Eval(context)
    np.testing.assert_allclose(rate, np.radians([0.0, 25.0, -10.0, 0.0]), atol=np.radians(0.1))
    # Wheel accelerations limited to 74 rad/s^2; unit 4 holds its (zero) speed.
    np.testing.assert_allclose(Omega - OMEGA_0, [74.0, -74.0, 10.0, 0.0], atol=0.5)


def test_a_wheel_over_its_speed_limit_is_the_reason_to_stop():
    platform, simulator = make(accel=np.array([74.0, 0.0, 0.0, 0.0]))
    limit = PlatformParameters().wheel_speed_limit

    def reason():
        context = simulator.get_context()
        Omega = platform.GetOutputPort("Omega").Eval(context)
        return wheel_over_speed(Omega, limit, context.get_time())

    assert reason() is None
    # From 1797 rpm at 74 rad/s^2, 3500 rpm is reached after (3500 - 1797) rpm / 74 = 2.4 s.
    run(simulator, 2.5)
    assert reason() is not None and reason().startswith("wheel 1 over speed at t=2.50 s")


def test_valve_lag_and_thrust_and_the_torque_it_produces():
    # Thruster 8 (tau = 33.3 ms, T_max 0.97 N) opened at t = 0: after one time constant the
    # thrust is 63.2% of 1.1 T_max; thruster 1 and 8's torque about CR turns the upper stage.
    p = PlatformParameters(g=0.0)
    valves = np.zeros(12)
    valves[7] = 1.0
    platform, simulator = make(valves=valves, parameters=p)
    context = run(simulator, 0.033)
    T = platform.GetOutputPort("thrust").Eval(context)
    # At a step instant, the mean of 1 - exp(-t / tau) over the coming 1 ms step (tau = 33.3
    # ms for thruster 8).
    tau, t0, h = 0.0333, 0.033, 1e-3
    mean = 1.0 - tau / h * (np.exp(-t0 / tau) - np.exp(-(t0 + h) / tau))
    assert T[7] == pytest.approx(mean * 1.1 * 0.97, rel=1e-9)
    assert np.all(np.delete(T, 7) == 0.0)
    wrench = platform.GetOutputPort("thruster_force_torque_S").Eval(context)
    np.testing.assert_allclose(wrench[:3], [0, 0, T[7]])
    np.testing.assert_allclose(wrench[3:], np.cross(p.thruster_positions[7], [0, 0, T[7]]))
    run(simulator, 1.0)
    omega = platform.GetOutputPort("omega_SI_S").Eval(context)
    # tau = r8 x [0, 0, T] = T [-0.002, 0.483, 0]: a pitch (J_S) rate. Its impulse over 1 s,
    # less the valve's rise, over the J_S moment of inertia (the wheels' gyroscopic coupling
    # turns part of it into other axes).
    J = p.upper_stage_inertia(GAMMA_0)
    h = 1.1 * 0.97 * (1.0 - 0.0333) * np.cross(p.thruster_positions[7], [0, 0, 1.0])
    assert omega[1] > 0.2 * (np.linalg.solve(J, h))[1]


def discrete_valve_lag(tau, h):
    """ValveStepInputs -> make_valve_lag, as a discrete PlatformPlant chains them: the
    diagram (its input the valve command) and the lag."""
    from dqdrake.platform.actuators import ValveStepInputs, make_valve_lag

    builder = DiagramBuilder()
    steps = builder.AddSystem(ValveStepInputs(tau, h))
    lag = builder.AddSystem(make_valve_lag(tau, h))
    builder.Connect(steps.get_output_port(), lag.get_input_port())
    builder.ExportInput(steps.get_input_port(), "valve_command")
    return builder.Build(), lag


@pytest.mark.parametrize("enabled", [True, False])
def test_the_discrete_valve_lag_takes_a_whole_open_or_closed_step_in_closed_form(enabled):
    # Over a step the valve is open throughout (f = 1), closed throughout (f = 0) or closes
    # inside it; the first two are x(h) = 1 + (x0 - 1) a and x0 a (a = e^(-h/tau)), with the
    # mean openings 1 + (x0 - 1) c and x0 c (c = tau (1 - a) / h), to rounding at any
    # opening (valve_step's general form loses x0's digits below 1 when f = 0); the third is
    # valve_step's. The lag is linear in x0: x0 a is exact where f = 0.
    from dqdrake.platform.actuators import valve_step

    tau, h = np.asarray(PlatformParameters().valve_time_constants), 2e-3
    a, c = np.exp(-h / tau), tau * (1.0 - np.exp(-h / tau)) / h
    diagram, lag = discrete_valve_lag(tau, h)
    context = diagram.CreateDefaultContext()
    lag_context = lag.GetMyMutableContextFromRoot(context)
    rng = np.random.default_rng(5)
    with kernels(enabled):
        for x0 in (rng.random(12), 1e-9 * rng.random(12), 1.0 - 1e-9 * rng.random(12)):
            f = rng.choice([0.0, 1.0], 12)
            f[:3] = rng.random(3)
            lag_context.SetDiscreteState(x0)
            diagram.get_input_port().FixValue(context, f)
            x_end = lag.EvalUniquePeriodicDiscreteUpdate(lag_context).get_value()
            mean = lag.get_output_port().Eval(lag_context)
            whole, shut = f == 1.0, f == 0.0
            np.testing.assert_allclose(x_end[whole], 1.0 + (x0[whole] - 1.0) * a[whole], atol=3e-16)
            np.testing.assert_allclose(mean[whole], 1.0 + (x0[whole] - 1.0) * c[whole], atol=3e-16)
            np.testing.assert_array_equal(x_end[shut], x0[shut] * a[shut])
            np.testing.assert_allclose(mean[shut], x0[shut] * c[shut], rtol=1e-15, atol=0.0)
            np.testing.assert_allclose(
                np.stack((x_end[:3], mean[:3])), valve_step(x0[:3], f[:3], tau[:3], h), rtol=1e-14
            )


def test_the_valve_step_inputs_kernel_is_valve_step_from_a_closed_valve():
    # Fractions inside the step, at its ends and beyond them (clipped): the kernel's libm
    # exponentials against numpy's, to rounding (openings, so absolute).
    from dqdrake.platform.actuators import ValveStepInputs

    tau, h = np.asarray(PlatformParameters().valve_time_constants), 2e-3
    system = ValveStepInputs(tau, h)
    context = system.CreateDefaultContext()
    rng = np.random.default_rng(11)
    for f in (rng.random(12), rng.choice([0.0, 1.0], 12), rng.uniform(-0.5, 1.5, 12)):
        system.get_input_port().FixValue(context, f)
        with kernels(True):
            compiled = system.get_output_port().Eval(context).copy()
        context.SetTime(context.get_time() + 1.0)  # a new evaluation
        system.get_input_port().FixValue(context, f)
        with kernels(False):
            numpy = system.get_output_port().Eval(context).copy()
        np.testing.assert_allclose(compiled, numpy, rtol=0.0, atol=1e-15)
        closed = np.clip(f, 0.0, 1.0) == 0.0
        assert np.all(compiled[:12][closed] == 0.0) and np.all(compiled[12:][closed] == 0.0)


def test_stuck_closed_valve():
    valves = np.ones(12)
    platform, simulator = make(valves=valves, valve_faults=[ValveFault(12, 0.0, 0.5)])
    assert platform.GetOutputPort("thrust").Eval(run(simulator, 0.4))[11] == 0.0
    assert platform.GetOutputPort("thrust").Eval(run(simulator, 0.8))[11] > 0.9 * 1.1 * 5.23


def test_constant_floor_slope_pushes_the_platform_downhill():
    # 2+1-DOF at rest on a slope f_x = 1e-3: CR accelerates at g f_x / sqrt(1 + f_x^2) along x.
    platform, simulator = make("2+1dof", floor=FloorConfig(slope=np.array([1e-3, 0.0])))
    context = run(simulator, 2.0)
    v = platform.GetOutputPort("v_CR_I_I").Eval(context)
    assert v[0] == pytest.approx(9.8e-3 / np.hypot(1, 1e-3) * 2.0, rel=1e-3)
    assert abs(v[1]) < 1e-6
    # A constant slope is a constant force: a library source, no Python system to visit.
    assert isinstance(platform.GetSubsystemByName("floor_slope"), ConstantVectorSource)


def test_the_floor_force_is_gravity_along_the_tangents_on_a_steep_slope():
    """Eq. (209) where the tangents' normalisation shows: f = (0.5, -0.3), m g f / sqrt(1 + f^2)
    per axis (1/n_x = 0.894, an 11% effect)."""
    f = np.array([0.5, -0.3])
    floor = FloorConfig(slope=f)
    p = PlatformParameters()
    expected = p.m_t * p.g * f / np.sqrt(1.0 + f**2)
    np.testing.assert_allclose(floor_force_I(floor, p.m_t, p.g, 0.3, -0.2)[:2], expected,
                               rtol=1e-15)  # fmt: skip
    assert floor_force_I(floor, p.m_t, p.g, 0.3, -0.2)[2] == 0.0


def test_slope_map_is_interpolated():
    # Heights on one cell [-1, 1]^2: f_x = dz/dx runs from 1e-3 at y = -1 to 3e-3 at y = 1,
    # f_y = dz/dy from 0 at x = -1 to 2e-3 at x = 1.
    z = np.array([[0.0, 2e-3], [0.0, 6e-3]])
    floor = FloorConfig(map_x=np.array([-1.0, 1.0]), map_y=np.array([-1.0, 1.0]), map_z=z)
    platform, _ = make("2+1dof", floor=floor)
    slope = platform.GetSubsystemByName("floor_slope")
    np.testing.assert_allclose(slope.slope_at(0.0, 0.3), [2.3e-3, 1e-3], rtol=1e-12)
    # Outside the grid: held at the nearest grid point's, (1, 0).
    np.testing.assert_allclose(slope.slope_at(5.0, 0.0), [2e-3, 2e-3], rtol=1e-12)


def _random_map(rng, n_x=5, n_y=4):
    """A non-uniform grid over [0, 4] x [0, 3] m and heights of the order of a mm."""
    xs = np.concatenate(([0.0], np.sort(rng.uniform(0.3, 3.7, n_x - 2)), [4.0]))
    ys = np.concatenate(([0.0], np.sort(rng.uniform(0.3, 2.7, n_y - 2)), [3.0]))
    return xs, ys, rng.normal(scale=1e-3, size=(n_y, n_x))


def _loop_work(force, xs, ys, centre, radius, sides=720):
    """The line integral of ``force`` (x, y) -> (F_x, F_y) around the polygon of ``sides``
    vertices on the circle, and the polygon's length: each side split where it crosses the
    grid's lines and each piece integrated by 3-point Gauss-Legendre (exact for the gradient
    of a piecewise bilinear height, linear along a straight piece in one cell)."""
    theta = 2.0 * np.pi * np.arange(sides) / sides
    vertices = np.asarray(centre) + radius * np.column_stack((np.cos(theta), np.sin(theta)))
    u, w = np.polynomial.legendre.leggauss(3)
    work = length = 0.0
    for p0, p1 in zip(vertices, np.roll(vertices, -1, axis=0), strict=True):
        d = p1 - p0
        cuts = [0.0, 1.0]
        for k, lines in ((0, xs), (1, ys)):
            if d[k] != 0.0:
                cuts += [(line - p0[k]) / d[k] for line in lines]
        cuts = np.unique(np.clip(cuts, 0.0, 1.0))
        for s0, s1 in itertools.pairwise(cuts):
            for u_k, w_k in zip(u, w, strict=True):
                q = p0 + d * (s0 + (s1 - s0) * (u_k + 1.0) / 2.0)
                work += w_k * (s1 - s0) / 2.0 * (np.asarray(force(*q)) @ d)
        length += np.linalg.norm(d)
    return work, length


def test_slope_map_is_the_gradient_of_the_bilinear_height():
    # Against central differences of the bilinear height (scipy's, an independent
    # interpolant) at random points inside the cells (away from the cells' edges, where the
    # gradient jumps).
    from scipy.interpolate import RegularGridInterpolator

    rng = np.random.default_rng(7)
    xs, ys, z = _random_map(rng)
    floor = FloorConfig(map_x=xs, map_y=ys, map_z=z)
    height = RegularGridInterpolator((ys, xs), z)
    h = 1e-6
    for _ in range(200):
        i, j = rng.integers(len(xs) - 1), rng.integers(len(ys) - 1)
        x = rng.uniform(xs[i] + 1e-3, xs[i + 1] - 1e-3)
        y = rng.uniform(ys[j] + 1e-3, ys[j + 1] - 1e-3)
        f_x = (height([[y, x + h]])[0] - height([[y, x - h]])[0]) / (2 * h)
        f_y = (height([[y + h, x]])[0] - height([[y - h, x]])[0]) / (2 * h)
        np.testing.assert_allclose(floor_slope(floor, x, y), [f_x, f_y], rtol=0, atol=1e-11)


def _independent_slopes(xs, ys, f_x, f_y):
    """The old map: f_x and f_y interpolated bilinearly and independently from node values."""
    from scipy.interpolate import RegularGridInterpolator

    fx, fy = (RegularGridInterpolator((ys, xs), f) for f in (f_x, f_y))
    return lambda x, y: np.array([fx([[y, x]])[0], fy([[y, x]])[0]])


def test_the_floor_force_does_no_work_around_a_closed_loop():
    # On the shipped map, around the 1.2 m circle of §6.7.4 (inside the grid). m g times the
    # slope, the height's gradient, does no work to rounding (measured: 2e-19 m g L); the seed's
    # tangent normalisation m g f / sqrt(1 + f^2) (Eq. 209) leaves a curl of relative order
    # f^2, about 1.5 twist (f_x^2 - f_y^2) (measured: 6.3e-13 m g L, 19 nJ).
    s = load_scenario(SCENARIOS / "platform_5dof_thrusters_floor_map.yaml")
    f, p = s.floor, s.platform
    mg = p.m_t * p.g
    centre, radius = [1.803, 2.151], 1.2

    def force(x, y):
        return floor_force_I(f, p.m_t, p.g, x, y)[:2]

    work, length = _loop_work(force, f.map_x, f.map_y, centre, radius)
    assert abs(work) < 1e-12 * mg * length
    work, _ = _loop_work(lambda x, y: mg * floor_slope(f, x, y), f.map_x, f.map_y, centre, radius)
    assert abs(work) < 1e-15 * mg * length
    # The test can fail: the old map, f_x and f_y bilinear and independent between corner
    # values with d f_x/dy != d f_y/dx, does work around the loop (measured: 0.71 J,
    # 2.4e-5 m g L).
    old_f_x = np.array([[0.10e-3, 0.40e-3], [0.15e-3, 0.35e-3]])
    old_f_y = np.array([[-0.35e-3, -0.20e-3], [-0.15e-3, -0.05e-3]])
    old = _independent_slopes(f.map_x, f.map_y, old_f_x, old_f_y)
    work_old, _ = _loop_work(lambda x, y: mg * old(x, y), f.map_x, f.map_y, centre, radius)
    assert abs(work_old) > 1e-6 * mg * length
    # A map of many cells, a loop crossing their edges: the slope is the height's gradient
    # (measured: 4e-18).
    xs, ys, z = _random_map(np.random.default_rng(3))
    many = FloorConfig(map_x=xs, map_y=ys, map_z=z)
    work, length = _loop_work(
        lambda x, y: floor_slope(many, x, y), xs, ys, centre=[2.0, 1.5], radius=1.3
    )
    assert abs(work) < 1e-12 * np.max(np.abs(z)) * length


def test_one_cell_has_a_constant_twist_and_the_side_height_differences_as_slopes():
    # The shipped map: one cell, dx = 3.0 m, dy = 2.7 m. f_x on the lower and upper y edges
    # and f_y on the left and right x edges are the height differences over those sides.
    f = load_scenario(SCENARIOS / "platform_5dof_thrusters_floor_map.yaml").floor
    (x0, x1), (y0, y1), z = f.map_x, f.map_y, f.map_z
    dx, dy = x1 - x0, y1 - y0
    for x in np.linspace(x0, x1, 7):
        np.testing.assert_allclose(floor_slope(f, x, y0)[0], (z[0, 1] - z[0, 0]) / dx, rtol=1e-12)
        np.testing.assert_allclose(floor_slope(f, x, y1)[0], (z[1, 1] - z[1, 0]) / dx, rtol=1e-12)
    for y in np.linspace(y0, y1, 7):
        np.testing.assert_allclose(floor_slope(f, x0, y)[1], (z[1, 0] - z[0, 0]) / dy, rtol=1e-12)
        np.testing.assert_allclose(floor_slope(f, x1, y)[1], (z[1, 1] - z[0, 1]) / dy, rtol=1e-12)
    # The twist d f_x/dy = d f_y/dx = (z11 - z10 - z01 + z00) / (dx dy), the same everywhere.
    twist = (z[1, 1] - z[1, 0] - z[0, 1] + z[0, 0]) / (dx * dy)
    rng = np.random.default_rng(5)
    for x, y in zip(rng.uniform(x0, x1, 10), rng.uniform(y0, y1, 10), strict=True):
        f_x, f_y = floor_slope(f, x, y)
        np.testing.assert_allclose(f_x, (z[0, 1] - z[0, 0]) / dx + twist * (y - y0), rtol=1e-12)
        np.testing.assert_allclose(f_y, (z[1, 0] - z[0, 0]) / dy + twist * (x - x0), rtol=1e-12)
    # The ranges the scenario's comments state [mrad], and its twist [1/m].
    np.testing.assert_allclose(
        1e3 * np.array([floor_slope(f, x0, y0), floor_slope(f, x1, y1)]),
        [[0.10, -0.35], [0.37, -0.05]],
        rtol=1e-9,
    )
    assert twist == pytest.approx(1.0e-4, rel=1e-9)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"map_x": [1.0]}, r"floor\.map_x must have at least 2 nodes"),
        ({"map_y": []}, r"floor\.map_y must have at least 2 nodes"),
        ({"map_x": [1.0, 0.5]}, r"floor\.map_x must be finite and strictly increasing"),
        ({"map_y": [0.0, 0.0]}, r"floor\.map_y must be finite and strictly increasing"),
        ({"map_z": np.zeros((3, 2))}, r"floor\.map_z must have shape .* = \(2, 2\), got \(3, 2\)"),
        ({"map_z": [[0.0, np.nan], [0.0, 0.0]]}, r"floor\.map_z must be finite"),
        ({"slope": [1e-4, 0.0]}, r"floor: give a constant slope or a height map .*, not both"),
    ],
)  # fmt: skip
def test_a_bad_height_map_is_refused_naming_the_field(change, message):
    floor = FloorConfig(
        map_x=np.array([0.0, 1.0]), map_y=np.array([0.0, 1.0]), map_z=np.zeros((2, 2))
    )
    floor = dc.replace(floor, **{k: np.asarray(v, float) for k, v in change.items()})
    with pytest.raises(ConfigError, match=message):
        floor.check()


def test_a_scenario_with_a_bad_height_map_is_refused():
    text = (SCENARIOS / "platform_5dof_thrusters_floor_map.yaml").read_text()
    with pytest.raises(ConfigError, match=r"floor\.map_x must be finite and strictly"):
        parse_scenario(text.replace("map_x: [0.5, 3.5]", "map_x: [3.5, 0.5]"))
    # The old slope corner values are no longer a key.
    with pytest.raises(ConfigError, match=r"unknown key 'floor\.map_f_x'"):
        parse_scenario(text.replace("map_z:", "map_f_x:"))


def test_kinematic_and_imu_outputs_at_rest():
    platform, simulator = make("5dof")
    context = run(simulator, 0.01)
    np.testing.assert_allclose(
        platform.GetOutputPort("q_SI").Eval(context), [1, 0, 0, 0], atol=1e-6
    )
    np.testing.assert_allclose(
        platform.GetOutputPort("r_CR_OI_I").Eval(context), [0, 0, -1.2], atol=1e-9
    )
    # At rest the IMU point does not accelerate and the gyro reads zero.
    a = platform.GetOutputPort("imu_acceleration").Eval(context)
    np.testing.assert_allclose(a, 0.0, atol=1e-3)
    np.testing.assert_allclose(
        platform.GetOutputPort("imu_angular_velocity").Eval(context), 0.0, atol=1e-5
    )
    np.testing.assert_allclose(platform.GetOutputPort("gamma").Eval(context), GAMMA_0, atol=1e-6)


def test_servo_gains_are_configurable():
    fast, sim_fast = make(
        rate=np.radians([10.0, 0, 0, 0]), servo=ServoGains(gimbal_bandwidth_hz=40)
    )
    slow, sim_slow = make(rate=np.radians([10.0, 0, 0, 0]), servo=ServoGains(gimbal_bandwidth_hz=5))
    ctx_fast, ctx_slow = run(sim_fast, 0.02), run(sim_slow, 0.02)
    assert (
        fast.GetOutputPort("gamma_dot").Eval(ctx_fast)[0]
        > slow.GetOutputPort("gamma_dot").Eval(ctx_slow)[0]
    )


def test_a_platform_run_can_be_replayed_in_meshcat():
    import logging

    from pydrake.geometry import Meshcat, MeshcatParams

    from dqdrake.platform import add_platform_visualizer

    logging.getLogger("drake").setLevel(logging.WARNING)
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    builder = DiagramBuilder()
    platform = builder.AddSystem(PlatformPlant(configuration="5dof"))
    visualizer = add_platform_visualizer(builder, platform, meshcat)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    sub = platform.GetMyMutableContextFromRoot(context)
    platform.GetInputPort("gimbal_rate_command").FixValue(sub, np.radians([10, 10, 10, 0]))
    platform.GetInputPort("wheel_acceleration_command").FixValue(sub, np.zeros(4))
    platform.GetInputPort("valve_command").FixValue(sub, np.zeros(12))
    visualizer.StartRecording()
    Simulator(diagram, context).AdvanceTo(0.5)
    visualizer.StopRecording()
    visualizer.PublishRecording()
    for path in ("upper_stage", "lower_stage", "gimbal_1", "wheel_4"):
        assert meshcat.HasPath(f"/drake/visualizer/{path}")
    assert len(meshcat.StaticHtml()) > 100_000


def test_valve_step_is_the_exact_lag_over_a_step_with_an_edge_inside():
    # Against a fine explicit integration of x' = (u - x) / tau with u = 1 then 0 at 0.3 h.
    from dqdrake.platform.actuators import valve_step

    tau, h, x0 = np.array([6.7e-3, 33.3e-3]), 1e-3, np.array([0.2, 0.9])
    x1, mean = valve_step(x0, np.array([0.3, 0.3]), tau, h)
    n = 300_000
    dt = h / n
    x, area = x0.copy(), np.zeros(2)
    for k in range(n):
        u = 1.0 if (k + 0.5) * dt < 0.3 * h else 0.0
        x_mid = x + 0.5 * dt * (u - x) / tau  # midpoint rule
        area += dt * x_mid
        x = x + dt * (u - x_mid) / tau
    np.testing.assert_allclose(x1, x, rtol=1e-9)
    np.testing.assert_allclose(mean, area / h, rtol=1e-9)
    # 0 and 1 are a closed and an open valve; one step equals two half steps.
    np.testing.assert_allclose(valve_step(x0, np.zeros(2), tau, h)[0], x0 * np.exp(-h / tau))
    half = valve_step(valve_step(x0, np.ones(2), tau, h / 2)[0], np.ones(2), tau, h / 2)[0]
    np.testing.assert_allclose(valve_step(x0, np.ones(2), tau, h)[0], half, rtol=1e-14)


def test_pwm_through_the_discrete_valves_delivers_the_commanded_impulse():
    # PWM in step mode -> the 1 ms platform: over whole carrier periods, in periodic steady
    # state, the mean thrust equals 1.1 x the commanded thrust (the lag has unit DC gain).
    from dqdrake.platform.allocation.pwm import PwmSchmitt

    p = PlatformParameters(g=0.0)
    builder = DiagramBuilder()
    platform = builder.AddSystem(PlatformPlant(p, "3dof"))
    T = np.zeros(12)
    T[[1, 4]] = [0.437 * p.T_max[1], 0.6123 * p.T_max[4]]
    pwm = builder.AddSystem(PwmSchmitt(p.T_max, step=1e-3))
    source = builder.AddSystem(ConstantVectorSource(T))
    builder.Connect(source.get_output_port(), pwm.get_input_port())
    builder.Connect(pwm.GetOutputPort("valve_command"), platform.GetInputPort("valve_command"))
    log = LogVectorOutput(platform.GetOutputPort("thrust"), builder, 1e-3)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    sub = platform.GetMyMutableContextFromRoot(context)
    for name in ("gimbal_rate_command", "wheel_acceleration_command"):
        platform.GetInputPort(name).FixValue(sub, np.zeros(4))
    Simulator(diagram, context).AdvanceTo(2.0)
    data = log.FindLog(context)
    t, thrust = data.sample_times(), data.data()
    late = (t >= 1.0 - 1e-9) & (t < 2.0 - 1e-9)  # ten whole periods, the lag settled
    np.testing.assert_allclose(thrust[[1, 4]][:, late].mean(axis=1), 1.1 * T[[1, 4]], rtol=1e-6)


def test_the_shaper_kernel_is_shape_bit_for_bit():
    # Random commands around the deadzone and the limits, their exact values, signed zeros and
    # NaN, every operational mask: the kernel's output and shape()'s, with the zeros' signs.
    from dqdrake.platform.actuators import VscmgCommandShaper
    from dqdrake.platform.multibody import make_platform_plant

    rng = np.random.default_rng(3)
    model = make_platform_plant(PlatformParameters(), "3dof", 0.0)
    special = [0.0, -0.0, np.nan]
    for mask in itertools.product((True, False), repeat=4):
        shaper = VscmgCommandShaper(model, mask)
        context = shaper.CreateDefaultContext()
        p = model.parameters
        rates = [p.gimbal_rate_deadzone, -p.gimbal_rate_deadzone, p.gimbal_rate_limit, *special]
        accels = [p.wheel_acceleration_limit, -p.wheel_acceleration_limit, *special]
        for _ in range(20):
            rate = rng.choice([*rates, *rng.normal(scale=2 * p.gimbal_rate_limit, size=3)], 4)
            accel = rng.choice(
                [*accels, *rng.normal(scale=2 * p.wheel_acceleration_limit, size=3)], 4
            )
            shaper.GetInputPort("gimbal_rate_command").FixValue(context, rate)
            shaper.GetInputPort("wheel_acceleration_command").FixValue(context, accel)
            with kernels(True):
                compiled = shaper.GetOutputPort("shaped_command").Eval(context).copy()
            expected = shaper.shape(rate, accel)
            np.testing.assert_array_equal(compiled, expected)
            np.testing.assert_array_equal(np.signbit(compiled), np.signbit(expected))
