"""§5.3.2: mass and inertia identification in GEO (full runs are ~900 s of simulated time)."""

from pathlib import Path

import numpy as np
import pytest

from dqdrake.orbit.scenario.metrics import INERTIA_NAMES
from dqdrake.scenario import load_scenario, simulate

SCENARIOS = Path(__file__).parents[2] / "scenarios"
NAME = "orbit_geo_mass_inertia_identification"
TRUTH = {"mass": 100.0, "I11": 22.0, "I12": 0.2, "I13": 0.5, "I22": 20.0, "I23": 0.4, "I33": 23.0}
SEED_DELTA_V_NONADAPTIVE = 16.0103  # m/s, §5.3.2
SEED_DELTA_V_ADAPTIVE_EXTRA = 0.1143


@pytest.mark.long
def test_adaptive_law_identifies_mass_and_inertia_from_zero():
    result = simulate(load_scenario(SCENARIOS / f"{NAME}.yaml"))
    assert result.status == "completed"
    m = result.metrics
    # Bar: every entry within 1% of the truth. Measured: m 0.48% low (the one v_y wave
    # leaves it still converging), every I_ij within 0.01%.
    assert m["identified_mass_kg"] == pytest.approx(TRUTH["mass"], rel=0.01)
    for name in INERTIA_NAMES:
        assert m[f"identified_{name}_kg_m2"] == pytest.approx(TRUTH[name], rel=0.01), name
    # Seed: 1.15 over its 14,030 integrator samples; measured 1.51 over the 0.5 s log.
    assert 0.5 < m["identification_min_singular_value"] < 5.0
    # Seed: 16.0103 + 0.1143 m/s; measured 16.094.
    expected = SEED_DELTA_V_NONADAPTIVE + SEED_DELTA_V_ADAPTIVE_EXTRA
    assert m["delta_v_m_s"] == pytest.approx(expected, rel=0.05)
    assert m["final_position_error_m"] < 0.01 and m["final_attitude_error_deg"] < 0.1


@pytest.mark.long
def test_nonadaptive_delta_v_matches_the_seed():
    result = simulate(load_scenario(SCENARIOS / f"{NAME}_nonadaptive.yaml"))
    assert result.status == "completed"
    # Measured 16.0058 m/s against the seed's 16.0103 (0.03%).
    assert result.metrics["delta_v_m_s"] == pytest.approx(SEED_DELTA_V_NONADAPTIVE, rel=0.01)
    # Eq. (166) is handed the truth: nothing is identified, so nothing is reported as such.
    assert result.metrics["identified_mass_kg"] is None


def test_translation_wave_identifies_the_mass_first():
    # Shortened form: the first 100 s (the v_y wave). Measured m_hat(100 s) = 93.3 kg; the
    # inertia is not excited yet and stays at its zero initial estimate.
    result = simulate(load_scenario(SCENARIOS / f"{NAME}.yaml"), duration=100.0)
    assert result.status == "completed"
    v_M = result.logs["mass_inertia_estimate"]
    assert v_M[0, 6] == 0.0 and 80.0 < v_M[-1, 6] < 100.5
    np.testing.assert_allclose(v_M[-1, :6], 0.0, atol=1e-3)
    # The reference alone (W(t) of Eq. 167) cannot see the inertia yet: rank-deficient.
    assert result.metrics["identification_min_singular_value"] < 1e-3
    assert result.metrics["identified_mass_kg"] is None
