"""Median time of one 100 Hz filter step: propagation (one RK4 sub-step), plus a pose update
when a pose arrives (our target: <= 100 us), for the DQ-MEKF (§4.3-4.4) and the gyro +
accelerometer DQ-MEKF (§4.5), as plain functions and as the Drake systems' discrete update.
(The current code only: the gyro + accelerometer filter's agreement with the implementation it
replaced is a test, tests/estimation/test_dq_mekf_imu.py.)

Run: python benchmarks/speed/dq_mekf_step.py [--repeat N]
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import median_us  # the sibling script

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

    for label, kind in (("DQ-MEKF", "dq"), ("DQ-MEKF gyro+accel", "imu")):
        for with_update in (False, True):
            what = "propagation + pose update" if with_update else "propagation"
            a = median_us(core(kind, with_update), args.repeat)
            b = median_us(system(kind, with_update), args.repeat)
            print(f"{label:>18} {what:>26}: core {a:6.1f} us, system step {b:6.1f} us")


if __name__ == "__main__":
    main()
