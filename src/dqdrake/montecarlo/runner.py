"""Running a campaign: the runs not yet in ``runs.jsonl``, on a local process pool, serially,
or on a Dask distributed cluster, then the reports.

Inputs: a :class:`~dqdrake.montecarlo.campaign.Campaign`, the output folder, and one of
``workers`` (local processes; default ``os.cpu_count()``; 1: serially in this process) or
``scheduler`` (the address of a running Dask scheduler, e.g. ``tcp://127.0.0.1:8786``; needs
the ``cluster`` extra, ``dask[distributed]``, and dqdrake importable on the workers).
Outputs: the files of :mod:`dqdrake.montecarlo.results`, the histograms, and for a NEES study
``nees.png`` and ``nees.npz``; ``summary.json`` (status counts, wall time, the NEES band
fraction); progress lines on stderr. Returns the summary, whose ``status`` is the campaign's:

- "completed": every run finished, none failed ("stopped" runs, e.g. a wheel over speed, are
  ordinary outcomes of a campaign);
- "failed": every run finished, and ``failed_runs`` (their indices) is not empty: a run's
  input was invalid or the run raised (the rows' ``reason`` says why; one line on stderr too).

The campaign is checked (:func:`~dqdrake.montecarlo.campaign.check_campaign`) before the
output folder is touched: a bad input raises :class:`~dqdrake.montecarlo.campaign.CampaignError`.
Each finished run is appended to ``runs.jsonl`` at once, so an interrupted campaign loses at
most the runs in flight; running it again with the same folder runs only the missing ones.
An interruption (KeyboardInterrupt) or a lost worker or cluster propagates out of
:func:`run_campaign` after the reports of the rows written so far (``summary.json`` with
status "incomplete"); run it again to finish.
"""

from __future__ import annotations

import concurrent.futures as cf
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from dqdrake.folder_lock import FolderLock
from dqdrake.montecarlo.campaign import Campaign, check_campaign
from dqdrake.montecarlo.results import RunStore, write_csv, write_percentiles
from dqdrake.montecarlo.worker import run_one

POSE_DOF = 6


class Progress:
    """One line per finished run on stderr: index, status, wall time, count, time left."""

    def __init__(self, total: int, done: int, stream=sys.stderr) -> None:
        self.total, self.done, self.stream = total, done, stream
        self.start, self.new = time.perf_counter(), 0

    def __call__(self, row: dict) -> None:
        self.done += 1
        self.new += 1
        elapsed = time.perf_counter() - self.start
        left = elapsed / self.new * (self.total - self.done)
        reason = f" ({row['reason']})" if row.get("reason") else ""
        self.stream.write(
            f"montecarlo: run {row['run']:4d} {row['status']}{reason} in "
            f"{row['wall_time_s']:.1f} s  [{self.done}/{self.total}]  elapsed {elapsed:.0f} s,"
            f" ~{left:.0f} s left\n"
        )
        self.stream.flush()


def _run_local(campaign: Campaign, pending: list[int], workers: int, on_row) -> None:
    if workers == 1:
        for i in pending:
            on_row(run_one(campaign, i))
        return
    with cf.ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(run_one, campaign, i) for i in pending]
        try:
            for future in cf.as_completed(futures):
                on_row(future.result())
        except BaseException:
            for future in futures:
                future.cancel()
            raise


def _run_dask(campaign: Campaign, pending: list[int], scheduler: str, on_row) -> None:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise RuntimeError(
            "--scheduler needs dask.distributed: pip install 'dqdrake[cluster]'"
        ) from None
    with Client(scheduler, timeout="30s") as client:
        futures = client.map(run_one, [campaign] * len(pending), pending, pure=False)
        try:
            for future in as_completed(futures):
                on_row(future.result())
        finally:
            client.cancel(futures)


def run_campaign(
    campaign: Campaign,
    out: str | Path,
    workers: int | None = None,
    scheduler: str | None = None,
    stream=sys.stderr,
) -> dict:
    """Runs the missing runs of ``campaign`` into ``out`` and writes the reports, holding
    ``out`` alone (a second campaign on it is refused while this one runs)."""
    if workers is not None and scheduler is not None:
        raise ValueError("give workers or scheduler, not both")
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be a positive integer, got {workers}")
    out = Path(out)
    check_campaign(campaign)  # a bad path or value fails here, before any run
    # One campaign at a time per folder: a second would run and record the runs the first has
    # not finished yet.
    with FolderLock(out, f"--out {out}"):
        return _run_campaign_locked(campaign, out, workers, scheduler, stream)


def _run_campaign_locked(campaign, out: Path, workers, scheduler, stream) -> dict:
    store = RunStore(out, campaign)
    pending = [i for i in range(campaign.runs) if i not in store.rows]
    n_workers = workers or os.cpu_count() or 1
    where = f"Dask scheduler {scheduler}" if scheduler else f"{n_workers} local process(es)"
    stream.write(
        f"montecarlo: {campaign.name}: {campaign.runs} runs, {campaign.runs - len(pending)} "
        f"already in {store.path}, {len(pending)} to run on {where}\n"
    )
    progress = Progress(campaign.runs, campaign.runs - len(pending), stream)

    def on_row(row: dict) -> None:
        store.append(row)
        progress(row)

    wall = time.perf_counter()
    try:
        if pending and scheduler:
            _run_dask(campaign, pending, scheduler, on_row)
        elif pending:
            _run_local(campaign, pending, min(n_workers, len(pending)), on_row)
    finally:
        store.close()
        runs_wall = time.perf_counter() - wall
        summary = write_reports(campaign, store, out, runs_wall, where)
    if summary["failed_runs"]:
        failed = summary["failed_runs"]
        first = store.rows[failed[0]]
        stream.write(
            f"montecarlo: {len(failed)} of {campaign.runs} runs failed (run {failed[0]}: "
            f"{first['reason']}); their rows are in {store.path}\n"
        )
    return summary


def write_reports(campaign: Campaign, store: RunStore, out: Path, wall: float, where: str) -> dict:
    """runs.csv, percentiles.json, the histograms, the NEES study and summary.json from the
    rows in the store (also after an interruption: then ``complete`` is false and ``status``
    "incomplete")."""
    from dqdrake.montecarlo.plots import plot_histograms

    rows = store.ordered(campaign.runs)
    write_csv(rows, out / "runs.csv")
    table = write_percentiles(rows, out / "percentiles.json")
    plot_histograms(rows, table, out, campaign.name)
    statuses: dict[str, int] = {}
    for row in rows:
        statuses[row["status"]] = statuses.get(row["status"], 0) + 1
    failed = [row["run"] for row in rows if row["status"] == "failed"]
    complete = len(rows) == campaign.runs
    summary = {
        "campaign": campaign.name,
        "status": "failed" if complete and failed else "completed" if complete else "incomplete",
        "scenario": campaign.scenario_path,
        "fingerprint": campaign.fingerprint(),
        "runs": campaign.runs,
        "finished_runs": len(rows),
        "complete": complete,
        "statuses": statuses,
        "failed_runs": failed,
        "executed_on": where,
        "wall_time_s": round(wall, 3),  # of this invocation's runs, the reports not counted
        "sum_of_run_wall_times_s": round(sum(r["wall_time_s"] for r in rows), 3),
    }
    if campaign.nees is not None:
        summary["nees"] = nees_report(campaign, rows, out)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def nees_report(campaign: Campaign, rows: list[dict], out: Path) -> dict:
    """The average NEES over the runs, its band, the fraction inside it, nees.png/nees.npz."""
    from dqdrake.montecarlo.plots import plot_nees
    from dqdrake.montecarlo.stats import average_nees, chi2_band, fraction_inside

    series = [r["nees"] for r in rows if r.get("nees")]
    if not series:
        return {"runs": 0}
    longest = max(series, key=lambda s: len(s["t"]))
    t = np.array(longest["t"])
    for s in series:
        if not np.allclose(s["t"], t[: len(s["t"])]):
            raise ValueError("the runs' NEES samples are at different times")
    values = [np.array([np.nan if v is None else v for v in s["nees"]]) for s in series]
    average, count = average_nees(values)
    lower, upper = chi2_band(POSE_DOF, count, campaign.nees.confidence)
    settle = campaign.nees.settle
    report = {
        "runs": len(series),
        "dof": POSE_DOF,
        "confidence": campaign.nees.confidence,
        "duration_s": float(t[-1]),
        "samples": len(t),
        "band_at_full_count": [float(lower[0]), float(upper[0])],
        "fraction_inside_band": fraction_inside(average, lower, upper),
        "settle_s": settle,
        "fraction_inside_band_after_settle": fraction_inside(average, lower, upper, t >= settle),
        "fraction_below_band_after_settle": _fraction(average < lower, t >= settle),
        "fraction_above_band_after_settle": _fraction(average > upper, t >= settle),
        "median_average_nees_after_settle": float(np.nanmedian(average[t >= settle])),
    }
    np.savez_compressed(out / "nees.npz", t=t, average=average, runs=count, lower=lower,
                        upper=upper)  # fmt: skip
    plot_nees(
        t, average, lower, upper, count, POSE_DOF, out / "nees.png",
        f"{campaign.name}: {100 * report['fraction_inside_band']:.1f}% of samples inside",
    )  # fmt: skip
    return report


def _fraction(flags: np.ndarray, keep: np.ndarray) -> float | None:
    return float(np.mean(flags[keep])) if keep.any() else None
