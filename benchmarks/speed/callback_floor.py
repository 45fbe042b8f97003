"""The framework's floor under a loop of Python LeafSystems: what a Python callback costs
beside the bare plant, however little it computes, and how many of them a platform scenario
makes per simulated second.

1. The bare plant of a scenario (its MultibodyPlant and SceneGraph, inputs fixed) with N
   Python LeafSystems added, each doing nothing but its callback: a periodic discrete update,
   a periodic unrestricted update or a periodic publish at 100 Hz reading the plant's state,
   or a vector output that a 100 Hz ZeroOrderHold samples. The cost of one callback is the
   added CPU time over the number of callbacks (the systems are LeanLeafSystems, as the
   package's). And the cost of a system that does nothing at all, per plant step: an empty
   pydrake LeafSystem, an empty LeanLeafSystem and a C++ Gain nobody reads (what each system
   of a diagram costs the framework at every step: its events' next time, the time's
   propagation, and for a pydrake LeafSystem the witness-function query in Python).
2. The scenario's closed loop profiled (cProfile): the calls per simulated second of every
   Python function the Simulator calls directly (events and output calculations).
3. The floor: the bare plant's time plus each callback at the no-op cost (a callback that is
   a lambda, has "calc" in its name or returns the witness functions counts at the output's
   cost, the others as events); against
   it, the loop's own time. No component's math is in the floor.

Run: python benchmarks/speed/callback_floor.py [--only SUBSTRING] [--duration S]
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Gain, ZeroOrderHold

from dqdrake.platform import make_platform_plant
from dqdrake.platform.initial_state import initial_plant_state
from dqdrake.scenario import build_diagram, load_scenario
from dqdrake.scenario.simulation_config import simulator_config
from dqdrake.systems import LeanLeafSystem

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
PERIOD = 0.01
KINDS = ("discrete", "unrestricted", "publish", "output")
IDLE = {"idle pydrake LeafSystem": LeafSystem, "idle LeanLeafSystem": LeanLeafSystem,
        "idle C++ Gain": lambda: Gain(1.0, 1)}  # fmt: skip


class NoOp(LeanLeafSystem):
    """Reads the plant's state in one callback of ``kind`` every PERIOD, and does nothing."""

    def __init__(self, kind: str, n: int) -> None:
        super().__init__()
        self._u = self.DeclareVectorInputPort("state", n)
        self._x = self.DeclareDiscreteState(3)
        if kind == "discrete":
            self.DeclarePeriodicDiscreteUpdateEvent(PERIOD, 0.0, self._discrete)
        elif kind == "unrestricted":
            self.DeclarePeriodicUnrestrictedUpdateEvent(PERIOD, 0.0, self._unrestricted)
        elif kind == "publish":
            self.DeclarePeriodicPublishEvent(PERIOD, 0.0, self._publish)
        self.DeclareVectorOutputPort(
            "y", 3, lambda c, y: y.SetFromVector(self._u.Eval(c)[:3]), {self._u.ticket()}
        )

    def _publish(self, context) -> None:
        self._u.Eval(context)

    def _discrete(self, context, xd) -> None:
        xd.get_mutable_vector(self._x).SetFromVector(self._u.Eval(context)[:3])

    def _unrestricted(self, context, state) -> None:
        state.get_mutable_discrete_state(self._x).SetFromVector(self._u.Eval(context)[:3])


def bare_plant_with(s, kind: str | None, n: int, duration: float) -> float:
    """CPU seconds per simulated second of the bare plant with n NoOp systems of ``kind``."""
    builder = DiagramBuilder()
    integration = getattr(s, "plant_integration", "discrete")
    h = s.plant_time_step if integration == "discrete" else 0.0
    model = make_platform_plant(s.platform, s.configuration, h, builder,
                                r_CR_OI_I=s.initial_state.r_CR_OI_I)  # fmt: skip
    plant = model.plant
    for _ in range(n if kind in IDLE else 0):
        builder.AddSystem(IDLE[kind]())
    for _ in range(n if kind in KINDS else 0):
        noop = builder.AddSystem(NoOp(kind, plant.num_multibody_states()))
        builder.Connect(plant.get_state_output_port(), noop.get_input_port())
        if kind == "output":
            hold = builder.AddSystem(ZeroOrderHold(PERIOD, 3))
            builder.Connect(noop.get_output_port(), hold.get_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositionsAndVelocities(plant_context, initial_plant_state(model, s.initial_state))
    plant.get_actuation_input_port().FixValue(plant_context, np.zeros(plant.num_actuators()))
    context.SetTime(s.start_time)
    simulator = Simulator(diagram, context)
    ApplySimulatorConfig(simulator_config(s), simulator)
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(context.get_time() + duration)
    return (time.process_time() - start) / duration


def loop_callbacks(s, duration: float) -> tuple[float, dict[str, float]]:
    """(CPU seconds per simulated second of the loop, unprofiled; {callback: calls per
    simulated second}) of the scenario's diagram."""
    diagram = build_diagram(s)

    def run(profiler=None) -> float:
        simulator = Simulator(diagram)
        ApplySimulatorConfig(simulator_config(s), simulator)
        simulator.Initialize()
        t_0 = simulator.get_context().get_time()
        start = time.process_time()
        if profiler:
            profiler.enable()
        simulator.AdvanceTo(t_0 + duration)
        if profiler:
            profiler.disable()
        return (time.process_time() - start) / duration

    cpu = run()
    profiler = cProfile.Profile()
    run(profiler)
    calls = {}
    for (path, line, name), (_, n, _, _, callers) in pstats.Stats(profiler).stats.items():
        if any("AdvanceTo" in caller[2] for caller in callers):
            calls[f"{Path(path).name}:{line} {name}"] = n / duration
    return cpu, calls


def _is_query(name: str) -> bool:
    """An output calculation or a framework query (the witness functions), not an event."""
    return "lambda" in name or "calc" in name or "DoGetWitnessFunctions" in name


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="5dof_thrusters_pose")
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--systems", type=int, default=10)
    args = parser.parse_args()
    for path in sorted(SCENARIOS.glob(f"platform_*{args.only}*.yaml")):
        s = load_scenario(path)
        bare = bare_plant_with(s, None, 0, args.duration)
        cost = {}
        for kind in KINDS:
            added = bare_plant_with(s, kind, args.systems, args.duration) - bare
            cost[kind] = added / (args.systems / PERIOD)
        idle = {}
        if getattr(s, "plant_integration", "discrete") == "discrete":
            steps = 4 * args.systems * args.duration / s.plant_time_step
            for kind in IDLE:
                added = bare_plant_with(s, kind, 4 * args.systems, args.duration) - bare
                idle[kind] = added * args.duration / steps
        cpu, calls = loop_callbacks(s, args.duration)
        events = sum(n for name, n in calls.items() if not _is_query(name))
        outputs = sum(calls.values()) - events
        floor = bare + events * cost["discrete"] + outputs * cost["output"]
        print(f"{s.name}: bare plant {1e3 * bare:.1f} ms per simulated s (RTF {1 / bare:.1f})")
        for kind in KINDS:
            print(f"  one no-op Python {kind:<12} callback: {1e6 * cost[kind]:6.1f} us")
        for kind, per_step in idle.items():
            print(f"  one {kind} that does nothing, per plant step: {1e6 * per_step:.2f} us")
        print(f"  the loop's Python callbacks per simulated s: {events:.0f} events, "
              f"{outputs:.0f} outputs")  # fmt: skip
        print(f"  floor (bare plant + callbacks at no-op cost): {1e3 * floor:.1f} ms/s "
              f"(RTF {1 / floor:.1f}, ratio to the bare plant {bare / floor:.2f})")  # fmt: skip
        print(f"  the loop: {1e3 * cpu:.1f} ms/s (RTF {1 / cpu:.1f}, ratio {bare / cpu:.2f})")
        for name, n in sorted(calls.items(), key=lambda kv: -kv[1])[:12]:
            print(f"    {n:8.1f}/s  {name}")


if __name__ == "__main__":
    main()
