"""Bounds of a polynomial over boxes from its tensor-product Bernstein form (the hull property).

On a box [lo, hi] each coordinate is x = lo + (hi - lo) t with t in [0, 1], and
x^i = sum_m C(i, m) lo^(i-m) (hi-lo)^m t^m,  t^m = sum_{k>=m} C(k, m) / C(d, m) B_k^d(t)
(Farin, "Curves and Surfaces for CAGD", sec. 6.9), so the coefficients over the box are
B = Mx (x) My (x) Mz applied to the monomials. The polynomial lies between the smallest and the
largest coefficient on the box: where all have one sign it has no zero there.
"""

import math

import numpy as np


def _power_to_bernstein(d):
    q = np.zeros((d + 1, d + 1))
    for k in range(d + 1):
        for m in range(k + 1):
            q[k, m] = math.comb(k, m) / math.comb(d, m)
    return q


def axis_matrices(lo, hi, d):
    """M (B, d+1, d+1): M[b] @ (monomial coefficients in x) = Bernstein coefficients on [lo, hi]."""
    lo, width = np.asarray(lo, float), np.asarray(hi, float) - np.asarray(lo, float)
    lo_pow = np.cumprod(np.column_stack([np.ones_like(lo)] + [lo] * d), axis=1)  # lo^e
    w_pow = np.cumprod(np.column_stack([np.ones_like(lo)] + [width] * d), axis=1)  # w^m
    m, i = np.indices((d + 1, d + 1))
    binom = np.array([[math.comb(b, a) if b >= a else 0 for b in range(d + 1)] for a in range(d + 1)], float)
    power = binom[None] * lo_pow[:, np.clip(i - m, 0, None)] * w_pow[:, m]  # P[m, i], zero for i < m
    return _power_to_bernstein(d)[None] @ power


def box_coefficients(c, lo, hi):
    """Tensor Bernstein coefficients (B, d+1, d+1, d+1) of monomials c over boxes lo, hi (B, 3).

    Only the nonzero rows of c are carried: symmetric surfaces have few (Sarti's dodecic uses
    28 of the 91 (i, j) rows and 7 of the 13 powers of x)."""
    d = c.shape[0] - 1
    n = d + 1
    mx, my, mz = (axis_matrices(lo[:, a], hi[:, a], d) for a in range(3))
    rows_i = np.unique(np.nonzero(c)[0])
    pairs = np.argwhere(np.any(c != 0, axis=2))  # (P, 2): (i, j) with a nonzero c[i, j, :]
    slot = np.searchsorted(rows_i, pairs[:, 0])
    t1 = c[pairs[:, 0], pairs[:, 1]][None] @ mz.transpose(0, 2, 1)  # [b, pair, m]
    t = np.zeros((len(lo), len(rows_i), n, n))
    t[:, slot, pairs[:, 1]] = t1  # [b, i, j, m]
    t = my[:, None] @ t  # [b, i, l, m]
    return (mx[:, :, rows_i] @ t.reshape(len(lo), len(rows_i), n * n)).reshape(-1, n, n, n)  # [b, k, l, m]


def may_vanish(c, lo, hi, chunk=2048):
    """(B,) bool: the box's Bernstein coefficients do not all have one sign (a zero is possible)."""
    c = np.asarray(c, float)
    tol = 1e-12 * float(np.sum(np.abs(c)))
    out = np.zeros(len(lo), bool)
    for s in range(0, len(lo), chunk):
        b = box_coefficients(c, lo[s : s + chunk], hi[s : s + chunk]).reshape(min(chunk, len(lo) - s), -1)
        out[s : s + chunk] = ~((b.min(axis=1) > tol) | (b.max(axis=1) < -tol))
    return out
