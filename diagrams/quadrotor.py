"""A quadrotor flight built from public blocks: the hover and two position steps of
scenarios/quadrotor_hover_step.yaml, flown by the eigenaxis controller.

The QuadrotorStation (airframe, rotors, motors; it starts itself in its initial state) takes
the duties the QuadrotorFlightComputer sends (law, yaw prefilter, inverse mixing, thrust
limits, duty held at 200 Hz), and the flight computer reads the station's body state and rotor
speeds and a set-point reference. Drake's Simulator runs it; the script prints the scenario's
metrics and writes the diagram's graph to results/diagrams/ (quadrotor.dot, quadrotor.svg when
Graphviz is installed; ``--out DIR`` for another folder).

    python diagrams/quadrotor.py [--duration SECONDS] [--out DIR]
"""

import argparse
import json
import math
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from dqdrake.analysis.diagram_graph import write_graphs
from dqdrake.quadrotor import (
    ControlLaw,
    QuadrotorFlightComputer,
    QuadrotorInitialState,
    QuadrotorParameters,
    QuadrotorStation,
)
from dqdrake.quadrotor.scenario.metrics import position_step_metrics, total_rotation_angle
from dqdrake.systems import add_logs, collect_logs

STEP_TIMES = [0.0, 1.0, 8.0]  # [s]: hover at 1 m, then 2 m along x, then 1.5 m along y
SET_POINTS = [[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [2.0, 1.5, 1.0]]  # r_ref [m] in I
TOLERANCE = 0.05  # [m] a step settles within this distance of its set point
OUT = Path("results") / "diagrams"  # the default folder of the graph, from the working directory


def fly(duration: float, out: Path = OUT) -> dict[str, float | None]:
    vehicle = QuadrotorParameters()  # 1.2 kg, l = 0.23 m, tau_up = 40 ms, tau_down = 70 ms
    builder = DiagramBuilder()
    # Reference [r_ref, v_ref, a_ref, psi_ref]: the set points held, no velocity, no heading.
    samples = np.zeros((10, len(SET_POINTS) + 1))
    samples[0:3] = np.array([*SET_POINTS, SET_POINTS[-1]]).T
    breaks = [*STEP_TIMES, max(duration, STEP_TIMES[-1]) + 1.0]
    reference = builder.AddNamedSystem(
        "reference", TrajectorySource(PiecewisePolynomial.ZeroOrderHold(breaks, samples))
    )
    flight_computer = builder.AddNamedSystem(
        "flight_computer", QuadrotorFlightComputer(ControlLaw(), vehicle, control_rate_hz=200.0)
    )
    start = QuadrotorInitialState(r_BI_I=np.array([0.0, 0.0, 1.0]))
    station = builder.AddNamedSystem("station", QuadrotorStation(vehicle, start))
    builder.Connect(reference.get_output_port(), flight_computer.GetInputPort("reference"))
    builder.Connect(flight_computer.GetOutputPort("duty"), station.GetInputPort("duty"))
    for name in ("body_state", "rotor_speed"):
        builder.Connect(station.GetOutputPort(name), flight_computer.GetInputPort(name))
    logged = ("body_state", "thrust")
    add_logs(builder, {name: station.GetOutputPort(name) for name in logged}, 0.01)
    add_logs(builder, {"reference": reference.get_output_port()}, 0.01)
    diagram = builder.Build()
    write_graphs(diagram, out, "quadrotor")

    simulator = Simulator(diagram)
    config = SimulatorConfig(integration_scheme="runge_kutta3", accuracy=1e-4, max_step_size=0.01)
    ApplySimulatorConfig(config, simulator)
    simulator.AdvanceTo(duration)

    times, logs = collect_logs(diagram, simulator.get_context())
    x, r_ref = logs["body_state"], logs["reference"][:, 0:3]
    metrics = position_step_metrics(times, x[:, 4:7], r_ref, STEP_TIMES, TOLERANCE)
    metrics["total_rotation_angle_deg"] = math.degrees(total_rotation_angle(times, x[:, 7:10]))
    metrics["max_rotor_thrust_n"] = float(logs["thrust"].max())
    metrics["min_rotor_thrust_n"] = float(logs["thrust"].min())
    return metrics


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=15.0, help="simulated time [s]")
    parser.add_argument("--out", type=Path, default=OUT, help="where to write the graph")
    args = parser.parse_args()
    print(json.dumps(fly(args.duration, args.out), indent=1))
