"""The kernels switch: with them off the numpy path runs, with them on the kernel does (the
comparisons of the two paths rest on it)."""

import numpy as np
import pytest

import dqdrake.estimation.dq_mekf_imu as dq_mekf_imu
from dqdrake.estimation.dq_mekf_imu import DqMekfImuEstimate, ImuModel
from tests.kernel_paths import kernels


@pytest.mark.parametrize("enabled", [False, True])
def test_the_switch_picks_the_path(enabled, monkeypatch):
    calls = []
    kernel = dq_mekf_imu._propagate_kernel
    monkeypatch.setattr(dq_mekf_imu, "_propagate_kernel", lambda *a: calls.append(1) or kernel(*a))
    q_hat = np.array([1.0, 0, 0, 0, 0, 0, 0, 0])
    estimate = DqMekfImuEstimate(q_hat, np.zeros(9), np.eye(15))
    with kernels(enabled):
        dq_mekf_imu.propagate(estimate, np.zeros(3), np.zeros(3), 0.01, np.eye(15), ImuModel())
    assert len(calls) == int(enabled)
