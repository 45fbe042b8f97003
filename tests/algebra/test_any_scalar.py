"""clip_float is numpy's clip of a float, value and sign, NaN and bounds included."""

import itertools

import numpy as np

from dqdrake.algebra.any_scalar import clip_float


def test_clip_float_is_numpys_clip_of_a_float():
    values = [-2.0, -1.0, -0.5, -0.0, 0.0, 0.5, 1.0, 2.0, np.inf, -np.inf, np.nan]
    bounds = [(-1.0, 1.0), (0.0, 1.0), (-1.0, 0.0), (-0.0, 0.0), (0.5, 0.5)]
    rng = np.random.default_rng(7)
    values += rng.normal(size=200).tolist()
    for v, (low, high) in itertools.product(values, bounds):
        ours, numpys = clip_float(v, low, high), float(np.clip(v, low, high))
        assert np.array_equal(ours, numpys, equal_nan=True), (v, low, high, ours, numpys)
        assert np.signbit(ours) == np.signbit(numpys), (v, low, high, ours, numpys)
