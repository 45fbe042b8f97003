"""Record the thruster LP's inputs (u, q_SI) at every 100 Hz update of the §6.7.4 closed loop,
from the moment the controller is on, into tests/allocation/data/thruster_lp_sequence.npz: the
recorded sequence of test_thruster_lp.py and test_allocator_systems.py (a script, not a test:
pytest does not collect it).

Run: python tests/allocation/record_thruster_lp_sequence.py [--duration S]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from dqdrake.platform.allocation import allocators as allocator_systems
from dqdrake.scenario import load_scenario, simulate

HERE = Path(__file__).resolve().parent
SCENARIO = HERE.parents[1] / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"
OUT = HERE / "data" / "thruster_lp_sequence.npz"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=27.5)
    args = parser.parse_args()
    rows = []
    update = allocator_systems.ThrusterAllocator._update

    def recorded(self, context, state):
        rows.append((context.get_time(), *self._u.Eval(context), *self._q.Eval(context)))
        update(self, context, state)

    # The handler is bound when the system is built: patch the class before simulate builds it.
    allocator_systems.ThrusterAllocator._update = recorded
    try:
        scenario = load_scenario(SCENARIO)
        result = simulate(scenario, duration=args.duration)
    finally:
        allocator_systems.ThrusterAllocator._update = update
    rows = np.array(rows)
    on = np.abs(rows[:, 1:6]).sum(1) > 0.0
    rows = rows[np.argmax(on) :]
    np.savez_compressed(OUT, t=rows[:, 0], u=rows[:, 1:6], q_SI=rows[:, 6:10])
    print(f"{len(rows)} updates from t = {rows[0, 0]:.2f} s to {OUT} ({OUT.stat().st_size} B)")
    print(result.metrics)


if __name__ == "__main__":
    main()
