"""A pose sensor (VICON-like, or a relative-navigation sensor): attitude and position samples
with additive white Gaussian noise (seed §4.6 Table 3, §4.7)."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, Context, LeafSystem

from dqdrake.algebra import dq_from_pose, dq_translation_in_body, dq_translation_in_parent
from dqdrake.sensors.sampling import check_rate, sample_count, sample_noise

POSITION_FRAMES = ("parent", "body")


class PoseSensor(LeafSystem):
    """Samples the pose q_XY of a frame X relative to Y at ``rate_hz``.

    @system
    name: PoseSensor
    input_ports:
    - pose
    output_ports:
    - pose_measurement
    - attitude_position_measurement
    @endsystem

    ``pose``: q_XY (8). Sample k adds N(0, sigma_q^2) to each quaternion component and
    renormalises (§4.7), and adds N(0, sigma_r^2) to each component of the position, in
    ``position_frame`` coordinates: "parent" (r^Y_X/Y, as VICON gives it) or "body" (r^X_X/Y,
    as §4.7's relative sensor gives r^B_B/D).

    Outputs (see :mod:`dqdrake.sensors.sampling` for k and timing): ``pose_measurement``
    [k, q_m (8)], the pose dual quaternion of the noisy attitude and position (Eq. 130);
    ``attitude_position_measurement`` [k, q_m (4), r^Y_m (3)] (Eq. 137).
    """

    def __init__(
        self,
        rate_hz: float,
        sigma_q: float,
        sigma_r: float,
        seed: int,
        stream: int = 0,
        position_frame: str = "parent",
    ) -> None:
        super().__init__()
        if position_frame not in POSITION_FRAMES:
            raise ValueError(
                f"position_frame must be one of {', '.join(POSITION_FRAMES)}, "
                f"got {position_frame!r}"
            )
        for name, value in (("sigma_q", sigma_q), ("sigma_r", sigma_r)):
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be non-negative, got {value}")
        self._rate = check_rate(rate_hz)
        self._scale = np.array([sigma_q] * 4 + [sigma_r] * 3)
        self._seed, self._stream = int(seed), int(stream)
        self._body = position_frame == "body"
        self._pose = self.DeclareVectorInputPort("pose", 8)
        deps = {self.time_ticket(), self._pose.ticket()}
        self.DeclareVectorOutputPort(
            "pose_measurement", 9, self._calc_pose, prerequisites_of_calc=deps
        )
        self.DeclareVectorOutputPort(
            "attitude_position_measurement",
            8,
            self._calc_attitude_position,
            prerequisites_of_calc=deps,
        )

    def _calc_sample(self, context: Context) -> np.ndarray:
        """[k, q_m (4), r_m (3) in the noise frame]."""
        q = self._pose.Eval(context)
        k = sample_count(context.get_time(), self._rate)
        r = dq_translation_in_body(q) if self._body else dq_translation_in_parent(q)
        noisy = np.concatenate((q[:4], r)) + sample_noise(self._seed, self._stream, k, self._scale)
        noisy[:4] /= np.linalg.norm(noisy[:4])
        return np.concatenate(([float(k)], noisy))

    def _calc_pose(self, context: Context, output: BasicVector) -> None:
        s = self._calc_sample(context)
        frame = {"r_B": s[5:8]} if self._body else {"r_I": s[5:8]}
        output.SetFromVector(np.concatenate((s[:1], dq_from_pose(s[1:5], **frame))))

    def _calc_attitude_position(self, context: Context, output: BasicVector) -> None:
        s = self._calc_sample(context)
        if self._body:
            pose = dq_from_pose(s[1:5], r_B=s[5:8])
            s = np.concatenate((s[:5], dq_translation_in_parent(pose)))
        output.SetFromVector(s)
