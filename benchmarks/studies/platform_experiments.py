"""The four-experiment table of seed §6.7: each platform scenario's full run, its wall time,
and its metrics next to the seed's simulation figures (our targets).

Run: python benchmarks/studies/platform_experiments.py [--only SUBSTRING]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from dqdrake.scenario import load_scenario, simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"

# metric: (the seed's figure, how it is judged) per scenario; "rms" rows within a factor 1.5.
SECTION_6_7_1 = {  # the seed's simulation
    "max_abs_euler_error_deg_after_transient": (1.0, "<="),
    "max_abs_rate_error_deg_s_after_transient": (0.5, "<="),
}
SECTION_6_7_2 = {  # the seed's experiment
    "max_abs_yaw_error_deg_after_transient": (2.0, "<="),
    "max_abs_pitch_error_deg_after_transient": (2.0, "<="),
    "max_abs_roll_error_deg_after_transient": (2.0, "<="),
    "max_abs_rate_error_deg_s_after_transient": (1.0, "<="),
}
TARGETS = {
    "platform_3dof_vscmg_imu_attitude_tracking": SECTION_6_7_1,
    "platform_3dof_vscmg_camera_attitude_regulation": SECTION_6_7_2,
    "platform_3dof_vscmg_imu_attitude_tracking_deadzone_compensated": SECTION_6_7_1,
    "platform_3dof_vscmg_camera_attitude_regulation_deadzone_compensated": SECTION_6_7_2,
    "platform_3dof_thrusters_attitude_tracking": {
        "rms_attitude_estimation_error_deg": (0.35, "rms"),
        "rms_angular_velocity_estimation_error_deg_s": (0.27, "rms"),
        "max_abs_yaw_error_deg_after_transient": (2.0, "<="),
        "max_abs_pitch_error_deg_after_transient": (1.0, "<="),
        "max_abs_roll_error_deg_after_transient": (1.0, "<="),
        "max_abs_rate_error_deg_s_after_transient": (1.0, "<="),
        "max_lp_thrust_over_T_max": (1.0, "<="),
    },
    "platform_5dof_thrusters_pose_tracking": {
        "rms_attitude_estimation_error_deg": (0.24, "rms"),
        "rms_angular_velocity_estimation_error_deg_s": (0.37, "rms"),
        "rms_position_estimation_error_mm": (2.4, "rms"),
        "rms_linear_velocity_estimation_error_mm_s": (12.5, "rms"),
        "max_abs_yaw_error_deg_after_transient": (2.0, "<="),
        "max_abs_pitch_error_deg_after_transient": (1.0, "<="),
        "max_abs_roll_error_deg_after_transient": (1.0, "<="),
        "max_abs_position_error_cm_after_transient": (4.0, "<="),
        "max_abs_linear_velocity_error_m_s_after_transient": (0.05, "<="),
        "wall_time_s": (60.0, "<="),
    },
}


def verdict(value, target, rule) -> str:
    if value is None:
        return "n/a"
    ok = target / 1.5 <= value <= 1.5 * target if rule == "rms" else value <= target
    return "ok" if ok else "MISSED"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="", help="only scenarios whose name contains this")
    args = parser.parse_args()
    for name, targets in TARGETS.items():
        if args.only not in name:
            continue
        scenario = load_scenario(SCENARIOS / f"{name}.yaml")
        start = time.perf_counter()
        result = simulate(scenario)
        wall = time.perf_counter() - start
        simulated = result.sim_time_s - scenario.start_time
        status = result.status + (f" ({result.reason})" if result.reason else "")
        print(f"\n{name}: {simulated:.1f} s simulated in {wall:.1f} s "
              f"({simulated / wall:.2f}x real time), {status}")  # fmt: skip
        metrics = {**result.metrics, "wall_time_s": wall}
        for key, (target, rule) in targets.items():
            value = metrics.get(key)
            shown = "n/a" if value is None else f"{value:.4g}"
            seed = f"{target:g}" + (" (x1.5)" if rule == "rms" else " max")
            print(f"  {key:<52} {shown:>10}   seed {seed:<12} {verdict(value, target, rule)}")


if __name__ == "__main__":
    main()
