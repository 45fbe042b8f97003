"""§4.6: DQ-MEKF, QV-AEKF and SQV-AEKF on identical simulated inputs (no velocity
measurements; attitude + position at 10 Hz and at 0.5 Hz)."""

import pytest

from dqdrake.estimation.comparison import ComparisonCase, run


@pytest.mark.parametrize("rate_hz", [10.0, 0.5])
def test_three_filters_on_identical_inputs(rate_hz):
    rms = run(ComparisonCase(pose_rate_hz=rate_hz))
    dq, qv, sqv = rms["dq_mekf"], rms["qv_aekf"], rms["sqv_aekf"]
    # The three represent and update the attitude the same way (§4.6): equal attitude errors.
    for other in (qv, sqv):
        assert other["rms_attitude_error_deg"] == pytest.approx(
            dq["rms_attitude_error_deg"], rel=0.01
        )
    # The split filter ignores that the position measurement depends on the attitude: worse
    # position and linear velocity (measured 2.7-4x at 10 Hz, 2.5-2.9x at 0.5 Hz).
    for key in ("rms_position_error_m", "rms_linear_velocity_error_m_s"):
        assert sqv[key] > 1.5 * max(dq[key], qv[key]), key
        # Measured: the DQ-MEKF and the QV-AEKF agree to 0.2% on this gentle trajectory.
        assert dq[key] == pytest.approx(qv[key], rel=0.05), key
