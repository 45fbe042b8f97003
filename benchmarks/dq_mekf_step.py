"""Median time of one 100 Hz filter step: propagation (one RK4 sub-step), plus a pose update
when a pose arrives (our target: <= 100 us), for the DQ-MEKF (§4.3-4.4) and the gyro +
accelerometer DQ-MEKF (§4.5), as plain functions and as the Drake systems' discrete update.

First, the gyro + accelerometer filter's propagation and pose update against the
implementation they replaced (tests/estimation/dq_mekf_imu_reference.py), timed call by call
in turn in this process: the old and new medians and their ratio.

Run: python benchmarks/dq_mekf_step.py [--repeat N]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from dqdrake.algebra import dq_from_pose
from dqdrake.estimation import (
    DqMekf,
    DqMekfEstimate,
    DqMekfImu,
    DqMekfImuEstimate,
    ImuModel,
    dq_mekf_imu,
    propagate,
    update_pose,
)

sys.path.insert(0, str(Path(__file__).parents[1] / "tests" / "estimation"))
import dq_mekf_imu_reference as reference


def interleaved_medians_us(steps: dict, repeat: int) -> dict[str, float]:
    """The median time of each step, the steps timed one call each in turn."""
    times = {name: [] for name in steps}
    for _ in range(repeat):
        for name, step in steps.items():
            start = time.perf_counter()
            step()
            times[name].append(time.perf_counter() - start)
    return {name: 1e6 * statistics.median(t) for name, t in times.items()}


def median_us(step, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        step()
        times.append(time.perf_counter() - start)
    return 1e6 * statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5000)
    args = parser.parse_args()
    q = dq_from_pose(
        np.array([0.7071, 0.0, 0.0, 0.7071]) / np.sqrt(2 * 0.7071**2), r_I=[0, 0, -1.4]
    )
    Q, R = np.diag([1e-6] * 6 + [1e-4] * 6), 1e-6 * np.eye(8)
    w_m = np.array([0.01, 0.02, -0.01, 0.1, 0.0, 0.05])
    Q15 = np.diag([7e-7] * 3 + [0.0] * 3 + [2e-6] * 3 + [1.9e-5] * 3 + [1.6e-5] * 3)
    imu = ImuModel(c=9.8, r_AB_B=np.array([0.113, -0.016, -0.089]))
    omega_m, n_m = w_m[:3], np.array([0.0, 0.0, -1.0])
    state = {
        "dq": DqMekfEstimate(q, np.zeros(6), 1e-3 * np.eye(12)),
        "imu": DqMekfImuEstimate(q, np.zeros(9), 1e-3 * np.eye(15)),
    }

    def core(kind: str, with_update: bool):
        def step():
            e = state[kind]
            if kind == "dq":
                if with_update:
                    e, _ = update_pose(e, e.q_hat, R)
                e = propagate(e, w_m, 0.01, Q)
            else:
                if with_update:
                    e, _ = dq_mekf_imu.update_pose(e, e.q_hat, R)
                e = dq_mekf_imu.propagate(e, omega_m, n_m, 0.01, Q15, imu)
            state[kind] = e

        return step

    def system(kind: str, with_update: bool):
        if kind == "dq":
            s = DqMekf(q, np.zeros(6), 1e-3 * np.eye(12), Q, R)
            inputs = {"dual_velocity_measurement": w_m}
        else:
            s = DqMekfImu(q, np.zeros(9), 1e-3 * np.eye(15), Q15, R, imu)
            inputs = {"gyro_measurement": omega_m, "specific_force_measurement": n_m}
        context = s.CreateDefaultContext()
        for name, value in inputs.items():
            s.GetInputPort(name).FixValue(context, value)
        port = s.GetInputPort("pose_measurement")
        port.FixValue(context, np.concatenate(([1.0], q)))
        k = [1.0]

        def step():
            if with_update:  # a new sample every step
                k[0] += 1.0
                port.FixValue(context, np.concatenate((k, q)))
            update = s.EvalUniquePeriodicDiscreteUpdate(context)
            context.SetDiscreteState(update.get_vector(0).CopyToVector())

        return step

    # A running state: biases and a full covariance (the values do not change the cost).
    rng = np.random.default_rng(1)
    X = rng.normal(scale=1e-2, size=(15, 15))
    running = DqMekfImuEstimate(
        q, np.array([0.01, -0.02, 0.01, 1e-3, 2e-3, -1e-3, 0.02, 0.01, 1e-3]), X @ X.T
    )
    q_m = q + 1e-4 * rng.normal(size=8)
    medians = interleaved_medians_us(
        {
            "old propagation": lambda: reference.propagate(running, omega_m, n_m, 0.01, Q15, imu),
            "new propagation": lambda: dq_mekf_imu.propagate(running, omega_m, n_m, 0.01, Q15, imu),
            "old pose update": lambda: reference.update_pose(running, q_m, R),
            "new pose update": lambda: dq_mekf_imu.update_pose(running, q_m, R),
        },
        args.repeat,
    )
    for what in ("propagation", "pose update"):
        old, new = medians[f"old {what}"], medians[f"new {what}"]
        print(
            f"DQ-MEKF gyro+accel {what:>11}: old {old:6.1f} us, new {new:6.1f} us, "
            f"old/new {old / new:4.2f}"
        )
    for label, kind in (("DQ-MEKF", "dq"), ("DQ-MEKF gyro+accel", "imu")):
        for with_update in (False, True):
            what = "propagation + pose update" if with_update else "propagation"
            a = median_us(core(kind, with_update), args.repeat)
            b = median_us(system(kind, with_update), args.repeat)
            print(f"{label:>18} {what:>26}: core {a:6.1f} us, system step {b:6.1f} us")


if __name__ == "__main__":
    main()
