"""The diagram of a ``kind: quadrotor`` scenario: per controller a station and its flight
computer, one reference for all, loggers and a run monitor.

::

    reference ─► <c>_flight_computer ────────── duty ──────────► <c>_station
                  ▲ (law ─► yaw prefilter ─► Eq. 16^-1              │ (motors ─► MultibodyPlant
                  │  ─► thrust limits ─► duty [─► hold])            │  ◄─ rotor aerodynamics)
                  └──────────── body_state, rotor_speed ────────────┘
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from dqdrake.quadrotor.flight_computer import QuadrotorFlightComputer
from dqdrake.quadrotor.scenario.schema import (
    AccelerationTarget,
    PositionSteps,
    QuadrotorScenario,
    prefix,
)
from dqdrake.quadrotor.station import QuadrotorStation
from dqdrake.systems import add_log_monitor, add_logs
from dqdrake.units import DEG

# The logged output ports of each flight computer and each station (log names: <prefix><port>).
FLIGHT_COMPUTER_LOGS = ("wrench_command", "thrust_command", "desired_attitude", "attitude_error")
STATION_LOGS = ("body_state", "rotor_speed", "thrust", "motor_torque")


def reference_samples(r, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """(breaks, (10, N) samples) of the piecewise-constant reference [r_ref, v_ref, a_ref,
    psi_ref] (zero-order hold; the last sample repeats the last set point)."""
    if isinstance(r, AccelerationTarget):
        value = np.concatenate((np.zeros(6), r.acceleration, [r.yaw_deg * DEG]))
        return np.array([0.0, duration]), np.column_stack((value, value))
    points = [(0.0, r.position_0, r.yaw_0_deg)] + [(s.time, s.position, s.yaw_deg) for s in r.steps]
    values = [np.concatenate((p, np.zeros(6), [y * DEG])) for _, p, y in points]
    breaks = [t for t, _, _ in points]
    breaks.append(max(duration, breaks[-1]) + 1.0)
    values.append(values[-1])
    return np.array(breaks), np.column_stack(values)


def add_reference(builder: DiagramBuilder, r, duration: float):
    """The reference source named ``reference``: constant for an acceleration target, a
    zero-order hold of the set points for position steps."""
    breaks, samples = reference_samples(r, duration)
    if isinstance(r, AccelerationTarget):
        source = ConstantVectorSource(samples[:, 0])
    else:
        source = TrajectorySource(PiecewisePolynomial.ZeroOrderHold(breaks, samples))
    return builder.AddNamedSystem("reference", source)


def build_diagram(s: QuadrotorScenario) -> Diagram:
    """The Diagram of the module docstring, with ``log_<prefix><signal>`` sinks; each station
    starts in ``s.initial_state``."""
    builder = DiagramBuilder()
    reference = add_reference(builder, s.reference, s.simulation.duration)
    logged = {"reference": reference.get_output_port()}
    for c in s.controllers:
        p = prefix(c)
        flight_computer = builder.AddNamedSystem(
            f"{p}flight_computer",
            QuadrotorFlightComputer(
                c, s.vehicle, s.control_rate_hz, isinstance(s.reference, PositionSteps)
            ),
        )
        station = builder.AddNamedSystem(
            f"{p}station", QuadrotorStation(s.vehicle, s.initial_state)
        )
        builder.Connect(reference.get_output_port(), flight_computer.GetInputPort("reference"))
        builder.Connect(flight_computer.GetOutputPort("duty"), station.GetInputPort("duty"))
        for name in ("body_state", "rotor_speed"):
            builder.Connect(station.GetOutputPort(name), flight_computer.GetInputPort(name))
        logged |= {p + name: flight_computer.GetOutputPort(name) for name in FLIGHT_COMPUTER_LOGS}
        logged |= {p + name: station.GetOutputPort(name) for name in STATION_LOGS}
    add_log_monitor(builder, add_logs(builder, logged, s.simulation.log_period),
                    s.simulation.log_period)  # fmt: skip
    return builder.Build()
