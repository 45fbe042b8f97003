"""A campaign's output folder (no Drake).

Inputs: the output folder and the campaign; rows from :func:`dqdrake.montecarlo.worker.run_one`.
Outputs, in the folder:

- ``campaign.json``: the campaign's description and fingerprint (a resumed campaign must have
  the same fingerprint: results of different campaigns never mix);
- ``runs.jsonl``: one JSON line per finished run, appended (flushed and fsynced) as each run
  finishes, the resume record: runs already there are not run again;
- ``runs.csv``: one row per run (run, seed, status, reason, times, every metric, every drawn
  value as ``dispersion.<path>[i]``);
- ``percentiles.json``: per metric p5/p50/p95, mean and counts (:mod:`dqdrake.montecarlo.stats`).

A line cut short by an interruption (the last line, without its newline or not JSON) is
dropped on reading and removed from the file before appending again.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

from dqdrake.montecarlo.campaign import Campaign, CampaignError
from dqdrake.montecarlo.stats import metric_names, percentile_table

RUNS_FILE = "runs.jsonl"
FIXED_COLUMNS = ("run", "seed", "status", "reason", "sim_time_s", "wall_time_s")


class RunStore:
    """The ``runs.jsonl`` of a folder: read the finished runs, append new ones durably."""

    def __init__(self, out: Path, campaign: Campaign) -> None:
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.path = self.out / RUNS_FILE
        self._check_campaign(campaign)
        self.rows: dict[int, dict] = {}
        self._repair_and_read()
        self._file = None

    def _check_campaign(self, campaign: Campaign) -> None:
        info = self.out / "campaign.json"
        if info.is_file():
            previous = json.loads(info.read_text()).get("fingerprint")
            if previous != campaign.fingerprint() and self.path.is_file():
                raise CampaignError(
                    f"{self.out} holds runs of a different campaign (fingerprint {previous}, "
                    f"this one {campaign.fingerprint()}: the scenario, overrides, dispersions, "
                    "base_seed, duration or NEES study changed); give another --out"
                )
        info.write_text(json.dumps(campaign.describe(), indent=2) + "\n")

    def _repair_and_read(self) -> None:
        if not self.path.is_file():
            return
        text = self.path.read_text()
        lines = text.split("\n")
        good: list[str] = []
        for i, line in enumerate(lines):
            if not line.strip():
                continue
            if i == len(lines) - 1:
                continue  # no newline after it: cut short by an interruption, not recorded
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                raise CampaignError(f"{self.path}: line {i + 1} is not a JSON run record") from None
            if row["run"] not in self.rows:
                self.rows[row["run"]] = row
                good.append(line)
        repaired = "".join(g + "\n" for g in good)
        if repaired != text:
            tmp = self.path.with_suffix(".jsonl.tmp")
            tmp.write_text(repaired)
            os.replace(tmp, self.path)

    def append(self, row: dict) -> None:
        """Writes one row as a line, flushed and fsynced before returning."""
        if row["run"] in self.rows:
            return
        if self._file is None:
            self._file = self.path.open("a")
        self._file.write(json.dumps(row) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())
        self.rows[row["run"]] = row

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def ordered(self, runs: int | None = None) -> list[dict]:
        """The rows of runs 0..runs-1 that are done, by run index."""
        return [self.rows[i] for i in sorted(self.rows) if runs is None or i < runs]


def _flatten_dispersion(values: dict) -> dict[str, float]:
    out = {}
    for path, value in values.items():
        if isinstance(value, list):
            flat = _flat(value)
            out.update({f"dispersion.{path}[{i}]": v for i, v in enumerate(flat)})
        else:
            out[f"dispersion.{path}"] = value
    return out


def _flat(value) -> list:
    return [x for v in value for x in _flat(v)] if isinstance(value, list) else [value]


def write_csv(rows: list[dict], path: Path) -> Path:
    """runs.csv: fixed columns, the metrics (empty where null), the drawn values."""
    metrics = metric_names(rows)
    dispersion: dict[str, None] = {}
    for row in rows:
        dispersion.update(dict.fromkeys(_flatten_dispersion(row.get("dispersion") or {})))
    with Path(path).open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow([*FIXED_COLUMNS, *metrics, *dispersion])
        for row in rows:
            m = row.get("metrics") or {}
            d = _flatten_dispersion(row.get("dispersion") or {})
            writer.writerow(
                [row.get(c) if row.get(c) is not None else "" for c in FIXED_COLUMNS]
                + ["" if m.get(k) is None else repr(m[k]) for k in metrics]
                + ["" if d.get(k) is None else repr(d[k]) for k in dispersion]
            )
    return Path(path)


def write_percentiles(rows: list[dict], path: Path) -> dict:
    table = percentile_table(rows)
    Path(path).write_text(json.dumps(table, indent=2) + "\n")
    return table
