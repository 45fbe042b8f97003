"""The field validators every scenario kind uses: one rule per kind of value, one message
shape ("<field> must be ..., got ...")."""

from __future__ import annotations

import re
from collections.abc import Iterable

import numpy as np

UNIT_TOLERANCE = 1e-4


class ScenarioError(ValueError):
    """A scenario field is missing, malformed or non-physical; the message names the field."""


def vector(value, size: int, field: str) -> np.ndarray:
    """``size`` finite numbers."""
    a = np.asarray(value, dtype=float)
    if a.shape != (size,):
        raise ScenarioError(f"{field} must be a list of {size} numbers, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ScenarioError(f"{field} must be finite, got {a.tolist()}")
    return a


def unit_quaternion(value, field: str) -> np.ndarray:
    """A quaternion [q0, q1, q2, q3] within ``UNIT_TOLERANCE`` of unit norm (one printed to
    four decimals, as the dissertation prints them), returned normalised."""
    q = vector(value, 4, field)
    n = float(np.linalg.norm(q))
    if abs(n - 1.0) > UNIT_TOLERANCE:
        raise ScenarioError(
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
        raise ScenarioError(
            f"{field} must be {'non-negative' if allow_zero else 'positive'}, got {value}"
        )
    return v


def covariance_diagonal(value, size: int, field: str) -> np.ndarray:
    """``size`` non-negative numbers (the diagonal of a covariance)."""
    d = vector(value, size, field)
    if np.any(d < 0.0):
        raise ScenarioError(f"{field} must be non-negative (a covariance diagonal)")
    return d


def one_of(value, choices: Iterable, field: str):
    """``value`` if it is one of ``choices``."""
    choices = tuple(choices)
    if value not in choices:
        raise ScenarioError(f"{field} must be one of {', '.join(map(str, choices))}, got {value!r}")
    return value


def identifier(value: str, field: str) -> str:
    """A non-empty Python identifier (used in log and metric names)."""
    if not isinstance(value, str) or not value.isidentifier():
        raise ScenarioError(f"{field} must be a non-empty identifier, got {value!r}")
    return value


_FILE_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")


def validate_header(s, kind: str | None) -> None:
    """The fields of every scenario: its kind (for a ``kind:`` scenario), a name, a seed."""
    if kind is not None and s.kind != kind:
        raise ScenarioError(f"kind must be {kind}, got {s.kind!r}")
    if not isinstance(s.name, str) or not _FILE_NAME.fullmatch(s.name):
        raise ScenarioError(
            "name must be a file name of letters, digits, '_', '-' and '.' not starting with "
            f"'.' (it names the output folder results/<name>/), got {s.name!r}"
        )
    if s.seed < 0:
        raise ScenarioError(f"seed must be a non-negative integer, got {s.seed}")
