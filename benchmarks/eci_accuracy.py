"""ECI integration accuracy: the relative pose error at the chosen accuracy vs 100x tighter.

The chaser is integrated in ECI (|r| up to 4e7 m) while the quantity of interest is the
relative pose (~1 m). Issue 3's bar: over a full orbit, the relative position error changes by
less than 1e-4 m between the scenario's accuracy and a 100x tighter one.

Run: python benchmarks/eci_accuracy.py [SCENARIO.yaml] [--duration S]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from dqdrake.scenario import load_scenario, simulate

DEFAULT = Path(__file__).resolve().parents[1] / "scenarios" / "orbit_molniya_ellipse_tracking.yaml"


def compare(path: Path, duration: float | None) -> dict[str, float]:
    runs = []
    for factor in (1.0, 0.01):
        scenario = load_scenario(path)
        scenario.simulation.accuracy *= factor
        start = time.perf_counter()
        result = simulate(scenario, duration=duration)
        runs.append((scenario.simulation.accuracy, time.perf_counter() - start, result))
    (acc, wall, a), (acc_tight, wall_tight, b) = runs
    n = min(len(a.times), len(b.times))
    assert np.allclose(a.times[:n], b.times[:n])
    dr = np.linalg.norm(a.logs["error_r_BD_B"][:n] - b.logs["error_r_BD_B"][:n], axis=1)
    dq = np.abs(a.logs["error_attitude_error_deg"][:n] - b.logs["error_attitude_error_deg"][:n])
    return {
        "accuracy": acc,
        "wall_s": wall,
        "tight_accuracy": acc_tight,
        "tight_wall_s": wall_tight,
        "max_position_change_m": float(dr.max()),
        "max_attitude_change_deg": float(dq.max()),
        "delta_v_change_m_s": abs(a.metrics["delta_v_m_s"] - b.metrics["delta_v_m_s"]),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(DEFAULT))
    parser.add_argument("--duration", type=float, help="instead of the scenario's full duration")
    args = parser.parse_args()
    for key, value in compare(Path(args.scenario), args.duration).items():
        print(f"{key:>26}: {value:.4g}")


if __name__ == "__main__":
    main()
