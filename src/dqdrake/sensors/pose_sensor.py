"""Pose sensors: VICON (attitude and position in I), the vision system (pose relative to a
target frame T fixed in I), or a relative-navigation sensor (§4.6 Table 3, §4.7, §6.2 items
5-6): samples with additive white Gaussian noise, the quaternion renormalised.

:class:`PoseSensorConfig` is the sensor's configuration (a scenario's ``pose_sensor:``
section); this module is loaded by ``yaml_load_typed``, so its annotations are real types.
"""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import Context

from dqdrake.algebra import (
    dq_conj,
    dq_from_pose,
    dq_mul,
    dq_translation_in_body,
    dq_translation_in_parent,
)
from dqdrake.config import one_of, positive
from dqdrake.sensors.sampled_sensor import SampledSensor

POSITION_FRAMES = ("parent", "body")


@dc.dataclass
class PoseSensorConfig:
    """Attitude and position samples at ``rate_hz`` with AWGN: ``sigma_q`` per quaternion
    component (renormalised), ``sigma_r`` [m] per position component, in ``position_frame``
    coordinates: "parent" (r^I_B/I; the bench, VICON) or "body" (r^B_B/D; §4.7). In a closed
    loop the sensor measures q_BD."""

    rate_hz: float = 10.0
    sigma_q: float = 1e-3
    sigma_r: float = 1.58e-3
    position_frame: str = "parent"

    def check(self, path: str = "pose_sensor") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid."""
        positive(self.rate_hz, f"{path}.rate_hz")
        positive(self.sigma_q, f"{path}.sigma_q", allow_zero=True)
        positive(self.sigma_r, f"{path}.sigma_r", allow_zero=True)
        one_of(self.position_frame, POSITION_FRAMES, f"{path}.position_frame")


class PoseSensor(SampledSensor):
    """Samples the pose q_XY of a frame X relative to Y at ``rate_hz``.

    .. pydrake_system::

        name: PoseSensor
        input_ports:
        - pose
        output_ports:
        - pose_measurement
        - attitude_position_measurement

    ``pose``: q_XY (8). With ``target`` = q_TY (a frame T fixed in Y, e.g. the vision target),
    the sensor measures q_XT = q_TY* q_XY instead. Sample k adds N(0, sigma_q^2) to each
    quaternion component and renormalises, and N(0, sigma_r^2) to each position component, in
    ``position_frame`` coordinates: "parent" (r^Y_X/Y, as VICON gives it) or "body" (r^X_X/Y,
    as §4.7's relative sensor gives r^B_B/D). sigma_q, sigma_r: a number or one per component.

    Outputs ([k, z], :mod:`dqdrake.sensors.sampled_sensor` for timing, dropouts, latency):
    ``pose_measurement`` [k, q_m (8)], the pose dual quaternion of the noisy attitude and
    position (Eq. 130); ``attitude_position_measurement`` [k, q_m (4), r_m (3) in the parent
    frame] (Eq. 137).
    """

    def __init__(
        self,
        rate_hz: float,
        sigma_q,
        sigma_r,
        seed: int,
        stream: int = 0,
        position_frame: str = "parent",
        target: np.ndarray | None = None,
        **sampling,
    ) -> None:
        super().__init__(rate_hz, seed, stream, **sampling)
        if position_frame not in POSITION_FRAMES:
            raise ValueError(
                f"position_frame must be one of {', '.join(POSITION_FRAMES)}, "
                f"got {position_frame!r}"
            )
        sigma = np.concatenate(
            (
                np.broadcast_to(np.asarray(sigma_q, float), 4),
                np.broadcast_to(np.asarray(sigma_r, float), 3),
            )
        )
        for name, value in (("sigma_q", sigma[:4]), ("sigma_r", sigma[4:])):
            if not (np.all(np.isfinite(value)) and np.all(value >= 0.0)):
                raise ValueError(f"{name} must be non-negative, got {value}")
        self._body = position_frame == "body"
        self._target_conj = None if target is None else dq_conj(np.asarray(target, float))
        self._pose = self.DeclareVectorInputPort("pose", 8)
        self.declare_measurement(sigma, z_0=np.array([1.0, 0, 0, 0, 0, 0, 0]))
        self.declare_output("pose_measurement", 8, self._to_dual_quaternion)
        self.declare_output("attitude_position_measurement", 7, self._to_parent_position)

    @classmethod
    def from_config(cls, config: PoseSensorConfig, seed: int, stream: int = 0) -> "PoseSensor":
        """The sensor of a checked :class:`PoseSensorConfig`, its noise seeded by (seed,
        stream)."""
        return cls(
            config.rate_hz,
            config.sigma_q,
            config.sigma_r,
            seed,
            stream,
            config.position_frame,
        )

    def measure_with(self, context: Context, k: int, eta: np.ndarray) -> np.ndarray:
        """[q_m (4), r_m (3) in the noise frame]."""
        q = self._pose.Eval(context)
        if self._target_conj is not None:
            q = dq_mul(self._target_conj, q)
        r = dq_translation_in_body(q) if self._body else dq_translation_in_parent(q)
        noisy = np.concatenate((q[:4], r)) + eta
        noisy[:4] /= np.linalg.norm(noisy[:4])
        return noisy

    def _to_dual_quaternion(self, z: np.ndarray) -> np.ndarray:
        return dq_from_pose(z[:4], **({"r_B": z[4:]} if self._body else {"r_I": z[4:]}))

    def _to_parent_position(self, z: np.ndarray) -> np.ndarray:
        if not self._body:
            return z
        return np.concatenate((z[:4], dq_translation_in_parent(dq_from_pose(z[:4], r_B=z[4:]))))
