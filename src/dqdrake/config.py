"""The field validators every scenario kind uses: one rule per kind of value, one message
shape ("<field> must be ..., got ...")."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

UNIT_TOLERANCE = 1e-4


class ConfigError(ValueError):
    """A scenario field is missing, malformed or non-physical; the message names the field."""


def vector(value, size: int, field: str) -> np.ndarray:
    """``size`` finite numbers."""
    a = np.asarray(value, dtype=float)
    if a.shape != (size,):
        raise ConfigError(f"{field} must be a list of {size} numbers, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ConfigError(f"{field} must be finite, got {a.tolist()}")
    return a


def unit_quaternion(value, field: str) -> np.ndarray:
    """A quaternion [q0, q1, q2, q3] within ``UNIT_TOLERANCE`` of unit norm (one printed to
    four decimals, as the dissertation prints them), returned normalised."""
    q = vector(value, 4, field)
    n = float(np.linalg.norm(q))
    if abs(n - 1.0) > UNIT_TOLERANCE:
        raise ConfigError(
            f"{field} must be a unit quaternion [q0, q1, q2, q3] (norm within {UNIT_TOLERANCE} "
            f"of 1), got norm {n:.6g}"
        )
    # Repeating q / |q| may move the last bit again, and may cycle between two values: return
    # one fixed representative of the cycle it ends in, so that a scenario validated twice (a
    # Monte Carlo run, a script) keeps its bits.
    seen: list[tuple[float, ...]] = []
    key = tuple(q / n)
    while key not in seen:
        seen.append(key)
        q = np.array(key)
        key = tuple(q / np.linalg.norm(q))
    return np.array(min(seen[seen.index(key) :]))


def positive(value: float, field: str, allow_zero: bool = False) -> float:
    """A finite number > 0 (>= 0 with ``allow_zero``)."""
    v = float(value)
    if not np.isfinite(v) or v < 0.0 or (v == 0.0 and not allow_zero):
        raise ConfigError(
            f"{field} must be {'non-negative' if allow_zero else 'positive'}, got {value}"
        )
    return v


def covariance_diagonal(value, size: int, field: str) -> np.ndarray:
    """``size`` non-negative numbers (the diagonal of a covariance)."""
    d = vector(value, size, field)
    if np.any(d < 0.0):
        raise ConfigError(f"{field} must be non-negative (a covariance diagonal)")
    return d


def one_of(value, choices: Iterable, field: str):
    """``value`` if it is one of ``choices``."""
    choices = tuple(choices)
    if value not in choices:
        raise ConfigError(f"{field} must be one of {', '.join(map(str, choices))}, got {value!r}")
    return value


def identifier(value: str, field: str) -> str:
    """A non-empty Python identifier (used in log and metric names)."""
    if not isinstance(value, str) or not value.isidentifier():
        raise ConfigError(f"{field} must be a non-empty identifier, got {value!r}")
    return value


def windows(value, field: str) -> np.ndarray:
    """A list of [start, end] pairs with end > start, as an (n, 2) array (n may be 0)."""
    a = np.asarray(value, dtype=float)
    if a.size == 0:
        return np.zeros((0, 2))
    a = a.reshape(-1, 2) if a.ndim == 1 and a.size == 2 else a
    if a.ndim != 2 or a.shape[1] != 2 or np.any(a[:, 1] <= a[:, 0]):
        raise ConfigError(f"{field} must be a list of [start, end] pairs with end > start")
    return a
