"""The metrics and logged signals of ``kind: orbit`` (computed in
:mod:`dqdrake.orbit.scenario.metrics`, logged by :mod:`dqdrake.orbit.scenario.build`).

B is the chaser's body frame, D the desired (reference) frame, I the inertial frame (ECI in
orbit), T the target's frame. A scenario with ``branches`` logs and reports each loop with its
branch name as prefix; a single loop has none.
"""

from __future__ import annotations

from dqdrake.analysis.definitions import (
    FINAL,
    WHOLE_RUN,
    Definitions,
    MetricDefinition,
    Placeholder,
    SignalDefinition,
)

STEADY = (
    "steady state: the samples at t >= steady_state_after; the 10 s moving mean is taken over "
    "the whole run, centred, shrinking at its ends"
)
STEADY_WHEN = "steady_state_after > 0 and the run reaches it"
INERTIA_FREE = "the inertia-free law (it logs mass_inertia_estimate)"
IDENTIFIED = (
    f"{INERTIA_FREE}; null unless the law adapts and identification_min_singular_value > 1e-3"
)
POSE_UNIT = "1 [0:4], m [4:8]"
DUAL_VELOCITY_UNIT = "rad/s [0:3], m/s [3:6]"
DUAL_FORCE_UNIT = "N [0:3], N m [3:6]"

PLACEHOLDERS = (
    Placeholder(
        "loop", r"(?:[A-Za-z0-9_]+_)?",
        "the branch name followed by _ (empty for a scenario without branches)",
    ),
    Placeholder("entry", "I11|I12|I13|I22|I23|I33", "an entry of the inertia matrix I^B"),
)  # fmt: skip

METRICS = (
    MetricDefinition(
        "{loop}final_position_error_m", "|r^B_B/D| (Eq. 45) of q_BD = q_DI* q_BI (Eq. 54)",
        "B", FINAL, "m",
    ),
    MetricDefinition(
        "{loop}final_attitude_error_deg",
        "the rotation angle 2 atan2(|vec(q_BD,r)|, |q_BD,r scalar|) of q_BD",
        "B relative to D", FINAL, "deg",
    ),
    MetricDefinition(
        "{loop}final_linear_velocity_error_m_s", "|v^B_B/D| of w^B_B/D (Eq. 55)", "B", FINAL,
        "m/s",
    ),
    MetricDefinition(
        "{loop}final_angular_velocity_error_deg_s", "|omega^B_B/D| of w^B_B/D (Eq. 55)", "B",
        FINAL, "deg/s",
    ),
    MetricDefinition(
        "{loop}max_control_force_n", "max over the samples of |f| of f^B_c = [f, tau]", "B",
        WHOLE_RUN, "N",
    ),
    MetricDefinition(
        "{loop}max_control_torque_n_m", "max over the samples of |tau| of f^B_c = [f, tau]",
        "B", WHOLE_RUN, "N m",
    ),
    MetricDefinition(
        "{loop}delta_v_m_s", "the integral of |f| / m over the run (the delta_v log, §3.3.2)",
        "-", FINAL, "m/s",
    ),
    MetricDefinition(
        "{loop}steady_state_rms_position_error_m", "sqrt(mean |r^B_B/D|^2) (§4.7)", "B",
        STEADY, "m", STEADY_WHEN,
    ),
    MetricDefinition(
        "{loop}steady_state_rms_attitude_error_deg",
        "sqrt(mean alpha^2), alpha the rotation angle of q_BD", "B relative to D", STEADY,
        "deg", STEADY_WHEN,
    ),
    MetricDefinition(
        "{loop}steady_state_control_force_std_n", "sqrt(mean |f - mean f|^2)", "B", STEADY,
        "N", STEADY_WHEN,
    ),
    MetricDefinition(
        "{loop}steady_state_control_torque_std_n_m", "sqrt(mean |tau - mean tau|^2)", "B",
        STEADY, "N m", STEADY_WHEN,
    ),
    MetricDefinition(
        "{loop}steady_state_control_force_noise_n",
        "sqrt(mean |f - f_10s|^2), f_10s its centred 10 s moving mean", "B", STEADY, "N",
        STEADY_WHEN,
    ),
    MetricDefinition(
        "{loop}steady_state_control_torque_noise_n_m",
        "sqrt(mean |tau - tau_10s|^2), tau_10s its centred 10 s moving mean", "B", STEADY,
        "N m", STEADY_WHEN,
    ),
    MetricDefinition(
        "{loop}identification_min_singular_value",
        "the smallest singular value of [W(t_1); ...; W(t_N)] over the reference's samples "
        "(Eq. 168; grows like sqrt(N))", "D", WHOLE_RUN, "as W (not normalised)", INERTIA_FREE,
    ),
    MetricDefinition(
        "{loop}identified_mass_kg", "m_hat, entry 6 of v(M_hat) (Eq. 160)", "-", FINAL, "kg",
        IDENTIFIED,
    ),
    MetricDefinition(
        "{loop}identified_{entry}_kg_m2",
        "that entry of v(M_hat) = [I11, I12, I13, I22, I23, I33, m] (Eq. 160)", "B", FINAL,
        "kg m^2", IDENTIFIED,
    ),
)  # fmt: skip

SIGNALS = (
    SignalDefinition("reference_pose", "the desired pose q_DI", POSE_UNIT, "D relative to I"),
    SignalDefinition(
        "reference_dual_velocity", "the desired w^D_D/I (Eq. 86)", DUAL_VELOCITY_UNIT, "D",
    ),
    SignalDefinition(
        "reference_dual_acceleration", "the derivative of w^D_D/I (Eq. 87)",
        "rad/s^2 [0:3], m/s^2 [3:6]", "D",
    ),
    SignalDefinition(
        "target_pose", "the target's pose q_TI", POSE_UNIT, "T relative to I",
        "an orbital reference",
    ),
    SignalDefinition(
        "relative_pose", "the desired pose relative to the target q_DT", POSE_UNIT,
        "D relative to T", "an orbital reference",
    ),
    SignalDefinition(
        "relative_velocity", "the commanded [omega^T_D/T, v^T_D/T]", DUAL_VELOCITY_UNIT, "T",
        "an orbital reference",
    ),
    SignalDefinition("{loop}pose", "the true pose q_BI", POSE_UNIT, "B relative to I"),
    SignalDefinition("{loop}dual_velocity", "the true w^B_B/I", DUAL_VELOCITY_UNIT, "B"),
    SignalDefinition("{loop}dual_force", "the control dual force f^B_c = [f, tau]",
                     DUAL_FORCE_UNIT, "B"),
    SignalDefinition("{loop}delta_v", "the integral of |f| / m of f^B_c", "m/s", "-"),
    SignalDefinition(
        "{loop}measured_relative_pose", "the held measurement of q_BD", POSE_UNIT,
        "B relative to D", "a pose sensor without a filter (the velocity-free law)",
    ),
    SignalDefinition(
        "{loop}estimated_relative_pose", "the DQ-MEKF's estimate of q_BD", POSE_UNIT,
        "B relative to D", "a DQ-MEKF estimator",
    ),
    SignalDefinition(
        "{loop}estimated_relative_velocity", "the DQ-MEKF's estimate of w^B_B/D",
        DUAL_VELOCITY_UNIT, "B", "a DQ-MEKF estimator",
    ),
    SignalDefinition(
        "{loop}mass_inertia_estimate", "v(M_hat) = [I11, I12, I13, I22, I23, I33, m]",
        "kg m^2 [0:6], kg [6:7]", "B", INERTIA_FREE,
    ),
    SignalDefinition(
        "{loop}disturbance_estimate", "the disturbance estimate f_d_hat = [force, torque]",
        DUAL_FORCE_UNIT, "B", INERTIA_FREE,
    ),
    SignalDefinition(
        "{loop}error_q_BD", "q_BD = q_DI* q_BI (Eq. 54)", POSE_UNIT, "B relative to D",
    ),
    SignalDefinition("{loop}error_r_BD_B", "r^B_B/D (Eq. 45)", "m", "B"),
    SignalDefinition(
        "{loop}error_attitude_error_deg", "the rotation angle of q_BD", "deg",
        "B relative to D",
    ),
    SignalDefinition("{loop}error_omega_BD_B", "omega^B_B/D of w^B_B/D (Eq. 55)", "rad/s", "B"),
    SignalDefinition("{loop}error_v_BD_B", "v^B_B/D of w^B_B/D (Eq. 55)", "m/s", "B"),
)  # fmt: skip


def loop_prefixes(scenario) -> dict[str, tuple[str, ...]]:
    """The ``{loop}`` values of ``scenario``: each loop's prefix."""
    return {"loop": tuple(f"{loop.name}_" if loop.name else "" for loop in scenario.loops())}


DEFINITIONS = Definitions(PLACEHOLDERS, METRICS, SIGNALS, loop_prefixes)
