"""The §6.7.1 loop (IMU -> inertia-free controller -> VSCMG allocation -> 3-DOF platform) runs
and closes on the Euler-angle sinusoid (a shortened run; the full §6.7.1 scenario and its
metrics are issue 8's)."""

import numpy as np
from pydrake.systems.analysis import Simulator

from dqdrake.algebra import euler321_to_quat, quat_conj, quat_mul
from dqdrake.platform.attitude_loop import AttitudeTrackingLoop


def attitude_error_deg(loop, context):
    q = loop.GetOutputPort("q_SI").Eval(context)
    q_D = loop.GetOutputPort("reference_pose").Eval(context)[:4]
    dq = quat_mul(quat_conj(q_D), q)
    return np.degrees(2 * np.arctan2(np.linalg.norm(dq[1:]), abs(dq[0])))


def test_the_loop_starts_where_the_seed_does_and_reduces_the_tracking_error():
    loop = AttitudeTrackingLoop()
    context = loop.CreateDefaultContext()
    loop.set_initial_state(context)
    q_0 = euler321_to_quat(*np.radians([-6.1477, 0.3568, 1.4642]))
    np.testing.assert_allclose(loop.GetOutputPort("q_SI").Eval(context), q_0, atol=1e-12)
    simulator = Simulator(loop, context)
    simulator.AdvanceTo(5.0)
    early = attitude_error_deg(loop, context)
    simulator.AdvanceTo(20.0)
    late = attitude_error_deg(loop, context)
    # Measured: 8.1 deg at 5 s, 3.1 deg at 20 s (0.9-1.2 deg per axis by 30 s).
    assert late < 0.6 * early, (early, late)
    Omega = loop.GetOutputPort("Omega").Eval(context)
    # Unit 4 is off: its servo holds the wheel at rest (to the loop's stiffness).
    assert np.all(np.abs(Omega) < 3500 * 2 * np.pi / 60) and abs(Omega[3]) < 1e-3
    assert np.all(np.isfinite(loop.GetOutputPort("allocation_diagnostics").Eval(context)))
