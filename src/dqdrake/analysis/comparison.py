"""Overlaying runs of any kind: one figure per logged signal that every run has, one line per
run, one panel per component (``dqdrake compare`` of runs that are not closed loops)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from dqdrake.analysis.plots import save_figure

MAX_PANELS = 12


def common_signals(runs: list[tuple[str, dict]]) -> list[str]:
    """The logged signals (besides the time ``t``) every run holds, in the first run's order."""
    keys = [k for k in runs[0][1] if k != "t"]
    return [k for k in keys if all(k in log for _, log in runs[1:])]


def plot_common_signals(runs: list[tuple[str, dict]], out_dir: Path) -> list[Path]:
    """``compare_<signal>.png`` for each signal of :func:`common_signals` whose width is the
    same in every run (at most ``MAX_PANELS`` components shown); returns the files written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for key in common_signals(runs):
        data = [np.asarray(log[key]).reshape(len(log["t"]), -1) for _, log in runs]
        width = data[0].shape[1]
        if any(d.shape[1] != width for d in data) or width == 0:
            continue
        panels = min(width, MAX_PANELS)
        fig = Figure(figsize=(10, 1.6 * panels + 0.6))
        axes = np.atleast_1d(fig.subplots(panels, 1, sharex=True))
        for (name, log), d in zip(runs, data, strict=True):
            for k, ax in enumerate(axes):
                ax.plot(log["t"], d[:, k], label=name, linewidth=1.0)
        for k, ax in enumerate(axes):
            ax.set_ylabel(f"{key}[{k}]" if width > 1 else key)
            ax.grid(True, alpha=0.3)
        axes[0].legend(loc="upper right", fontsize="small")
        axes[-1].set_xlabel("time [s]")
        shown = "" if width <= MAX_PANELS else f" (first {MAX_PANELS} of {width} components)"
        fig.suptitle(f"{key}{shown}")
        written.append(save_figure(fig, out_dir / f"compare_{key}.png"))
    return written
