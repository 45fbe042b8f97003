"""The §6.7.4 station flown by a controller written here: a PD on the dual-quaternion error
takes the inertia-free law's place between the DQ-MEKF's navigation and the thrusters' LP +
PWM (seed §6.4-§6.6), all else as in scenarios/platform_5dof_thrusters_pose_tracking.yaml.

    python diagrams/platform_custom_controller.py --duration 40

prints the tracking errors from the controller's switch-on (20 s) plus 10 s on and writes the
graph to results/diagrams/ (platform_custom_controller.dot, and .svg when Graphviz is
installed; ``--out DIR`` for another folder).
"""

import argparse
import shutil
import subprocess
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder

from dqdrake.algebra import dq_translation_in_parent, quat_conj, quat_mul
from dqdrake.control import pose_error_feedback
from dqdrake.dynamics import error_dual_quaternion, relative_dual_velocity
from dqdrake.platform import (
    PlatformNavigation,
    PlatformReference,
    PlatformStation,
    ThrusterActuation,
    connect_by_name,
    connect_unused_commands,
)
from dqdrake.scenario import load_scenario, simulator_config
from dqdrake.systems import LeanLeafSystem, add_logs, collect_logs

HERE = Path(__file__).resolve().parent
SCENARIO = HERE.parent / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"
OUT = Path("results") / "diagrams"  # the default folder of the graph, from the working directory


class DualQuaternionPd(LeanLeafSystem):
    """f^S_c = -K_p vec(q_SD* (q_SD^s - 1^s)) - K_d (w^S_S/D)^s (Eq. 79 without its
    feedforward), K_p = diag(k_r I, k_q I) and K_d = diag(k_v I, k_omega I) on [f, tau]."""

    def __init__(self, k_r: float, k_q: float, k_v: float, k_omega: float) -> None:
        super().__init__()
        self.K_p, self.K_d = np.repeat([k_r, k_q], 3), np.repeat([k_v, k_omega], 3)
        sizes = {"pose": 8, "dual_velocity": 6, "reference_pose": 8, "reference_dual_velocity": 6}
        self.inputs = [self.DeclareVectorInputPort(name, n) for name, n in sizes.items()]
        self.DeclareVectorOutputPort("dual_force", 6, self.calc)

    def calc(self, context, out) -> None:
        q_SI, w_SI_S, q_DI, w_DI_D = (port.Eval(context) for port in self.inputs)
        q_SD = error_dual_quaternion(q_SI, q_DI)
        w_SD_S = relative_dual_velocity(q_SD, w_SI_S, w_DI_D)  # [omega, v]
        swapped = np.concatenate((w_SD_S[3:], w_SD_S[:3]))  # [v, omega], as [f, tau]
        out.SetFromVector(-self.K_p * pose_error_feedback(q_SD) - self.K_d * swapped)


def build(s, gains):
    builder = DiagramBuilder()
    navigation = PlatformNavigation(s.estimator, s.sensors, s.platform)
    station = PlatformStation(s.configuration, s.initial_state, s.sensors, s.platform,
                              s.plant_time_step, s.floor, operational=(False,) * 4,
                              seed=s.seed, start_time=s.start_time,
                              integration=s.plant_integration,
                              measurements=navigation.measurements)  # fmt: skip
    station = builder.AddNamedSystem("station", station)
    navigation = builder.AddNamedSystem("navigation", navigation)
    controller = builder.AddNamedSystem("controller", DualQuaternionPd(*gains))
    actuation = ThrusterActuation(s.actuators, s.platform, s.configuration, s.controller_on_after,
                                  s.plant_time_step)  # fmt: skip
    actuation = builder.AddNamedSystem("actuation", actuation)
    reference = builder.AddNamedSystem("reference", PlatformReference(s.reference))
    connect_by_name(builder, station, navigation, navigation.measurements)
    connect_by_name(builder, navigation, controller, ("pose", "dual_velocity"))
    for port in ("pose", "dual_velocity"):
        builder.Connect(reference.GetOutputPort(port), controller.GetInputPort(f"reference_{port}"))
    builder.Connect(controller.GetOutputPort("dual_force"), actuation.GetInputPort("dual_force"))
    connect_by_name(builder, navigation, actuation, ("q_SI",))
    connect_by_name(builder, actuation, station, actuation.commands)
    connect_unused_commands(builder, station, actuation.commands)
    add_logs(builder, {"truth_pose": station.GetOutputPort("pose"),
                       "reference_pose": reference.GetOutputPort("pose")}, 0.02)  # fmt: skip
    return builder.Build()


def tracking_errors(times, logs, after: float) -> dict[str, float | None]:
    """The largest x-y position and attitude errors of the truth against the reference from
    ``after`` on (None for a run that ends before)."""
    keep = times >= after
    if not keep.any():
        return {"max_position_error_cm": None, "max_attitude_error_deg": None}
    q, q_D = logs["truth_pose"][keep], logs["reference_pose"][keep]
    r = np.array([dq_translation_in_parent(a) - dq_translation_in_parent(b)
                  for a, b in zip(q, q_D, strict=True)])  # fmt: skip
    w = np.array([abs(quat_mul(quat_conj(b[:4]), a[:4])[0]) for a, b in zip(q, q_D, strict=True)])
    return {
        "max_position_error_cm": float(100.0 * np.linalg.norm(r[:, :2], axis=1).max()),
        "max_attitude_error_deg": float(np.degrees(2.0 * np.arccos(np.minimum(w, 1.0))).max()),
    }


def main(argv=None) -> dict[str, float | None]:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=None, help="simulated time [s]")
    parser.add_argument("--out", type=Path, default=OUT, help="where to write the graph")
    parser.add_argument("--gains", type=float, nargs=4, default=[80.0, 8.0, 220.0, 15.0],
                        metavar=("K_R", "K_Q", "K_V", "K_OMEGA"))  # fmt: skip
    args = parser.parse_args(argv)
    s = load_scenario(SCENARIO)
    diagram = build(s, args.gains)
    args.out.mkdir(parents=True, exist_ok=True)
    dot = args.out / "platform_custom_controller.dot"
    dot.write_text(diagram.GetGraphvizString(max_depth=1))
    if shutil.which("dot"):
        subprocess.run(["dot", "-Tsvg", str(dot), "-o", str(dot.with_suffix(".svg"))], check=True)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(s), simulator)
    duration = args.duration if args.duration is not None else s.simulation.duration
    simulator.AdvanceTo(s.start_time + duration)
    times, logs = collect_logs(diagram, simulator.get_context())
    errors = tracking_errors(times, logs, s.controller_on_after + 10.0)
    print(errors)
    return errors


if __name__ == "__main__":
    main()
