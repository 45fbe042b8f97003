"""Orbit tracking from the public blocks: a chaser tracks an ellipse around a target in a
Molniya orbit (seed §3.3.2), as scenarios/orbit_molniya_ellipse_tracking.yaml flies it.

The truth side is a ChaserStation (the chaser's MultibodyPlant in ECI, gravity, J2, gravity
gradient and the disturbance); the on-board side a TruthFlightComputer (the velocity-feedback
law of Eq. (79) on the true pose and dual velocity, minus the known environment). Both take
the scenario file's own sections, and the station starts itself in the scenario's initial
state: the script sets nothing in the context.

    python diagrams/orbit_tracking.py --duration 200

prints the scenario's metrics over that duration and writes the graph to results/diagrams/
(orbit_tracking.dot, and .svg when Graphviz is installed; ``--out DIR`` for another folder).
"""

import argparse
from pathlib import Path

from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder

from dqdrake.analysis import pose_tracking_metrics, tracking_errors
from dqdrake.analysis.delta_v import DeltaV
from dqdrake.analysis.diagram_graph import write_graphs
from dqdrake.orbit import ChaserStation, TargetReference, TruthFlightComputer, connect_chaser_loop
from dqdrake.scenario import load_scenario, simulator_config
from dqdrake.systems import add_logs, collect_logs

HERE = Path(__file__).resolve().parent
SCENARIO = HERE.parent / "scenarios" / "orbit_molniya_ellipse_tracking.yaml"
OUT = Path("results") / "diagrams"  # the default folder of the graph, from the working directory


def build(s):
    """Reference, station, flight computer, delta-v and loggers, wired."""
    builder = DiagramBuilder()
    reference = builder.AddNamedSystem("reference", TargetReference.from_config(s.reference))
    station = builder.AddNamedSystem(
        "station", ChaserStation(s.body, s.initial_state, reference, s.environment)
    )
    computer = builder.AddNamedSystem(
        "flight_computer", TruthFlightComputer(s.controller, s.body, s.environment)
    )
    delta_v = builder.AddNamedSystem("delta_v", DeltaV(s.body.mass))
    connect_chaser_loop(builder, reference, station, computer)
    f_c = computer.GetOutputPort("dual_force")
    builder.Connect(f_c, delta_v.get_input_port())
    signals = {
        "pose": station.GetOutputPort("pose"),
        "dual_velocity": station.GetOutputPort("dual_velocity"),
        "reference_pose": reference.GetOutputPort("pose"),
        "reference_dual_velocity": reference.GetOutputPort("dual_velocity"),
        "dual_force": f_c,
        "delta_v": delta_v.get_output_port(),
    }
    add_logs(builder, signals, s.simulation.log_period)
    return builder.Build()


def main(argv=None) -> dict[str, float]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, help="simulated time [s] (default: the file's)")
    parser.add_argument("--out", type=Path, default=OUT, help="where to write the graph")
    args = parser.parse_args(argv)
    s = load_scenario(SCENARIO)
    duration = args.duration or s.simulation.duration

    diagram = build(s)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(s), simulator)
    simulator.AdvanceTo(duration)

    times, logs = collect_logs(diagram, simulator.get_context())
    errors = tracking_errors(
        logs["pose"], logs["dual_velocity"], logs["reference_pose"], logs["reference_dual_velocity"]
    )
    metrics = pose_tracking_metrics(errors, logs["dual_force"])
    metrics["delta_v_m_s"] = float(logs["delta_v"][-1, 0])
    print(f"{s.name}, {times[-1]:g} s:")
    for name, value in metrics.items():
        print(f"  {name:<36} {value:.6g}")
    write_graphs(diagram, args.out, "orbit_tracking")
    return metrics


if __name__ == "__main__":
    main()
