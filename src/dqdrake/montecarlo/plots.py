"""Campaign plots (matplotlib, Agg; no Drake).

Inputs: run rows, the percentile table, the NEES average and band.
Outputs: ``histograms/<metric>.png`` (each metric's distribution over the runs, with its
5th, 50th and 95th percentiles), and ``nees.png`` (the average NEES against time with its
chi-square band, log scale).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def plot_histograms(rows: list[dict], table: dict, out: Path, title: str) -> list[Path]:
    folder = Path(out) / "histograms"
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, entry in table.items():
        x = np.array(
            [r["metrics"][name] for r in rows if (r.get("metrics") or {}).get(name) is not None]
        )
        if not x.size:
            continue
        fig, ax = plt.subplots(figsize=(6, 4))
        bins = max(5, min(30, int(np.sqrt(x.size)) * 2))
        edges = np.linspace(x.min(), x.max(), bins + 1)
        # Runs a few ulps apart have no distinct bin edges between them: one bar.
        if np.all(np.diff(edges) > 0.0):
            ax.hist(x, bins=edges, color="0.6", edgecolor="0.3")
        else:
            ax.bar([x[0]], [x.size], width=max(abs(x[0]) * 0.05, 1e-9), color="0.6")
        for p, style in (("p5", ":"), ("p50", "-"), ("p95", ":")):
            ax.axvline(entry[p], color="C3", linestyle=style, label=f"{p} = {entry[p]:.4g}")
        ax.set_xlabel(name)
        ax.set_ylabel("runs")
        ax.set_title(
            f"{title}: {entry['n']} runs" + (f", {entry['n_null']} null" * bool(entry["n_null"]))
        )
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        written.append(path)
    return written


def plot_nees(t, average, lower, upper, runs, dof: int, path: Path, title: str) -> Path:
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.fill_between(t, lower, upper, color="C2", alpha=0.3, step="mid",
                    label=f"95% band, chi-square({dof} M)/M")  # fmt: skip
    ax.semilogy(
        t, average, color="C0", lw=1.0, label=f"average NEES over M = {int(max(runs))} runs"
    )
    ax.axhline(dof, color="k", lw=0.6, ls="--", label=f"expected value {dof}")
    ax.set_xlabel("time from the run's start [s]")
    ax.set_ylabel("NEES of the pose error vec(dq)")
    ax.set_title(title)
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)
