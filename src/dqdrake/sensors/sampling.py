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

import functools
import math

import numpy as np
from numpy.random.bit_generator import ISeedSequence

_EPS = 1e-9  # sample instants k / rate computed in floating point


def sample_count(t: float, rate_hz: float) -> int:
    """k = floor(t * rate) + 1: the samples taken at or before t."""
    return math.floor(t * rate_hz + _EPS) + 1


_WORD = 2**32
_BLOCK = 128  # samples whose generator seeds are hashed together


def noise_generator(seed: int, stream: int, k: int) -> np.random.Generator:
    """The generator of sample k's noise: numpy's ``default_rng((seed, stream, k))``, the same
    draws bit for bit. For entropy words below 2**32 its seed (the SeedSequence hash of the
    three words) comes from :func:`_seed_words`, hashed for a block of samples at a time."""
    if 0 <= seed < _WORD and 0 <= stream < _WORD and 0 <= k < _WORD:
        block, i = divmod(k, _BLOCK)
        return np.random.Generator(np.random.PCG64(_Hashed(_seed_words(seed, stream, block)[i])))
    return np.random.default_rng((seed, stream, k))


def sample_noise(seed: int, stream: int, k: int, scale: np.ndarray) -> np.ndarray:
    """Zero-mean Gaussian noise of standard deviation ``scale`` (per entry) for sample k, from
    :func:`noise_generator` (seed, stream, k): its ``normal(size=len(scale))`` times scale,
    drawn with those of the block's other samples (:func:`_normal_block`)."""
    scale = np.asarray(scale, dtype=float)
    if scale.ndim != 1 or k < 0:
        return noise_generator(seed, stream, k).normal(size=scale.shape) * scale
    block, i = divmod(k, _BLOCK)
    return _normal_block(seed, stream, block, len(scale))[i] * scale


def sample_uniform(seed: int, stream: int, k: int) -> float:
    """The uniform draw on [0, 1) of :func:`noise_generator` (seed, stream, k) (``random()``),
    drawn with those of the block's other samples."""
    if k < 0:
        return float(noise_generator(seed, stream, k).random())
    block, i = divmod(k, _BLOCK)
    return _uniform_block(seed, stream, block)[i]


@functools.lru_cache(maxsize=64)
def _normal_block(seed: int, stream: int, block: int, n: int) -> np.ndarray:
    """Row i: ``normal(size=n)`` of the generator of sample 128 block + i (read-only). A cache
    of this pure function, so each sensor makes its samples' generators 128 at a time."""
    k_0 = block * _BLOCK
    rows = np.array([noise_generator(seed, stream, k_0 + i).normal(size=n) for i in range(_BLOCK)])
    rows.flags.writeable = False
    return rows


@functools.lru_cache(maxsize=64)
def _uniform_block(seed: int, stream: int, block: int) -> tuple[float, ...]:
    """Entry i: ``random()`` of the generator of sample 128 block + i (cached as
    :func:`_normal_block`)."""
    k_0 = block * _BLOCK
    return tuple(float(noise_generator(seed, stream, k_0 + i).random()) for i in range(_BLOCK))


class _Hashed(ISeedSequence):
    """A SeedSequence whose state words are already hashed (a PCG64 takes 4 uint64 words)."""

    __slots__ = ("_words",)

    def __init__(self, words: np.ndarray) -> None:
        self._words = words

    def generate_state(self, n_words: int, dtype=np.uint32) -> np.ndarray:
        if n_words != 4 or np.dtype(dtype) != np.uint64:
            raise ValueError("the hashed words seed a PCG64: 4 words of uint64")
        return self._words


# numpy's SeedSequence (pool of 4 uint32 words, numpy/random/bit_generator.pyx): each hash of a
# word multiplies by the next constant of a fixed sequence, whatever the words are.
_INIT_A, _MULT_A, _INIT_B, _MULT_B = 0x43B0D7E5, 0x931E8875, 0x8B51F9DD, 0x58F38DED
_MIX_L, _MIX_R = np.uint32(0xCA01F9DD), np.uint32(0x4973F715)
_SHIFT = np.uint32(16)


def _constants(first: int, multiplier: int, count: int) -> np.ndarray:
    c = [first]
    for _ in range(count):
        c.append(c[-1] * multiplier % _WORD)
    return np.array(c, dtype=np.uint32)


_HASH_A = _constants(_INIT_A, _MULT_A, 16)  # the mixing of the entropy into the pool
_HASH_B = _constants(_INIT_B, _MULT_B, 8)  # the state words drawn from the pool


def _hash(value, j: int):
    """hashmix: the j-th hash of the pool's mixing."""
    value = (value ^ _HASH_A[j]) * _HASH_A[j + 1]
    return value ^ (value >> _SHIFT)


def _mix(x, y):
    result = _MIX_L * x - _MIX_R * y
    return result ^ (result >> _SHIFT)


@functools.lru_cache(maxsize=64)
def _seed_words(seed: int, stream: int, block: int) -> np.ndarray:
    """The PCG64 seed words (128, 4 uint64) of SeedSequence([seed, stream, k]) for the samples
    k of ``block`` (k = 128 block + i, row i): the pool mixes the entropy words in a fixed order
    (16 hashes, each entry with every other one), then 8 hashes of the pool give the words.
    Computed for the whole block in uint32 arrays (wrapping on overflow, as the C code does);
    a cache of this pure function, so each sensor hashes once per 128 samples."""
    k = np.arange(block * _BLOCK, (block + 1) * _BLOCK, dtype=np.uint64).astype(np.uint32)
    with np.errstate(over="ignore"):
        pool = [_hash(np.full_like(k, w), j) for j, w in ((0, seed), (1, stream))]
        pool += [_hash(k, 2), _hash(np.zeros_like(k), 3)]
        for source in range(4):
            for target in range(4):
                if source != target:
                    j = 4 + 3 * source + target - (target > source)
                    pool[target] = _mix(pool[target], _hash(pool[source], j))
        words = np.empty((_BLOCK, 8), dtype=np.uint32)
        for i in range(8):
            value = (pool[i % 4] ^ _HASH_B[i]) * _HASH_B[i + 1]
            words[:, i] = value ^ (value >> _SHIFT)
    return words.view(np.uint64)


def check_rate(rate_hz: float) -> float:
    if not (math.isfinite(rate_hz) and rate_hz > 0.0):
        raise ValueError(f"rate_hz must be positive, got {rate_hz}")
    return float(rate_hz)
