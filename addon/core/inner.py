"""The inner ball: near the centre, the monomial form is better conditioned than any
Bernstein form on a domain around the whole volume.

A Bernstein form's float32 error is about eps times its largest coefficient, wherever on the
domain it is evaluated; for high degrees that coefficient is set by the domain's far corners
(it grows like their reach to the d-th power), while f near the centre is tiny beside it
(Barth's decic: |f| at a third of the radius is ~1e-7 of its wedge coefficients, float32's
whole precision). Expanded about the centre, the error of f(q) is eps * sum |c_a| |q|^|a|,
which shrinks like |q|^k with the lowest degree k present. Rays are cut where they enter and
leave the ball |q| <= rho, and inside it the surface is read from the homogeneous form

    F(x, y, z, w) = sum c_a x^a1 y^a2 z^a3 w^(d - |a|),   f(q) = F(q, 1),

stored like a Bernstein block (b_a = c_a a!/d!, so sum b_a d!/a! beta^a = F(beta)) with
"barycentric" coordinates beta = (q, 1): the blossom, the Horner loops and the gradient run on
it unchanged, and give the univariate Bernstein coefficients of f on each inner piece.
"""

import numpy as np

from .bernstein import from_homogeneous
from .polynomial import evaluate, total_degrees

GAIN = 16.0  # the ball's error bound must be this many times below the domain's
RADII = np.round(np.arange(0.2, 0.801, 0.05), 2)  # candidate ball radii (q units)
# Used only where the domain's coefficients dwarf f in the ball: peak / median |f| above this
# leaves float32 fewer than about three of its seven digits there. Below it the extra pieces
# cost (4-8% at degrees 5-6 on llvmpipe, bench) and buy nothing measurable.
AMPLIFICATION = 1e4


def homogeneous_block(c):
    """Monomials c[i, j, k] (degree d) as a block: they are already the homogeneous form's
    coefficients in x, y, z, w with a4 = d - |a|."""
    return from_homogeneous(np.asarray(c, float))


def error_bound(c, rho):
    """sum |c_a| rho^|a|: the scale of float32's error in f, and in the ray coefficients of a
    piece, anywhere in the ball of radius rho (relative to eps)."""
    return float(np.sum(np.abs(c) * rho ** total_degrees(c.shape[0])))


def typical_value(c, rho, samples=2000):
    """Median |f| over the ball of radius rho (fixed sample points)."""
    q = np.random.default_rng(11).uniform(-1.0, 1.0, (samples, 3))
    q = q[np.sum(q * q, axis=1) <= 1.0] * rho
    return float(np.median(np.abs(evaluate(c, q))))


def candidate_radius(c, peak):
    """Largest candidate radius whose ball bounds float32's error GAIN times below peak (the
    largest coefficient of the Bernstein blocks it replaces there); 0 when none does."""
    good = [rho for rho in RADII if error_bound(c, rho) * GAIN <= peak]
    return float(max(good)) if good else 0.0


def inner_radius(c, peak, typical=typical_value):
    """The ball's radius for blocks whose largest coefficient is peak, 0 for no ball: the
    candidate radius where f there is typically below peak / AMPLIFICATION."""
    rho = candidate_radius(c, peak)
    if rho == 0.0:
        return 0.0
    value = typical(c, rho)
    return rho if value == 0.0 or peak / value > AMPLIFICATION else 0.0
