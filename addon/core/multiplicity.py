"""Detecting repeated factors: f = g^2 h has no sign change across g = 0.

Sign-change root finders cannot see an even-multiplicity component, so such a polynomial is
refused with a clear message instead of drawing nothing there. Test: along a generic line,
f restricted to it has a double root wherever the line meets g = 0 (in complex space too),
while a square-free f has only simple roots there. Three random lines must all agree.
"""

import numpy as np

from .polynomial import evaluate


def _line_roots(monomials, a, b, half_length):
    d = monomials.shape[0] - 1
    n = 2 * d + 2
    x = np.cos(np.pi * (np.arange(n) + 0.5) / n)  # Chebyshev points of the first kind
    values = evaluate(monomials, a + (x * half_length)[:, None] * b)
    cheb = np.polynomial.chebyshev.chebfit(x, values, d)
    scale = np.max(np.abs(cheb))
    if scale == 0:
        return np.array([])
    while len(cheb) > 1 and abs(cheb[-1]) <= 1e-13 * scale:
        cheb = cheb[:-1]
    return np.polynomial.chebyshev.chebroots(cheb) if len(cheb) > 1 else np.array([])


def _double_roots(roots, tol):
    used = np.zeros(len(roots), bool)
    count = 0
    for i in range(len(roots)):
        if used[i]:
            continue
        near = np.nonzero(~used & (np.abs(roots - roots[i]) < tol))[0]
        if len(near) >= 2:
            used[near[:2]] = True
            count += 1
    return count


def repeated_factor_degree(monomials, radius, lines=3, seed=11):
    """Degree of the repeated part found on every one of `lines` random lines (0: none)."""
    rng = np.random.default_rng(seed)
    found = []
    for _ in range(lines):
        a = rng.uniform(-0.5, 0.5, 3) * radius
        b = rng.normal(size=3)
        b /= np.linalg.norm(b)
        roots = _line_roots(np.asarray(monomials, float), a, b, 3.0 * radius)
        found.append(_double_roots(roots, 1e-5))
    return min(found)


def check_square_free(monomials, radius=1.0):
    """Raise EquationError (the one message the panel, the add operator and the CLI all show)
    where the polynomial has a repeated factor."""
    from .parser import EquationError

    repeated = repeated_factor_degree(np.asarray(monomials, float), radius)
    if repeated:
        raise EquationError(
            f"the polynomial has a repeated factor (a squared factor of degree {repeated}): "
            "sign-change root finding cannot see where it vanishes; enter that factor once"
        )
