"""The §6.7.4 experiment from public blocks: pose tracking on the 5-DOF ASTROS platform with
its cold-gas thrusters, as scenarios/platform_5dof_thrusters_pose_tracking.yaml flies it.

The PlatformStation (the plant, valves, VSCMG servo, floor slope, IMU, rate gyros, VICON, ...)
starts itself at the scenario's initial state at the experiment's clock (17.5 s); the
PlatformFlightComputer reads its measurements (the DQ-MEKF on VICON, the gyros and the
accelerometer, the inertia-free law, the LP and the PWM + Schmitt trigger at 100 Hz) and
sends the valve commands. Both take the scenario file's own sections; the script sets
nothing in the context.

    python diagrams/platform_thrusters.py --duration 20

prints the scenario's metrics over that duration (the same as ``dqdrake run``'s) and writes
the graph to results/diagrams/ (platform_thrusters.dot, and .svg when Graphviz is installed;
``--out DIR`` for another folder).
"""

import argparse
import json
from pathlib import Path

from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder

from dqdrake.analysis.diagram_graph import write_graphs
from dqdrake.platform import (
    PlatformFlightComputer,
    PlatformReference,
    PlatformStation,
    connect_platform_loop,
)
from dqdrake.platform.scenario import platform_metrics
from dqdrake.scenario import load_scenario, simulator_config
from dqdrake.systems import add_logs, collect_logs

HERE = Path(__file__).resolve().parent
SCENARIO = HERE.parent / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"
OUT = Path("results") / "diagrams"  # the default folder of the graph, from the working directory


def build(s):
    """Station, flight computer, reference and loggers, wired."""
    builder = DiagramBuilder()
    # The flight computer first: the station carries the sensors it reads.
    computer = PlatformFlightComputer(s.estimator, s.controller, s.actuators, s.configuration,
                                      s.sensors, s.platform, s.plant_time_step,
                                      s.controller_on_after)  # fmt: skip
    station = builder.AddNamedSystem(
        "station",
        PlatformStation(s.configuration, s.initial_state, s.sensors, s.platform,
                        s.plant_time_step, s.floor, operational=(False,) * 4, seed=s.seed,
                        start_time=s.start_time, integration=s.plant_integration,
                        measurements=computer.measurements),
    )  # fmt: skip
    builder.AddNamedSystem("flight_computer", computer)
    reference = builder.AddNamedSystem("reference", PlatformReference(s.reference))
    connect_platform_loop(builder, reference, station, computer)
    signals = {
        "truth_pose": station.GetOutputPort("pose"),
        "truth_dual_velocity": station.GetOutputPort("dual_velocity"),
        "reference_pose": reference.GetOutputPort("pose"),
        "reference_dual_velocity": reference.GetOutputPort("dual_velocity"),
    }
    for name in ("pose_estimate", "dual_velocity_estimate", "mass_inertia_estimate",
                 "thrust_command", "lp_status", "duty_cycle"):  # fmt: skip
        signals[name] = computer.GetOutputPort(name)
    add_logs(builder, signals, s.simulation.log_period)
    return builder.Build()


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=None, help="simulated time [s]")
    parser.add_argument("--out", type=Path, default=OUT, help="where to write the graph")
    args = parser.parse_args(argv)
    s = load_scenario(SCENARIO)
    duration = args.duration if args.duration is not None else s.simulation.duration
    diagram = build(s)
    write_graphs(diagram, args.out, "platform_thrusters")
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(s), simulator)  # also sets t0 = 17.5 s
    simulator.AdvanceTo(s.start_time + duration)
    times, logs = collect_logs(diagram, simulator.get_context())
    metrics = platform_metrics(s, logs, times)
    print(json.dumps({"scenario": s.name, "duration": duration, "metrics": metrics}, indent=1))
    return metrics


if __name__ == "__main__":
    main()
