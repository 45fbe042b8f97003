"""Metrics of quadrotor runs from logged samples (plain numpy), and the ``kind: quadrotor``
summary built from them."""

from __future__ import annotations

import itertools
import math

import numpy as np

from dqdrake.quadrotor.control_law import eigenaxis_error, error_quaternion
from dqdrake.quadrotor.scenario.schema import AccelerationTarget, QuadrotorScenario, prefix
from dqdrake.units import DEG


def eigenaxis_errors(q_BI: np.ndarray, Q_d: np.ndarray) -> np.ndarray:
    """(N, 3): a = alpha e (Eq. 32, shortest path) of each sample's Q^-1 Q_d."""
    return np.array(
        [eigenaxis_error(error_quaternion(q, d)) for q, d in zip(q_BI, Q_d, strict=True)]
    )


def total_rotation_angle(times: np.ndarray, omega_B: np.ndarray) -> float:
    """The rotation angle travelled, integral of |omega| dt [rad] (trapezoidal): the length of
    the attitude path; an eigenaxis rotation without overshoot travels its error angle only."""
    speed = np.linalg.norm(omega_B, axis=1)
    return float(np.sum(0.5 * (speed[1:] + speed[:-1]) * np.diff(times)))


def first_time_below(times: np.ndarray, values: np.ndarray, threshold: float) -> int | None:
    """Index of the first sample with values < threshold, or None."""
    below = np.flatnonzero(values < threshold)
    return int(below[0]) if below.size else None


def axis_deviation(a: np.ndarray) -> np.ndarray:
    """(N,): angle [rad] between each sample's eigenaxis a_k / |a_k| and the initial one."""
    e = a / np.linalg.norm(a, axis=1, keepdims=True)
    return np.arccos(np.clip(e @ e[0], -1.0, 1.0))


def reorientation_metrics(
    times: np.ndarray,
    q_BI: np.ndarray,
    omega_B: np.ndarray,
    Q_d: np.ndarray,
    threshold: float,
) -> dict[str, float | None]:
    """The eigenaxis claims of §III-D for a constant target Q_d:

    initial_error_angle_deg, time_to_attitude_threshold_s (first time the error angle is below
    ``threshold`` [rad]), max_axis_deviation_deg (largest angle between the instantaneous
    error eigenaxis and the initial one before that time), total_rotation_angle_deg (up to the
    end of the run), final_attitude_error_deg.
    """
    a = eigenaxis_errors(q_BI, Q_d)
    alpha = np.linalg.norm(a, axis=1)
    k = first_time_below(times, alpha, threshold)
    end = len(times) if k is None else k
    deviation = axis_deviation(a[:end]) if end > 0 else np.zeros(1)
    return {
        "initial_error_angle_deg": math.degrees(alpha[0]),
        "time_to_attitude_threshold_s": None if k is None else float(times[k]),
        "max_axis_deviation_deg": math.degrees(float(deviation.max())),
        "total_rotation_angle_deg": math.degrees(total_rotation_angle(times, omega_B)),
        "final_attitude_error_deg": math.degrees(alpha[-1]),
    }


def settling_time(
    times: np.ndarray, error: np.ndarray, start: float, end: float, tolerance: float
) -> float | None:
    """Time after ``start`` from which ``error`` stays <= tolerance until ``end`` (excluded,
    except at the end of the run): None if it never does, or if the window holds no sample."""
    window = (times >= start) & ((times < end) | (end >= times[-1]))
    t, e = times[window], error[window]
    if t.size == 0 or e[-1] > tolerance:
        return None
    outside = np.flatnonzero(e > tolerance)
    return 0.0 if outside.size == 0 else float(t[outside[-1] + 1] - start)


def position_step_metrics(
    times: np.ndarray,
    r_BI_I: np.ndarray,
    r_ref: np.ndarray,
    step_times: list[float],
    tolerance: float,
) -> dict[str, float | None]:
    """settling_time_s (the longest over the steps: each step's error |r - r_ref| within
    ``tolerance`` [m] before the next step), final_position_error_m, max_altitude_error_m
    (max |z - z_ref| over the run)."""
    error = np.linalg.norm(r_BI_I - r_ref, axis=1)
    bounds = [*step_times, float(times[-1])]
    settle = [settling_time(times, error, a, b, tolerance) for a, b in itertools.pairwise(bounds)]
    return {
        "settling_time_s": None if any(s is None for s in settle) else max(settle, default=0.0),
        "final_position_error_m": float(error[-1]),
        "max_altitude_error_m": float(np.max(np.abs(r_BI_I[:, 2] - r_ref[:, 2]))),
    }


def metrics(s: QuadrotorScenario, logs: dict, times: np.ndarray) -> dict[str, float | None]:
    """Per controller (prefixed with its name): the reorientation metrics and the largest
    altitude change for an acceleration target; the position-step metrics and the rotation
    angle travelled for position steps; the largest and smallest rotor thrusts."""
    out: dict[str, float | None] = {}
    for c in s.controllers:
        p = prefix(c)
        x = logs[f"{p}body_state"]
        thrust = logs[f"{p}thrust"]
        values: dict[str, float | None] = {}
        if isinstance(s.reference, AccelerationTarget):
            values.update(
                reorientation_metrics(
                    times,
                    x[:, 0:4],
                    x[:, 7:10],
                    logs[f"{p}desired_attitude"],
                    s.reference.threshold_deg * DEG,
                )
            )
            values["max_altitude_error_m"] = float(np.max(np.abs(x[:, 6] - x[0, 6])))
        else:
            values.update(
                position_step_metrics(
                    times,
                    x[:, 4:7],
                    logs["reference"][:, 0:3],
                    [0.0] + [step.time for step in s.reference.steps],
                    s.reference.tolerance_m,
                )
            )
            values["total_rotation_angle_deg"] = math.degrees(
                total_rotation_angle(times, x[:, 7:10])
            )
        values["max_rotor_thrust_n"] = float(thrust.max())
        values["min_rotor_thrust_n"] = float(thrust.min())
        out.update({p + k: v for k, v in values.items()})
    return out
