"""A rate gyro and accelerometer on a rigid body whose motion is given as pose, dual velocity
and dual acceleration (a reference or a truth trajectory), for the filter test bench (§4.6.2).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import Context, ValueProducer

from dqdrake.algebra import cross3, quat_to_rotation
from dqdrake.sensors.imu_model import ImuModel
from dqdrake.sensors.sampling import check_rate, sample_count, sample_noise
from dqdrake.systems.lean_leaf_system import LeanLeafSystem


class RigidBodyImu(LeanLeafSystem):
    """Gyro omega_m = omega + b_omega + eta_omega and accelerometer n_m = n + b_n + eta_n
    (Eq. 140) at ``rate_hz``, with constant biases and white noise of the given standard
    deviations per sample.

    .. pydrake_system::

        name: RigidBodyImu
        input_ports:
        - pose
        - dual_velocity
        - dual_acceleration
        output_ports:
        - gyro_measurement
        - specific_force_measurement

    Inputs: q_BI (8), w^B_B/I = [omega, v] (6, body axes) and its derivative d/dt w^B (6, of the
    body-axis components). The specific force at the accelerometer A is
    n = (d/dt v^B + omega x v^B - R^T g_I + alpha x r_A + omega x (omega x r_A)) / c.
    Outputs hold the sample of the current instant (see :mod:`dqdrake.sensors.sampling`), both
    from one evaluation (and one draw) per time and input.
    """

    def __init__(
        self,
        imu: ImuModel,
        rate_hz: float,
        gyro_sigma: float,
        gyro_bias: np.ndarray,
        accel_sigma: float,
        accel_bias: np.ndarray,
        seed: int,
        stream: int = 1,
    ) -> None:
        super().__init__()
        self._imu, self._rate = imu, check_rate(rate_hz)
        self._gyro_bias = np.asarray(gyro_bias, float)
        self._accel_bias = np.asarray(accel_bias, float)
        self._scale = np.array([gyro_sigma] * 3 + [accel_sigma] * 3)
        self._seed, self._stream = int(seed), int(stream)
        self._pose = self.DeclareVectorInputPort("pose", 8)
        self._w = self.DeclareVectorInputPort("dual_velocity", 6)
        self._w_dot = self.DeclareVectorInputPort("dual_acceleration", 6)
        sample = self.DeclareCacheEntry(
            "[omega_m, n_m]",
            ValueProducer(
                allocate=lambda: Value[object](np.zeros(6)),
                calc=lambda context, value: value.set_value(self._sample(context)),
            ),
            {self.time_ticket(), self.all_input_ports_ticket()},
        )
        parts = {"gyro_measurement": slice(0, 3), "specific_force_measurement": slice(3, 6)}
        for name, part in parts.items():
            self.DeclareVectorOutputPort(
                name,
                3,
                lambda context, out, part=part: out.SetFromVector(sample.Eval(context)[part]),
                prerequisites_of_calc={sample.ticket()},
            )

    def specific_force(self, q: np.ndarray, w: np.ndarray, w_dot: np.ndarray) -> np.ndarray:
        """The true n^B_A/I (Eq. 148 solved for n, with the angular acceleration kept)."""
        omega, v, alpha, v_dot = w[:3], w[3:], w_dot[:3], w_dot[3:]
        r = self._imu.r_AB_B
        g_B = quat_to_rotation(q[:4]).T @ self._imu.g_I
        a_A = v_dot + cross3(omega, v) + cross3(alpha, r) + cross3(omega, cross3(omega, r))
        return (a_A - g_B) / self._imu.c

    def _sample(self, context: Context) -> np.ndarray:
        k = sample_count(context.get_time(), self._rate)
        noise = sample_noise(self._seed, self._stream, k, self._scale)
        w = self._w.Eval(context)
        n = self.specific_force(self._pose.Eval(context), w, self._w_dot.Eval(context))
        return np.concatenate(
            (w[:3] + self._gyro_bias + noise[:3], n + self._accel_bias + noise[3:])
        )
