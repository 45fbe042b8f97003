"""The shared field validators: one quaternion rule, and validating twice keeps the bits."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from dqdrake.config import ConfigError, unit_quaternion

near_unit = (
    st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4)
    .filter(lambda q: np.linalg.norm(q) > 0.5)
    .map(lambda q: np.round(np.asarray(q) / np.linalg.norm(q), 4))
)


@given(near_unit)
def test_unit_quaternion_is_idempotent(q):
    """A quaternion printed to four decimals is normalised once and for all: a scenario
    validated again (a Monte Carlo run, a script) keeps its bits."""
    if abs(np.linalg.norm(q) - 1.0) > 1e-4:
        return
    once = unit_quaternion(q, "q")
    np.testing.assert_array_equal(unit_quaternion(once, "q"), once)
    # q / |q| rounds each component (relative error u = eps / 2), and the norm of the result
    # rounds again in its squares, sum and square root: |(|once| - 1)| <= about 4 u = 2 eps, a
    # bound floating point can meet (one ulp of 1.0 from above is eps itself).
    assert abs(np.linalg.norm(once) - 1.0) <= 2.0 * np.finfo(float).eps


def test_unit_quaternion_refuses_a_norm_off_by_more_than_the_tolerance():
    with pytest.raises(ConfigError, match=r"initial_state.q_BD must be a unit quaternion"):
        unit_quaternion([1.0, 0.0, 0.0, 0.02], "initial_state.q_BD")
    with pytest.raises(ConfigError, match=r"must be a list of 4 numbers"):
        unit_quaternion([1.0, 0.0, 0.0], "q")
