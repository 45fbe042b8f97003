"""The closed-loop metrics (kinds.closed_loop.metrics) on synthetic logs with closed-form
answers: per-branch tracking, delta-v and steady-state metrics, and when the mass and inertia
estimates are reported (Proposition 4)."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from dqdrake.algebra import dq_from_pose, euler321_to_quat
from dqdrake.analysis.identification import min_singular_value
from dqdrake.control.inertia_free_tracker import InertiaFree
from dqdrake.control.velocity_feedback import VelocityFeedback
from dqdrake.orbit.scenario.metrics import (
    IDENTIFIED_THRESHOLD,
    closed_loop_metrics,
    identification_metrics,
    loop_metrics,
)

TIMES = np.arange(100.0)  # 1 s log period: a 10-sample noise window
N = len(TIMES)
V_M = np.array([22.0, 0.2, 0.5, 20.0, 0.4, 23.0, 100.0])


def branch_logs(prefix, offset_m):
    """A branch 2 deg (yaw) and |r| = 13 offset_m off a resting D at the origin, moving at a
    constant dual velocity; its control is 1 N along x and 0.5 N m about z, with a peak of
    [3, 4, 0 | 0, 0, 12] at t = 0; its delta-v ends at 4.5 m/s."""
    q_BI = dq_from_pose(
        euler321_to_quat(math.radians(2.0), 0.0, 0.0), r_B=offset_m * np.array([3.0, 4.0, 12.0])
    )
    f = np.tile([1.0, 0.0, 0.0, 0.0, 0.0, 0.5], (N, 1))
    f[0] = [3.0, 4.0, 0.0, 0.0, 0.0, 12.0]
    return {
        f"{prefix}pose": np.tile(q_BI, (N, 1)),
        f"{prefix}dual_velocity": np.tile([0.01, 0.02, 0.02, 0.1, 0.2, 0.2], (N, 1)),
        f"{prefix}dual_force": f,
        f"{prefix}delta_v": np.linspace(0.0, 4.5, N)[:, None],
    }


def reference_logs():
    return {
        "reference_pose": np.tile(dq_from_pose([1.0, 0, 0, 0], r_I=np.zeros(3)), (N, 1)),
        "reference_dual_velocity": np.zeros((N, 6)),
        "reference_dual_acceleration": np.zeros((N, 6)),
    }


def scenario(loops, steady_state_after=50.0, environment=None):
    return SimpleNamespace(
        loops=lambda: loops, steady_state_after=steady_state_after, environment=environment
    )


def test_every_branch_gets_its_prefixed_metrics():
    loops = [
        SimpleNamespace(name="velocity_free", controller=VelocityFeedback()),
        SimpleNamespace(name="dq_mekf", controller=VelocityFeedback()),
    ]
    logs = reference_logs() | branch_logs("velocity_free_", 1.0) | branch_logs("dq_mekf_", 2.0)
    m = closed_loop_metrics(scenario(loops), logs, TIMES)
    for branch, offset in (("velocity_free", 1.0), ("dq_mekf", 2.0)):
        expected = {
            "final_position_error_m": 13.0 * offset,
            "final_attitude_error_deg": 2.0,
            "final_linear_velocity_error_m_s": 0.3,
            "final_angular_velocity_error_deg_s": math.degrees(0.03),
            "max_control_force_n": 5.0,
            "max_control_torque_n_m": 12.0,
            "delta_v_m_s": 4.5,
            # After 50 s: constant errors and a constant control (the peak is 50 samples back).
            "steady_state_rms_position_error_m": 13.0 * offset,
            "steady_state_rms_attitude_error_deg": 2.0,
            "steady_state_control_force_std_n": 0.0,
            "steady_state_control_torque_std_n_m": 0.0,
            "steady_state_control_force_noise_n": 0.0,
            "steady_state_control_torque_noise_n_m": 0.0,
        }
        got = {k.removeprefix(f"{branch}_"): v for k, v in m.items() if k.startswith(branch)}
        assert got == pytest.approx(expected, rel=1e-12, abs=1e-12), branch
        np.testing.assert_allclose(
            logs[f"{branch}_error_r_BD_B"][-1], offset * np.array([3, 4, 12])
        )
    assert len(m) == 2 * 13


def test_steady_state_metrics_need_the_run_to_reach_the_steady_state():
    loop = SimpleNamespace(name="", controller=VelocityFeedback())
    logs = reference_logs() | branch_logs("", 1.0)
    for after in (0.0, 120.0):  # none asked for, or after the end of the run
        m = loop_metrics(scenario([loop], after), loop, dict(logs), TIMES)
        assert len(m) == 7 and not any(k.startswith("steady_state") for k in m)
        assert m["final_position_error_m"] == pytest.approx(13.0)


def orbit_reference(rng=None):
    """A reference at a 7000 km orbit-like position, at rest or, given rng, with rich dual
    velocities and accelerations of about 0.01 (Proposition 4: they excite all seven entries
    of v(M), sigma = 0.093)."""
    logs = reference_logs()
    logs["reference_pose"] = np.tile(dq_from_pose([1.0, 0, 0, 0], r_I=[7e6, 1e5, 2e5]), (N, 1))
    if rng is None:
        return logs
    logs["reference_dual_velocity"] = 0.01 * rng.normal(size=(N, 6))
    logs["reference_dual_acceleration"] = 0.01 * rng.normal(size=(N, 6))
    return logs


def test_mass_and_inertia_are_reported_only_when_identified():
    names = ["I11", "I12", "I13", "I22", "I23", "I33"]
    keys = {"identification_min_singular_value", "identified_mass_kg"}
    keys |= {f"identified_{n}_kg_m2" for n in names}
    adaptive = SimpleNamespace(name="b", controller=InertiaFree(adaptive=True))
    fixed = SimpleNamespace(name="b", controller=InertiaFree(adaptive=False))
    v_M = np.tile(np.arange(1.0, 8.0), (N, 1))
    v_M[-1] = V_M
    rich = orbit_reference(np.random.default_rng(2))
    free = {"gravity": False, "j2": False, "gravity_gradient": False}
    sigma = min_singular_value(
        rich["reference_pose"],
        rich["reference_dual_velocity"],
        rich["reference_dual_acceleration"],
        **free,
    )
    assert sigma > 10 * IDENTIFIED_THRESHOLD
    logs = rich | {"b_mass_inertia_estimate": v_M}
    m = identification_metrics(scenario([adaptive]), adaptive, logs, "b_")
    assert set(m) == keys
    assert m["identification_min_singular_value"] == pytest.approx(sigma, rel=1e-12)
    assert m["identified_mass_kg"] == 100.0
    assert [m[f"identified_{n}_kg_m2"] for n in names] == list(V_M[:6])
    # Nonadaptive (Eq. 166: given the truth), or a reference at rest (sigma = 0): null values.
    m = identification_metrics(scenario([fixed]), fixed, logs, "b_")
    assert m["identification_min_singular_value"] == pytest.approx(sigma, rel=1e-12)
    assert all(m[k] is None for k in keys - {"identification_min_singular_value"})
    resting = orbit_reference() | {"b_mass_inertia_estimate": v_M}
    m = identification_metrics(scenario([adaptive]), adaptive, resting, "b_")
    assert m["identification_min_singular_value"] < 1e-12 and m["identified_mass_kg"] is None


def test_identification_uses_the_modelled_environment():
    # A reference that only rotates: the mass enters W (Eq. 167) only through the modelled
    # gravity (or J2) acceleration -m a_g, so without it sigma = 0 and nothing is identified;
    # with it sigma = 0.093 (the gravity gradient alone adds nothing to the mass column).
    loop = SimpleNamespace(name="b", controller=InertiaFree(adaptive=True))
    logs = orbit_reference(np.random.default_rng(2)) | {
        "b_mass_inertia_estimate": np.tile(V_M, (N, 1))
    }
    logs["reference_dual_velocity"][:, 3:] = 0.0
    logs["reference_dual_acceleration"][:, 3:] = 0.0
    for flags, identified in (
        ((False, False, False), False),
        ((True, False, False), True),
        ((False, True, False), True),
        ((False, False, True), False),
    ):
        model = dict(zip(("gravity", "j2", "gravity_gradient"), flags, strict=True))
        environment = SimpleNamespace(**model)
        m = identification_metrics(scenario([loop], environment=environment), loop, logs, "b_")
        sigma = min_singular_value(
            logs["reference_pose"],
            logs["reference_dual_velocity"],
            logs["reference_dual_acceleration"],
            **model,
        )
        assert m["identification_min_singular_value"] == pytest.approx(sigma, rel=1e-12)
        assert (sigma > 0.05) == identified and (sigma < 1e-12) == (not identified), (flags, sigma)
        assert (m["identified_mass_kg"] == 100.0) == identified, flags


def test_loop_metrics_include_the_identification_of_the_inertia_free_law():
    loop = SimpleNamespace(name="b", controller=InertiaFree(adaptive=True))
    logs = orbit_reference(np.random.default_rng(2)) | branch_logs("b_", 1.0)
    logs["b_mass_inertia_estimate"] = np.tile(V_M, (N, 1))
    m = loop_metrics(scenario([loop], 0.0), loop, logs, TIMES)
    assert m["b_identified_mass_kg"] == 100.0
    assert len(m) == 7 + 8
