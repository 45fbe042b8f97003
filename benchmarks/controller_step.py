"""Median time of one 100 Hz tick of the platform's inertia-free controller (§6.7.4 gains):
today's code (commit 5ddfc47, loaded from git) against the current one, interleaved in one
process, as the LeafSystem's tick (discrete update of v(M_hat), then the dual_force output on
the new state) and as the bare core functions. Each tick has new inputs (a 5-DOF pose near
its reference, set outside the timed part), so no cache is reused from the tick before.

Run: python benchmarks/controller_step.py [--ticks N] [--rounds R] [--profile]
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import statistics
import subprocess
import sys
import time
import types
from pathlib import Path

import numpy as np

from dqdrake.algebra import (
    dq_from_pose,
    dq_translation_in_parent,
    dual_inertia_from_vector,
    euler321_to_quat,
)
from dqdrake.control import inertia_free
from dqdrake.control.inertia_free_tracker import InertiaFreePoseTracker
from dqdrake.dynamics import error_dual_quaternion
from dqdrake.platform.control_law import make_inertia_free_tracker
from dqdrake.platform.flight_computer import PlatformController

TODAY = "5ddfc47"
ROOT = Path(__file__).parents[1]


def _module_at(commit: str, path: str, name: str, replace: tuple[str, str] | None = None):
    source = subprocess.run(
        ["git", "show", f"{commit}:{path}"], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout
    if replace is not None:
        source = source.replace(*replace)
    module = types.ModuleType(name)
    sys.modules[name] = module
    exec(compile(source, f"{commit}:{path}", "exec"), module.__dict__)
    return module


def old_modules():
    """Today's core and LeafSystem, as modules of their own."""
    core = _module_at(TODAY, "src/dqdrake/control/inertia_free.py", "_inertia_free_5ddfc47")
    shell = _module_at(
        TODAY,
        "src/dqdrake/control/inertia_free_tracker.py",
        "_inertia_free_tracker_5ddfc47",
        ("from dqdrake.control.inertia_free import", f"from {core.__name__} import"),
    )
    return core, shell


CONTROLLER = PlatformController(K_r=0.74, K_q=0.2, K_v=84.37, K_omega=15.0, K_i=500.0)


def old_tracker(core, shell) -> InertiaFreePoseTracker:
    """make_inertia_free_tracker with today's classes."""
    c = CONTROLLER
    gains = core.InertiaFreeGains(
        *(x * np.eye(3) for x in (c.K_r, c.K_q, c.K_v, c.K_omega)),
        c.K_i * np.eye(7),
        np.eye(3),
        np.eye(3),
    )
    return shell.InertiaFreePoseTracker(
        gains,
        core.EnvironmentModel(False, False, False),
        np.array([12.2, -0.09, -0.05, 13.0, -0.42, 16.3, 410.0]),
        np.zeros(6),
        adaptive=True,
        adapt_disturbance=False,
        period=0.01,
    )


def inputs(n: int, seed: int = 0) -> list[dict[str, np.ndarray]]:
    """Controller inputs near the §6.7.4 reference: yaw about -1.5 rad, a few cm and degrees of
    error, cm/s and deg/s rates."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        yaw_D = rng.uniform(-np.pi, np.pi)
        r_D = np.array([3.0, 2.15, -1.006]) + rng.normal(0.0, 0.3, 3) * [1, 1, 0]
        angles = np.array([yaw_D, 0.0, 0.0]) + rng.normal(0.0, np.radians(3.0), 3)
        w_D, wdot_D = np.zeros(6), np.zeros(6)
        w_D[[2, 3, 4]], wdot_D[[2, 3, 4]] = rng.normal(0, 0.03, 3), rng.normal(0, 1e-3, 3)
        out.append(
            {
                "pose": dq_from_pose(euler321_to_quat(*angles), r_I=r_D + rng.normal(0, 0.03, 3)),
                "dual_velocity": np.concatenate(
                    (rng.normal(0, np.radians(1.0), 3), rng.normal(0, 0.02, 3))
                ),
                "reference_pose": dq_from_pose(euler321_to_quat(yaw_D, 0.0, 0.0), r_I=r_D),
                "reference_dual_velocity": w_D,
                "reference_dual_acceleration": wdot_D,
            }
        )
    return out


class Tick:
    """One tick of a tracker on its own context: update the estimates, then the force."""

    def __init__(self, tracker, samples) -> None:
        self.tracker, self.samples = tracker, samples
        self.context = tracker.CreateDefaultContext()
        self.context.SetTime(30.0)  # after on_after: adapting
        self.ports = [(tracker.GetInputPort(name), name) for name in samples[0]]
        self.force = tracker.GetOutputPort("dual_force")
        self.k = 0

    def set_inputs(self) -> None:
        sample = self.samples[self.k % len(self.samples)]
        self.k += 1
        for port, name in self.ports:
            port.FixValue(self.context, sample[name])

    def __call__(self) -> np.ndarray:
        update = self.tracker.EvalUniquePeriodicDiscreteUpdate(self.context)
        self.context.get_mutable_discrete_state().SetFrom(update)
        return self.force.Eval(self.context)


def core_step(module, samples):
    """The core functions one tick calls, as benchmarks/speed_table.py times them."""
    c = CONTROLLER
    gains = module.InertiaFreeGains(
        *(x * np.eye(3) for x in (c.K_r, c.K_q, c.K_v, c.K_omega)),
        c.K_i * np.eye(7),
        np.eye(3),
        np.eye(3),
    )
    model = module.EnvironmentModel(False, False, False)
    v_M = np.array([12.2, -0.09, -0.05, 13.0, -0.42, 16.3, 410.0])
    state = {"k": 0}

    def step():
        x = samples[state["k"] % len(samples)]
        state["k"] += 1
        q = x["pose"]
        terms = module.tracking_terms(gains, model, error_dual_quaternion(q, x["reference_pose"]),
                                      x["dual_velocity"], x["reference_dual_velocity"],
                                      x["reference_dual_acceleration"], q[:4],
                                      dq_translation_in_parent(q))  # fmt: skip
        f = module.dual_force_from_terms(
            dual_inertia_from_vector(v_M), np.zeros(6), gains, model, terms
        )
        return f, module.adaptation_rates_from_terms(gains, model, terms)

    return step


def interleaved(candidates: dict, ticks: int, rounds: int, prepare=None) -> dict[str, float]:
    """Median [us] of each callable, measured in alternating blocks of ``ticks`` calls."""
    times: dict[str, list[float]] = {name: [] for name in candidates}
    prepare = prepare or {}
    for _ in range(rounds):
        for name, step in candidates.items():
            before = prepare.get(name, lambda: None)
            for _ in range(ticks):
                before()
                start = time.perf_counter()
                step()
                times[name].append(time.perf_counter() - start)
    return {name: 1e6 * statistics.median(t) for name, t in times.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=500, help="ticks per block")
    parser.add_argument("--rounds", type=int, default=20, help="blocks per candidate")
    parser.add_argument("--profile", action="store_true", help="cProfile both ticks")
    args = parser.parse_args()
    core, shell = old_modules()
    samples = inputs(1000)
    ticks = {"5ddfc47": Tick(old_tracker(core, shell), samples)}
    ticks["current"] = Tick(make_inertia_free_tracker(CONTROLLER), samples)
    ticks["current"].context.SetDiscreteState(
        ticks["5ddfc47"].context.get_discrete_state_vector().value()
    )

    # Same outputs: the two trackers side by side along the samples (estimates carried along).
    worst = 0.0
    for _ in range(len(samples)):
        outs = []
        for tick in ticks.values():
            tick.set_inputs()
            outs.append(np.concatenate((tick(), tick.context.get_discrete_state_vector().value())))
        worst = max(worst, np.abs(outs[0] - outs[1]).max() / max(1.0, np.abs(outs[0]).max()))
    print(f"largest difference of [force, v(M_hat), f_d_hat] over {len(samples)} ticks, "
          f"relative to the largest entry: {worst:.1e}")  # fmt: skip

    cores = {"5ddfc47": core_step(core, samples), "current": core_step(inertia_free, samples)}
    candidates = {f"tick {n}": t for n, t in ticks.items()} | {
        f"core {n}": c for n, c in cores.items()
    }
    prepare = {f"tick {n}": t.set_inputs for n, t in ticks.items()}
    m = interleaved(candidates, args.ticks, args.rounds, prepare)
    print(f"{'median [us]':40s} {'5ddfc47':>9s} {'current':>9s} {'ratio':>7s}")
    for label, kind in (("tracker tick (update + dual_force)", "tick"),
                        ("core functions (speed_table form)", "core")):  # fmt: skip
        old, new = m[f"{kind} 5ddfc47"], m[f"{kind} current"]
        print(f"{label:40s} {old:9.1f} {new:9.1f} {new / old:7.3f}")
    print(f"current tick / 5ddfc47 core functions: {m['tick current'] / m['core 5ddfc47']:.3f}")

    if args.profile:
        for name, tick in ticks.items():
            profile = cProfile.Profile()
            profile.enable()
            for _ in range(5000):
                tick.set_inputs()
                tick()
            profile.disable()
            print(f"--- {name}")
            pstats.Stats(profile).sort_stats("tottime").print_stats(15)


if __name__ == "__main__":
    main()
