"""Median cost of one 100 Hz step of the DQ-MEKF (§4.3-4.4) and of the DQ-UKF on its error
state: propagation alone and propagation + attitude and position update (Eq. 137), as plain
functions and as the Drake systems' discrete update; then the same pair with the IMU (§4.5,
the gyro and accelerometer propagation and the pose update of Eq. 130, plain functions), all
timed call by call in turn in this process (microseconds; the ratio UKF / MEKF is the number to
compare across machines).

Run: python benchmarks/speed/filter_step_cost.py [--repeat N]
"""

from __future__ import annotations

import argparse

import numpy as np
from timing import interleaved_medians_us  # the sibling script

import dqdrake.estimation.dq_mekf as dq_mekf
import dqdrake.estimation.dq_mekf_imu as dq_mekf_imu
import dqdrake.estimation.dq_ukf as dq_ukf
import dqdrake.estimation.dq_ukf_imu as dq_ukf_imu
from dqdrake.algebra import dq_from_pose, dq_translation_in_parent
from dqdrake.estimation import DqMekf, DqMekfEstimate, DqMekfImuEstimate, DqUkf, ImuModel


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3000)
    args = parser.parse_args()
    q = dq_from_pose(np.array([0.7071, 0.0, 0.0, 0.7071]) / np.sqrt(2 * 0.7071**2), [0, 0, -1.4])
    Q = np.diag([0.0] * 6 + [1e-4] * 6)  # Table 5, velocity-free
    R = np.diag([1e-6] * 4 + [2.5e-6] * 3)
    rng = np.random.default_rng(1)
    X = rng.normal(scale=1e-2, size=(12, 12))
    running = DqMekfEstimate(q, np.array([0.01, -0.02, 0.01, 1e-3, 2e-3, -1e-3]), X @ X.T)
    w_m = np.zeros(6)
    q_m, r_m = q[:4] + 1e-4 * rng.normal(size=4), dq_translation_in_parent(q) + 1e-3

    def core(module, with_update: bool):
        def step():
            e = running
            if with_update:
                e, _ = module.update_pose_position(e, q_m, r_m, R)
            module.propagate(e, w_m, 0.01, Q)

        return step

    def system(kind, with_update: bool):
        s = kind(q, running.b_hat, running.P, Q, R, measurement="attitude_position")
        context = s.CreateDefaultContext()
        port = s.GetInputPort("pose_measurement")
        k = [1.0 if with_update else 0.0]  # k = 0: no sample yet
        port.FixValue(context, np.concatenate((k, q_m, r_m)))
        x0 = context.get_discrete_state_vector().CopyToVector()

        def step():
            if with_update:  # a new sample every step
                k[0] += 1.0
                port.FixValue(context, np.concatenate((k, q_m, r_m)))
            context.SetDiscreteState(x0)
            s.EvalUniquePeriodicDiscreteUpdate(context)

        return step

    X15 = rng.normal(scale=1e-2, size=(15, 15))
    imu_estimate = DqMekfImuEstimate(q, np.concatenate((running.b_hat, [1e-3] * 3)), X15 @ X15.T)
    imu = ImuModel(c=9.8, r_AB_B=np.array([0.113, -0.016, -0.089]), g_I=[0.0, 0.0, -9.81])
    Q15, R8 = (
        np.diag([7e-7] * 3 + [0.0] * 3 + [2e-6] * 3 + [2e-7] * 3 + [1.6e-5] * 3),
        1e-6 * np.eye(8),
    )
    omega_m, n_m, pose_m = np.array([0.01, -0.02, 0.05]), np.array([0.0, 0.0, 1.0]), q + 1e-4

    def imu_core(module, with_update: bool):
        def step():
            e = imu_estimate
            if with_update:
                e, _ = module.update_pose(e, pose_m, R8)
            module.propagate(e, omega_m, n_m, 0.01, Q15, imu)

        return step

    steps = {}
    for label, module in (("DQ-MEKF", dq_mekf_imu), ("DQ-UKF", dq_ukf_imu)):
        for with_update in (False, True):
            what = "propagation + update" if with_update else "propagation"
            steps[f"{label} IMU core {what}"] = imu_core(module, with_update)
    for label, module, kind in (("DQ-MEKF", dq_mekf, DqMekf), ("DQ-UKF", dq_ukf, DqUkf)):
        for with_update in (False, True):
            what = "propagation + update" if with_update else "propagation"
            steps[f"{label} core {what}"] = core(module, with_update)
            steps[f"{label} system {what}"] = system(kind, with_update)
    medians = interleaved_medians_us(steps, args.repeat)
    for where in ("core", "system", "IMU core"):
        for what in ("propagation", "propagation + update"):
            a, b = medians[f"DQ-MEKF {where} {what}"], medians[f"DQ-UKF {where} {what}"]
            print(
                f"{where:>8} {what:>21}: DQ-MEKF {a:7.1f} us, DQ-UKF {b:7.1f} us, "
                f"UKF/MEKF {b / a:4.1f}"
            )


if __name__ == "__main__":
    main()
