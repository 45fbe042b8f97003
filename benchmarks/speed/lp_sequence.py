"""The thruster LP's inputs (u, q_SI) at every 100 Hz update of the §6.7.4 closed loop from the
moment the controller is on: the sequence allocation_step.py and speed_table.py time the warm
LP on. They record it at their start from a run of the checkout they import (about 27.5 s
simulated: the updates from 20 s to 45 s); this script saves one to a file, which they read
with ``--lp-sequence FILE`` instead (to time an older checkout on the same instances).

Run: python benchmarks/speed/lp_sequence.py --out FILE [--duration S]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"
DURATION = 27.5  # [s] simulated from the experiment's clock (17.5 s)


def record(duration: float = DURATION) -> dict[str, np.ndarray]:
    """{"t", "u", "q_SI"}: the time and the LP's inputs at each update of the allocator, from
    the first nonzero command on."""
    from dqdrake.platform.allocation import allocators as allocator_systems
    from dqdrake.scenario import load_scenario, simulate

    rows = []
    update = allocator_systems.ThrusterAllocator._update

    def recorded(self, context, state):
        u = self.GetInputPort("force_torque_command").Eval(context)
        rows.append((context.get_time(), *u, *self.GetInputPort("q_SI").Eval(context)))
        update(self, context, state)

    # The handler is bound when the system is built: patch the class before simulate builds it.
    allocator_systems.ThrusterAllocator._update = recorded
    try:
        simulate(load_scenario(SCENARIO), duration=duration)
    finally:
        allocator_systems.ThrusterAllocator._update = update
    rows = np.array(rows)
    on = np.abs(rows[:, 1:6]).sum(1) > 0.0
    rows = rows[np.argmax(on) :]
    return {"t": rows[:, 0], "u": rows[:, 1:6], "q_SI": rows[:, 6:10]}


def sequence(path: Path | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
    """[(u, q_SI), ...]: read from ``path`` (saved by this script), else recorded now."""
    data = np.load(path) if path is not None else record()
    return list(zip(data["u"], data["q_SI"], strict=True))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="the .npz file to write")
    parser.add_argument("--duration", type=float, default=DURATION, help="simulated seconds")
    args = parser.parse_args()
    data = record(args.duration)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(args.out, **data)
    print(f"{len(data['t'])} updates from t = {data['t'][0]:.2f} s to {args.out}")


if __name__ == "__main__":
    main()
