"""The ``kind: quadrotor`` scenarios (seed 001): schema, validation, diagram, metrics, outputs.

A scenario holds the vehicle (:class:`QuadrotorParameters`), its initial state, a reference
(``!PositionSteps``: hover set points; ``!AccelerationTarget``: a constant target acceleration
and heading, i.e. a constant Q_d from Eqs. 21-24, without position feedback) and a list of
controllers. Each controller flies its own quadrotor from the same initial state on the same
reference; its logs and metrics are prefixed with its name (none for a single unnamed one).

Diagram::

    reference ─► <c>_controller ─────────── duty ──────────► <c>_quadrotor
                  ▲ (law ─► yaw prefilter ─► Eq. 16^-1             │ (motors ─► MultibodyPlant
                  │  ─► thrust limits ─► duty [─► hold])           │  ◄─ rotor aerodynamics)
                  └──────────── body_state, rotor_speed ───────────┘
"""

import dataclasses as dc
import math
from pathlib import Path
from typing import Union

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from dqdrake.quadrotor.control import ATTITUDE_ERRORS, COMPOSITIONS, THRUST_LAWS
from dqdrake.quadrotor.controller import ControlLaw, FlightController
from dqdrake.quadrotor.parameters import QuadrotorParameters
from dqdrake.quadrotor.plant import QuadrotorPlant
from dqdrake.scenario.kinds import ScenarioKind, register_kind
from dqdrake.scenario.schema import (
    ScenarioError,
    Simulation,
    _positive,
    _unit_quaternion,
    _validate_simulation,
    _vector,
    validate_header,
)


@dc.dataclass
class QuadrotorInitialState:
    """Airframe pose and velocity at t = 0 (rotors at the hover speed omega_0)."""

    r_BI_I: np.ndarray = dc.field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    q_BI: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    omega_BI_B: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    v_BI_I: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))


@dc.dataclass
class PositionStep:
    """From ``time`` [s] on, hold ``position`` [m] in I at heading ``yaw_deg``."""

    time: float = 0.0
    position: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    yaw_deg: float = 0.0


@dc.dataclass
class PositionSteps:
    """Hover set points: ``position_0`` / ``yaw_0_deg`` until the first step, then each step.
    A step settles when |r - r_ref| stays within ``tolerance_m`` before the next one; the
    altitude is held when |z - z_ref| stays within ``altitude_tolerance_m`` throughout."""

    position_0: np.ndarray = dc.field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    yaw_0_deg: float = 0.0
    steps: list[PositionStep] = dc.field(default_factory=list)
    tolerance_m: float = 0.05
    altitude_tolerance_m: float = 0.05


@dc.dataclass
class AccelerationTarget:
    """A constant target acceleration [x'', y'', z''] (m/s^2, in I) and heading: Q_d of
    Eqs. (21)-(24) is constant; no position feedback. Metrics on the error angle use
    ``threshold_deg`` (the "error < 1 deg" of the eigenaxis claim)."""

    acceleration: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    yaw_deg: float = 0.0
    threshold_deg: float = 1.0


_LAW = ControlLaw()


@dc.dataclass
class QuadrotorController:
    """One controller (see :class:`dqdrake.quadrotor.controller.ControlLaw`, whose defaults
    these are); gains per axis [x, y, z], per unit inertia for the attitude."""

    name: str = ""
    attitude_error: str = _LAW.attitude_error
    composition: str = _LAW.composition
    thrust_law: str = _LAW.thrust_law
    kp_position: np.ndarray = dc.field(default_factory=lambda: np.copy(_LAW.kp_position))
    kd_position: np.ndarray = dc.field(default_factory=lambda: np.copy(_LAW.kd_position))
    kp_attitude: np.ndarray = dc.field(default_factory=lambda: np.copy(_LAW.kp_attitude))
    kd_attitude: np.ndarray = dc.field(default_factory=lambda: np.copy(_LAW.kd_attitude))
    gyroscopic_compensation: bool = _LAW.gyroscopic_compensation
    yaw_reaction_compensation: bool = _LAW.yaw_reaction_compensation


@dc.dataclass
class QuadrotorScenario:
    kind: str = "quadrotor"
    name: str = ""
    description: str = ""
    seed: int = 1
    vehicle: QuadrotorParameters = dc.field(default_factory=QuadrotorParameters)
    initial_state: QuadrotorInitialState = dc.field(default_factory=QuadrotorInitialState)
    reference: Union[PositionSteps, AccelerationTarget] = dc.field(  # noqa: UP007
        default_factory=PositionSteps
    )
    controllers: list[QuadrotorController] = dc.field(default_factory=list)
    control_rate_hz: float = 0.0  # > 0: duties held at this rate
    simulation: Simulation = dc.field(default_factory=Simulation)


REQUIRED_KEYS = (
    "kind",
    "name",
    "vehicle",
    "initial_state",
    "reference",
    "controllers",
    "simulation",
)


def _choice(value: str, options: tuple[str, ...], field: str) -> None:
    if value not in options:
        raise ScenarioError(f"{field} must be one of {', '.join(options)}, got {value!r}")


def _validate_vehicle(p: QuadrotorParameters) -> None:
    from dqdrake.algebra import check_mass_properties

    for field in dc.fields(p):
        if field.name != "inertia":
            _positive(getattr(p, field.name), f"vehicle.{field.name}")
    p.inertia = _vector(p.inertia, 3, "vehicle.inertia")
    try:
        check_mass_properties(p.mass, p.J, name="vehicle.inertia")
    except ValueError as error:
        raise ScenarioError(str(error)) from None
    if not p.omega_max > p.omega_0:
        raise ScenarioError(
            f"vehicle.omega_max must exceed the hover speed omega_0 = {p.omega_0} rad/s, "
            f"got {p.omega_max}"
        )
    if p.omega_min < 0.0:
        raise ScenarioError(
            f"vehicle.n must be at least T_0 / omega_0 = {p.T_0 / p.omega_0:.4g} N s/rad (the "
            f"linearised thrust of Eq. 8 must vanish at a non-negative speed), got {p.n}"
        )
    m_a, J_a = p.airframe_mass_properties()
    if m_a <= 0.0:
        raise ScenarioError(
            f"vehicle.rotor_mass: four rotors of {p.rotor_mass} kg leave no mass for the "
            f"airframe of a {p.mass} kg vehicle"
        )
    try:
        check_mass_properties(m_a, J_a, name="vehicle.inertia minus the rotors")
    except ValueError as error:
        raise ScenarioError(
            f"{error} (vehicle.inertia is the whole vehicle's; it must exceed the rotors' "
            "contribution)"
        ) from None


def _validate_reference(r) -> None:
    if isinstance(r, PositionSteps):
        r.position_0 = _vector(r.position_0, 3, "reference.position_0")
        _positive(r.tolerance_m, "reference.tolerance_m")
        _positive(r.altitude_tolerance_m, "reference.altitude_tolerance_m")
        previous = 0.0
        for i, step in enumerate(r.steps):
            step.position = _vector(step.position, 3, f"reference.steps[{i}].position")
            if not step.time > previous:
                raise ScenarioError(
                    f"reference.steps[{i}].time must be after {previous} s (steps in "
                    f"increasing time, after t = 0), got {step.time}"
                )
            previous = step.time
    else:
        r.acceleration = _vector(r.acceleration, 3, "reference.acceleration")
        _positive(r.threshold_deg, "reference.threshold_deg")


def _validate_controller(c: QuadrotorController, where: str) -> None:
    _choice(c.attitude_error, ATTITUDE_ERRORS, f"{where}.attitude_error")
    _choice(c.composition, COMPOSITIONS, f"{where}.composition")
    _choice(c.thrust_law, THRUST_LAWS, f"{where}.thrust_law")
    for field in ("kp_position", "kd_position", "kp_attitude", "kd_attitude"):
        gain = _vector(getattr(c, field), 3, f"{where}.{field}")
        if np.any(gain <= 0.0):
            raise ScenarioError(
                f"{where}.{field} must be three positive gains, got {gain.tolist()}"
            )
        setattr(c, field, gain)


def validate(s: QuadrotorScenario) -> QuadrotorScenario:
    """Check every field (ScenarioError naming it); arrays become numpy, quaternions unit."""
    validate_header(s, "quadrotor")
    _validate_vehicle(s.vehicle)
    x = s.initial_state
    x.r_BI_I = _vector(x.r_BI_I, 3, "initial_state.r_BI_I")
    x.q_BI = _unit_quaternion(x.q_BI, "initial_state.q_BI")
    x.omega_BI_B = _vector(x.omega_BI_B, 3, "initial_state.omega_BI_B")
    x.v_BI_I = _vector(x.v_BI_I, 3, "initial_state.v_BI_I")
    _validate_reference(s.reference)
    if not s.controllers:
        raise ScenarioError("controllers must list at least one controller")
    names = [c.name for c in s.controllers]
    for i, c in enumerate(s.controllers):
        where = f"controllers[{i}]"
        # A name prefixes its logs and metrics: only a single controller may go without one.
        if (c.name or len(s.controllers) > 1) and not c.name.isidentifier():
            raise ScenarioError(
                f"{where}.name must be an identifier (it prefixes the logs and metrics), "
                f"got {c.name!r}"
            )
        if c.name in names[:i]:
            raise ScenarioError(f"{where}.name {c.name!r} is used twice")
        _validate_controller(c, where)
    _positive(s.control_rate_hz, "control_rate_hz", allow_zero=True)
    _validate_simulation(s.simulation)
    return s


def prefix(c: QuadrotorController) -> str:
    return f"{c.name}_" if c.name else ""


def control_law(c: QuadrotorController, reference) -> ControlLaw:
    """The law of ``c``; the position loop is closed for position steps only."""
    chosen = {f.name: getattr(c, f.name) for f in dc.fields(ControlLaw) if hasattr(c, f.name)}
    return ControlLaw(position_feedback=isinstance(reference, PositionSteps), **chosen)


def reference_samples(r, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """(breaks, (10, N) samples) of the piecewise-constant reference [r_ref, v_ref, a_ref,
    psi_ref] (zero-order hold; the last sample repeats the last set point)."""
    if isinstance(r, AccelerationTarget):
        value = np.concatenate((np.zeros(6), r.acceleration, [math.radians(r.yaw_deg)]))
        return np.array([0.0, duration]), np.column_stack((value, value))
    points = [(0.0, r.position_0, r.yaw_0_deg)] + [(s.time, s.position, s.yaw_deg) for s in r.steps]
    values = [np.concatenate((p, np.zeros(6), [math.radians(y)])) for _, p, y in points]
    breaks = [t for t, _, _ in points]
    breaks.append(max(duration, breaks[-1]) + 1.0)
    values.append(values[-1])
    return np.array(breaks), np.column_stack(values)


LOGGED = {
    "controller": ("wrench_command", "thrust_command", "desired_attitude", "attitude_error"),
    "quadrotor": ("body_state", "rotor_speed", "thrust", "motor_torque"),
}


def build_diagram(s: QuadrotorScenario):
    """The Diagram of the module docstring, with ``log_<prefix><signal>`` sinks."""
    builder = DiagramBuilder()
    breaks, samples = reference_samples(s.reference, s.simulation.duration)
    if isinstance(s.reference, AccelerationTarget):
        reference = builder.AddNamedSystem("reference", ConstantVectorSource(samples[:, 0]))
    else:
        reference = builder.AddNamedSystem(
            "reference", TrajectorySource(PiecewisePolynomial.ZeroOrderHold(breaks, samples))
        )
    period = s.simulation.log_period
    log = LogVectorOutput(reference.get_output_port(), builder, period)
    log.set_name("log_reference")
    for c in s.controllers:
        p = prefix(c)
        controller = builder.AddNamedSystem(
            f"{p}controller",
            FlightController(control_law(c, s.reference), s.vehicle, s.control_rate_hz),
        )
        quadrotor = builder.AddNamedSystem(f"{p}quadrotor", QuadrotorPlant(s.vehicle))
        builder.Connect(reference.get_output_port(), controller.GetInputPort("reference"))
        builder.Connect(controller.GetOutputPort("duty"), quadrotor.GetInputPort("duty"))
        builder.Connect(
            quadrotor.GetOutputPort("body_state"), controller.GetInputPort("body_state")
        )
        builder.Connect(
            quadrotor.GetOutputPort("rotor_speed"), controller.GetInputPort("rotor_speed")
        )
        for system, signals in (
            (controller, LOGGED["controller"]),
            (quadrotor, LOGGED["quadrotor"]),
        ):
            for signal in signals:
                log = LogVectorOutput(system.GetOutputPort(signal), builder, period)
                log.set_name(f"log_{p}{signal}")
    return builder.Build()


def create_context(s: QuadrotorScenario, diagram):
    context = diagram.CreateDefaultContext()
    x = s.initial_state
    for c in s.controllers:
        quadrotor = diagram.GetSubsystemByName(f"{prefix(c)}quadrotor")
        quadrotor.set_state(context, x.q_BI, x.r_BI_I, x.omega_BI_B, x.v_BI_I)
    return context


def metrics(s: QuadrotorScenario, logs: dict, times) -> dict:
    from dqdrake.quadrotor import metrics as m

    out: dict = {}
    for c in s.controllers:
        p = prefix(c)
        x = logs[f"{p}body_state"]
        thrust = logs[f"{p}thrust"]
        values: dict = {}
        if isinstance(s.reference, AccelerationTarget):
            values.update(
                m.reorientation_metrics(
                    times,
                    x[:, 0:4],
                    x[:, 7:10],
                    logs[f"{p}desired_attitude"],
                    math.radians(s.reference.threshold_deg),
                )
            )
            values["max_altitude_error_m"] = float(np.max(np.abs(x[:, 6] - x[0, 6])))
        else:
            values.update(
                m.position_step_metrics(
                    times,
                    x[:, 4:7],
                    logs["reference"][:, 0:3],
                    [0.0] + [step.time for step in s.reference.steps],
                    s.reference.tolerance_m,
                )
            )
            values["total_rotation_angle_deg"] = math.degrees(
                m.total_rotation_angle(times, x[:, 7:10])
            )
        values["max_rotor_thrust_n"] = float(thrust.max())
        values["min_rotor_thrust_n"] = float(thrust.min())
        out.update({p + k: v for k, v in values.items()})
    return out


def write_outputs(result, s: QuadrotorScenario, out: Path, plots: bool, replay: bool) -> None:
    from dqdrake.quadrotor.plots import plot_run
    from dqdrake.quadrotor.replay import write_replay

    if plots and result.times.size:
        plot_run(result, s, out)
    if replay and result.times.size:
        write_replay(result, s, out / "replay.html")


QUADROTOR = register_kind(
    ScenarioKind(
        name="quadrotor",
        schema=QuadrotorScenario,
        required_keys=REQUIRED_KEYS,
        validate=validate,
        build_diagram=build_diagram,
        metrics=metrics,
        write_outputs=write_outputs,
    )
)
