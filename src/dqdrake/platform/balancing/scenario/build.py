"""The diagram of a balancing run: the 3-DOF station with its balance slides, the
:class:`~dqdrake.platform.balancing.procedure.MassBalancer` on the IMU's attitude, the rate
gyros, the encoders and the Hall sensors, the loggers and the run monitor (a wheel over speed
stops it).

station (plant, slides, IMU, gyros, encoders, Hall) ──► MassBalancer (100 Hz)
   ▲                                                       │
   └──── wheel-acceleration and balance-mass commands ◄────┘
"""

from __future__ import annotations

from pydrake.systems.framework import Diagram, DiagramBuilder

from dqdrake.platform.balancing.procedure import PERIOD, MassBalancer
from dqdrake.platform.balancing.scenario.schema import BalancingScenario
from dqdrake.platform.plant import wheel_over_speed
from dqdrake.platform.station import PlatformStation, connect_unused_commands
from dqdrake.systems import add_log_monitor, add_logs, add_run_monitor

MEASUREMENTS = ("imu_attitude_measurement", "imu_angular_velocity_measurement",
                "gyro_measurement", "gamma_measurement", "Omega_measurement")  # fmt: skip
COMMANDS = ("wheel_acceleration_command", "balance_mass_command")
TRUTH_LOGS = ("q_SI", "omega_SI_S", "Omega", "balance_mass_position")
BALANCER_LOGS = ("wheel_acceleration_command", "balance_mass_command", "offset_estimate",
                 "offset_three_sigma", "gyro_bias_estimate", "balancing_status")  # fmt: skip


def build_balancing_diagram(s: BalancingScenario) -> Diagram:
    """The Diagram of a balancing scenario, with ``log_*`` loggers and a run monitor; its
    default context starts at the scenario's initial state."""
    builder = DiagramBuilder()
    station = builder.AddNamedSystem(
        "station",
        PlatformStation(
            s.configuration, s.initial_state, s.sensors, s.platform, s.plant_time_step,
            operational=tuple(s.balancing.operational > 0.0), seed=s.seed,
            start_time=s.start_time, integration=s.plant_integration, measurements=MEASUREMENTS,
        ),
    )  # fmt: skip
    balancer = builder.AddNamedSystem("mass_balancer", MassBalancer(s.balancing, s.platform))
    for name in MEASUREMENTS:
        builder.Connect(station.GetOutputPort(name), balancer.GetInputPort(name))
    for name in COMMANDS:
        builder.Connect(balancer.GetOutputPort(name), station.GetInputPort(name))
    connect_unused_commands(builder, station, COMMANDS)
    logs = {name: station.GetOutputPort(name) for name in TRUTH_LOGS}
    logs.update({name: balancer.GetOutputPort(name) for name in BALANCER_LOGS})
    logged = add_logs(builder, logs, s.simulation.log_period)
    limit = s.platform.wheel_speed_limit

    def stop(values, t: float) -> str | None:
        return wheel_over_speed(values["Omega"], limit, t)

    add_run_monitor(builder, {"Omega": station.GetOutputPort("Omega")}, PERIOD, stop)
    add_log_monitor(builder, logged, s.simulation.log_period, name="run_monitor_logs")
    diagram = builder.Build()
    diagram.set_name(s.name)
    return diagram
