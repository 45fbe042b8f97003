"""Arrays of floats or of any other scalar type (Drake's AutoDiffXd, Expression).

The algebra's array functions take numpy float arrays or object arrays whose elements are
such scalars (numpy ufuncs call their ``sqrt``, ``cos``, ... methods). On floats each helper
is the operation the functions used before, so float results stay bit for bit the same; on
objects no value is cast to float (a cast would drop the derivatives).
"""

from __future__ import annotations

import math

import numpy as np

_OBJECT = np.dtype(object)


def holds_objects(*arrays) -> bool:
    """Whether any argument is (or converts to) an array of objects."""
    for a in arrays:
        dtype = getattr(a, "dtype", None)
        if dtype is None:
            dtype = np.asarray(a).dtype
        if dtype == _OBJECT:
            return True
    return False


def as_array(a) -> np.ndarray:
    """``np.asarray(a, dtype=float)``, or the object array of ``a``."""
    out = np.asarray(a)
    return out if out.dtype == _OBJECT else np.asarray(out, dtype=float)


def zeros(shape, *like) -> np.ndarray:
    """``np.zeros(shape)``, or an object array of 0.0 when any of ``like`` holds objects."""
    if holds_objects(*like):
        return np.full(shape, 0.0, dtype=object)
    return np.zeros(shape)


def empty(shape, *like) -> np.ndarray:
    """``np.empty(shape)``, or an object array when any of ``like`` holds objects."""
    if holds_objects(*like):
        return np.full(shape, 0.0, dtype=object)
    return np.empty(shape)


def sqrt(x):
    """``math.sqrt`` of a number, the scalar's own square root otherwise."""
    return math.sqrt(x) if isinstance(x, (float, int)) else np.sqrt(x)


def scalar(x):
    """``float(x)`` of a number (numpy's included), ``x`` itself otherwise."""
    return float(x) if isinstance(x, (float, int, np.floating, np.integer)) else x


def value(x) -> float:
    """The float value of a number or of an AutoDiffXd (for messages and branches)."""
    return float(x) if isinstance(x, (float, int, np.floating, np.integer)) else x.value()


def clip_float(v: float, low: float, high: float) -> float:
    """``np.clip`` of a Python float, without numpy's cost per call. numpy's clip keeps ``v``
    unless a bound is strictly beyond it, as Python's ``max`` and ``min`` do: NaN stays NaN, and
    -0 clipped at 0 stays -0."""
    return min(max(v, low), high)
