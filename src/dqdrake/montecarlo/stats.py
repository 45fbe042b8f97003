"""Campaign statistics (no Drake): metric percentiles and the NEES consistency test.

Inputs: run rows (``{"metrics": {name: float | None}, ...}``); per-run pose errors e_k (N, n)
and covariances P_k (N, n, n); per-run NEES series.
Outputs:

- :func:`percentile_table`: per metric, the 5th/50th/95th percentiles, mean, and counts over
  the runs where it is defined (a null metric, e.g. one not reached by a stopped run, is
  counted, not guessed);
- :func:`nees`: e_k^T P_k^-1 e_k per sample;
- :func:`average_nees`: the mean over runs at each sample and how many runs reach it;
- :func:`chi2_band`: the two-sided band that the average of M independent chi-square(n)
  values falls in with probability ``confidence``: M * mean ~ chi-square(n M), so the band
  is [chi2.ppf((1 - c)/2, n M), chi2.ppf((1 + c)/2, n M)] / M;
- :func:`fraction_inside`: the fraction of samples whose average lies in its band.

Parameters: ``percentiles`` (default 5, 50, 95), ``confidence`` (default 0.95).
"""

from __future__ import annotations

import numpy as np

PERCENTILES = (5, 50, 95)


def metric_names(rows: list[dict]) -> list[str]:
    """Every metric name of the rows, in order of first appearance."""
    names: dict[str, None] = {}
    for row in rows:
        names.update(dict.fromkeys(row.get("metrics") or {}))
    return list(names)


def percentile_table(rows: list[dict], percentiles=PERCENTILES) -> dict[str, dict]:
    """{metric: {"p5": ..., "p50": ..., "p95": ..., "mean": ..., "n": runs with a value,
    "n_null": runs without}} (percentiles by linear interpolation, numpy's default)."""
    table = {}
    for name in metric_names(rows):
        values = [(row.get("metrics") or {}).get(name) for row in rows]
        x = np.array([v for v in values if v is not None], dtype=float)
        entry: dict = {}
        for p in percentiles:
            entry[f"p{p:g}"] = float(np.percentile(x, p)) if x.size else None
        entry["mean"] = float(x.mean()) if x.size else None
        entry["n"] = int(x.size)
        entry["n_null"] = len(values) - int(x.size)
        table[name] = entry
    return table


def nees(errors: np.ndarray, covariances: np.ndarray) -> np.ndarray:
    """e_k^T P_k^-1 e_k for errors (N, n) and covariances (N, n, n) (solved, not inverted);
    a singular or non-finite P gives NaN at that sample."""
    e = np.asarray(errors, float)
    P = np.asarray(covariances, float)
    out = np.full(len(e), np.nan)
    for k in range(len(e)):
        try:
            out[k] = e[k] @ np.linalg.solve(P[k], e[k])
        except np.linalg.LinAlgError:
            pass
    return out


def average_nees(series: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(mean over the runs at each sample, number of runs averaged there): runs that stopped
    early are shorter and leave the later averages; NaN samples are left out."""
    n = max((len(s) for s in series), default=0)
    total, count = np.zeros(n), np.zeros(n, dtype=int)
    for s in series:
        s = np.asarray(s, float)
        ok = np.isfinite(s)
        total[: len(s)][ok] += s[ok]
        count[: len(s)][ok] += 1
    with np.errstate(invalid="ignore"):
        return np.where(count > 0, total / np.maximum(count, 1), np.nan), count


def chi2_band(dof: int, runs, confidence: float = 0.95) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) bounds of the average NEES of ``runs`` (a number or an array per sample)
    independent runs, each chi-square with ``dof`` degrees of freedom."""
    from scipy.stats import chi2  # scipy.stats takes most of a second to import

    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")
    m = np.asarray(runs, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        lower = chi2.ppf((1.0 - confidence) / 2.0, dof * m) / m
        upper = chi2.ppf((1.0 + confidence) / 2.0, dof * m) / m
    return np.where(m > 0, lower, np.nan), np.where(m > 0, upper, np.nan)


def fraction_inside(average: np.ndarray, lower: np.ndarray, upper: np.ndarray, mask=None):
    """The fraction of samples (where ``mask``, and the average is defined) with lower <=
    average <= upper."""
    a = np.asarray(average, float)
    keep = np.isfinite(a) & np.isfinite(lower) & np.isfinite(upper)
    if mask is not None:
        keep &= np.asarray(mask, bool)
    if not keep.any():
        return None
    inside = (a >= lower) & (a <= upper)
    return float(np.mean(inside[keep]))
