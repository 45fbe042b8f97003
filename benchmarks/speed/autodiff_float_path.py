"""The float path of the §3.3.1 loop: its Simulator's AdvanceTo over 20 s and, in the same
process, the bare chaser plant's (the MultibodyPlant with the loop's integrator, no force).

The loop's systems (reference, chaser plant, velocity-feedback tracker; with ``--scenario`` a
velocity-free one: pose error, law and, with ``filter: zoh``, the sampled filter) are
templates on the scalar type so that the loop linearises through AutoDiffXd; this measures
that their float instantiations still run as fast as the plain LeafSystems they replaced. For
a before/after comparison run it twice, once as it is and once with PYTHONPATH=<older
checkout>/src (it prints which dqdrake it imported), and compare the loop's median and its
ratio to the bare plant.
Runs alternate loop / bare plant; each is built afresh, only AdvanceTo is timed (wall and
process CPU time; the medians are printed).

Run: python benchmarks/speed/autodiff_float_path.py [--repeat N] [--duration S] [--scenario FILE]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator

import dqdrake
from dqdrake.orbit.chaser_plant import ChaserPlant
from dqdrake.scenario import build_diagram, load_scenario
from dqdrake.scenario.simulation_config import simulator_config

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "rigid_body_sinusoidal_tracking.yaml"


def _timed_advance(simulator: Simulator, duration: float) -> tuple[float, float]:
    simulator.Initialize()
    t0 = simulator.get_context().get_time()
    wall, cpu = time.perf_counter(), time.process_time()
    simulator.AdvanceTo(t0 + duration)
    return time.perf_counter() - wall, time.process_time() - cpu


def loop_run(path: Path, duration: float) -> tuple[float, float]:
    """The scenario's diagram (loggers and run monitor included, as ``dqdrake run``)."""
    scenario = load_scenario(path)
    simulator = Simulator(build_diagram(scenario))
    ApplySimulatorConfig(simulator_config(scenario), simulator)
    return _timed_advance(simulator, duration)


def bare_plant_run(path: Path, duration: float) -> tuple[float, float]:
    """The chaser plant alone, from the scenario's initial state at zero dual force."""
    scenario = load_scenario(path)
    body = scenario.body
    plant = ChaserPlant(body.mass, np.asarray(body.inertia))
    simulator = Simulator(plant)
    ApplySimulatorConfig(simulator_config(scenario), simulator)
    context = simulator.get_mutable_context()
    plant.GetInputPort("dual_force").FixValue(
        plant.GetMyMutableContextFromRoot(context), np.zeros(6)
    )
    x0 = np.zeros(13)
    x0[0] = 1.0
    x0[7:10] = scenario.initial_state.omega_BD_B
    x0[10:13] = scenario.initial_state.v_BD_B
    context.SetContinuousState(x0)
    return _timed_advance(simulator, duration)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="runs of each (medians kept)")
    parser.add_argument("--duration", type=float, default=20.0, help="simulated seconds")
    parser.add_argument("--scenario", type=Path, default=SCENARIO, help="a closed-loop scenario")
    args = parser.parse_args()
    print(f"dqdrake from {Path(dqdrake.__file__).parent}, {args.scenario.name}")
    loop, bare = [], []
    for _ in range(args.repeat):
        loop.append(loop_run(args.scenario, args.duration))
        bare.append(bare_plant_run(args.scenario, args.duration))
    for label, runs in (("loop", loop), ("bare plant", bare)):
        wall = statistics.median(r[0] for r in runs)
        cpu = statistics.median(r[1] for r in runs)
        print(
            f"{label:<11} wall {wall * 1e3:8.1f} ms   cpu {cpu * 1e3:8.1f} ms   (median of "
            f"{args.repeat}, AdvanceTo {args.duration:g} s)"
        )
    ratio_wall = statistics.median(a[0] / b[0] for a, b in zip(loop, bare, strict=True))
    ratio_cpu = statistics.median(a[1] / b[1] for a, b in zip(loop, bare, strict=True))
    print(f"loop / bare plant: wall {ratio_wall:.3f}, cpu {ratio_cpu:.3f} (median of pairs)")


if __name__ == "__main__":
    main()
