"""Speed-up of a Monte Carlo campaign on the local process pool against the same campaign run
serially in this process: 20 dispersed runs of the first 2 s of §6.7.4 (the campaign of
tests/montecarlo/test_campaigns.py), each way repeated, the median wall times and their ratio.

On two idle cores a pool of 2 should take about half the serial time (we expect a ratio
below 0.75, leaving room for the pool's start); "runs at once" (the sum of the runs' wall
times over the campaign's) should be near the number of workers. Neither holds while other
jobs occupy the cores, which is why this is measured here and not asserted in a test.

Run: python benchmarks/speed/montecarlo_pool_speedup.py [--workers K] [--repeats N] [--runs R]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

from dqdrake.montecarlo import load_campaign
from dqdrake.montecarlo.runner import run_campaign

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"

CAMPAIGN = f"""
name: pool_speedup
scenario: {SCENARIO}
runs: {{runs}}
base_seed: 77
duration: 2.0
dispersions:
  - path: initial_state.euler_deg
    normal_sigma: [0.5, 0.5, 0.5]
  - path: estimator.r_CR_OI_I_0
    normal_sigma: [0.003, 0.003, 0.0]
  - path: platform.r_s_CR_S
    uniform_half_width: [1.0e-4, 1.0e-4, 1.0e-4]
  - path: platform.thrust_factor
    normal_sigma: 0.02
  - paths: [sensors.vicon.sigma_q, sensors.vicon.sigma_r, sensors.rate_gyros.sigma_deg_s]
    uniform_half_width: 0.25
    operation: multiply
"""


class _Quiet:
    def write(self, text: str) -> None:
        pass

    def flush(self) -> None:
        pass


def campaign_wall(campaign, workers: int) -> tuple[float, float]:
    """(wall time of the runs [s], runs in flight on average) of one campaign into a fresh
    folder."""
    with tempfile.TemporaryDirectory() as out:
        summary = run_campaign(campaign, out, workers=workers, stream=_Quiet())
    wall = summary["wall_time_s"]  # from the first submission to the last row
    return wall, summary["sum_of_run_wall_times_s"] / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--runs", type=int, default=20)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "pool_speedup.yaml"
        path.write_text(CAMPAIGN.format(runs=args.runs))
        campaign = load_campaign(path)
    serial, pool, busy = [], [], []
    for _ in range(args.repeats):  # alternated, so that a change of load hits both
        serial.append(campaign_wall(campaign, 1)[0])
        wall, in_flight = campaign_wall(campaign, args.workers)
        pool.append(wall)
        busy.append(in_flight)
    s, p = statistics.median(serial), statistics.median(pool)
    print(f"{args.runs} runs of 2 s of §6.7.4, median of {args.repeats}:")
    print(f"  serial            {s:7.2f} s")
    in_flight = statistics.median(busy)
    print(f"  pool of {args.workers}         {p:7.2f} s   ({in_flight:.2f} runs at once)")
    print(f"  pool / serial     {p / s:7.3f}")


if __name__ == "__main__":
    main()
