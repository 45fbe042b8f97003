"""The metrics and logged signals of ``kind: quadrotor`` (computed in
:mod:`dqdrake.quadrotor.scenario.metrics`, logged by :mod:`dqdrake.quadrotor.scenario.build`).

B is the airframe's body frame, I the inertial frame (z up), B_d the desired attitude. Each
controller's logs and metrics are prefixed with its name (none for an unnamed controller).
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
from dqdrake.quadrotor.scenario.schema import prefix

FIRST = "the first logged sample"
ACCELERATION = "an acceleration target (reference: !AccelerationTarget)"
STEPS = "position steps (reference: !PositionSteps)"
EIGENAXIS = "a = alpha e, the eigenaxis error (Eq. 32, shortest path) of Q^-1 Q_d"

PLACEHOLDERS = (
    Placeholder(
        "controller", r"(?:[A-Za-z0-9_]+_)?",
        "the controller's name followed by _ (empty for an unnamed controller)",
    ),
)  # fmt: skip

METRICS = (
    MetricDefinition(
        "{controller}initial_error_angle_deg", f"alpha = |a|, {EIGENAXIS}", "B relative to B_d",
        FIRST, "deg", ACCELERATION,
    ),
    MetricDefinition(
        "{controller}time_to_attitude_threshold_s",
        "the time t of the first sample with alpha < threshold_deg (null if none)",
        "B relative to B_d", WHOLE_RUN, "s", ACCELERATION,
    ),
    MetricDefinition(
        "{controller}max_axis_deviation_deg",
        "max over the samples of the angle between a / |a| and the initial a / |a|",
        "B relative to B_d",
        "the samples before the first one with alpha < threshold_deg (all if none)", "deg",
        ACCELERATION,
    ),
    MetricDefinition(
        "{controller}total_rotation_angle_deg",
        "the integral of |omega^B_B/I| dt (trapezoidal): the length of the attitude path", "B",
        WHOLE_RUN, "deg",
    ),
    MetricDefinition(
        "{controller}final_attitude_error_deg", f"alpha = |a|, {EIGENAXIS}",
        "B relative to B_d", FINAL, "deg", ACCELERATION,
    ),
    MetricDefinition(
        "{controller}max_altitude_error_m",
        "max over the samples of |z - z_ref| with position steps; of |z - z(0)|, the change "
        "of altitude, with an acceleration target", "I (z)", WHOLE_RUN, "m",
    ),
    MetricDefinition(
        "{controller}settling_time_s",
        "the longest over the steps (the initial set point counting as one at t = 0) of the "
        "time after the step from which |r - r_ref| stays <= tolerance_m until the next step "
        "(the last until the end); null if one never settles", "I",
        "each step's samples, from its time up to the next step's", "s", STEPS,
    ),
    MetricDefinition(
        "{controller}final_position_error_m", "|r^I_B/I - r_ref|", "I", FINAL, "m", STEPS,
    ),
    MetricDefinition(
        "{controller}max_rotor_thrust_n",
        "max over the samples and the four rotors of the true thrust T_j", "rotor axes",
        WHOLE_RUN, "N",
    ),
    MetricDefinition(
        "{controller}min_rotor_thrust_n",
        "min over the samples and the four rotors of the true thrust T_j", "rotor axes",
        WHOLE_RUN, "N",
    ),
)  # fmt: skip

SIGNALS = (
    SignalDefinition(
        "reference", "[r_ref (3), v_ref (3), a_ref (3), psi_ref]",
        "m [0:3], m/s [3:6], m/s^2 [6:9], rad [9:10]", "I",
    ),
    SignalDefinition(
        "{controller}body_state", "[q_BI (4), r^I_B/I (3), omega^B_B/I (3), v^I_B/I (3)]",
        "1 [0:4], m [4:7], rad/s [7:10], m/s [10:13]", "q: B relative to I; r, v: I; omega: B",
    ),
    SignalDefinition("{controller}rotor_speed", "the rotor speeds omega_j (4)", "rad/s",
                     "rotor axes"),
    SignalDefinition("{controller}thrust", "the true rotor thrusts T_j (4)", "N", "rotor axes"),
    SignalDefinition(
        "{controller}motor_torque", "the motor torques tau_m,j (4)", "N m", "rotor axes",
    ),
    SignalDefinition(
        "{controller}wrench_command", "[T_d, M (3)], the commanded thrust and moment",
        "N [0:1], N m [1:4]", "B",
    ),
    SignalDefinition(
        "{controller}thrust_command", "the limited rotor thrusts T_j commanded (4)", "N",
        "rotor axes",
    ),
    SignalDefinition("{controller}desired_attitude", "Q_d", "1", "B_d relative to I"),
    SignalDefinition(
        "{controller}attitude_error", "the three-axis attitude error fed to the PD", "rad",
        "B relative to B_d",
    ),
)  # fmt: skip


def controller_prefixes(scenario) -> dict[str, tuple[str, ...]]:
    """The ``{controller}`` values of ``scenario``: each controller's prefix."""
    return {"controller": tuple(prefix(c) for c in scenario.controllers)}


DEFINITIONS = Definitions(PLACEHOLDERS, METRICS, SIGNALS, controller_prefixes)
