"""Small dense linear algebra whose result bits do not depend on the machine (numpy elementwise operations only).

numpy's ``@``, ``dot``, ``linalg.solve``, ``inv`` and ``eigh`` call BLAS and LAPACK kernels chosen at run time for
the CPU (OpenBLAS picks among SSE, AVX2 with fused multiply-adds, AVX-512, ...): the same product of two 3x3
matrices differs in the last bit between kernels, and an eigendecomposition may flip signs or rotate the basis of
a repeated eigenvalue. A model whose results pass through them gives other bits on another machine, and a random
stream shaped by an eigenvector basis gives another realisation altogether.

Everything here is built from IEEE-754 additions, multiplications, divisions and square roots, each rounded on its
own (numpy's elementwise ufuncs never fuse them), in an order fixed by this code: sums run over the inner index
from first to last. So the bits are the same on every CPU, BLAS build, SIMD path and thread count. The matrices of
the models are small (at most a few dozen rows), where this costs microseconds.
"""
from __future__ import annotations

import math

import numpy as np

_SMALL = 64  # matrices up to this many entries are multiplied in Python floats


def matvec(a, x) -> np.ndarray:
    """a @ x for a matrix a (n, m) and a vector x (m,): sum over j of a[:, j] x[j], j ascending."""
    a = np.asarray(a, dtype=float)
    x = np.asarray(x, dtype=float)
    if a.shape[1] == 0:
        return np.zeros(a.shape[0])
    if a.size <= _SMALL:  # Python floats: fewer calls for the 3x3 and 6x6 of the models, the same operations
        return np.array(matvec_rows(a.tolist(), x.tolist()))
    out = a[:, 0] * x[0]
    for j in range(1, a.shape[1]):
        out = out + a[:, j] * x[j]
    return out


def matmul(a, b) -> np.ndarray:
    """a @ b as numpy's ``@`` for matrices and vectors: (n, k) (k, m), (n, k) (k,), (k,) (k, m), (k,) (k,)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.ndim == 1 and b.ndim == 1:
        return dot(a, b)
    if b.ndim == 1:
        return matvec(a, b)
    if a.ndim == 1:
        return matvec(b.T, a)
    if a.shape[1] == 0:
        return np.zeros((a.shape[0], b.shape[1]))
    out = np.multiply.outer(a[:, 0], b[0])
    for p in range(1, a.shape[1]):
        out += np.multiply.outer(a[:, p], b[p])
    return out


def dot(x, y) -> float:
    """x . y of two vectors, summed first to last in Python floats."""
    total = 0.0
    for xi, yi in zip(np.asarray(x, dtype=float).tolist(), np.asarray(y, dtype=float).tolist()):
        total += xi * yi
    return total


def matvec_rows(rows, x) -> list:
    """rows @ x on Python lists (rows a list of lists): the per-step form of :func:`matvec`, the same bits."""
    out = []
    for row in rows:
        total = row[0] * x[0]
        for j in range(1, len(row)):
            total += row[j] * x[j]
        out.append(total)
    return out


def norm1(a) -> float:
    """The matrix 1-norm (largest column sum of magnitudes), summed row by row."""
    a = np.abs(np.asarray(a, dtype=float))
    sums = np.zeros(a.shape[1])
    for row in a:
        sums = sums + row
    return float(sums.max()) if sums.size else 0.0


def solve(a, b) -> np.ndarray:
    """x with a x = b, by Gaussian elimination with partial pivoting (the first largest pivot on ties).

    b may be a vector (n,) or a matrix (n, m). Raises numpy.linalg.LinAlgError when a is singular.
    """
    a = np.array(a, dtype=float)
    b = np.array(b, dtype=float)
    vector = b.ndim == 1
    if vector:
        b = b[:, None]
    n = a.shape[0]
    if a.shape != (n, n) or b.shape[0] != n:
        raise ValueError(f"solve needs a square matrix and a right-hand side of as many rows, got {a.shape}, {b.shape}")
    for k in range(n):
        pivot = k + int(np.argmax(np.abs(a[k:, k])))
        if a[pivot, k] == 0.0 or not math.isfinite(a[pivot, k]):
            raise np.linalg.LinAlgError("singular matrix")
        if pivot != k:
            a[[k, pivot]] = a[[pivot, k]]
            b[[k, pivot]] = b[[pivot, k]]
        for i in range(k + 1, n):
            factor = a[i, k] / a[k, k]
            if factor != 0.0:
                a[i, k:] = a[i, k:] - factor * a[k, k:]
                b[i] = b[i] - factor * b[k]
    x = np.zeros_like(b)
    for i in range(n - 1, -1, -1):
        acc = b[i].copy()
        for j in range(i + 1, n):
            acc = acc - a[i, j] * x[j]
        x[i] = acc / a[i, i]
    return x[:, 0] if vector else x


def inv(a) -> np.ndarray:
    """a^-1 by :func:`solve` against the identity."""
    a = np.asarray(a, dtype=float)
    return solve(a, np.eye(a.shape[0]))


def pivoted_cholesky(q) -> tuple[np.ndarray, list, int]:
    """(L, perm, rank) with L lower triangular, Q[perm][:, perm] = L L^T, for a symmetric positive semi-definite Q.

    Diagonal pivoting (LAPACK's dpstrf rule: the largest remaining diagonal, here the first of equal ones), which
    is stable for semi-definite matrices, stopping when every remaining diagonal entry is at most n eps max(diag
    Q): the rest is rounding, and leaving it out moves no entry of L L^T by more than that.
    """
    q = np.asarray(q, dtype=float)
    n = q.shape[0]
    rows = (0.5 * (q + q.T)).tolist()
    perm = list(range(n))
    diag = [rows[i][i] for i in range(n)]
    tol = n * 2.220446049250313e-16 * max((abs(d) for d in diag), default=0.0)
    low = [[0.0] * n for _ in range(n)]
    rank = 0
    for k in range(n):
        best = k
        for i in range(k + 1, n):
            if diag[i] > diag[best]:
                best = i
        if not diag[best] > tol:
            break
        if best != k:
            perm[k], perm[best] = perm[best], perm[k]
            diag[k], diag[best] = diag[best], diag[k]
            low[k], low[best] = low[best], low[k]
        d = math.sqrt(diag[k])
        lk = low[k]
        lk[k] = d
        pk = perm[k]
        for i in range(k + 1, n):
            li = low[i]
            total = rows[perm[i]][pk]
            for j in range(k):
                total -= li[j] * lk[j]
            li[k] = total / d
            diag[i] -= li[k] * li[k]
        rank = k + 1
    return np.array(low).reshape(n, n), perm, rank


def cholesky_psd(q) -> np.ndarray:
    """F with F F^T = Q for a symmetric positive semi-definite Q, by :func:`pivoted_cholesky`: F = P^T L.

    A function of Q's bits alone (unlike an eigendecomposition, whose vectors' signs and the basis of a repeated
    eigenvalue are the LAPACK kernel's choice), and accurate for the badly conditioned covariances of a random
    walk over a short step, whose eigenvalues span more than double precision does.
    """
    low, perm, _ = pivoted_cholesky(q)
    f = np.zeros_like(low)
    f[perm] = low
    return f
