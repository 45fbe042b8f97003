"""Median time of one thruster LP solve (Clp and Clarabel) and one VSCMG allocation (our
targets: LP <= 200 us, VSCMG <= 100 us).

Run: python benchmarks/allocation_step.py [--repeat N]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from dqdrake.algebra import quat_exp
from dqdrake.allocation.thruster_lp import ThrusterLp, allocation_matrix
from dqdrake.allocation.vscmg import Cluster, VscmgAllocation, allocate
from dqdrake.platform.parameters import PlatformParameters


def median_us(step, repeat: int, *args) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        step(*args)
        times.append(time.perf_counter() - start)
    return 1e6 * statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2000)
    args = parser.parse_args()
    p = PlatformParameters()
    rng = np.random.default_rng(0)
    q = quat_exp(np.array([0.1, -0.1, 0.5]))
    P = allocation_matrix(p.thruster_directions, p.thruster_positions, q)
    u = P @ (rng.uniform(0, 1, 12) * 1.5 * p.T_max)
    for solver in ("clp", "clarabel"):
        lp = ThrusterLp(p.thruster_directions, p.thruster_positions, 1.5 * p.T_max, solver=solver)
        t = median_us(lp.solve, args.repeat, u, q, lp.programs())
        print(f"thruster LP ({solver:>8}): median {t:6.1f} us")
    cluster = Cluster.from_parameters(p)
    state = (np.radians([183.25, 359.37, 124.90, 0]), np.array([188.2, 185.9, 187.6, 0.0]),
             np.array([0.01, -0.002, 0.05]), np.array([0.01, 0.02, -0.03]))  # fmt: skip
    for mode in ("vscmg", "cmg"):
        config = VscmgAllocation(mode=mode, operational=np.array([1.0, 1.0, 1.0, 0.0]))
        t = median_us(allocate, args.repeat, cluster, config, *state)
        print(f"VSCMG allocation ({mode:>5}): median {t:6.1f} us")


if __name__ == "__main__":
    main()
