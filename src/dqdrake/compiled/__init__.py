"""Compiled kernels for the float path of the hot math (numba, cached on disk).

A kernel is the float arithmetic of a numpy function, compiled: the same operations in the
same order (no fast-math), and the same BLAS and LAPACK routines called on the same operands
(:mod:`dqdrake.compiled.lapack`), so that its results are the numpy function's bit for bit.
The numpy function stays the reference and the path for any other scalar type; a test runs
each kernel against it on recorded inputs.

``DQDRAKE_COMPILED=0`` in the environment turns every kernel off (the numpy functions run).
Compiled code is cached beside the sources (or in numba's user cache when they are read-only),
so a new process loads it instead of compiling it again. A cached kernel is stamped with its
own file and with every Python source of its top-level package: numba's own stamp is the file
alone, so it would keep a kernel's machine code after a helper it inlines from another module
changed.
"""

from __future__ import annotations

import functools
import hashlib
import os
from pathlib import Path

from numba import njit
from numba.core import types
from numba.core.caching import (
    CompileResultCacheImpl,
    FunctionCache,
    InTreeCacheLocator,
    UserProvidedCacheLocator,
    UserWideCacheLocator,
)
from numba.extending import intrinsic, register_jitable

ENABLED = os.environ.get("DQDRAKE_COMPILED", "1") != "0"


@functools.cache
def package_digest(root: Path) -> bytes:
    """SHA-256 of every ``*.py`` file under ``root``: their paths relative to it and contents."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.digest()


def _package_root(py_file: str) -> Path:
    path = Path(py_file).resolve().parent
    while (path.parent / "__init__.py").exists():
        path = path.parent
    return path


class _PackageStamp:
    """A cache locator whose source stamp is numba's (the file's hash) and the package's digest."""

    def get_source_stamp(self):
        return super().get_source_stamp(), package_digest(_package_root(self._py_file))


class _UserProvided(_PackageStamp, UserProvidedCacheLocator):
    pass


class _InTree(_PackageStamp, InTreeCacheLocator):
    pass


class _UserWide(_PackageStamp, UserWideCacheLocator):
    pass


class _PackageStampedImpl(CompileResultCacheImpl):
    _locator_classes = (_UserProvided, _InTree, _UserWide)


class _PackageStampedCache(FunctionCache):
    _impl_class = _PackageStampedImpl


def kernel(function):
    """``function`` compiled to machine code (numba ``njit``, IEEE arithmetic), cached on disk
    under its package's source stamp."""
    dispatcher = njit(function)
    dispatcher._cache = _PackageStampedCache(function)
    return dispatcher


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


__all__ = ["ENABLED", "fma", "inlinable", "kernel", "package_digest"]
