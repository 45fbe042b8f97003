"""The metrics and logged signals of ``kind: platform`` (computed in
:mod:`dqdrake.platform.scenario.metrics`, logged by :mod:`dqdrake.platform.scenario.build`).

S is the upper stage's body frame, I the laboratory's inertial frame, D the reference frame,
T the vision target's frame; the tracking errors are those of the true platform against the
reference (``error_*`` logs).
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

AFTER_TRANSIENT = (
    "after transient: the samples at t >= controller_on_after (the controller's switch-on) "
    "and outside every [start, end) window of the scenario's transients"
)
SETTLED = "the samples at t >= estimation_settle"
NOT_3DOF = "configuration 5dof or 2+1dof (the planar position is controlled)"
WITH_FILTER = (
    "an estimator with a filter (the DQ-MEKF or the DQ-UKF with the IMU, the Q-MEKF); not ImuDirect"
)
THRUSTERS = "thruster actuation (the thruster LP and the PWM)"
KEEP_OUT = "thruster actuation with a plume keep_out"
VSCMG = "VSCMG actuation"
EULER = "the 3-2-1 angles [yaw psi, pitch theta, roll phi] of q_SD = q_DI* q_SI"
POSE_UNIT = "1 [0:4], m [4:8]"
DUAL_VELOCITY_UNIT = "rad/s [0:3], m/s [3:6]"
DUAL_FORCE_UNIT = "N [0:3], N m [3:6]"

PLACEHOLDERS = (
    Placeholder("axis", "yaw|pitch|roll", "the Euler angle: yaw psi, pitch theta, roll phi"),
    Placeholder("entry", "I11|I12|I13|I22|I23|I33", "an entry of the inertia matrix I^S"),
)

METRICS = (
    MetricDefinition(
        "max_abs_euler_error_deg_after_transient",
        f"max over the samples and the three angles of |angle|, the angles {EULER}",
        "S relative to D", AFTER_TRANSIENT, "deg",
    ),
    MetricDefinition(
        "max_abs_{axis}_error_deg_after_transient",
        f"max over the samples of |angle| of that one angle of {EULER}",
        "S relative to D", AFTER_TRANSIENT, "deg",
    ),
    MetricDefinition(
        "max_abs_rate_error_deg_s_after_transient",
        "max over the samples and the three components of |omega^S_S/D|, omega^S_S/D = "
        "omega^S_S/I - R_S<-D omega^D_D/I",
        "S", AFTER_TRANSIENT, "deg/s",
    ),
    MetricDefinition(
        "max_abs_position_error_cm_after_transient",
        "max over the samples and the x and y components (the largest single-axis error, not "
        "the norm) of |r^I_CR/OI - r^I_D|",
        "I (x, y)", AFTER_TRANSIENT, "cm", NOT_3DOF,
    ),
    MetricDefinition(
        "max_abs_linear_velocity_error_m_s_after_transient",
        "max over the samples and the x and y components of |v^I_CR/I - v^I_D/I|",
        "I (x, y)", AFTER_TRANSIENT, "m/s", NOT_3DOF,
    ),
    MetricDefinition(
        "final_position_error_cm",
        "norm of the planar position error (x, y) r^I_CR/OI - r^I_D",
        "I (x, y)", FINAL, "cm", NOT_3DOF,
    ),
    MetricDefinition(
        "rms_attitude_estimation_error_deg",
        "sqrt(mean alpha^2), alpha the rotation angle of q_hat_SI* q_SI",
        "S relative to its estimate", SETTLED, "deg", WITH_FILTER,
    ),
    MetricDefinition(
        "rms_angular_velocity_estimation_error_deg_s",
        "sqrt(mean |omega_hat - omega|^2) of the dual velocities' angular parts",
        "S", SETTLED, "deg/s", WITH_FILTER,
    ),
    MetricDefinition(
        "rms_position_estimation_error_mm",
        "sqrt(mean |r^I - r_hat^I|^2) of the poses' translations",
        "I", SETTLED, "mm", f"{WITH_FILTER}, and {NOT_3DOF}",
    ),
    MetricDefinition(
        "rms_linear_velocity_estimation_error_mm_s",
        "sqrt(mean |v_hat - v|^2) of the dual velocities' linear parts",
        "S", SETTLED, "mm/s", f"{WITH_FILTER}, and {NOT_3DOF}",
    ),
    MetricDefinition(
        "max_lp_thrust_over_T_max",
        "max over the samples and the thrusters of the LP's thrust command T_j / T_max,j",
        "-", WHOLE_RUN, "1", THRUSTERS,
    ),
    MetricDefinition(
        "fraction_of_time_any_lp_thrust_over_T_max",
        "fraction of the samples at which some thrust command T_j exceeds T_max,j",
        "-", WHOLE_RUN, "1", THRUSTERS,
    ),
    MetricDefinition(
        "lp_least_violation_count",
        "the number of infeasible LP updates (least-violation solutions) so far (lp_status[2])",
        "-", FINAL, "1", THRUSTERS,
    ),
    MetricDefinition(
        "mean_total_duty_cycle",
        "mean over the samples of the sum over the thrusters of the PWM duty cycle",
        "-", WHOLE_RUN, "1", THRUSTERS,
    ),
    MetricDefinition(
        "fraction_of_time_plume_on_target",
        "fraction of the samples at which a firing thruster (thrust after the valves above 1% "
        "of its T_max) has the target in its plume, from the true pose",
        "I", WHOLE_RUN, "1", KEEP_OUT,
    ),
    MetricDefinition(
        "total_impulse_n_s",
        "sum over the samples and the thrusters of the thrust after the valves, times the log "
        "period",
        "-", WHOLE_RUN, "N s", KEEP_OUT,
    ),
    MetricDefinition(
        "max_thrust_command_of_blocked_thrusters_n",
        "max over the samples of the thrust command of the thrusters the allocation blocked "
        "(plume_hits), 0 if it never commanded one",
        "-", WHOLE_RUN, "N", f"{KEEP_OUT} enforced by the allocation",
    ),
    MetricDefinition(
        "max_condition_number_C",
        "max over the samples of sigma_c = cond(C) (allocation_diagnostics[0])",
        "-", WHOLE_RUN, "1", VSCMG,
    ),
    MetricDefinition(
        "max_condition_number_D",
        "max over the samples of cond(D) (allocation_diagnostics[1])",
        "-", WHOLE_RUN, "1", VSCMG,
    ),
    MetricDefinition(
        "max_abs_wheel_acceleration_command",
        "max over the samples and the wheels of |Omega_dot command|",
        "wheel axes", WHOLE_RUN, "rad/s^2", VSCMG,
    ),
    MetricDefinition(
        "max_wheel_speed_rpm",
        "max over the samples and the wheels of |Omega|",
        "wheel axes", WHOLE_RUN, "rpm", VSCMG,
    ),
    MetricDefinition(
        "fraction_of_gimbal_commands_in_deadzone",
        "of the operational units' nonzero gimbal-rate commands, the fraction below the "
        "gimbal_rate_deadzone (dropped by the hardware, §6.2 item 9)",
        "gimbal axes", WHOLE_RUN, "1", VSCMG,
    ),
    MetricDefinition(
        "final_mass_estimate_kg",
        "m_hat, entry 6 of v(M_hat) (mass_inertia_estimate)",
        "-", FINAL, "kg",
    ),
    MetricDefinition(
        "final_{entry}_estimate_kg_m2",
        "that entry of v(M_hat) = [I11, I12, I13, I22, I23, I33, m] (mass_inertia_estimate)",
        "S", FINAL, "kg m^2",
    ),
)  # fmt: skip

SIGNALS = (
    SignalDefinition(
        "truth_pose", "the true pose q_SI with r^I_CR/OI (with the Q-MEKF: q_ST, relative to "
        "the target)", POSE_UNIT, "S relative to I (to T with the Q-MEKF)",
    ),
    SignalDefinition(
        "truth_dual_velocity", "the true w^S_S/I = [omega, v] (with the Q-MEKF: w^S_S/T)",
        DUAL_VELOCITY_UNIT, "S",
    ),
    SignalDefinition("q_SI", "the true attitude quaternion", "1", "S relative to I"),
    SignalDefinition("omega_SI_S", "the true angular velocity", "rad/s", "S"),
    SignalDefinition("r_CR_OI_I", "the true position of CR", "m", "I"),
    SignalDefinition("v_CR_I_I", "the true velocity of CR", "m/s", "I"),
    SignalDefinition("gamma", "the VSCMG gimbal angles (4)", "rad", "gimbal axes"),
    SignalDefinition("gamma_dot", "the VSCMG gimbal rates (4)", "rad/s", "gimbal axes"),
    SignalDefinition("Omega", "the VSCMG wheel speeds (4)", "rad/s", "wheel axes"),
    SignalDefinition(
        "state", "the MultibodyPlant state [q; v] in Drake's coordinate order",
        "per coordinate: 1 (quaternion), rad or m (positions); rad/s or m/s (velocities)",
        "the plant's joint coordinates",
    ),
    SignalDefinition(
        "target_pose", "the target's pose q_TI", POSE_UNIT, "T relative to I",
        "the Q-MEKF (vision relative to the target)",
    ),
    SignalDefinition("reference_pose", "the reference q_DI", POSE_UNIT, "D relative to I"),
    SignalDefinition(
        "reference_dual_velocity", "the reference w^D_D/I", DUAL_VELOCITY_UNIT, "D",
    ),
    SignalDefinition(
        "pose_estimate", "the filter's estimate of truth_pose", POSE_UNIT,
        "S relative to I (to T with the Q-MEKF)", WITH_FILTER,
    ),
    SignalDefinition(
        "dual_velocity_estimate", "the filter's estimate of truth_dual_velocity",
        DUAL_VELOCITY_UNIT, "S", WITH_FILTER,
    ),
    SignalDefinition(
        "covariance_diagonal", "diag(P) of the filter's error state (Q-MEKF: [vec(dq) (3), "
        "b_omega (3)]; DQ-MEKF with the IMU: [vec(dq) (6), b_omega, b_v, b_n] (Eq. 151))",
        "Q-MEKF: 1 [0:3], (rad/s)^2 [3:6]; DQ-MEKF with the IMU: 1 [0:3], m^2 [3:6], "
        "(rad/s)^2 [6:9], (m/s)^2 [9:12], c^2 [12:15]",
        "S", WITH_FILTER,
    ),
    SignalDefinition(
        "bias_estimate", "the filter's biases (Q-MEKF: b_omega; DQ-MEKF with the IMU: "
        "[b_omega, b_v, b_n])",
        "rad/s [0:3]; with the IMU also m/s [3:6], c (the accelerometer's scaling constant) "
        "[6:9]", "S", WITH_FILTER,
    ),
    SignalDefinition(
        "innovation", "the last measurement update's innovation (Q-MEKF: the attitude "
        "quaternion's (4); DQ-MEKF with the IMU: the pose dual quaternion's (8))",
        f"Q-MEKF: 1; DQ-MEKF with the IMU: {POSE_UNIT}", "the measurement's", WITH_FILTER,
    ),
    SignalDefinition(
        "pose_covariance", "the pose block of P (6 x 6, row-major), the covariance of vec(dq)",
        "1 (rotation-rotation), m (rotation-translation), m^2 (translation-translation)",
        "S", "the DQ-MEKF with the IMU",
    ),
    SignalDefinition("dual_force", "the control dual force f^S_c = [f, tau]", DUAL_FORCE_UNIT,
                     "S"),
    SignalDefinition(
        "mass_inertia_estimate", "v(M_hat) = [I11, I12, I13, I22, I23, I33, m]",
        "kg m^2 [0:6], kg [6:7]", "S",
    ),
    SignalDefinition(
        "disturbance_estimate", "the disturbance estimate f_d_hat = [force, torque]",
        DUAL_FORCE_UNIT, "S",
    ),
    SignalDefinition(
        "force_torque_command", "the allocation's input u = [f^I_c,1, f^I_c,2, tau^S_c]",
        "N [0:2], N m [2:5]", "I [0:2], S [2:5]", THRUSTERS,
    ),
    SignalDefinition(
        "thrust_command", "the LP's thrust per thruster T_j (12)", "N", "thruster axes",
        THRUSTERS,
    ),
    SignalDefinition(
        "lp_status", "[1 if u was produced exactly, |u - P T|_1, the number of infeasible "
        "updates so far]", "1 [0:1], N and N m summed [1:2], 1 [2:3]", "-", THRUSTERS,
    ),
    SignalDefinition("duty_cycle", "the PWM duty cycle per thruster (12)", "1", "-", THRUSTERS),
    SignalDefinition(
        "plume_hits", "per thruster, 1 if the allocation blocked it (its plume on the target)",
        "1", "-", f"{KEEP_OUT} enforced by the allocation",
    ),
    SignalDefinition(
        "thrust", "the thrust per thruster after the valves' lag (12)", "N", "thruster axes",
        THRUSTERS,
    ),
    SignalDefinition(
        "gimbal_rate_command", "the commanded gimbal rates (4)", "rad/s", "gimbal axes", VSCMG,
    ),
    SignalDefinition(
        "wheel_acceleration_command", "the commanded wheel accelerations (4)", "rad/s^2",
        "wheel axes", VSCMG,
    ),
    SignalDefinition(
        "allocation_diagnostics", "[sigma_c = cond(C), cond(D), the mode index]", "1", "-",
        VSCMG,
    ),
    SignalDefinition("error_euler_error", f"the attitude error: {EULER}", "rad",
                     "S relative to D"),
    SignalDefinition(
        "error_rate_error", "omega^S_S/D = omega^S_S/I - R_S<-D omega^D_D/I", "rad/s", "S",
    ),
    SignalDefinition(
        "error_position_error", "(r^I_CR/OI - r^I_D) x and y", "m", "I (x, y)",
    ),
    SignalDefinition(
        "error_linear_velocity_error", "(v^I_CR/I - v^I_D/I) x and y", "m/s", "I (x, y)",
    ),
)  # fmt: skip

DEFINITIONS = Definitions(PLACEHOLDERS, METRICS, SIGNALS)
