"""Median time of one 100 Hz tick of the platform's inertia-free controller (§6.7.4 gains), as
the LeafSystem's tick (discrete update of v(M_hat), then the dual_force output on the new
state) against the bare core functions it calls, interleaved in one process: their ratio is
what the Drake system adds to the math. Each tick has new inputs (a 5-DOF pose near its
reference, set outside the timed part), so no cache is reused from the tick before.

Run: python benchmarks/speed/controller_step.py [--ticks N] [--rounds R] [--profile]
"""

from __future__ import annotations

import argparse
import cProfile
import dataclasses as dc
import pstats
import statistics
import time

import numpy as np

from dqdrake.algebra import (
    dq_from_pose,
    dq_translation_in_parent,
    dual_inertia_from_vector,
    euler321_to_quat,
)
from dqdrake.control import inertia_free
from dqdrake.dynamics import error_dual_quaternion
from dqdrake.platform.control_law import make_inertia_free_tracker, platform_law

CONTROLLER = dc.replace(platform_law(), K_r=0.74, K_q=0.2, K_v=84.37, K_omega=15.0, K_i=500.0)
CONTROLLER.check()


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
    """The core functions one tick calls, as benchmarks/speed/speed_table.py times them."""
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
    parser.add_argument("--profile", action="store_true", help="cProfile the tick")
    args = parser.parse_args()
    samples = inputs(1000)
    tick = Tick(make_inertia_free_tracker(CONTROLLER), samples)
    candidates = {"tick": tick, "core": core_step(inertia_free, samples)}
    m = interleaved(candidates, args.ticks, args.rounds, {"tick": tick.set_inputs})
    print(f"{'median [us]':40s}")
    print(f"{'tracker tick (update + dual_force)':40s} {m['tick']:9.1f}")
    print(f"{'core functions (speed_table form)':40s} {m['core']:9.1f}")
    print(f"{'tick / core functions':40s} {m['tick'] / m['core']:9.3f}")

    if args.profile:
        profile = cProfile.Profile()
        profile.enable()
        for _ in range(5000):
            tick.set_inputs()
            tick()
        profile.disable()
        pstats.Stats(profile).sort_stats("tottime").print_stats(15)


if __name__ == "__main__":
    main()
