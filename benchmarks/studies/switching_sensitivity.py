"""The thruster experiments' metrics under a tiny perturbation, the noise seed and the plant.

Each thruster scenario is run N times with its initial attitude turned by k * 1e-7 deg on one
Euler angle (k = 0 .. N-1; k = 0 is the scenario as given) at the shipped discrete 2 ms
plant, the discrete 1 ms plant and the continuous plant under fixed-step RK3 at 1 ms (the
finest, the reference), and N times with seeds seed .. seed + N-1 (the noise realisations;
at the shipped setting, or at every setting with ``--seeds-at all``).

For every metric and setting: mean, std (ddof 1), min, max, std/|mean| and the largest move
of a perturbed run from the unperturbed one; each setting's mean against the reference's
(|mean - mean_ref| / std_ref, relative difference); with seeds at every setting, the seed by
seed relative differences from the reference. The PWM + Schmitt trigger decides each valve
at 100 Hz, so a perturbation could flip a decision and move a peak by a finite amount: the
spreads show whether it does (a metric that moves in proportion to k does not).

``--scan DEG,...``: one run per perturbation size at the shipped and the finest setting,
(x - x_0) / |x_0| per metric (where the response stops being linear). ``--zero-step
DURATION``: the plant's time_step-0 path (a continuous plant, the valves Drake's
FirstOrderLowPassFilter of 0/1 commands, the PWM edges located by witness functions) under
an error-controlled integrator (``--zero-step-integrator``, ``--zero-step-accuracy``, default
1e-6, max_step 0.01) for DURATION s (0: the full run; for a shorter one, the 1 ms settings
are run over the same time to compare with).

Run: python benchmarks/studies/switching_sensitivity.py [--only SUBSTRING] [--runs N] [--out FILE]
     [--scenarios DIR] [--angle 0|1|2] [--delta DEG] [--seeds-at none|shipped|all]
     [--scan DEG,...] [--zero-step DURATION]
Writes a JSON (by default results/studies/switching_sensitivity.json, from the working
directory) of {scenario: {"runs": {setting: {run: {"metrics", "cpu_s", "wall_s", ...}}},
"statistics", "against_reference", "paired_seeds", "scan", "zero_step"}}, resumes from it
(runs already in it are not run again) and prints the tables in markdown. Each run is one
simulation in this process; on a shared machine run it alone, under ``nice -n 10``.
"""

from __future__ import annotations

import argparse
import dataclasses as dc
import json
import time
from pathlib import Path
from unittest import mock

import numpy as np
from plant_step_study import with_plant
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorStatus

import dqdrake
import dqdrake.platform.scenario.build as platform_build
from dqdrake.scenario import kind_of, load_scenario, simulate, simulator_config
from dqdrake.systems.logs import collect_logs

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
THRUSTER_SCENARIOS = (
    "platform_3dof_thrusters_attitude_tracking",
    "platform_5dof_thrusters_pose_tracking",
)
SHIPPED = "discrete 2 ms (shipped)"
REFERENCE = "continuous RK3 1 ms"
SEEDS = "seeds, discrete 2 ms"


def seed_group(setting: str) -> str:
    """The name of a setting's seed runs."""
    return "seeds, " + setting.removesuffix(" (shipped)")


ZERO_STEP_ACCURACY = 1e-6
ZERO_STEP_MAX_STEP = 0.01


def plant_settings(s) -> dict:
    """The settings compared, the shipped one first and the finest (the reference) last."""
    return {
        SHIPPED: with_plant(s, "discrete", 2e-3),
        "discrete 1 ms": with_plant(s, "discrete", 1e-3),
        REFERENCE: with_plant(s, "continuous", 1e-3),
    }


def perturbed(s, k: int, angle: int, delta_deg: float):
    """``s`` with its initial attitude turned by k * delta_deg on Euler angle ``angle``,
    validated (the shipped scenario is not touched)."""
    euler = np.array(s.initial_state.euler_deg, dtype=float)
    euler[angle] += k * delta_deg
    p = dc.replace(s, initial_state=dc.replace(s.initial_state, euler_deg=euler))
    p = kind_of(p).validate(p)
    moved = p.initial_state.euler_deg - np.asarray(s.initial_state.euler_deg, dtype=float)
    expected = np.zeros(3)
    expected[angle] = k * delta_deg
    if not np.allclose(moved, expected, rtol=1e-6, atol=1e-15):
        raise AssertionError(f"perturbation k={k} gave {moved.tolist()}")
    return p


def zero_step(s, integrator: str, accuracy: float = ZERO_STEP_ACCURACY):
    """``s`` on the plant's time_step-0 path under an error-controlled ``integrator``."""
    sim = dc.replace(
        s.simulation,
        integrator=integrator,
        accuracy=accuracy,
        max_step=ZERO_STEP_MAX_STEP,
        fixed_step=False,
    )
    return dc.replace(s, plant_integration="continuous", plant_time_step=0.0, simulation=sim)


def simulate_zero_step(s, duration: float | None):
    """Run ``s`` (from :func:`zero_step`) as ``simulate`` would. The scenario schema asks for a
    positive plant_time_step, so everything else is validated with the step at max_step, and
    the diagram is built with the validator passed over for the step (the station and the
    flight computer take 0: the continuous valves and the witnessed PWM)."""
    sim = s.simulation if duration is None else dc.replace(s.simulation, duration=duration)
    s = dc.replace(s, simulation=sim)
    kind = kind_of(s)
    kind.validate(dc.replace(s, plant_time_step=sim.max_step))
    with mock.patch.object(platform_build, "validate_platform", lambda scenario: scenario):
        diagram = kind.build_diagram(s)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(s), simulator)
    context = simulator.get_context()
    # The Simulator isolates witness triggers to a window set by the context's accuracy, which
    # ApplySimulatorConfig leaves unset (it sets the integrator's): without it, error control
    # stops at the first PWM edge ("accuracy is not set in the context").
    context.SetAccuracy(sim.accuracy)
    t_start = context.get_time()
    status = simulator.AdvanceTo(t_start + sim.duration)
    stopped = status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition
    times, logs = collect_logs(diagram, context)
    metrics = kind.metrics(s, logs, times)
    stats = {
        "steps_taken": simulator.get_integrator().get_num_steps_taken(),
        "derivative_evaluations": simulator.get_integrator().get_num_derivative_evaluations(),
        "largest_step_s": simulator.get_integrator().get_largest_step_size_taken(),
        "smallest_step_s": simulator.get_integrator().get_smallest_adapted_step_size_taken(),
    }
    return metrics, context.get_time() - t_start, "stopped" if stopped else "completed", stats


def run_one(s, duration: float | None, zero: bool = False) -> dict:
    start, wall = time.process_time(), time.perf_counter()
    extra = {}
    if zero:
        metrics, sim_s, status, extra = simulate_zero_step(s, duration)
    else:
        result = simulate(s, duration=duration)
        metrics, sim_s, status = result.metrics, result.sim_time_s - s.start_time, result.status
    return {
        "metrics": {k: v for k, v in metrics.items() if isinstance(v, (int, float))},
        "cpu_s": time.process_time() - start,
        "wall_s": time.perf_counter() - wall,
        "sim_s": sim_s,
        "status": status,
        **extra,
    }


def statistics(runs: dict) -> dict:
    """Per metric over the runs of one setting: n, mean, std (ddof 1), min, max,
    std/|mean| and the largest |x_k - x_0| / |x_0| (x_0: the first run, the unperturbed)."""
    names = [n for n in next(iter(runs.values()))["metrics"]]
    first = next(iter(runs.values()))["metrics"]
    out = {}
    for name in names:
        x = np.array([r["metrics"][name] for r in runs.values() if name in r["metrics"]])
        mean = float(np.mean(x))
        std = float(np.std(x, ddof=1)) if len(x) > 1 else 0.0
        scale = abs(mean) if mean != 0.0 else np.inf
        x0 = first[name]
        out[name] = {
            "n": len(x),
            "mean": mean,
            "std": std,
            "min": float(np.min(x)),
            "max": float(np.max(x)),
            "relative_spread": std / scale,
            "max_move_from_first": float(np.max(np.abs(x - x0)) / abs(x0)) if x0 else 0.0,
        }
    return out


def against_reference(stats: dict, reference: str) -> dict:
    """Per setting and metric: |mean - mean_ref| / std_ref and (mean - mean_ref) / |mean_ref|."""
    ref = stats[reference]
    out = {}
    for setting, table in stats.items():
        if setting == reference or setting.startswith("seeds, "):
            continue
        rows = {}
        for name, row in table.items():
            if name not in ref:
                continue
            r = ref[name]
            diff = row["mean"] - r["mean"]
            rows[name] = {
                # None: the reference's runs all agree and the setting's mean differs.
                "difference_over_std_ref": abs(diff) / r["std"]
                if r["std"] > 0
                else (0.0 if diff == 0.0 else None),
                "relative_difference": diff / abs(r["mean"]) if r["mean"] else 0.0,
            }
        out[setting] = rows
    return out


def paired_seeds(entry: dict) -> dict:
    """Each setting's seed runs against the finest setting's with the same seeds: per metric,
    the relative differences d = (x - x_ref) / |x_ref| seed by seed (mean, std, largest |d|),
    the finest setting's own spread over the seeds (std/|mean|) and |Δmean| / std_ref."""
    ref_runs = entry["runs"].get(seed_group(REFERENCE), {})
    out = {}
    for group, runs in entry["runs"].items():
        if not group.startswith("seeds, ") or group == seed_group(REFERENCE):
            continue
        common = [label for label in runs if label in ref_runs]
        if len(common) < 2:
            continue
        rows = {}
        for name in runs[common[0]]["metrics"]:
            x = np.array([runs[c]["metrics"][name] for c in common])
            r = np.array([ref_runs[c]["metrics"][name] for c in common])
            scale = np.where(r != 0.0, np.abs(r), 1.0)
            d = (x - r) / scale
            std_ref = float(np.std(r, ddof=1))
            diff = float(np.mean(x) - np.mean(r))
            rows[name] = {
                "n": len(common),
                "mean_d": float(np.mean(d)),
                "std_d": float(np.std(d, ddof=1)),
                "max_abs_d": float(np.max(np.abs(d))),
                "reference_spread": std_ref / abs(np.mean(r)) if np.mean(r) else 0.0,
                "difference_over_std_ref": abs(diff) / std_ref
                if std_ref
                else (0.0 if diff == 0.0 else None),
            }
        out[group] = rows
    return out


def zero_step_comparison(entry: dict) -> dict:
    """Each time_step-0 run against the perturbation runs of the 1 ms settings over the same
    time: per metric, (x - mean) / std and (x - mean) / |mean|."""
    out = {}
    for setting, runs in entry["runs"].items():
        if not setting.startswith("time_step 0") or "k=0" not in runs:
            continue
        label = setting[setting.rindex("(") + 1 : -1]
        x = runs["k=0"]["metrics"]
        rows = {}
        for base in ("discrete 1 ms", REFERENCE):
            group = base if label == "full" else f"{base} ({label})"
            if group not in entry["runs"]:
                continue
            stats = statistics(entry["runs"][group])
            rows[group] = {
                name: {
                    "value": x[name],
                    "mean": r["mean"],
                    "std": r["std"],
                    "difference_over_std": (x[name] - r["mean"]) / r["std"]
                    if r["std"]
                    else (0.0 if x[name] == r["mean"] else None),
                    "relative_difference": (x[name] - r["mean"]) / abs(r["mean"])
                    if r["mean"]
                    else 0.0,
                }
                for name, r in stats.items()
                if name in x
            }
        out[setting] = rows
    return out


def scan_table(entry: dict) -> dict:
    """Per scanned setting, perturbation [deg] and metric: (x - x_0) / |x_0|, x_0 the
    setting's unperturbed run."""
    out = {}
    for setting, runs in entry["runs"].items():
        base = setting.removeprefix("scan, ")
        if base == setting or "k=0" not in entry["runs"].get(base, {}):
            continue
        x0 = entry["runs"][base]["k=0"]["metrics"]
        out[setting] = {
            label: {
                name: (value - x0[name]) / abs(x0[name]) if x0[name] else float(value != 0.0)
                for name, value in run["metrics"].items()
                if name in x0
            }
            for label, run in sorted(runs.items(), key=lambda item: float(item[0].split()[0]))
        }
    return out


def _spread_cell(r: dict | None) -> str:
    if r is None:
        return "–"
    spread, move = 100 * r["relative_spread"], 100 * r["max_move_from_first"]
    return f"{r['mean']:.5g}, {spread:.2f}%, {move:.2f}%"


def _reference_cell(r: dict | None) -> str:
    if r is None:
        return "–"
    return f"{_ratio(r['difference_over_std_ref'])}, {100 * r['relative_difference']:+.2f}%"


def _ratio(x: float | None) -> str:
    return "∞" if x is None else f"{x:.2f}"


def _signed(x: float | None) -> str:
    return "∞" if x is None else f"{x:+.2f}"


def _table(head: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"]
    return lines + ["| " + " | ".join(row) + " |" for row in rows]


def _paired_cell(r: dict | None) -> str:
    if r is None:
        return "–"
    mean, std, worst = (100 * r[k] for k in ("mean_d", "std_d", "max_abs_d"))
    return f"{mean:+.2f}% ± {std:.2f}% (max {worst:.2f}%), {_ratio(r['difference_over_std_ref'])}"


def markdown(name: str, entry: dict) -> str:
    """The scenario's tables: spread per setting (perturbations, then seeds), means against
    the finest setting's, seed by seed differences, cost, the scan and the time_step-0 runs."""
    stats, ref = entry["statistics"], entry["against_reference"]
    perturbations = [k for k in stats if not k.startswith("seeds, ")]
    seeds = [k for k in stats if k.startswith("seeds, ")]
    lines = [f"### {name}", ""]
    for settings in (perturbations, seeds):
        if not settings:
            continue
        lines += _table(
            ["metric", *(f"{k}: mean, std/mean, max move" for k in settings)],
            [
                [f"`{m}`", *(_spread_cell(stats[k].get(m)) for k in settings)]
                for m in stats[SHIPPED]
            ],
        )
        lines.append("")
    lines += _table(
        ["metric", *(f"{k}: abs(Δmean)/std_ref, Δmean/mean_ref" for k in ref)],
        [[f"`{m}`", *(_reference_cell(ref[k].get(m)) for k in ref)] for m in stats[REFERENCE]],
    )
    paired = entry.get("paired_seeds", {})
    if paired:
        ref_seeds = seed_group(REFERENCE)
        lines += [
            "",
            f"Seed by seed against {ref_seeds} (mean ± std of the relative difference, "
            "largest; abs(Δmean)/std_ref):",
            "",
        ]
        names = list(next(iter(paired.values())))
        lines += _table(
            ["metric", f"{ref_seeds}: std/mean", *paired],
            [
                [
                    f"`{m}`",
                    f"{100 * next(iter(paired.values()))[m]['reference_spread']:.2f}%",
                    *(_paired_cell(paired[g].get(m)) for g in paired),
                ]
                for m in names
            ],
        )
    lines.append("")
    rows = []
    for k, runs in entry["runs"].items():
        cpu = [r["cpu_s"] for r in runs.values()]
        wall = [r["wall_s"] for r in runs.values()]
        sim = next(iter(runs.values()))["sim_s"]
        cost = f"{np.mean(cpu):.1f} ({min(cpu):.1f}–{max(cpu):.1f})"
        rows.append([k, str(len(runs)), cost, f"{np.mean(wall):.1f}", f"{sim:.1f}"])
    lines += _table(["setting", "runs", "CPU per run [s]", "wall per run [s]", "sim [s]"], rows)
    for setting, rows in entry.get("scan", {}).items():
        labels = list(rows)
        names = list(next(iter(rows.values()), {}))
        lines += ["", f"{setting}, (x - x_0)/x_0 per perturbation:", ""]
        lines += _table(
            ["metric", *labels],
            [[f"`{m}`", *(f"{rows[k].get(m, 0.0):+.1e}" for k in labels)] for m in names],
        )
    for setting, groups in entry.get("zero_step", {}).items():
        lines += ["", f"{setting}:", ""]
        names = list(next(iter(groups.values()), {}))
        lines += _table(
            ["metric", "value", *(f"{g}: mean, (x - mean)/std, rel." for g in groups)],
            [
                [
                    f"`{m}`",
                    f"{next(iter(groups.values()))[m]['value']:.5g}",
                    *(
                        f"{g[m]['mean']:.5g}, {_signed(g[m]['difference_over_std'])}, "
                        f"{100 * g[m]['relative_difference']:+.2f}%"
                        for g in groups.values()
                    ),
                ]
                for m in names
            ],
        )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="", help="a substring of the scenario name")
    parser.add_argument("--runs", type=int, default=6, help="perturbations (and seeds) per setting")
    parser.add_argument(
        "--out", type=Path, default=Path("results/studies/switching_sensitivity.json")
    )
    parser.add_argument("--scenarios", type=Path, default=SCENARIOS)
    parser.add_argument(
        "--angle",
        type=int,
        default=0,
        choices=(0, 1, 2),
        help="the Euler angle perturbed: 0 yaw, 1 pitch, 2 roll",
    )
    parser.add_argument("--delta", type=float, default=1e-7, help="perturbation step [deg]")
    parser.add_argument("--duration", type=float, default=None, help="shorter runs (tests)")
    parser.add_argument(
        "--scan", default="", metavar="DEG,DEG,...", help="single runs at these perturbations [deg]"
    )
    parser.add_argument(
        "--seeds-at",
        default="shipped",
        choices=("none", "shipped", "all"),
        help="the settings also run with seeds seed .. seed + N-1",
    )
    parser.add_argument(
        "--zero-step",
        type=float,
        default=None,
        metavar="DURATION",
        help="also the time_step-0 path for DURATION s (0: full run)",
    )
    parser.add_argument("--zero-step-accuracy", type=float, default=ZERO_STEP_ACCURACY)
    parser.add_argument(
        "--zero-step-integrator", default="runge_kutta3", choices=("runge_kutta3", "runge_kutta5")
    )
    args = parser.parse_args()
    results = json.loads(args.out.read_text()) if args.out.is_file() else {}
    meta = {
        "dqdrake": str(Path(dqdrake.__file__).parent),
        "angle": args.angle,
        "delta_deg": args.delta,
        "scenarios": str(args.scenarios),
        "duration": args.duration,
    }
    if results.setdefault("_meta", meta) != meta:
        raise SystemExit(f"{args.out} holds runs of {results['_meta']}, not {meta}")

    def save() -> None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(results, indent=1))

    for scenario_name in THRUSTER_SCENARIOS:
        if args.only not in scenario_name:
            continue
        s = load_scenario(args.scenarios / f"{scenario_name}.yaml")
        entry = results.setdefault(s.name, {"runs": {}})
        jobs = []
        for setting, base in plant_settings(s).items():
            for k in range(args.runs):
                p = perturbed(base, k, args.angle, args.delta)
                jobs.append((setting, f"k={k}", p, args.duration, None))
        seeded = {"none": (), "shipped": (SHIPPED,), "all": tuple(plant_settings(s))}
        for setting in seeded[args.seeds_at]:
            base = plant_settings(s)[setting]
            for i in range(args.runs):
                seed = s.seed + i
                # The scenario's own seed is the unperturbed run again: rerun at the shipped
                # setting (the runs are deterministic), copied at the others.
                same = (setting, "k=0") if i == 0 and setting != SHIPPED else None
                p = dc.replace(base, seed=seed)
                jobs.append((seed_group(setting), f"seed={seed}", p, args.duration, same))
        magnitudes = [float(m) for m in args.scan.split(",") if m]
        for setting in (SHIPPED, REFERENCE) if magnitudes else ():
            base = plant_settings(s)[setting]
            for m in magnitudes:
                p = perturbed(base, 1, args.angle, m)
                jobs.append((f"scan, {setting}", f"{m:g} deg", p, args.duration, None))
        if args.zero_step is not None:
            duration = args.zero_step or None
            label = "full" if duration is None else f"{duration:g} s"
            zero = f"time_step 0, {args.zero_step_integrator} {args.zero_step_accuracy:g} ({label})"
            p = zero_step(s, args.zero_step_integrator, args.zero_step_accuracy)
            jobs.append((zero, "k=0", p, duration, None))
            if duration is not None:
                for setting, base in plant_settings(s).items():
                    if setting == SHIPPED:
                        continue
                    for k in range(args.runs):
                        p = perturbed(base, k, args.angle, args.delta)
                        jobs.append((f"{setting} ({label})", f"k={k}", p, duration, None))
        for setting, label, scenario, duration, same in jobs:
            runs = entry["runs"].setdefault(setting, {})
            if label in runs:
                continue
            if same is not None and same[1] in entry["runs"].get(same[0], {}):
                runs[label] = {**entry["runs"][same[0]][same[1]], "same_as": " ".join(same)}
                continue
            runs[label] = run_one(scenario, duration, zero=setting.startswith("time_step 0"))
            save()
            row = runs[label]
            print(
                f"{s.name:<44} {setting:<36} {label:<9} cpu {row['cpu_s']:7.1f} s "
                f"wall {row['wall_s']:7.1f} s {row['status']}",
                flush=True,
            )
        entry["zero_step"] = zero_step_comparison(entry)
        entry["scan"] = scan_table(entry)
        groups = [*plant_settings(s), *(seed_group(k) for k in plant_settings(s))]
        main_settings = {k: v for k, v in entry["runs"].items() if k in groups}
        entry["statistics"] = {k: statistics(v) for k, v in main_settings.items()}
        if REFERENCE in entry["statistics"]:
            entry["against_reference"] = against_reference(entry["statistics"], REFERENCE)
        entry["paired_seeds"] = paired_seeds(entry)
        # The seed's own run is the unperturbed shipped one again: the runs are deterministic.
        again = entry["runs"].get(SEEDS, {}).get(f"seed={s.seed}")
        first = entry["runs"].get(SHIPPED, {}).get("k=0")
        if again and first:
            entry["deterministic"] = again["metrics"] == first["metrics"]
        save()
        if "against_reference" in entry:
            print(markdown(s.name, entry), flush=True)


if __name__ == "__main__":
    main()
