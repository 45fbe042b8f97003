"""What a Monte Carlo campaign pays besides simulating: a worker process's start (imports and
loading the campaign, which checks every value it can draw), and each run's start-up in a
worker that has already run one (the dispersed scenario, its diagram, the simulator, the
metrics), timed as the wall time of runs shortened to ``--duration`` (default 0.02 s, whose
simulation costs a few milliseconds).

Run: python benchmarks/speed/montecarlo_startup.py [CAMPAIGN] [--runs N] [--duration S]
"""

from __future__ import annotations

import argparse
import dataclasses as dc
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CAMPAIGN = ROOT / "campaigns" / "platform_5dof_dispersed.yaml"


def process_start(campaign: Path) -> float:
    """Wall time of a fresh interpreter importing the runner and loading ``campaign``."""
    code = (
        "from dqdrake.montecarlo import load_campaign; "
        "from dqdrake.montecarlo.worker import run_one; "
        f"load_campaign({str(campaign)!r})"
    )
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True)
    return time.perf_counter() - start


def per_run_startup(campaign: Path, runs: int, duration: float) -> list[float]:
    """Wall times of runs 1..runs of the campaign shortened to ``duration``, after run 0."""
    from dqdrake.montecarlo import load_campaign
    from dqdrake.montecarlo.worker import run_one

    shortened = dc.replace(load_campaign(campaign), duration=duration)
    run_one(shortened, 0)
    walls = []
    for run in range(1, runs + 1):
        start = time.perf_counter()
        row = run_one(shortened, run)
        walls.append(time.perf_counter() - start)
        if row["status"] == "failed":
            raise RuntimeError(f"run {run} failed: {row['reason']}")
    return walls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("campaign", nargs="?", type=Path, default=CAMPAIGN)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--duration", type=float, default=0.02)
    args = parser.parse_args()
    starts = [process_start(args.campaign) for _ in range(3)]
    walls = per_run_startup(args.campaign, args.runs, args.duration)
    print(f"campaign: {args.campaign.name}")
    print(
        f"worker process start (imports, campaign load): median {statistics.median(starts):.2f} s"
    )
    print(
        f"per-run start-up ({args.runs} runs of {args.duration:g} s): median "
        f"{statistics.median(walls):.3f} s, min {min(walls):.3f} s, max {max(walls):.3f} s"
    )


if __name__ == "__main__":
    main()
