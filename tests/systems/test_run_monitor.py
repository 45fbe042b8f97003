"""The run monitor's finiteness check: numpy's isfinite().all() on both paths."""

import numpy as np
import pytest

import dqdrake.compiled
from dqdrake.systems.run_monitor import all_finite


@pytest.mark.parametrize("enabled", [False, True])
def test_all_finite_is_numpys(enabled, monkeypatch):
    monkeypatch.setattr(dqdrake.compiled, "ENABLED", enabled)
    rng = np.random.default_rng(12)
    for n in (1, 5, 60):
        for bad in (None, np.nan, np.inf, -np.inf):
            x = rng.normal(size=n) * 1e300
            if bad is not None:
                x[rng.integers(n)] = bad
            assert all_finite(x) is bool(np.isfinite(x).all())
    assert all_finite(np.array([np.finfo(float).max, -0.0, 5e-324]))
