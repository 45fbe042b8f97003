"""Real-time factor (simulated seconds per wall-clock second) of every shipped scenario.

Run: python benchmarks/speed/real_time_factor.py [--duration S] [--repeat N] [--only SUBSTRING]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from dqdrake.scenario import load_scenario, simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, help="simulate this long instead of the full run")
    parser.add_argument("--repeat", type=int, default=1, help="runs per scenario (median kept)")
    parser.add_argument("--only", default="", help="only scenarios whose name contains this")
    args = parser.parse_args()
    print(f"{'scenario':<55} {'sim [s]':>8} {'wall [s]':>9} {'RTF':>7}")
    for path in sorted(SCENARIOS.glob(f"*{args.only}*.yaml" if args.only else "*.yaml")):
        scenario = load_scenario(path)
        walls = []
        for _ in range(args.repeat):
            start = time.perf_counter()
            result = simulate(scenario, duration=args.duration)
            walls.append(time.perf_counter() - start)
        wall = statistics.median(walls)
        simulated = result.sim_time_s - getattr(scenario, "start_time", 0.0)
        print(f"{scenario.name:<55} {simulated:8.1f} {wall:9.2f} {simulated / wall:7.1f}")


if __name__ == "__main__":
    main()
