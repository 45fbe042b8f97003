"""Sampled measurements as ``[k, z]`` (the guide's measurement ports).

A sampled sensor's output at time t is the k-th sample, k = floor(t * rate) + 1 (the first is
taken at t = 0), formed from its input at t with the noise of sample k. The noise of sample k is
drawn from a generator seeded by (seed, stream, k), so a measurement is a pure function of the
input, time and seed: re-evaluating it gives the same value, and runs with the same seed are
bit-identical. A consumer samples the port at its own events (a filter step, a ZeroOrderHold)
and takes each new k once; when the consumer's steps fall on the sample instants (a 10 Hz
sensor read by a 100 Hz filter) it reads every sample at the instant it is taken.
"""

from __future__ import annotations

import math

import numpy as np

_EPS = 1e-9  # sample instants k / rate computed in floating point


def sample_count(t: float, rate_hz: float) -> int:
    """k = floor(t * rate) + 1: the samples taken at or before t."""
    return math.floor(t * rate_hz + _EPS) + 1


_WORD = 2**32


def sample_noise(seed: int, stream: int, k: int, scale: np.ndarray) -> np.ndarray:
    """Zero-mean Gaussian noise of standard deviation ``scale`` (per entry) for sample k, from
    the generator seeded by the entropy (seed, stream, k)."""
    scale = np.asarray(scale, dtype=float)
    if 0 <= seed < _WORD and 0 <= stream < _WORD and 0 <= k < _WORD:
        # The same entropy as the tuple's, one 32-bit word per number, without the tuple's
        # conversion (which enters np.errstate on every draw).
        entropy = np.array((seed, stream, k), dtype=np.uint32)
    else:
        entropy = (seed, stream, k)
    return np.random.default_rng(entropy).normal(size=scale.shape) * scale


def check_rate(rate_hz: float) -> float:
    if not (math.isfinite(rate_hz) and rate_hz > 0.0):
        raise ValueError(f"rate_hz must be positive, got {rate_hz}")
    return float(rate_hz)
