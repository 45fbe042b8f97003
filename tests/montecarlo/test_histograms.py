"""Campaign histograms draw whatever spread the runs have: none, a few ulps, or a real one."""

import numpy as np
import pytest

from dqdrake.montecarlo.plots import plot_histograms


@pytest.mark.parametrize("values", [[1.0, 1.0], [1.0, 1.0 + 2.2e-16], [1.0, 2.0, 3.0]])
def test_histogram_of_any_spread(tmp_path, values):
    rows = [{"metrics": {"e_m": v}} for v in values]
    p = np.percentile(values, [5, 50, 95])
    table = {"e_m": {"p5": p[0], "p50": p[1], "p95": p[2], "n": len(values), "n_null": 0}}
    (path,) = plot_histograms(rows, table, tmp_path, "spread")
    assert path == tmp_path / "histograms" / "e_m.png" and path.stat().st_size > 0
