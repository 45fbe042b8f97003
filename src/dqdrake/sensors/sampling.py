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


def sample_noise(seed: int, stream: int, k: int, scale: np.ndarray) -> np.ndarray:
    """Zero-mean Gaussian noise of standard deviation ``scale`` (per entry) for sample k."""
    scale = np.asarray(scale, dtype=float)
    return np.random.default_rng((seed, stream, k)).normal(size=scale.shape) * scale


def check_rate(rate_hz: float) -> float:
    if not (math.isfinite(rate_hz) and rate_hz > 0.0):
        raise ValueError(f"rate_hz must be positive, got {rate_hz}")
    return float(rate_hz)
