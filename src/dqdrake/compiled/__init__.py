"""Compiled kernels for the float path of the hot math (numba, cached on disk).

A kernel is the float arithmetic of a numpy function, compiled: the same operations in the
same order (no fast-math), and the same BLAS and LAPACK routines called on the same operands
(:mod:`dqdrake.compiled.lapack`), so that its results are the numpy function's bit for bit.
The numpy function stays the reference and the path for any other scalar type; a test runs
each kernel against it on recorded inputs.

``DQDRAKE_COMPILED=0`` in the environment turns every kernel off (the numpy functions run).
Compiled code is cached beside the sources (or in numba's user cache when they are read-only),
so a new process loads it instead of compiling it again.
"""

from __future__ import annotations

import os

from numba import njit
from numba.core import types
from numba.extending import intrinsic, register_jitable

ENABLED = os.environ.get("DQDRAKE_COMPILED", "1") != "0"


def kernel(function):
    """``function`` compiled to machine code (numba ``njit``, cached; IEEE arithmetic)."""
    return njit(cache=True)(function)


def inlinable(function):
    """``function`` itself, callable from kernels too (numba ``register_jitable``): a scalar
    helper the numpy path and the kernels share."""
    return register_jitable(function)


@intrinsic
def fma(typingctx, a, b, c):
    """a b + c rounded once (LLVM's ``llvm.fma``: the FMA instruction, or libm's fma), inside
    kernels: the arithmetic of a product Drake's Eigen computes with fused multiply-adds."""
    signature = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, sig, args):
        return builder.fma(*args)

    return signature, codegen


__all__ = ["ENABLED", "fma", "inlinable", "kernel"]
