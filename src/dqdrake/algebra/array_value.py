"""The immutable array-backed value type shared by Quaternion and DualQuaternion."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import ClassVar, TypeVar

import numpy as np

T = TypeVar("T", bound="ArrayValue")


class ArrayValue:
    """An immutable value held in a read-only numpy array of ``SIZE`` floats.

    Subclasses set ``SIZE``, ``LAYOUT`` (for error messages) and ``PRODUCT`` (their algebra's
    product on arrays); ``*`` is that product between values and scaling by a number.
    """

    __slots__ = ("_a",)
    __array_ufunc__ = None  # numpy operands defer to __rmul__ / __rmatmul__
    SIZE: ClassVar[int]
    LAYOUT: ClassVar[str]
    PRODUCT: ClassVar[Callable[[np.ndarray, np.ndarray], np.ndarray]]

    def __init__(self, values: Sequence[float] | np.ndarray) -> None:
        a = np.array(values, dtype=float).reshape(-1)
        if a.shape != (self.SIZE,):
            raise ValueError(
                f"a {type(self).__name__} has {self.SIZE} elements {self.LAYOUT}, got {len(a)}"
            )
        a.flags.writeable = False
        self._a = a

    def as_array(self) -> np.ndarray:
        return self._a.copy()

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        return self._a.astype(dtype) if dtype is not None else self._a.copy()

    def __mul__(self: T, other: T | float) -> T:
        if isinstance(other, type(self)):
            return type(self)(type(self).PRODUCT(self._a, other._a))
        return type(self)(self._a * float(other))

    def __rmul__(self: T, other: float) -> T:
        return type(self)(self._a * float(other))

    def __rmatmul__(self: T, M: np.ndarray) -> T:
        """M * q (§2.1) or M star q (§2.2): the matrix acting on the array of the value."""
        return type(self)(np.asarray(M) @ self._a)

    def __add__(self: T, other: T) -> T:
        return type(self)(self._a + other._a)

    def __sub__(self: T, other: T) -> T:
        return type(self)(self._a - other._a)

    def __neg__(self: T) -> T:
        return type(self)(-self._a)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, type(self)) and bool(np.array_equal(self._a, other._a))

    def __hash__(self) -> int:
        return hash((self._a + 0.0).tobytes())  # + 0.0 maps -0.0 to 0.0, as == does

    def __repr__(self) -> str:
        return f"{type(self).__name__}({np.array2string(self._a, precision=6, separator=', ')})"

    def isclose(self: T, other: T, atol: float = 1e-12) -> bool:
        return bool(np.allclose(self._a, other._a, rtol=0.0, atol=atol))
