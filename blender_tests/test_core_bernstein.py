"""Bernstein form over the tetrahedron, de Casteljau, blossom and Lemma 1 against monomials."""

import math

import numpy as np
import pytest

from addon.core import bernstein as bb
from addon.core.polynomial import evaluate, expand

RNG = np.random.default_rng(20261213)


def random_points_in_volume(count, radius, clip):
    if clip == "box":
        return RNG.uniform(-radius, radius, (count, 3))
    p = RNG.normal(size=(count, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return p * radius * RNG.random((count, 1)) ** (1 / 3)


def random_polynomial(degree):
    """Dense random monomial coefficients of total degree `degree`."""
    c = np.zeros((degree + 1,) * 3)
    for i in range(degree + 1):
        for j in range(degree + 1 - i):
            for k in range(degree + 1 - i - j):
                c[i, j, k] = RNG.normal()
    return c


def term_scale(c, points):
    """sum |c_ijk x^i y^j z^k|: the size of the terms whose cancellation float64 sees."""
    return evaluate(np.abs(c), np.abs(points))


@pytest.mark.parametrize("degree", [1, 2, 3, 5, 8, 12])
@pytest.mark.parametrize("clip", ["sphere", "box"])
def test_de_casteljau_of_bb_form_equals_monomials_at_1000_points(degree, clip):
    """Relative to the scale each side can resolve: sum |b_a| B_a (de Casteljau's condition)
    or sum |c_ijk x^i y^j z^k| (Horner's), whichever is larger; and, looser, to max |f|."""
    # The add-on converts in normalized coordinates q = p / R (Surface.normalized_monomials).
    radius = 1.0
    c = random_polynomial(degree)
    verts = bb.enclosing_tetrahedron(radius, clip)
    b = bb.monomial_to_bernstein(c, verts)
    p = random_points_in_volume(1000, radius, clip)
    beta = bb.barycentric(verts, p)
    got = bb.de_casteljau(b, beta)
    want = evaluate(c, p)
    scale = np.maximum(bb.de_casteljau(np.abs(b), beta), term_scale(c, p))
    assert np.max(np.abs(got - want) / scale) < 1e-12
    assert np.max(np.abs(got - want)) < 1e-9 * np.max(np.abs(want))


def test_tetrahedron_encloses_its_volume():
    for clip in ("sphere", "box"):
        verts = bb.enclosing_tetrahedron(2.0, clip)
        beta = bb.barycentric(verts, random_points_in_volume(5000, 2.0, clip))
        assert np.all(beta >= -1e-12)
    corners = np.array([[sx, sy, sz] for sx in (-2, 2) for sy in (-2, 2) for sz in (-2, 2)])
    assert np.all(bb.barycentric(bb.enclosing_tetrahedron(2.0, "box"), corners) >= -1e-12)


def test_constant_one_has_all_bernstein_coefficients_one():
    # (beta1 + ... + beta4)^d = sum of all Bernstein basis polynomials (partition of unity).
    c = np.zeros((7, 7, 7))
    c[0, 0, 0] = 1
    b = bb.monomial_to_bernstein(c, bb.enclosing_tetrahedron(1.0))
    mask = bb.multinomials(6) > 0
    assert np.allclose(b[mask], 1.0, atol=1e-14)


def test_linear_function_has_its_values_at_the_domain_points():
    # For f = x, b_a = x at the domain point sum a_n v_n / d (linear precision).
    c = np.zeros((4, 4, 4))
    c[1, 0, 0] = 1
    verts = bb.enclosing_tetrahedron(1.0)
    b = bb.monomial_to_bernstein(c, verts, degree=3)
    for a1 in range(4):
        for a2 in range(4 - a1):
            for a3 in range(4 - a1 - a2):
                a4 = 3 - a1 - a2 - a3
                point = (a1 * verts[0] + a2 * verts[1] + a3 * verts[2] + a4 * verts[3]) / 3
                assert abs(b[a1, a2, a3] - point[0]) < 1e-14


def test_blossom_of_x_plus_y_power_is_the_product_of_linear_factors():
    # f = (x+y)^n: B(f)(p_1..p_n) = prod (x_i + y_i) for points with beta summing to 1.
    n = 6
    poly = expand(f"(x+y)^{n}")
    verts = bb.enclosing_tetrahedron(1.0)
    b = bb.monomial_to_bernstein(poly.to_array(), verts)
    pts = random_points_in_volume(n, 1.0, "sphere")
    betas = [bb.barycentric(verts, p[None]) for p in pts]
    assert math.isclose(bb.blossom(b, betas)[0], np.prod(pts[:, 0] + pts[:, 1]), rel_tol=1e-12)


@pytest.mark.parametrize("degree", [2, 4, 7, 10])
def test_lemma_1_coefficients_reproduce_f_along_random_segments(degree):
    c = random_polynomial(degree)
    verts = bb.enclosing_tetrahedron(1.0)
    b = bb.monomial_to_bernstein(c, verts)
    p0 = random_points_in_volume(50, 1.0, "sphere")
    p1 = random_points_in_volume(50, 1.0, "sphere")
    coef = bb.segment_coefficients(b, bb.barycentric(verts, p0), bb.barycentric(verts, p1))
    for s in (0.0, 0.13, 0.5, 0.77, 1.0):
        pts = (1 - s) * p0 + s * p1
        want = evaluate(c, pts)
        got = bb.bernstein_eval(coef, np.full(50, s))
        assert np.max(np.abs(got - want) / term_scale(c, pts)) < 1e-12
