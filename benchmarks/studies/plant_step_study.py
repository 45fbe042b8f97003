"""The platform plant's integration, scenario by scenario: each platform scenario's metrics
with the plant discrete or continuous (fixed-step Runge-Kutta at the plant step) at several
steps, against a converged reference (the continuous plant at a quarter of the shipped step,
checked by the half step), with the CPU time of each run.

Run: python benchmarks/studies/plant_step_study.py [--only SUBSTRING] [--duration S] [--out FILE]
Writes a JSON (by default results/studies/plant_step_study.json, from the working directory)
of {scenario: {setting: {"metrics": ..., "cpu_s": ..., "sim_s": ...}}}, resumes from it, and
prints, per scenario, the largest relative difference of any metric from the reference.
"""

from __future__ import annotations

import argparse
import dataclasses as dc
import json
import time
from pathlib import Path

import numpy as np

from dqdrake.scenario import load_scenario, simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def with_plant(s, integration: str, h: float, scheme: str = "runge_kutta3"):
    """The scenario with its plant integrated as asked (the PWM step follows the plant's)."""
    sim = s.simulation
    if integration == "continuous":
        sim = dc.replace(sim, integrator=scheme, max_step=h, fixed_step=True)
    else:
        sim = dc.replace(sim, max_step=max(sim.max_step, h), fixed_step=False)
    return dc.replace(s, plant_integration=integration, plant_time_step=h, simulation=sim)


def settings(s) -> dict:
    """The scenario as shipped, the plant steps and integrations it could ship with, and the
    reference: the continuous plant under RK3 at 0.5 ms (converged: 1 ms gives the same
    metrics to well under the 1% asked, and RK3's error falls eightfold per halving)."""
    cases = {"shipped": s}
    candidates = {
        "discrete 1 ms": with_plant(s, "discrete", 1e-3),
        "discrete 2 ms": with_plant(s, "discrete", 2e-3),
        "continuous RK2 2 ms": with_plant(s, "continuous", 2e-3, "runge_kutta2"),
        "continuous RK3 2 ms": with_plant(s, "continuous", 2e-3),
        "reference/2: continuous RK3 1 ms": with_plant(s, "continuous", 1e-3),
        "reference: continuous RK3 0.5 ms": with_plant(s, "continuous", 5e-4),
    }
    for name, candidate in candidates.items():
        same = (candidate.plant_integration, candidate.plant_time_step, candidate.simulation) == (
            s.plant_integration, s.plant_time_step, s.simulation)  # fmt: skip
        if not same:
            cases[name] = candidate
    return cases


def relative_differences(metrics: dict, reference: dict) -> dict:
    out = {}
    for name, value in reference.items():
        if isinstance(value, (int, float)) and name in metrics and np.isfinite(value):
            scale = max(abs(value), 1e-12)
            out[name] = abs(metrics[name] - value) / scale
    return out


def markdown(results: dict, shipped: dict) -> str:
    """Per scenario: the largest relative difference of any metric from the reference, at the
    setting it ships with and at the others run (``shipped``: scenario -> setting name)."""
    lines = ["| scenario | setting | worst metric difference from the reference | metric |",
             "|---|---|---|---|"]  # fmt: skip
    for scenario, rows in results.items():
        reference = next((v for k, v in rows.items() if k.startswith("reference:")), None)
        if reference is None:
            continue
        for name, row in rows.items():
            if name.startswith("reference:"):
                continue
            diff = relative_differences(row["metrics"], reference["metrics"])
            worst = max(diff, key=diff.get)
            label = f"**{name}** (shipped)" if name == shipped.get(scenario) else name
            lines.append(f"| `{scenario}` | {label} | {100 * diff[worst]:.3f}% | `{worst}` |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="", help="a scenario file name, or a substring")
    parser.add_argument("--duration", type=float, default=None)
    parser.add_argument("--out", type=Path, default=Path("results/studies/plant_step_study.json"))
    parser.add_argument("--skip", default="", help="comma-separated settings not to run")
    args = parser.parse_args()
    results = json.loads(args.out.read_text()) if args.out.is_file() else {}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    pattern = args.only if args.only.endswith(".yaml") else f"platform_*{args.only}*.yaml"
    for path in sorted(SCENARIOS.glob(pattern)):
        s = load_scenario(path)
        rows = results.setdefault(s.name, {})
        for name, scenario in settings(s).items():
            if name in rows or name in args.skip.split(","):
                continue
            start = time.process_time()
            result = simulate(scenario, duration=args.duration)
            rows[name] = {
                "metrics": {k: v for k, v in result.metrics.items() if isinstance(v, (int, float))},
                "cpu_s": time.process_time() - start,
                "sim_s": result.sim_time_s - s.start_time,
                "status": result.status,
            }
            args.out.write_text(json.dumps(results, indent=1))
            print(f"{s.name:<50} {name:<40} {rows[name]['cpu_s']:8.1f} s", flush=True)
        reference = next((v for k, v in rows.items() if k.startswith("reference:")), None)
        if reference is None:
            continue
        reference = reference["metrics"]
        for name, row in rows.items():
            diff = relative_differences(row["metrics"], reference)
            worst = max(diff, key=diff.get) if diff else None
            print(f"  {name:<44} worst {diff.get(worst, 0.0):9.2e} ({worst})")


if __name__ == "__main__":
    main()
