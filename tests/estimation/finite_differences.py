"""Central-difference Jacobians shared by the filter tests."""

import numpy as np


def jacobian(f, x, h=1e-6):
    """d f / d x at x, column by column (truncation ~h^2, round-off ~eps/h ~ 1e-10)."""
    return np.column_stack([(f(x + h * e) - f(x - h * e)) / (2 * h) for e in np.eye(len(x))])
