"""Eigen-decomposition of many real symmetric 3x3 matrices at once (cyclic Jacobi, float64).

numpy's eigh calls LAPACK once per matrix (about 3 microseconds each); the singular-point
search decomposes the Hessian at every Newton step of thousands of starts, where that took a
tenth of a bake at N = 128. Here each rotation is a few array operations over all matrices.

A Jacobi rotation in the plane (p, q) zeroes a_pq (Golub & Van Loan, Matrix Computations,
8.5.2; Numerical Recipes 11.1):

    theta = (a_qq - a_pp) / (2 a_pq),   t = sign(theta) / (|theta| + sqrt(theta^2 + 1)),
    c = 1 / sqrt(t^2 + 1),   s = t c,
    a_pp <- a_pp - t a_pq,   a_qq <- a_qq + t a_pq,   a_pq <- 0,
    a_rp <- c a_rp - s a_rq,   a_rq <- s a_rp + c a_rq   (r the third index),

and the eigenvectors V <- V J (the same rotation on V's columns). The off-diagonal part falls
quadratically sweep by sweep; each eigenvalue ends with an error of about eps times the
matrix's norm, as LAPACK's, and rank-deficient or repeated cases need no special handling.
Each matrix is scaled to its largest entry first, so neither tiny nor huge ones under- or
overflow.
"""

import numpy as np

PAIRS = ((0, 1), (0, 2), (1, 2))
MAX_SWEEPS = 10
CONVERGED = 1e-34  # off-diagonal energy below this (matrices scaled to 1): float64's last digit
FEW = 1000  # fewer matrices than this: LAPACK's per-matrix cost is below the rotations' fixed one


def eigh(h):
    """(w (n, 3) the eigenvalues, v (n, 3, 3) the unit eigenvectors as columns, v[:, :, k] of
    w[:, k]) of symmetric h (n, 3, 3), as numpy.linalg.eigh but in no particular order; a matrix
    that is not finite gives values that are not."""
    h = np.asarray(h, float).reshape(-1, 3, 3)
    if len(h) < FEW and np.isfinite(h).all():
        return np.linalg.eigh(h)
    upper = [(p, q) for p in range(3) for q in range(p, 3)]
    scale = np.abs(h[:, 0, 0])
    for p, q in upper[1:]:
        scale = np.maximum(scale, np.abs(h[:, p, q]))
    with np.errstate(invalid="ignore"):
        scale = np.where((scale > 0) & np.isfinite(scale), scale, 1.0)
    a = {(p, q): h[:, p, q] / scale for p, q in upper}
    v = {(i, j): np.full(len(h), float(i == j)) for i in range(3) for j in range(3)}
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):  # not finite: NaN; a_pq ~ 0: inf
        for _ in range(MAX_SWEEPS):
            if not np.any(a[0, 1] ** 2 + a[0, 2] ** 2 + a[1, 2] ** 2 > CONVERGED):  # NaN: False
                break
            for p, q in PAIRS:
                _rotate(a, v, p, q, 3 - p - q)
    w = np.stack([a[0, 0], a[1, 1], a[2, 2]], axis=1) * scale[:, None]
    return w, np.stack([v[i, j] for i in range(3) for j in range(3)], axis=1).reshape(-1, 3, 3)


def _rotate(a, v, p, q, r):
    """One Jacobi rotation zeroing a_pq in every matrix (a: the upper triangle by (row, column);
    v: the eigenvectors' entries by (row, column))."""
    apq = a[p, q]
    zero = apq == 0
    # |theta| > 1e150: a_pq is below 1e-150 of the (scaled) matrix, already converged
    theta = np.clip((a[q, q] - a[p, p]) / (2 * np.where(zero, 1.0, apq)), -1e150, 1e150)
    t = np.copysign(1.0, theta) / (np.abs(theta) + np.sqrt(theta * theta + 1))
    t = np.where(zero | np.isnan(t), 0.0, t)
    c = 1 / np.sqrt(t * t + 1)
    s = t * c
    rp, rq = _key(r, p), _key(r, q)
    arp, arq = a[rp], a[rq]
    a[p, p] = a[p, p] - t * apq
    a[q, q] = a[q, q] + t * apq
    a[p, q] = np.zeros_like(apq)
    a[rp], a[rq] = c * arp - s * arq, s * arp + c * arq
    for i in range(3):
        vp, vq = v[i, p], v[i, q]
        v[i, p], v[i, q] = c * vp - s * vq, s * vp + c * vq


def _key(i, j):
    return (i, j) if i <= j else (j, i)
