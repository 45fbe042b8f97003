"""The kernels' BLAS and LAPACK calls give scipy's results bit for bit."""

import numpy as np
import pytest
from scipy.linalg.blas import ddot, dgemm, dgemv
from scipy.linalg.lapack import dgesv, dposv

from dqdrake.compiled.lapack import dot, gemm, gemv, gesv, posv


def test_dot_is_scipys_ddot():
    rng = np.random.default_rng(2)
    for n in (1, 3, 4, 8, 15):
        for _ in range(50):
            x, y = rng.normal(size=n), rng.normal(size=n)
            assert dot(x, y) == ddot(x, y)


@pytest.mark.parametrize("trans_a", [False, True])
@pytest.mark.parametrize("trans_b", [False, True])
def test_gemm_is_scipys_dgemm(trans_a, trans_b):
    rng = np.random.default_rng(3)
    for m, n, k in [(15, 15, 15), (8, 15, 6), (5, 14, 6), (1, 3, 7)]:
        A = rng.normal(size=(k, m) if trans_a else (m, k))
        B = rng.normal(size=(n, k) if trans_b else (k, n))
        C = rng.normal(size=(m, n))
        for alpha, beta in [(1.0, 0.0), (0.3, 1.0), (-2.5, 0.7)]:
            expected = dgemm(alpha, A, B, beta, C, trans_a=trans_a, trans_b=trans_b)
            got = gemm(alpha, np.asfortranarray(A), np.asfortranarray(B), beta,
                       np.asfortranarray(C), trans_a, trans_b)  # fmt: skip
            assert np.array_equal(got, expected)


def test_gemm_with_zero_beta_does_not_read_c():
    A, B = np.asfortranarray(np.eye(3)), np.asfortranarray(np.arange(9.0).reshape(3, 3))
    C = np.asfortranarray(np.full((3, 3), np.nan))
    assert np.array_equal(gemm(1.0, A, B, 0.0, C), B)


@pytest.mark.parametrize("trans", [False, True])
def test_gemv_is_scipys_dgemv(trans):
    rng = np.random.default_rng(5)
    for m, n in [(5, 14), (12, 5), (15, 8), (1, 1)]:
        A = rng.normal(size=(m, n))
        x = rng.normal(size=m if trans else n)
        y = rng.normal(size=n if trans else m)
        for alpha, beta in [(1.0, 0.0), (0.3, 1.0)]:
            expected = dgemv(alpha, A, x, beta, y, trans=int(trans))
            got = gemv(alpha, np.asfortranarray(A), x, beta, y.copy(), trans)
            assert np.array_equal(got, expected)


def test_gesv_is_scipys_dgesv():
    rng = np.random.default_rng(4)
    for n, nrhs in [(6, 14), (8, 15), (3, 1)]:
        A, B = rng.normal(size=(n, n)), rng.normal(size=(n, nrhs))
        lu, piv, expected, info = dgesv(A, B)
        a, got, pivots = np.asfortranarray(A), np.asfortranarray(B), np.zeros(n, np.int32)
        assert (gesv(a, got, pivots), info) == (0, 0)
        assert np.array_equal(got, expected) and np.array_equal(a, lu)
        assert np.array_equal(pivots - 1, piv)  # LAPACK's rows count from 1


def test_gesv_reports_a_singular_matrix():
    A = np.asfortranarray([[1.0, 2.0], [2.0, 4.0]])
    assert gesv(A, np.asfortranarray(np.ones((2, 1))), np.zeros(2, np.int32)) == 2


def test_posv_is_scipys_dposv():
    rng = np.random.default_rng(4)
    for n, nrhs in [(8, 15), (6, 14), (3, 1)]:
        X = rng.normal(size=(n, n))
        S = X @ X.T + n * np.eye(n)
        S[0, -1] += 1e-3  # not symmetric: both read the upper triangle only
        B = rng.normal(size=(n, nrhs))
        factor, expected, info = dposv(S, B)
        A, got = np.asfortranarray(S), np.asfortranarray(B)
        assert (posv(A, got), info) == (0, 0)
        assert np.array_equal(got, expected)
        assert np.array_equal(np.triu(A), np.triu(factor))


def test_posv_reports_a_matrix_that_is_not_positive_definite():
    A = np.asfortranarray(np.diag([1.0, -1.0, 2.0]))
    assert posv(A, np.asfortranarray(np.ones((3, 1)))) == 2
