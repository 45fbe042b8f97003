"""A platform run with the DQ-MEKF's full pose covariance (for the NEES study).

Input: a scenario whose estimator is the DQ-MEKF of §4.5 (it logs ``pose_covariance``), and
an optional duration.
Output: ``(result, P)``: :func:`dqdrake.scenario.simulate`'s result and the 6x6 covariance of
the pose error vec(q_hat* q) (Eq. 151) at each logged sample, (N, 6, 6). NEES needs the
off-diagonal terms: the dual part of the error, 1/2 (delta r + delta theta x r), couples the
attitude error to a position of metres.
"""

from __future__ import annotations

from dqdrake.scenario import simulate

POSE_DOF = 6


def simulate_with_pose_covariance(scenario, duration: float | None = None):
    """:func:`dqdrake.scenario.simulate` plus the estimator's pose covariance at the log
    samples."""
    result = simulate(scenario, duration=duration)
    if "pose_covariance" not in result.logs:
        raise ValueError(f"{scenario.name}: the NEES study needs a DQ-MEKF estimator")
    P = result.logs["pose_covariance"].reshape(-1, POSE_DOF, POSE_DOF)
    return result, P
