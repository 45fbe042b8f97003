"""The diagram of a closed-loop scenario: around one reference, per loop (each branch) a
:class:`~dqdrake.orbit.ChaserStation` and the flight computer of its estimator/controller
choice, then the loggers and a run monitor::

    reference ──┬───────────────────────────────────┐
                ▼ (q_DI, for the pose sensor)       ▼
     ┌─ station ─────────────────────┐     ┌─ flight computer ─────────────────────┐
     │ chaser plant, environment,    │ ──► │ [hold | DQ-MEKF] ► controller         │ ──┐
     │ pose sensor                   │     │ ► known-environment compensation,     │   │
     └───────────────────────────────┘     │   control hold, control limit         │   │
                  ▲                        └───────────────────────────────────────┘   │
                  └─────────────────────────── f_c ◄───────────────────────────────────┘

Without a pose sensor the flight computer reads the station's true pose and dual velocity;
without an environment (§3.3.1) f_c alone drives the plant.
"""

from __future__ import annotations

from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem, OutputPort

from dqdrake.analysis.delta_v import DeltaV
from dqdrake.control.reference import DualVelocityReference, SinusoidalReference
from dqdrake.orbit.flight_computer import (
    DqMekfFlightComputer,
    HeldPoseFlightComputer,
    TruthFlightComputer,
    connect_chaser_loop,
)
from dqdrake.orbit.scenario.schema import Branch, OrbitScenario
from dqdrake.orbit.station import ChaserStation
from dqdrake.orbit.target_reference import OrbitalReference, TargetReference
from dqdrake.systems import add_log_monitor, add_logs

COMPUTER_LOGS = (
    "measured_relative_pose",
    "estimated_relative_pose",
    "estimated_relative_velocity",
    "mass_inertia_estimate",
    "disturbance_estimate",
)


def make_reference(config: SinusoidalReference | OrbitalReference) -> LeafSystem:
    """The system whose outputs are q_DI, w^D_D/I and its derivative."""
    if isinstance(config, OrbitalReference):
        return TargetReference.from_config(config)
    return DualVelocityReference.from_config(config)


def reference_signals(reference: LeafSystem) -> dict[str, OutputPort]:
    """The reference's logged outputs: reference_pose, ... (+ the target frames in orbit)."""
    signals = {f"reference_{p}": reference.GetOutputPort(p) for p in ("pose", "dual_velocity")}
    signals["reference_dual_acceleration"] = reference.GetOutputPort("dual_acceleration")
    for port in ("target_pose", "relative_pose", "relative_velocity"):
        if reference.HasOutputPort(port):
            signals[port] = reference.GetOutputPort(port)
    return signals


def make_flight_computer(s: OrbitScenario, loop: Branch, station: ChaserStation) -> Diagram:
    """The flight computer of one loop: the DQ-MEKF with its velocity-feedback law, the
    velocity-free law on held measurements, or the law alone on the truth."""
    actuation = {
        "environment": s.environment,
        "control_rate_hz": s.control_rate_hz,
        "control_limit": s.control_limit,
    }
    if loop.estimator is not None:
        return DqMekfFlightComputer(loop.controller, loop.estimator, s.body, **actuation)
    q_BD_0 = station.initial_relative_pose()
    if s.pose_sensor is not None:
        return HeldPoseFlightComputer(
            loop.controller, s.body, s.pose_sensor.rate_hz, initial_pose_error=q_BD_0, **actuation
        )
    return TruthFlightComputer(loop.controller, s.body, initial_pose_error=q_BD_0, **actuation)


def add_loop(
    builder: DiagramBuilder, s: OrbitScenario, loop: Branch, reference: LeafSystem
) -> dict[str, OutputPort]:
    """Station, flight computer and delta-v of one loop, named with the loop's prefix; returns
    the ports to log by signal name."""
    prefix = f"{loop.name}_" if loop.name else ""
    station = builder.AddNamedSystem(
        prefix + "station",
        ChaserStation(s.body, s.initial_state, reference, s.environment, s.pose_sensor, s.seed),
    )
    computer = builder.AddNamedSystem(
        prefix + "flight_computer", make_flight_computer(s, loop, station)
    )
    delta_v = builder.AddNamedSystem(prefix + "delta_v", DeltaV(s.body.mass))
    connect_chaser_loop(builder, reference, station, computer)
    f_c = computer.GetOutputPort("dual_force")
    builder.Connect(f_c, delta_v.get_input_port())
    signals = {p: computer.GetOutputPort(p) for p in COMPUTER_LOGS if computer.HasOutputPort(p)}
    signals |= {
        "pose": station.GetOutputPort("pose"),
        "dual_velocity": station.GetOutputPort("dual_velocity"),
        "dual_force": f_c,
        "delta_v": delta_v.get_output_port(),
    }
    return {prefix + name: port for name, port in signals.items()}


def build_loop_diagram(s: OrbitScenario) -> Diagram:
    """The Diagram of a closed-loop scenario: one loop, or one per branch, with ``log_*``
    loggers and a run monitor (a non-finite logged signal ends the run) at the log period.
    ``s`` is a checked scenario (:func:`~dqdrake.orbit.scenario.schema.validate`, which loading
    runs)."""
    builder = DiagramBuilder()
    reference = builder.AddNamedSystem("reference", make_reference(s.reference))
    signals = reference_signals(reference)
    for loop in s.loops():
        signals |= add_loop(builder, s, loop, reference)
    logged = add_logs(builder, signals, s.simulation.log_period)
    add_log_monitor(builder, logged, s.simulation.log_period)
    diagram = builder.Build()
    diagram.set_name(s.name)
    return diagram
