"""The ``dqdrake`` command: list, run and draw the shipped scenarios."""

from __future__ import annotations

import argparse
import contextlib
import dataclasses as dc
import json
import signal
import sys
import time
from pathlib import Path

import numpy as np

from dqdrake.config import ConfigError
from dqdrake.scenario import build_diagram, load_scenario, simulate
from dqdrake.scenario.run import INTERRUPTED, with_duration

REPO_SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"

EXIT_COMPLETED = 0
EXIT_BAD_INPUT = 2  # also argparse's status for a usage error
EXIT_STOPPED = 3
EXIT_INTERRUPTED = 130
EXIT_STATUS = {"completed": EXIT_COMPLETED, "stopped": EXIT_STOPPED, INTERRUPTED: EXIT_INTERRUPTED}


def scenarios_dir() -> Path:
    """The shipped scenarios: ``scenarios/`` of the source tree, else of the working directory."""
    return REPO_SCENARIOS if REPO_SCENARIOS.is_dir() else Path.cwd() / "scenarios"


def shipped_scenarios() -> list[Path]:
    return sorted(scenarios_dir().glob("*.yaml"))


class ProgressBar:
    """One status line on stderr: sim time, fraction done, real-time factor, time left."""

    def __init__(self, stream=sys.stderr, width: int = 30) -> None:
        self._stream, self._width = stream, width
        self._start = time.perf_counter()
        self._interactive = stream.isatty()
        self._last_decile = -1
        self._line_open = False

    def __call__(self, t: float, t_start: float, t_final: float) -> None:
        fraction = min(1.0, (t - t_start) / (t_final - t_start))
        if not self._interactive:
            decile = int(10 * fraction)
            if decile == self._last_decile:
                return
            self._last_decile = decile
        elapsed = time.perf_counter() - self._start
        rtf = (t - t_start) / elapsed if elapsed > 0 else float("inf")
        left = elapsed * (1.0 - fraction) / fraction if fraction > 0 else float("nan")
        bar = "#" * int(self._width * fraction)
        self._stream.write(
            ("\r" if self._interactive else "")
            + f"[{bar:<{self._width}}] {100 * fraction:5.1f}%  t = {t:8.2f} / {t_final:.2f} s"
            f"  {rtf:6.1f}x real time  {left:5.0f} s left"
        )
        self._line_open = self._interactive and fraction < 1.0
        if not self._line_open:
            self._stream.write("\n")
        self._stream.flush()

    def end(self) -> None:
        """Close an unfinished status line (a run that stopped early)."""
        if self._line_open:
            self._stream.write("\n")
            self._stream.flush()
            self._line_open = False


class StopOnSignals:
    """While active, the first SIGINT or SIGTERM asks the run to stop at the current time
    (:attr:`requested`); a second one ends the process as usual."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.requested = False
        self._previous: dict = {}

    def _handle(self, signum, frame) -> None:
        self.requested = True
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        print(
            f"\ndqdrake: {signal.Signals(signum).name}: stopping the run and writing its "
            "outputs (again to abort)",
            file=sys.stderr,
        )

    def __enter__(self) -> StopOnSignals:
        self._previous = {sig: signal.signal(sig, self._handle) for sig in self.SIGNALS}
        return self

    def __exit__(self, *exc) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)


def _metrics_table(summary: dict) -> str:
    rows = [
        ("status", summary["status"] + (f" ({summary['reason']})" if summary["reason"] else ""))
    ]
    rows += [
        ("sim time [s]", f"{summary['sim_time_s']:.2f}"),
        ("wall time [s]", f"{summary['wall_time_s']:.2f}"),
    ]
    rows += [(k, "n/a" if v is None else f"{v:.6g}") for k, v in summary["metrics"].items()]
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"  {k:<{width}}  {v}" for k, v in rows)


def cmd_list(args: argparse.Namespace) -> int:
    for path in shipped_scenarios():
        scenario = load_scenario(path)
        print(f"{path.name}\n    {scenario.description}")
    return 0


def _check_duration_flag(args: argparse.Namespace) -> None:
    if args.duration is not None and not 0.0 < args.duration < float("inf"):
        raise ConfigError(f"--duration must be a positive number of seconds, got {args.duration}")


def _check_run_flags(args: argparse.Namespace) -> None:
    _check_duration_flag(args)
    if args.seed is not None and args.seed < 0:
        raise ConfigError(f"--seed must be a non-negative integer, got {args.seed}")


def _with_overrides(scenario, args: argparse.Namespace):
    """``scenario`` with ``--seed`` and ``--duration`` applied, the new duration checked (so
    one that could never finish is refused here, before the run)."""
    if args.seed is not None:
        scenario.seed = args.seed
    if args.duration is not None:
        try:
            scenario = with_duration(scenario, args.duration)
        except ConfigError as error:
            raise ConfigError(f"--duration {args.duration:g}: {error}") from None
    return scenario


def write_run_outputs(result, scenario, out: Path, plots: bool = True, replay: bool = True) -> dict:
    """Every output of a run into the folder ``out``: the diagram graph, summary.json,
    log.npz, log_units.json (each logged array's quantity, unit and frame, for a kind that
    defines them), the kind's plots and replay, and report.html; returns the summary."""
    from dqdrake.analysis.diagram_graph import write_graphs
    from dqdrake.analysis.report import write_report
    from dqdrake.scenario.registry import kind_of

    kind = kind_of(scenario)
    definitions = None if kind.definitions is None else kind.definitions.for_scenario(scenario)
    write_graphs(result.diagram, out, "diagram")
    summary = result.summary()
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    np.savez_compressed(out / "log.npz", t=result.times, **result.logs)
    if definitions is not None:
        units = definitions.log_units(["t", *result.logs])
        (out / "log_units.json").write_text(json.dumps(units, indent=2) + "\n")
    kind.write_outputs(result, scenario, out, plots, replay)
    write_report(out, summary, definitions)
    return summary


@contextlib.contextmanager
def writing_into(folder: Path):
    """A file-system error without a path (a full disk: ENOSPC) names ``folder``, the folder
    being written."""
    try:
        yield
    except OSError as error:
        if error.filename is None:
            raise OSError(error.errno, error.strerror or str(error), str(folder)) from None
        raise


def run_and_write(scenario, out: Path, args: argparse.Namespace) -> int:
    """Run ``scenario`` into the folder ``out`` (checked and locked before the run, replaced
    whole after it), print the metrics table, and return the exit status."""
    from dqdrake.output_folder import OutputFolder
    from dqdrake.scenario.registry import kind_of

    with OutputFolder(out, scenario.name, force=args.force) as folder, writing_into(out):
        progress = None if args.quiet else ProgressBar()
        with StopOnSignals() as stop:
            result = simulate(scenario, progress=progress, stop_requested=lambda: stop.requested)
            if progress is not None:
                progress.end()
            summary = write_run_outputs(
                result, scenario, folder.staging, not args.no_plots, not args.no_replay
            )
            folder.commit()
    print(f"{scenario.name}: outputs in {out}/")
    print(_metrics_table(summary))
    kind = kind_of(scenario)
    report = kind.report(scenario, summary["metrics"]) if kind.report else None
    if report:
        print(report)
    return EXIT_STATUS[result.status]


def cmd_run(args: argparse.Namespace) -> int:
    _check_run_flags(args)
    scenario = _with_overrides(load_scenario(args.scenario), args)
    out = Path(args.out) if args.out else Path("results") / scenario.name
    return run_and_write(scenario, out, args)


def cmd_diagram(args: argparse.Namespace) -> int:
    from dqdrake.analysis.diagram_graph import write_graphs

    if args.all == bool(args.scenario):
        raise ConfigError("give a scenario file or --all, not both")
    paths = shipped_scenarios() if args.all else [Path(args.scenario)]
    out = Path(args.out)
    for path in paths:
        scenario = load_scenario(path)
        with writing_into(out):
            written = write_graphs(build_diagram(scenario), out, scenario.name)
        for file in written:
            print(file)
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from dqdrake.analysis.comparison import common_signals, plot_common_signals
    from dqdrake.analysis.plots import plot_comparison
    from dqdrake.output_folder import scenario_of_run

    runs = []
    for run in map(Path, args.runs):
        name = scenario_of_run(run)
        if name is None or not (run / "log.npz").is_file():
            raise ConfigError(
                f"{run} is not a folder written by `dqdrake run` (it needs summary.json and "
                "log.npz)"
            )
        try:
            with np.load(run / "log.npz") as log:
                runs.append((name, dict(log)))
        except (OSError, ValueError) as error:
            raise ConfigError(f"{run / 'log.npz'} cannot be read: {error}") from None
    closed_loop = ("error_q_BD", "error_r_BD_B", "error_omega_BD_B", "error_v_BD_B", "dual_force")
    out = Path(args.out)
    if all(k in log for _, log in runs for k in closed_loop):
        with writing_into(out):
            written = plot_comparison(runs, out)
    else:
        if not common_signals(runs):
            raise ConfigError(
                f"the runs {', '.join(args.runs)} have no logged signal in common to overlay"
            )
        with writing_into(out):
            written = plot_common_signals(runs, out)
    for path in written:
        print(path)
    return 0


def cmd_montecarlo(args: argparse.Namespace) -> int:
    from dqdrake.montecarlo import CampaignError, campaign_from_scenario, load_campaign
    from dqdrake.montecarlo.campaign import MAX_RUNS, is_campaign_file
    from dqdrake.montecarlo.runner import run_campaign
    from dqdrake.montecarlo.worker import dispersed_scenario

    if args.workers is not None and args.scheduler is not None:
        raise ConfigError("give --workers or --scheduler, not both")
    for flag, value in (("--runs", args.runs), ("--workers", args.workers)):
        if value is not None and value < 1:
            raise ConfigError(f"{flag} must be a positive integer, got {value}")
    if args.runs is not None and args.runs > MAX_RUNS:
        raise ConfigError(f"--runs must be at most {MAX_RUNS:,}, got {args.runs}")
    _check_duration_flag(args)
    try:
        if is_campaign_file(args.campaign):
            campaign = load_campaign(args.campaign)
        else:
            campaign = campaign_from_scenario(args.campaign, runs=args.runs or 1)
        changes = {"runs": args.runs, "duration": args.duration, "base_seed": args.base_seed}
        campaign = dc.replace(campaign, **{k: v for k, v in changes.items() if v is not None})
        out = Path(args.out) if args.out else Path("results") / "montecarlo" / campaign.name
        if args.reproduce is not None:
            if not 0 <= args.reproduce < campaign.runs:
                raise ConfigError(
                    f"--reproduce must be a run of the campaign, 0 to {campaign.runs - 1}, "
                    f"got {args.reproduce}"
                )
            scenario, drawn = dispersed_scenario(campaign, args.reproduce)
            print(f"run {args.reproduce}: seed {scenario.seed}")
            for path, value in drawn.items():
                print(f"  {path} = {np.array2string(np.asarray(value), precision=6)}")
            if not args.out:
                out = out / f"run_{args.reproduce}"
            return run_and_write(scenario, out, args)
        with writing_into(out):
            summary = run_campaign(campaign, out, workers=args.workers, scheduler=args.scheduler)
    except CampaignError as error:
        raise ConfigError(str(error)) from None
    except KeyboardInterrupt:
        print("dqdrake: interrupted; run the same command again to finish", file=sys.stderr)
        return EXIT_INTERRUPTED
    print(f"{campaign.name}: outputs in {out}/")
    print(json.dumps(summary, indent=2))
    # Failed runs are runs whose dispersed input was refused (or that raised).
    return EXIT_COMPLETED if summary["status"] == "completed" else EXIT_BAD_INPUT


def _add_output_flags(parser: argparse.ArgumentParser, prefix: str = "") -> None:
    parser.add_argument("--no-plots", action="store_true", help=prefix + "skip the PNG plots")
    parser.add_argument(
        "--no-replay", action="store_true", help=prefix + "skip the Meshcat replay.html"
    )
    parser.add_argument("--quiet", action="store_true", help=prefix + "no progress line")
    parser.add_argument(
        "--force",
        action="store_true",
        help=prefix + "replace a run of another scenario in --out",
    )


def make_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="dqdrake", description="Dual-quaternion spacecraft pose control, as Drake systems."
    )
    sub = parser.add_subparsers(dest="command", required=True)

    sub.add_parser("list", help="scenarios shipped in scenarios/").set_defaults(func=cmd_list)

    run = sub.add_parser("run", help="simulate a scenario and write its outputs")
    run.add_argument("scenario", help="scenario YAML file")
    run.add_argument("--out", help="output directory (default results/<scenario name>/)")
    run.add_argument("--seed", type=int, help="override the scenario's seed")
    run.add_argument("--duration", type=float, help="override the simulated duration [s]")
    _add_output_flags(run)
    run.set_defaults(func=cmd_run)

    diagram = sub.add_parser("diagram", help="write the Graphviz graph of scenario diagrams")
    diagram.add_argument("scenario", nargs="?", help="scenario YAML file")
    diagram.add_argument("--all", action="store_true", help="every shipped scenario")
    diagram.add_argument(
        "--out", default="results/diagrams", help="output directory (default results/diagrams/)"
    )
    diagram.set_defaults(func=cmd_diagram)

    compare = sub.add_parser("compare", help="overlay the logs of several runs (Figures 7-9)")
    compare.add_argument("runs", nargs="+", help="output directories of `dqdrake run`")
    compare.add_argument("--out", default="results/compare", help="where to write the PNGs")
    compare.set_defaults(func=cmd_compare)

    mc = sub.add_parser(
        "montecarlo", help="a Monte Carlo campaign: dispersed runs, percentiles, NEES band"
    )
    mc.add_argument("campaign", help="campaign YAML (campaigns/) or a scenario YAML (seeds only)")
    mc.add_argument("--runs", type=int, help="number of runs (default: the campaign's; 1)")
    mc.add_argument("--duration", type=float, help="override the simulated duration [s]")
    mc.add_argument("--base-seed", type=int, help="override the campaign's base_seed")
    mc.add_argument("--workers", type=int, help="local processes (default: every core)")
    mc.add_argument("--scheduler", help="address of a Dask scheduler, e.g. tcp://host:8786")
    mc.add_argument(
        "--out",
        help="output folder (default results/montecarlo/<campaign name>/); "
        "an interrupted campaign resumes there",
    )
    mc.add_argument(
        "--reproduce",
        type=int,
        metavar="RUN",
        help="run one run alone and write its outputs as `dqdrake run` does "
        "(default --out results/montecarlo/<campaign name>/run_<RUN>/)",
    )
    _add_output_flags(mc, "with --reproduce: ")
    mc.set_defaults(func=cmd_montecarlo)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = make_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, ValueError) as error:
        print(f"dqdrake: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as error:
        where = "" if error.filename is None else f"{error.filename}: "
        print(f"dqdrake: error: {where}{error.strerror or error}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
