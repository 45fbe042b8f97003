"""A filter bench from the public blocks: the DQ-MEKF, the QV-AEKF and the SQV-AEKF fed the
same 10 Hz pose measurements of one simulated truth (seed §4.6.1, Table 6), as
scenarios/filter_bench_case1_10hz.yaml runs it.

The truth is a DualVelocityReference (the body's sinusoidal dual velocity), the sensor a
PoseSensor, and each filter a library LeafSystem started from the bench's initial estimate
(Table 4). The script sets nothing in the context.

    python diagrams/filter_bench.py --duration 30

prints the bench's metrics over that duration (the RMS errors count after the 20 s settle
time) and writes the graph to results/diagrams/ (filter_bench.dot, and .svg with Graphviz;
``--out DIR`` for another folder).
"""

import argparse
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder

from dqdrake.algebra import dq_from_pose, dq_translation_in_body
from dqdrake.analysis.diagram_graph import write_graphs
from dqdrake.control import DualVelocityReference
from dqdrake.estimation import DqMekf, QvAekf, SqvAekf, initial_covariance
from dqdrake.filter_bench.scenario.metrics import bench_metrics
from dqdrake.scenario import load_scenario, simulator_config
from dqdrake.sensors import PoseSensor
from dqdrake.systems import add_logs, collect_logs

HERE = Path(__file__).resolve().parent
SCENARIO = HERE.parent / "scenarios" / "filter_bench_case1_10hz.yaml"
OUT = Path("results") / "diagrams"  # the default folder of the graph, from the working directory
LOGGED = ("pose_estimate", "dual_velocity_estimate", "covariance_diagonal")
LOGGED += ("innovation", "innovation_covariance")


def make_filter(f, e):
    """One filter of the bench from its entry ``f`` and the initial estimate ``e``."""
    q_hat_0 = dq_from_pose(e.q_BI, r_I=e.r_BI_I)
    b_0 = np.concatenate((np.radians(e.b_omega_deg_s), e.b_v))
    Q, R, period = np.diag(f.Q), np.diag(f.R), 1.0 / f.rate_hz
    if f.kind == "dq_mekf":
        P_0 = initial_covariance(q_hat_0, np.diag(f.P_tilde_0))
        return DqMekf(q_hat_0, b_0, P_0, Q, R, period, measurement=f.measurement)
    Filter = {"qv_aekf": QvAekf, "sqv_aekf": SqvAekf}[f.kind]
    return Filter(e.q_BI, dq_translation_in_body(q_hat_0), b_0, np.diag(f.P_0), Q, R, period)


def build(bench):
    """Truth, pose sensor and filters, wired, with loggers."""
    builder = DiagramBuilder()
    truth = builder.AddNamedSystem("truth", DualVelocityReference.from_config(bench.truth))
    sensor = builder.AddNamedSystem(
        "pose_sensor", PoseSensor.from_config(bench.pose_sensor, bench.seed)
    )
    builder.Connect(truth.GetOutputPort("pose"), sensor.get_input_port())
    signals = {f"truth_{port}": truth.GetOutputPort(port) for port in ("pose", "dual_velocity")}
    for f in bench.filters:
        system = builder.AddNamedSystem(f.name, make_filter(f, bench.initial_estimate))
        measurement = sensor.GetOutputPort(f"{f.measurement}_measurement")  # Eq. 130 or 137
        builder.Connect(measurement, system.GetInputPort("pose_measurement"))
        signals |= {f"{f.name}_{port}": system.GetOutputPort(port) for port in LOGGED}
    add_logs(builder, signals, bench.simulation.log_period)
    return builder.Build()


def main(argv=None) -> dict[str, float]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, help="simulated time [s] (default: the file's)")
    parser.add_argument("--out", type=Path, default=OUT, help="where to write the graph")
    args = parser.parse_args(argv)
    bench = load_scenario(SCENARIO)
    duration = args.duration or bench.simulation.duration

    diagram = build(bench)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(bench), simulator)
    simulator.AdvanceTo(duration)

    times, logs = collect_logs(diagram, simulator.get_context())
    metrics = bench_metrics(bench, logs, times)
    print(f"{bench.name}, {times[-1]:g} s:")
    for name, value in metrics.items():
        print(f"  {name:<44} {value:.6g}")
    write_graphs(diagram, args.out, "filter_bench")
    return metrics


if __name__ == "__main__":
    main()
