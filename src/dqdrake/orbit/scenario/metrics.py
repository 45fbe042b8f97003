"""Metrics of a closed-loop scenario: tracking errors per loop, ΔV, steady state, and the
mass and inertia identification of the inertia-free law (Eqs. 160, 168)."""

from __future__ import annotations

import numpy as np

from dqdrake.analysis import pose_tracking_metrics, tracking_errors
from dqdrake.analysis.identification import min_singular_value
from dqdrake.analysis.metrics import steady_state_metrics
from dqdrake.control.inertia_free_tracker import InertiaFree
from dqdrake.orbit.scenario.schema import OrbitScenario

IDENTIFIED_THRESHOLD = 1e-3
INERTIA_NAMES = ("I11", "I12", "I13", "I22", "I23", "I33")


def loop_metrics(
    scenario: OrbitScenario, loop, logs: dict, times: np.ndarray
) -> dict[str, float | None]:
    """One loop's tracking metrics (prefixed with its branch name), adding its ``error_*``
    logs."""
    p = f"{loop.name}_" if loop.name else ""
    with np.errstate(over="ignore", invalid="ignore"):
        errors = tracking_errors(
            logs[f"{p}pose"],
            logs[f"{p}dual_velocity"],
            logs["reference_pose"],
            logs["reference_dual_velocity"],
        )
        metrics = pose_tracking_metrics(errors, logs[f"{p}dual_force"])
        metrics["delta_v_m_s"] = float(logs[f"{p}delta_v"][-1, 0])
        if scenario.steady_state_after > 0.0:
            if times[-1] >= scenario.steady_state_after:
                metrics.update(
                    steady_state_metrics(
                        errors, logs[f"{p}dual_force"], times, scenario.steady_state_after
                    )
                )
        if f"{p}mass_inertia_estimate" in logs:
            metrics.update(identification_metrics(scenario, loop, logs, p))
    logs.update({f"{p}error_{k}": v for k, v in errors.items()})
    return {p + k: v for k, v in metrics.items()}


def identification_metrics(
    scenario: OrbitScenario, loop, logs: dict, prefix: str = ""
) -> dict[str, float | None]:
    """Proposition 4's diagnostic and the final mass/inertia estimates (Eqs. 160, 168).

    The estimates are reported as identified only when the law adapts and the reference
    excites all seven entries of v(M) (minimum singular value of Eq. 168 above
    ``IDENTIFIED_THRESHOLD``); otherwise they are null: Theorem 3 then only guarantees that
    they stay bounded (and the nonadaptive law of Eq. 166 is given the truth).
    """
    e = scenario.environment
    model = {
        "gravity": e is not None and e.gravity,
        "j2": e is not None and e.j2,
        "gravity_gradient": e is not None and e.gravity_gradient,
    }
    sigma = min_singular_value(
        logs["reference_pose"],
        logs["reference_dual_velocity"],
        logs["reference_dual_acceleration"],
        **model,
    )
    v_M = logs[f"{prefix}mass_inertia_estimate"][-1]
    adaptive = isinstance(loop.controller, InertiaFree) and loop.controller.adaptive
    identified = adaptive and sigma > IDENTIFIED_THRESHOLD
    metrics: dict[str, float | None] = {"identification_min_singular_value": sigma}
    metrics["identified_mass_kg"] = float(v_M[6]) if identified else None
    for name, value in zip(INERTIA_NAMES, v_M[:6], strict=True):
        metrics[f"identified_{name}_kg_m2"] = float(value) if identified else None
    return metrics


def closed_loop_metrics(scenario: OrbitScenario, logs: dict, times) -> dict:
    """Every loop's metrics (prefixed with its branch name)."""
    metrics: dict = {}
    for loop in scenario.loops():
        metrics.update(loop_metrics(scenario, loop, logs, times))
    return metrics
