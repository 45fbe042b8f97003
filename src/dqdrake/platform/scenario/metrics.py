"""The platform experiments' metrics (seed §6.7) from logged signals (no Drake).

Tracking errors are those of the true platform against the reference: the 3-2-1 angles
[psi, theta, phi] of the error rotation q_DI* q_SI, the angular velocity error omega^S_S/D =
omega^S_S/I - R_S<-D omega^D_D/I, and the planar position and velocity errors r^I_CR/OD,
v^I_CR/I - v^I_D/I (x, y). "After transient" means at or after the controller's switch-on and
outside the scenario's ``transients`` windows.
"""

from __future__ import annotations

import numpy as np

from dqdrake.algebra import (
    dq_translation_in_parent,
    quat_conj,
    quat_mul,
    quat_to_euler321,
    quat_to_rotation,
)
from dqdrake.analysis.estimation_metrics import estimation_errors, rms_table
from dqdrake.platform.allocation.plume import plume_hits
from dqdrake.units import RPM

AXES = ("yaw", "pitch", "roll")


def tracking_errors(logs: dict) -> dict[str, np.ndarray]:
    """Per sample: euler_error (N, 3) [rad], rate_error (N, 3) [rad/s], position_error (N, 2)
    and linear_velocity_error (N, 2) [m, m/s]."""
    q, w = logs["truth_pose"], logs["truth_dual_velocity"]
    q_D, w_D = logs["reference_pose"], logs["reference_dual_velocity"]
    n = len(q)
    euler, rate = np.empty((n, 3)), np.empty((n, 3))
    position, velocity = np.empty((n, 2)), np.empty((n, 2))
    for k in range(n):
        q_SD = quat_mul(quat_conj(q_D[k, :4]), q[k, :4])
        euler[k] = quat_to_euler321(q_SD if q_SD[0] >= 0.0 else -q_SD)
        R_DS = quat_to_rotation(q_SD)
        rate[k] = w[k, :3] - R_DS.T @ w_D[k, :3]
        position[k] = (dq_translation_in_parent(q[k]) - dq_translation_in_parent(q_D[k]))[:2]
        R_IS, R_ID = quat_to_rotation(q[k, :4]), quat_to_rotation(q_D[k, :4])
        velocity[k] = (R_IS @ w[k, 3:] - R_ID @ w_D[k, 3:])[:2]
    return {
        "euler_error": euler,
        "rate_error": rate,
        "position_error": position,
        "linear_velocity_error": velocity,
    }


def after_transient_mask(scenario, times: np.ndarray) -> np.ndarray:
    keep = times >= scenario.controller_on_after
    for start, end in scenario.transients:
        keep &= ~((times >= start) & (times < end))
    return keep


def _max_abs(x: np.ndarray, keep: np.ndarray) -> float | None:
    return float(np.max(np.abs(x[keep]))) if keep.any() else None


def platform_metrics(scenario, logs: dict, times: np.ndarray) -> dict[str, float | None]:
    """The summary metrics of a platform run; adds the ``error_*`` logs it derives."""
    errors = tracking_errors(logs)
    logs.update({f"error_{k}": v for k, v in errors.items()})
    keep = after_transient_mask(scenario, times)
    m: dict[str, float | None] = {}
    euler = np.degrees(errors["euler_error"])
    m["max_abs_euler_error_deg_after_transient"] = _max_abs(euler, keep)
    for i, axis in enumerate(AXES):
        m[f"max_abs_{axis}_error_deg_after_transient"] = _max_abs(euler[:, i], keep)
    m["max_abs_rate_error_deg_s_after_transient"] = _max_abs(np.degrees(errors["rate_error"]), keep)
    if scenario.configuration != "3dof":
        m["max_abs_position_error_cm_after_transient"] = _max_abs(
            100.0 * errors["position_error"], keep
        )
        m["max_abs_linear_velocity_error_m_s_after_transient"] = _max_abs(
            errors["linear_velocity_error"], keep
        )
        m["final_position_error_cm"] = float(100.0 * np.linalg.norm(errors["position_error"][-1]))
    if "pose_estimate" in logs:
        settled = times >= scenario.estimation_settle
        e = estimation_errors(
            logs["truth_pose"],
            logs["truth_dual_velocity"],
            logs["pose_estimate"],
            logs["dual_velocity_estimate"],
        )
        rms = rms_table(e, settled)
        m["rms_attitude_estimation_error_deg"] = rms["rms_attitude_error_deg"]
        m["rms_angular_velocity_estimation_error_deg_s"] = rms["rms_angular_velocity_error_deg_s"]
        if scenario.configuration != "3dof":
            m["rms_position_estimation_error_mm"] = rms["rms_position_error_mm"]
            m["rms_linear_velocity_estimation_error_mm_s"] = rms["rms_linear_velocity_error_mm_s"]
    if "thrust_command" in logs:
        T_max = np.asarray(scenario.platform.T_max, float)
        ratio = logs["thrust_command"] / T_max
        m["max_lp_thrust_over_T_max"] = float(ratio.max())
        m["fraction_of_time_any_lp_thrust_over_T_max"] = float(np.mean(np.any(ratio > 1.0, 1)))
        m["lp_least_violation_count"] = float(logs["lp_status"][-1, 2])
        m["mean_total_duty_cycle"] = float(np.mean(np.sum(logs["duty_cycle"], axis=1)))
    keep_out = getattr(scenario.actuators, "keep_out", None)
    if keep_out is not None and "thrust" in logs:
        m.update(plume_metrics(scenario, keep_out, logs, times))
    if "allocation_diagnostics" in logs:
        d = logs["allocation_diagnostics"]
        m["max_condition_number_C"] = float(np.max(d[:, 0]))
        m["max_condition_number_D"] = float(np.max(d[:, 1]))
        m["max_abs_wheel_acceleration_command"] = float(
            np.max(np.abs(logs["wheel_acceleration_command"]))
        )
        m["max_wheel_speed_rpm"] = float(np.max(np.abs(logs["Omega"])) / RPM)
        # Of the operational units' nonzero gimbal-rate commands, those inside the deadzone,
        # which the hardware drops (§6.2 item 9).
        on = np.asarray(scenario.actuators.operational) > 0
        rate = np.abs(logs["gimbal_rate_command"][:, on])
        nonzero = rate > 0.0
        lost = nonzero & (rate < scenario.platform.gimbal_rate_deadzone)
        m["fraction_of_gimbal_commands_in_deadzone"] = float(lost.sum() / max(nonzero.sum(), 1))
    v_M = logs["mass_inertia_estimate"][-1]
    m["final_mass_estimate_kg"] = float(v_M[6])
    for name, value in zip(("I11", "I12", "I13", "I22", "I23", "I33"), v_M[:6], strict=True):
        m[f"final_{name}_estimate_kg_m2"] = float(value)
    return m


def plume_metrics(scenario, keep_out, logs: dict, times: np.ndarray) -> dict[str, float]:
    """With a plume keep-out: the fraction of the logged instants at which a firing thruster
    (its thrust, after the valves, above 1% of its T_max) has the target in its plume, from
    the true pose; the total impulse of all thrusters [N s] (the thrust log's samples times
    the log period); and, when the allocation enforces the keep-out, the largest thrust it
    commanded to a thruster it had blocked (0 if it never did)."""
    p = scenario.platform
    pose = logs["truth_pose"]
    geometry = (p.thruster_positions, p.thruster_directions, keep_out)
    hits = np.array([plume_hits(dq_translation_in_parent(q), q[:4], *geometry) for q in pose])
    firing = logs["thrust"] > 0.01 * np.asarray(p.T_max, float)
    m = {
        "fraction_of_time_plume_on_target": float(np.mean(np.any(hits & firing, axis=1))),
        "total_impulse_n_s": float(np.sum(logs["thrust"]) * scenario.simulation.log_period),
    }
    if "plume_hits" in logs:
        blocked = logs["plume_hits"] > 0.5
        m["max_thrust_command_of_blocked_thrusters_n"] = float(
            np.max(np.where(blocked, logs["thrust_command"], 0.0), initial=0.0)
        )
    return m
