"""Median time of one 100 Hz DQ-MEKF step: propagation (one RK4 sub-step), plus a pose update
when a pose arrives (issue 4's target: <= 100 us).

Run: python benchmarks/dq_mekf_step.py [--repeat N]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from dqdrake.algebra import dq_from_pose
from dqdrake.estimation import DqMekfEstimate, propagate, update_pose


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5000)
    args = parser.parse_args()
    q = dq_from_pose([0.7071, 0.0, 0.0, 0.7071], r_I=[0.0, 0.0, -1.4])
    q = q / np.linalg.norm(q[:4])
    est = DqMekfEstimate(q, np.zeros(6), 1e-3 * np.eye(12))
    Q, R = np.diag([1e-6] * 6 + [1e-4] * 6), 1e-6 * np.eye(8)
    w_m = np.array([0.01, 0.02, -0.01, 0.1, 0.0, 0.05])
    for name, with_update in (("propagation", False), ("propagation + pose update", True)):
        times = []
        for _ in range(args.repeat):
            start = time.perf_counter()
            est = propagate(est, w_m, 0.01, Q)
            if with_update:
                est, _ = update_pose(est, est.q_hat, R)
            times.append(time.perf_counter() - start)
        print(f"{name:>28}: median {1e6 * statistics.median(times):6.1f} us")


if __name__ == "__main__":
    main()
