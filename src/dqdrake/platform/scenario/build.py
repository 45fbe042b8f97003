"""The diagram of a platform experiment (seed §6.7): the station, the flight computer, the
reference, the loggers and the run monitor::

    reference ─────────────────────────────┐
    station (plant, actuators, sensors) ──► flight computer (100 Hz: navigation ► law ► actuation)
       ▲                                                                                │
       └──────────── valve commands, or gimbal-rate and wheel-acceleration commands ◄───┘

The run stops (two RunMonitors) at a wheel over its speed limit or an infeasible LP under the
``stop`` policy (checked every 100 Hz cycle), or at a non-finite logged signal (checked at the
log period, when the loggers read them).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder

from dqdrake.platform.allocation import ThrusterAllocation, VscmgAllocation, lp_stop_reason
from dqdrake.platform.flight_computer import PlatformFlightComputer, connect_platform_loop
from dqdrake.platform.navigation import QMekfEstimator
from dqdrake.platform.on_board import CONTROL_PERIOD
from dqdrake.platform.plant import wheel_over_speed
from dqdrake.platform.reference import PlatformReference
from dqdrake.platform.scenario.schema import PlatformScenario
from dqdrake.platform.station import PlatformStation
from dqdrake.systems import add_log_monitor, add_logs, add_run_monitor

TRUTH_LOGS = ("q_SI", "omega_SI_S", "r_CR_OI_I", "v_CR_I_I", "gamma", "gamma_dot", "Omega",
              "state")  # fmt: skip
FLIGHT_LOGS = ("pose_covariance", "pose_estimate", "dual_velocity_estimate",
               "covariance_diagonal", "bias_estimate", "innovation", "dual_force",
               "mass_inertia_estimate", "disturbance_estimate", "force_torque_command",
               "gimbal_rate_command", "wheel_acceleration_command", "allocation_diagnostics",
               "thrust_command", "lp_status", "duty_cycle", "plume_hits")  # fmt: skip


def operational_units(s: PlatformScenario) -> np.ndarray:
    """The VSCMG units that take commands (none on a thruster experiment)."""
    if isinstance(s.actuators, VscmgAllocation):
        return np.asarray(s.actuators.operational, dtype=float)
    return np.zeros(4)


def make_station(s: PlatformScenario, measurements=None) -> PlatformStation:
    """The scenario's station, starting at its initial state at its start time, with the
    sensors giving ``measurements`` (None: every sensor)."""
    return PlatformStation(
        s.configuration,
        s.initial_state,
        s.sensors,
        s.platform,
        s.plant_time_step,
        s.floor,
        s.thruster_health,
        tuple(operational_units(s) > 0.0),
        s.seed,
        s.start_time,
        integration=s.plant_integration,
        measurements=measurements,
    )


def make_flight_computer(s: PlatformScenario) -> PlatformFlightComputer:
    """The scenario's on-board computer."""
    return PlatformFlightComputer(s.estimator, s.controller, s.actuators, s.configuration,
                                  s.sensors, s.platform, s.plant_time_step,
                                  s.controller_on_after)  # fmt: skip


def stop_condition(s: PlatformScenario):
    """The run's stop condition for the RunMonitor: a wheel over speed (§6.3.2), or an
    infeasible LP under the ``stop`` policy."""
    limit = s.platform.wheel_speed_limit
    policy = s.actuators.policy if isinstance(s.actuators, ThrusterAllocation) else None

    def stop(values, t: float) -> str | None:
        reason = wheel_over_speed(values["Omega"], limit, t)
        if reason is None and policy is not None:
            reason = lp_stop_reason(policy, values["lp_status"], values["first_infeasible_time"][0])
        return reason

    return stop


def build_platform_diagram(s: PlatformScenario) -> Diagram:
    """The Diagram of a platform scenario, with ``log_*`` loggers and a run monitor; its
    default context starts the run at the scenario's initial state."""
    builder = DiagramBuilder()
    flight = make_flight_computer(s)
    station = builder.AddNamedSystem("station", make_station(s, flight.measurements))
    builder.AddNamedSystem("flight_computer", flight)
    reference = builder.AddNamedSystem("reference", PlatformReference(s.reference))
    connect_platform_loop(builder, reference, station, flight)

    # §6.7.2 works relative to the target: its truth is the pose relative to T.
    relative = "relative_" if isinstance(s.estimator, QMekfEstimator) else ""
    logs = {
        "truth_pose": station.GetOutputPort(f"{relative}pose"),
        "truth_dual_velocity": station.GetOutputPort(f"{relative}dual_velocity"),
        **{name: station.GetOutputPort(name) for name in TRUTH_LOGS},
    }
    if relative:
        logs["target_pose"] = station.GetOutputPort("target_pose")
    logs.update(
        reference_pose=reference.GetOutputPort("pose"),
        reference_dual_velocity=reference.GetOutputPort("dual_velocity"),
    )
    logs.update({name: flight.GetOutputPort(name) for name in FLIGHT_LOGS
                 if flight.HasOutputPort(name)})  # fmt: skip
    if "valve_command" in flight.commands:
        logs["thrust"] = station.GetOutputPort("thrust")
    logged = add_logs(builder, logs, s.simulation.log_period)
    # The stop conditions every on-board cycle; the logged signals checked for non-finite
    # values where the loggers read them (at the log period, a multiple of the cycle).
    limits = {"Omega": station.GetOutputPort("Omega")}
    for name in ("lp_status", "first_infeasible_time"):
        if flight.HasOutputPort(name):
            limits[name] = flight.GetOutputPort(name)
    add_run_monitor(builder, limits, CONTROL_PERIOD, stop_condition(s))
    add_log_monitor(builder, logged, s.simulation.log_period, name="run_monitor_logs")
    diagram = builder.Build()
    diagram.set_name(s.name)
    return diagram
