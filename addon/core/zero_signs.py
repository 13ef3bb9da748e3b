"""The sign a lattice point gets where it is a singular point of f = 0 (f and grad f vanish).

Marching cubes reads only signs. Where a line of singular points runs through lattice points,
f there is 0 or float64's rounding of 0, of either sign, and either way a wrong sign strands
triangles with no area on the line:

- The cross cap's lone segment of the z axis, where
      f = 4 x^2 (x^2 + y^2 + z^2 + z) + y^2 (y^2 + z^2 - 1),  the Hessian diag(8 z (1 + z), 2 (z^2 - 1), 0),
  f < 0 beside the axis for -1 < z < 0. A 0 there counted positive (as 0 is) is a positive point
  among negatives: the cells close a tube round the axis that projection flattens onto it, 126
  triangles with no area at N = 48, 348 at N = 128, which no collapse of their edges keeps a
  manifold (weld.py). On a lattice beside the axis no point is 0 and the segment leaves no
  trace, as in the ray caster, which looks for changes of sign.
- The seed quartic's double lines x = +-y, z = 0, where f = (x^2 - y^2)^2 - 2 z^2 (x^2 + y^2)
  - 16 z^2 + z^4 is positive across the plane z = 0 and negative above and below. At N = 48 its
  lattice points on the lines have f = -5e-20 and the like: a negative point between positive
  neighbours in the plane, two crossings at it in one cell, 67 triangles with no area (80 at
  N = 40, 192 at N = 80); where f is 0 to the bit (N = 64) there were none.

So at a singular point of f = 0 on the lattice (f and grad f under ROUNDING of their terms'
sizes) the value is put at 0, counted positive as ever, but at -STAND_IN where f is negative all
round the point save along at most one line (the Hessian negative semidefinite with at most one
null direction: f ~ p^T H p / 2 < 0 off that line, as on a lone line or at an isolated point).
On a smooth sheet f has both signs beside the point, either is as good, and the values stay as
they are. Every derivative comes from singular.by_terms, element by element, so a point gets
the same value whichever block or cap asks (lattice_values.py's promise).
"""

import numpy as np

from .polynomial import total_degrees
from .singular import ROUNDING, by_terms

STAND_IN = 1e-300  # minus f at a lattice point where f is 0 and negative all round: a sign, no distance


def singular_and_negative(c, q, f):
    """Two (M,) bools at points q (M, 3) where f (dense monomials c) takes the values f: whether
    each is a singular point of f = 0 (f and grad f under ROUNDING of their terms' sizes there),
    and whether f is negative all round it but along at most one line (the Hessian negative
    semidefinite with at most one null direction: the module's docstring)."""
    q = np.asarray(q, float)
    _, g, h = by_terms(c, q)
    size, g_size, h_size = by_terms(np.abs(c), np.abs(q))  # each derivative's terms' sizes
    singular = (np.abs(f) <= ROUNDING * size) & np.all(np.abs(g) <= ROUNDING * g_size, axis=1)
    w = np.linalg.eigvalsh(h)  # ascending
    null = ROUNDING * np.maximum(np.abs(h_size).max(axis=(1, 2)), 1e-300)
    return singular, singular & (w[:, 1] < -null) & (w[:, 2] <= null)


def signed_zeros(values, c, q_of):
    """values (in place; also returned) with each value at a singular point of f = 0 put at 0,
    or at -STAND_IN where f is negative all round it (singular_and_negative); q_of(flat indices)
    gives the points' coordinates in the volume. Before the derivatives, two bounds on f's terms'
    sizes leave out the points where f is more than its rounding: sum |c| over the unit volume,
    then sum_e |f_e|_1 r^e at r = max |q_i| (f_e: f's homogeneous part of degree e, |f_e|_1 the
    sum of its |c|), as |q^a| <= r^|a|. Sarti's dodecic at N = 128 has 2840 points under the
    first (its terms reach 1e12), none under the second."""
    flat = values.reshape(-1)
    near = np.flatnonzero(np.abs(flat) <= ROUNDING * np.sum(np.abs(c)))
    if not len(near):
        return values
    q = q_of(near)
    f = flat[near]
    bound = np.polynomial.polynomial.polyval(np.abs(q).max(axis=1), _degree_sums(c))
    keep = np.abs(f) <= ROUNDING * bound
    if keep.any():
        near, q, f = near[keep], q[keep], f[keep]
        singular, negative = singular_and_negative(c, q, f)
        flat[near[singular]] = np.where(negative[singular], -STAND_IN, 0.0)
    return values


def _degree_sums(c):
    """(d + 1,) the sum of |c| over the terms of each degree: sum_e of these times r^e is
    inner.error_bound(c, r), taken per point."""
    n = c.shape[0]
    return np.bincount(total_degrees(n).ravel(), weights=np.abs(c).ravel(), minlength=3 * n)[:n]
