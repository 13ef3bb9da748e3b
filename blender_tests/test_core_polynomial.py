"""f and grad f in float64 (core/polynomial.value_and_gradient), and with the Hessian too
(core/singular.value_gradient_hessian), judged by exact rational arithmetic: a preset's
coefficients are binary fractions and so are the points, so Python's Fraction gives f and its
derivatives with no rounding at all."""

from fractions import Fraction

import numpy as np
import pytest

from addon.core import presets
from addon.core.polynomial import FEW_POINTS, value_and_gradient
from addon.core.singular import FEW_POINTS as SINGULAR_FEW_POINTS
from addon.core.singular import value_gradient_hessian

FIRST = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]  # f and grad f
SECOND = FIRST + [(2, 0, 0), (1, 1, 0), (1, 0, 1), (0, 2, 0), (0, 1, 1), (0, 0, 2)]  # and the Hessian's


def exact(c, point, orders=FIRST):
    """f's derivatives of the given orders (dx, dy, dz) at one point in Fractions, each with the
    sum of its terms' sizes."""
    x, y, z = (Fraction(float(v)) for v in point)
    values, sizes = [Fraction(0)] * len(orders), [Fraction(0)] * len(orders)

    def falling(e, n):  # d^n/dt^n t^e = e (e - 1) ... t^(e - n)
        out = 1
        for m in range(n):
            out *= e - m
        return out

    for i, j, k in np.argwhere(c).tolist():
        a = Fraction(float(c[i, j, k]))
        for n, (p, q, r) in enumerate(orders):
            if p <= i and q <= j and r <= k:
                scale = falling(i, p) * falling(j, q) * falling(k, r)
                t = a * scale * x ** (i - p) * y ** (j - q) * z ** (k - r)
                values[n] += t
                sizes[n] += abs(t)
    return values, sizes


@pytest.mark.parametrize("name", ["kummer", "sarti_dodecic", "chmutov_16"])
@pytest.mark.parametrize("count", [1, 7, FEW_POINTS, FEW_POINTS + 1, 300])
def test_f_and_its_gradient_match_exact_rational_arithmetic_for_few_and_many_points(name, count):
    """Both ways of evaluating (dense contractions up to FEW_POINTS points, term by term above)
    land within float64's rounding of the exact values: 1e-13 of the sum of the terms' sizes."""
    c = presets.get(name).surface().normalized_monomials()
    rng = np.random.default_rng(count)
    points = rng.integers(-60, 61, (count, 3)) / 64.0  # dyadic: exact in float64 and in Fraction
    f, g = value_and_gradient(c, points)
    got = np.column_stack([f, g])
    for row in rng.choice(count, size=min(count, 12), replace=False):
        values, sizes = exact(c, points[row])
        for n in range(4):
            assert abs(got[row, n] - float(values[n])) <= 1e-13 * float(sizes[n]) + 1e-300


@pytest.mark.parametrize("name", ["kummer", "sarti_dodecic", "chmutov_16"])
@pytest.mark.parametrize("count", [1, 7, SINGULAR_FEW_POINTS, SINGULAR_FEW_POINTS + 1, 400])
def test_the_singular_point_search_s_f_gradient_and_hessian_match_exact_rational_arithmetic(name, count):
    """singular.value_gradient_hessian, both ways (dense contractions up to its FEW_POINTS
    points, term by term above), within float64's rounding of the exact values: 1e-13 of the
    sum of the terms' sizes, for f, its gradient and each entry of its Hessian."""
    c = presets.get(name).surface().normalized_monomials()
    rng = np.random.default_rng(count + 1)
    points = rng.integers(-60, 61, (count, 3)) / 64.0  # dyadic: exact in float64 and in Fraction
    f, g, h = value_gradient_hessian(c, points)
    got = np.column_stack([f, g, h[:, 0, 0], h[:, 0, 1], h[:, 0, 2], h[:, 1, 1], h[:, 1, 2], h[:, 2, 2]])
    assert np.array_equal(h, np.transpose(h, (0, 2, 1)))
    for row in rng.choice(count, size=min(count, 8), replace=False):
        values, sizes = exact(c, points[row], SECOND)
        for n in range(len(values)):
            assert abs(got[row, n] - float(values[n])) <= 1e-13 * float(sizes[n]) + 1e-300


@pytest.mark.parametrize("name", ["kummer", "sarti_dodecic"])
def test_the_taylor_form_at_a_point_is_f_there_in_exact_rational_arithmetic(name):
    """polynomial.translated(c, a, s) are the monomials of g(t) = f(a + s t) (the patches' own
    polynomial, patches.py): with a, s and t binary fractions, g(t) is within float64's rounding
    of f(a + s t) computed exactly (1e-12 of the sum of f's terms' sizes there)."""
    from addon.core.polynomial import evaluate, translated

    c = presets.get(name).surface().normalized_monomials()
    rng = np.random.default_rng(3)
    for _ in range(3):
        a, s = rng.integers(-40, 41, 3) / 64.0, 5 / 64.0
        g = translated(c, a, s)
        t = rng.integers(-60, 61, (6, 3)) / 64.0
        got = evaluate(g, t)
        for row in range(len(t)):
            values, sizes = exact(c, a + s * t[row])
            assert abs(got[row] - float(values[0])) <= 1e-12 * float(sizes[0]) + 1e-300
