"""BLAS and LAPACK from kernels: scipy's own routines (``scipy.linalg.cython_blas`` and
``cython_lapack``), the ones ``scipy.linalg.blas.ddot``, ``dgemm``, ``dgemv`` and
``scipy.linalg.lapack.dgesv``, ``dposv``, ``dpotrf`` call, so a kernel's products, solves and
factors are theirs bit for bit. numpy's own products call the same routines of its own
OpenBLAS: where that build runs the same compute kernels as scipy's, a kernel that makes numpy's
calls matches numpy's results bit for bit too (each kernel's test holds it to its numpy path).

Each routine is linked by name (the symbol registered with LLVM when this module is imported),
so the compiled callers can be cached and loaded by another process. Matrices are
Fortran-ordered (a C array's ``.T``), as the routines take them. Each is a kernel itself
(callable from Python too); :func:`matmul_T` makes numpy's own dgemm call for a product of
C- or Fortran-ordered operands, whose edge blocks (a size not a multiple of the compute
kernel's) sum as numpy's only with the operands in numpy's roles.
"""

from __future__ import annotations

import llvmlite.binding as llvm
import numpy as np
from numba import types
from numba.extending import get_cython_function_address

from dqdrake.compiled import inlinable, kernel

for _module, _name in (
    ("cython_blas", "ddot"),
    ("cython_blas", "dgemm"),
    ("cython_blas", "dgemv"),
    ("cython_lapack", "dgesv"),
    ("cython_lapack", "dposv"),
    ("cython_lapack", "dpotrf"),
):
    llvm.add_symbol(
        f"dqdrake_{_name}", get_cython_function_address(f"scipy.linalg.{_module}", _name)
    )

_f8, _i4, _c1 = (types.CPointer(t) for t in (types.float64, types.int32, types.uint8))
_dgemm = types.ExternalFunction(
    "dqdrake_dgemm", types.void(_c1, _c1, _i4, _i4, _i4, _f8, _f8, _i4, _f8, _i4, _f8, _f8, _i4)
)
_ddot = types.ExternalFunction("dqdrake_ddot", types.float64(_i4, _f8, _i4, _f8, _i4))
_dgemv = types.ExternalFunction(
    "dqdrake_dgemv", types.void(_c1, _i4, _i4, _f8, _f8, _i4, _f8, _i4, _f8, _f8, _i4)
)
_dgesv = types.ExternalFunction("dqdrake_dgesv", types.void(_i4, _i4, _f8, _i4, _i4, _f8, _i4, _i4))
_dposv = types.ExternalFunction("dqdrake_dposv", types.void(_c1, _i4, _i4, _f8, _i4, _f8, _i4, _i4))
_dpotrf = types.ExternalFunction("dqdrake_dpotrf", types.void(_c1, _i4, _f8, _i4, _i4))
_N, _T, _U, _L = ord("N"), ord("T"), ord("U"), ord("L")


@inlinable
def fortran(m: int, n: int) -> np.ndarray:
    """An uninitialised m x n Fortran-ordered array (for a routine's operand or result)."""
    return np.empty((n, m)).T


@kernel
def dot(x, y) -> float:
    """x . y (ddot, what numpy's dot of two float vectors calls)."""
    sizes = np.array([x.shape[0], 1], np.int32)
    return _ddot(sizes.ctypes, x.ctypes, sizes[1:].ctypes, y.ctypes, sizes[1:].ctypes)


@kernel
def gemm(alpha, A, B, beta, C, trans_a=False, trans_b=False):
    """C <- alpha op(A) op(B) + beta C in place (dgemm; op: transposed when asked); C is
    returned. With beta = 0, C is not read."""
    flags = np.array([_T if trans_a else _N, _T if trans_b else _N], dtype=np.uint8)
    k = A.shape[0] if trans_a else A.shape[1]
    sizes = np.array([C.shape[0], C.shape[1], k, A.shape[0], B.shape[0], C.shape[0]], np.int32)
    scalars = np.array([alpha, beta])
    _dgemm(flags.ctypes, flags[1:].ctypes, sizes.ctypes, sizes[1:].ctypes, sizes[2:].ctypes,
           scalars.ctypes, A.ctypes, sizes[3:].ctypes, B.ctypes, sizes[4:].ctypes,
           scalars[1:].ctypes, C.ctypes, sizes[5:].ctypes)  # fmt: skip
    return C


@inlinable
def matmul_T(A, B):
    """(A @ B)^T, Fortran-ordered, by the dgemm call numpy's matmul makes for A @ B (its
    result C-ordered, so the call computes the transpose, B's operand first), for C- or
    Fortran-ordered A and B."""
    m, p = A.shape[0], B.shape[1]
    out = fortran(p, m)
    if A.flags.c_contiguous and B.flags.c_contiguous:
        return gemm(1.0, B.T, A.T, 0.0, out)
    if A.flags.c_contiguous:
        return gemm(1.0, B, A.T, 0.0, out, True, False)
    if B.flags.c_contiguous:
        return gemm(1.0, B.T, A, 0.0, out, False, True)
    return gemm(1.0, B, A, 0.0, out, True, True)


@kernel
def gemv(alpha, A, x, beta, y, trans=False):
    """y <- alpha op(A) x + beta y in place (dgemv); y is returned. With beta = 0, y is not
    read."""
    flag = np.array([_T if trans else _N], dtype=np.uint8)
    sizes = np.array([A.shape[0], A.shape[1], A.shape[0], 1], np.int32)
    scalars = np.array([alpha, beta])
    _dgemv(flag.ctypes, sizes.ctypes, sizes[1:].ctypes, scalars.ctypes, A.ctypes,
           sizes[2:].ctypes, x.ctypes, sizes[3:].ctypes, scalars[1:].ctypes, y.ctypes,
           sizes[3:].ctypes)  # fmt: skip
    return y


@kernel
def gesv(A, B, pivots) -> int:
    """Solve A X = B by LU with partial pivoting (dgesv), in place: A becomes its LU factors,
    B the solution X, ``pivots`` (int32, n) the row interchanges. The LAPACK info (0:
    solved; k > 0: U[k-1, k-1] is exactly zero)."""
    sizes = np.array([A.shape[0], B.shape[1], A.shape[0], B.shape[0], 0], np.int32)
    _dgesv(sizes.ctypes, sizes[1:].ctypes, A.ctypes, sizes[2:].ctypes, pivots.ctypes,
           B.ctypes, sizes[3:].ctypes, sizes[4:].ctypes)  # fmt: skip
    return sizes[4]


@kernel
def posv(A, B) -> int:
    """Solve A X = B for symmetric positive definite A by Cholesky (dposv on A's upper
    triangle), in place: A becomes its factor, B the solution X. The LAPACK info (0: solved;
    k > 0: A is not positive definite)."""
    flag = np.array([_U], dtype=np.uint8)
    sizes = np.array([A.shape[0], B.shape[1], A.shape[0], B.shape[0], 0], np.int32)
    _dposv(flag.ctypes, sizes.ctypes, sizes[1:].ctypes, A.ctypes, sizes[2:].ctypes, B.ctypes,
           sizes[3:].ctypes, sizes[4:].ctypes)  # fmt: skip
    return sizes[4]


@kernel
def potrf_lower(A) -> int:
    """A's Cholesky factor L (A = L L^T) in place in its lower triangle (dpotrf, what numpy's
    cholesky calls), the strict upper triangle left as it was. The LAPACK info (0: factored;
    k > 0: A is not positive definite)."""
    flag = np.array([_L], dtype=np.uint8)
    sizes = np.array([A.shape[0], A.shape[0], 0], np.int32)
    _dpotrf(flag.ctypes, sizes.ctypes, A.ctypes, sizes[1:].ctypes, sizes[2:].ctypes)
    return sizes[2]
