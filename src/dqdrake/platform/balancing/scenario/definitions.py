"""The metrics and logged signals of ``kind: balancing`` (computed in
:mod:`dqdrake.platform.balancing.scenario.metrics`, logged by
:mod:`dqdrake.platform.balancing.scenario.build`).

S is the upper stage's body frame, I the laboratory's inertial frame; the true offset is
r^S_s/CR = r_s_CR_S + m_b d / m_s, d the slides' logged displacements.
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

ESTIMATED = "the first sample after iteration k's estimate"
BEFORE = "the sample before iteration k's estimate"
RESIDUAL = "the first sample of the next release after iteration k's estimate (else the last)"
DONE_K = "iteration k completed within the run"

PLACEHOLDERS = (
    Placeholder("k", "[1-9][0-9]*", "the iteration number, 1, 2, ..."),
    Placeholder("axis", "x|y|z", "the axis of S (the slides along I_S, J_S, K_S)"),
)

METRICS = (
    MetricDefinition(
        "initial_offset_um", "|r_s_CR_S|, the offset the scenario's platform starts with",
        "S", "none: read from the scenario, not the logs", "um",
    ),
    MetricDefinition(
        "iteration_{k}_estimated_offset_{axis}_um", "that component of r_hat^S_s/CR", "S",
        ESTIMATED, "um", DONE_K,
    ),
    MetricDefinition(
        "iteration_{k}_true_offset_{axis}_um", "that component of the true r^S_s/CR", "S",
        BEFORE, "um", DONE_K,
    ),
    MetricDefinition(
        "iteration_{k}_three_sigma_{axis}_um", "that component of the estimate's 3 sigma", "S",
        ESTIMATED, "um", DONE_K,
    ),
    MetricDefinition(
        "iteration_{k}_estimate_error_um",
        "|r_hat^S_s/CR - r^S_s/CR|, the estimate against the true offset before it", "S",
        ESTIMATED, "um", DONE_K,
    ),
    MetricDefinition(
        "iteration_{k}_residual_offset_um", "|r^S_s/CR| once the slides have moved", "S",
        RESIDUAL, "um", DONE_K,
    ),
    MetricDefinition(
        "iteration_{k}_end_time_s", "the time t of that sample", "-", ESTIMATED, "s", DONE_K,
    ),
    MetricDefinition(
        "iteration_{k}_slides_at_travel",
        "how many slides the correction left at their travel (balancing_status[3])", "-",
        ESTIMATED, "1", DONE_K,
    ),
    MetricDefinition(
        "balancing_time_s",
        "the time of the first sample in phase done minus the first sample's (null if never "
        "done)", "-", WHOLE_RUN, "s",
    ),
    MetricDefinition("final_residual_offset_um", "|r^S_s/CR|", "S", FINAL, "um"),
    MetricDefinition(
        "final_residual_horizontal_offset_um", "|(x, y) of r^S_s/CR|", "S (x, y)", FINAL, "um",
    ),
    MetricDefinition(
        "final_residual_offset_{axis}_um", "that component of r^S_s/CR", "S", FINAL, "um",
    ),
    MetricDefinition(
        "final_balance_mass_position_{axis}_mm", "that slide's displacement from home", "S",
        FINAL, "mm",
    ),
    MetricDefinition(
        "final_balance_mass_command_{axis}_mm", "that slide's commanded displacement", "S",
        FINAL, "mm",
    ),
    MetricDefinition(
        "max_tilt_deg",
        "max over the samples of sqrt(theta^2 + phi^2), the pitch and roll of the 3-2-1 angles "
        "of q_SI", "S relative to I", WHOLE_RUN, "deg",
    ),
    MetricDefinition(
        "max_wheel_speed_rpm", "max over the samples and the wheels of |Omega|", "wheel axes",
        WHOLE_RUN, "rpm",
    ),
)  # fmt: skip

SIGNALS = (
    SignalDefinition("q_SI", "the true attitude quaternion", "1", "S relative to I"),
    SignalDefinition("omega_SI_S", "the true angular velocity", "rad/s", "S"),
    SignalDefinition("Omega", "the VSCMG wheel speeds (4)", "rad/s", "wheel axes"),
    SignalDefinition(
        "balance_mass_position", "the slides' displacements from home d (3)", "m", "S",
    ),
    SignalDefinition(
        "wheel_acceleration_command", "the commanded wheel accelerations (4)", "rad/s^2",
        "wheel axes",
    ),
    SignalDefinition(
        "balance_mass_command", "the slides' commanded displacements (3)", "m", "S",
    ),
    SignalDefinition("offset_estimate", "the latest r_hat^S_s/CR", "m", "S"),
    SignalDefinition("offset_three_sigma", "the latest estimate's 3 sigma", "m", "S"),
    SignalDefinition(
        "gyro_bias_estimate", "the gyro bias at the middle of the last hold", "rad/s", "S",
    ),
    SignalDefinition(
        "balancing_status",
        "[phase (0 capture, 1 release, 2 done), iterations done, windows of the current "
        "release, slides the last correction left at their travel]", "1", "-",
    ),
    SignalDefinition("true_offset", "the true r^S_s/CR", "m", "S"),
)  # fmt: skip

DEFINITIONS = Definitions(PLACEHOLDERS, METRICS, SIGNALS)
