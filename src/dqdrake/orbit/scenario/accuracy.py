"""Integration-accuracy check of a closed loop: the same scenario at its accuracy and at a
tighter one."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from dqdrake.scenario import load_scenario, simulate


def compare(path: Path, duration: float | None = None, factor: float = 0.01) -> dict[str, float]:
    """Run ``path`` at its accuracy and at ``factor`` times it; report the largest changes of
    the relative pose and the delta-v."""
    runs = []
    for scale in (1.0, factor):
        scenario = load_scenario(path)
        scenario.simulation.accuracy *= scale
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
