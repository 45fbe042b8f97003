"""A balancing run's metrics from its logs (no Drake): per iteration the estimated offset,
its 3 sigma and the true offset when it was estimated, the true offset once the slides had
moved (the residual) and how many slides the correction left at their travel; the time the
procedure took and the stage's excursions.

The true offset is r^S_s/CR = r_s_CR_S + m_b d / m_s, d the slides' logged displacements
(:meth:`~dqdrake.platform.PlatformParameters.centre_of_mass_offset`)."""

from __future__ import annotations

import numpy as np

from dqdrake.algebra import quat_to_euler321
from dqdrake.platform.balancing.procedure import DONE, RELEASE
from dqdrake.units import RPM

AXES = ("x", "y", "z")
UM = 1e6


def true_offsets(scenario, logs: dict) -> np.ndarray:
    """The true r^S_s/CR (N, 3) [m] at each logged sample."""
    return scenario.platform.centre_of_mass_offset(logs["balance_mass_position"])


def iteration_samples(status: np.ndarray) -> list[tuple[int, int]]:
    """Per completed iteration k (1, 2, ...): (the first sample after its estimate, the first
    sample of the next release or the last sample), the residual's sample."""
    iteration, phase = status[:, 1], status[:, 0]
    out = []
    for k in range(1, int(iteration.max(initial=0)) + 1):
        estimated = int(np.argmax(iteration >= k))
        later = np.flatnonzero((np.arange(len(phase)) > estimated) & (phase == RELEASE))
        out.append((estimated, int(later[0]) if later.size else len(phase) - 1))
    return out


def balancing_metrics(scenario, logs: dict, times: np.ndarray) -> dict[str, float | None]:
    """The summary metrics of a balancing run; adds the ``true_offset`` log."""
    r_true = true_offsets(scenario, logs)
    logs["true_offset"] = r_true
    status = logs["balancing_status"]
    m: dict[str, float | None] = {
        "initial_offset_um": float(UM * np.linalg.norm(scenario.platform.r_s_CR_S))
    }
    for k, (estimated, residual) in enumerate(iteration_samples(status), start=1):
        r_hat = logs["offset_estimate"][estimated]
        sigma = logs["offset_three_sigma"][estimated]
        r_then = r_true[max(estimated - 1, 0)]
        for i, axis in enumerate(AXES):
            m[f"iteration_{k}_estimated_offset_{axis}_um"] = float(UM * r_hat[i])
            m[f"iteration_{k}_true_offset_{axis}_um"] = float(UM * r_then[i])
            m[f"iteration_{k}_three_sigma_{axis}_um"] = float(UM * sigma[i])
        m[f"iteration_{k}_estimate_error_um"] = float(UM * np.linalg.norm(r_hat - r_then))
        m[f"iteration_{k}_residual_offset_um"] = float(UM * np.linalg.norm(r_true[residual]))
        m[f"iteration_{k}_end_time_s"] = float(times[estimated])
        m[f"iteration_{k}_slides_at_travel"] = float(status[estimated, 3])
    done = np.flatnonzero(status[:, 0] == DONE)
    m["balancing_time_s"] = float(times[done[0]] - times[0]) if done.size else None
    final = r_true[-1]
    m["final_residual_offset_um"] = float(UM * np.linalg.norm(final))
    m["final_residual_horizontal_offset_um"] = float(UM * np.linalg.norm(final[:2]))
    for i, axis in enumerate(AXES):
        m[f"final_residual_offset_{axis}_um"] = float(UM * final[i])
        m[f"final_balance_mass_position_{axis}_mm"] = float(
            1e3 * logs["balance_mass_position"][-1, i]
        )
        m[f"final_balance_mass_command_{axis}_mm"] = float(
            1e3 * logs["balance_mass_command"][-1, i]
        )
    tilt = [np.degrees(np.hypot(*quat_to_euler321(q)[1:])) for q in logs["q_SI"]]
    m["max_tilt_deg"] = float(np.max(tilt))
    m["max_wheel_speed_rpm"] = float(np.max(np.abs(logs["Omega"])) / RPM)
    return m
