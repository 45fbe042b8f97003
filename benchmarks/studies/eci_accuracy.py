"""ECI integration accuracy: the relative pose error at the chosen accuracy vs 100x tighter.

The chaser is integrated in ECI (|r| up to 4e7 m) while the quantity of interest is the
relative pose (~1 m). Our bar: over a full orbit, the relative position error changes by
less than 1e-4 m between the scenario's accuracy and a 100x tighter one.

Run: python benchmarks/studies/eci_accuracy.py [SCENARIO.yaml] [--duration S]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from dqdrake.orbit.scenario.accuracy import compare

DEFAULT = Path(__file__).resolve().parents[2] / "scenarios" / "orbit_molniya_ellipse_tracking.yaml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(DEFAULT))
    parser.add_argument("--duration", type=float, help="instead of the scenario's full duration")
    args = parser.parse_args()
    for key, value in compare(Path(args.scenario), args.duration).items():
        print(f"{key:>26}: {value:.4g}")


if __name__ == "__main__":
    main()
