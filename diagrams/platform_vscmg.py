"""The §6.7.1 experiment from public blocks: attitude tracking on the 3-DOF ASTROS platform
with VSCMGs 1-3, as scenarios/platform_3dof_vscmg_imu_attitude_tracking.yaml flies it.

The PlatformStation (the plant, the VSCMG servo, the IMU, the gimbal encoders and Hall
sensors, ...) starts itself at the scenario's initial state (attitude, rates, gimbal angles,
wheel speeds); the PlatformFlightComputer reads the IMU's filtered attitude and rate straight
into the inertia-free law and steers the VSCMGs from the encoders and Hall sensors at 100 Hz,
sending gimbal-rate and wheel-acceleration commands. Both take the scenario file's own
sections; the script sets nothing in the context.

    python diagrams/platform_vscmg.py --duration 20

prints the scenario's metrics over that duration (the same as ``dqdrake run``'s) and writes
the graph to results/diagrams/ (platform_vscmg.dot, and .svg when Graphviz is installed;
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
SCENARIO = HERE.parent / "scenarios" / "platform_3dof_vscmg_imu_attitude_tracking.yaml"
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
                        s.plant_time_step, s.floor, operational=s.actuators.operational > 0,
                        seed=s.seed, start_time=s.start_time, integration=s.plant_integration,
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
        "Omega": station.GetOutputPort("Omega"),
    }
    for name in ("mass_inertia_estimate", "allocation_diagnostics", "gimbal_rate_command",
                 "wheel_acceleration_command"):  # fmt: skip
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
    write_graphs(diagram, args.out, "platform_vscmg")
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(s), simulator)
    simulator.AdvanceTo(s.start_time + duration)
    times, logs = collect_logs(diagram, simulator.get_context())
    metrics = platform_metrics(s, logs, times)
    print(json.dumps({"scenario": s.name, "duration": duration, "metrics": metrics}, indent=1))
    return metrics


if __name__ == "__main__":
    main()
