"""Median time of one thruster LP solve and one VSCMG allocation (our targets: LP <= 60 us,
VSCMG <= 100 us).

The LP: today's solve (the dual simplex from the last optimal basis, the LP solver when that
fails) against Clp from scratch at every solve (the LP solver alone, on the package's own
program, ``ThrusterLp.programs``: how every solve was made before the warm start), interleaved
in this process: on the §6.7.4 sequence (100 Hz, warm from the previous update's basis;
recorded at the start from a run of the closed loop, see lp_sequence.py, or read with
``--lp-sequence FILE``) and on random feasible instances (warm from the previous, unrelated,
one).

Both are timed in alternating blocks of instances (as a loop of solves finds its caches) and
one call each in turn (each call after the other's, as in a closed loop where other systems
run between two updates).

Run: python benchmarks/speed/allocation_step.py [--repeat N] [--passes N] [--block N]
     [--lp-sequence FILE]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np
from lp_sequence import sequence  # the sibling script's recorder
from pydrake.solvers import ClpSolver
from timing import median_us  # the sibling script

from dqdrake.algebra import quat_exp
from dqdrake.platform.allocation.thruster_lp import ThrusterLp, allocation_matrix
from dqdrake.platform.allocation.vscmg import Cluster, VscmgAllocation, allocate
from dqdrake.platform.parameters import PlatformParameters


def clp_from_scratch(lp: ThrusterLp):
    """solve(u, q_SI) -> (T, |u - P T|_1): the LP of ``lp`` solved by Clp from scratch, on a
    workspace of its own (``lp.programs()``). For the feasible instances timed here."""
    w, (directions, positions), upper = lp.programs(), lp.geometry, lp.T_max_lp
    solver = ClpSolver()

    def solve(u, q_SI):
        P = allocation_matrix(directions, positions, q_SI)
        w.equality.evaluator().UpdateCoefficients(P, u)
        result = solver.Solve(w.prog)
        if not result.is_success():
            raise RuntimeError(f"Clp: {result.get_solution_result()}")
        T = np.clip(result.GetSolution(w.T), 0.0, upper)
        return T, float(np.abs(u - P @ T).sum())

    return solve


def interleaved(lp: ThrusterLp, clp, instances, passes: int, block: int):
    """Medians [us] of today's solve and Clp's from scratch of each instance, in alternating blocks
    of ``block`` instances (which goes first alternates too; block = 1: one call each in
    turn, so that each call finds the caches as the other left them), and the pivots each
    solve took (-1: the LP solver)."""
    programs = lp.programs()
    new, old, pivots = [], [], []
    for k in range(passes):
        basis = None
        for i in range(0, len(instances), block):
            part = instances[i : i + block]
            for first in ((i // block + k) % 2, 1 - (i // block + k) % 2):
                for u, q in part:
                    start = time.perf_counter()
                    if first:
                        result = lp.solve(u, q, programs, basis)
                        new.append(time.perf_counter() - start)
                        basis = result.basis
                        pivots.append(result.pivots)
                    else:
                        clp(u, q)
                        old.append(time.perf_counter() - start)
    new, pivots = 1e6 * np.array(new), np.array(pivots)
    return np.median(new), 1e6 * statistics.median(old), pivots, np.median(new[pivots == 0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2000)
    parser.add_argument("--passes", type=int, default=2)
    parser.add_argument("--block", type=int, default=25)
    parser.add_argument("--lp-sequence", type=Path, help="the §6.7.4 sequence from a file")
    args = parser.parse_args()
    p = PlatformParameters()
    T_lp = 1.5 * p.T_max
    lp = ThrusterLp(p.thruster_directions, p.thruster_positions, T_lp, policy="least_violation")
    clp = clp_from_scratch(lp)
    recorded = sequence(args.lp_sequence)
    rng = np.random.default_rng(0)
    random = []
    for _ in range(1000):
        q = quat_exp(np.array([*rng.uniform(-0.25, 0.25, 2), rng.uniform(-np.pi / 2, np.pi / 2)]))
        P = allocation_matrix(p.thruster_directions, p.thruster_positions, q)
        random.append((P @ (rng.uniform(0, 1, 12) * T_lp), q))
    for name, instances in (
        ("recorded §6.7.4 sequence", recorded),
        ("random feasible instances", random),
    ):
        print(f"thruster LP, {name} ({len(instances)} x {args.passes}):")
        for block in (args.block, 1):
            new, old, pivots, new_0 = interleaved(lp, clp, instances, args.passes, block)
            print(f"  blocks of {block:3d}: warm dual simplex median {new:6.1f} us "
                  f"(0 pivots: {new_0:6.1f}), Clp from scratch {old:6.1f} us, "
                  f"ratio {new / old:.3f}")  # fmt: skip
        counts = ", ".join(f"{k}: {np.mean(pivots == k):.1%}" for k in np.unique(pivots))
        print(f"  pivots per solve (-1: Clp): {counts}")
    u, q = random[0]
    matrix = (median_us(lp.bordered, args.repeat, u, q),
              median_us(allocation_matrix, args.repeat, p.thruster_directions,
                        p.thruster_positions, q))  # fmt: skip
    print(f"  A = [[P, u, 0], [w, 0, -1]] {matrix[0]:.1f} us, allocation_matrix {matrix[1]:.1f} us")
    cluster = Cluster.from_parameters(p)
    state = (np.radians([183.25, 359.37, 124.90, 0]), np.array([188.2, 185.9, 187.6, 0.0]),
             np.array([0.01, -0.002, 0.05]), np.array([0.01, 0.02, -0.03]))  # fmt: skip
    for mode in ("vscmg", "cmg"):
        config = VscmgAllocation(mode=mode, operational=np.array([1.0, 1.0, 1.0, 0.0]))
        t = median_us(allocate, args.repeat, cluster, config, *state)
        print(f"VSCMG allocation ({mode:>5}): median {t:6.1f} us")


if __name__ == "__main__":
    main()
