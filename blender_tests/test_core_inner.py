"""The inner ball (core/inner.py): its homogeneous block is f, and near the centre float32
reads f from it far more accurately than from the fan's wedges."""

import numpy as np
import pytest

from addon.core import bernstein as bb
from addon.core import fan, inner, presets
from addon.core.polynomial import evaluate

RNG = np.random.default_rng(21)


def points_in_ball(count, radius):
    p = RNG.normal(size=(count, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return p * radius * RNG.random((count, 1)) ** (1 / 3)


def homogeneous(q):
    return np.column_stack([q, np.ones(len(q))])


def float32_de_casteljau(b, beta):
    """f from a block at barycentric points, every operation rounded to float32."""
    arr = np.broadcast_to(b.astype(np.float32), (len(beta),) + b.shape)
    w = [beta[:, n, None, None, None].astype(np.float32) for n in range(4)]
    for _ in range(b.shape[0] - 1):
        arr = (
            w[0] * arr[:, 1:, :-1, :-1]
            + w[1] * arr[:, :-1, 1:, :-1]
            + w[2] * arr[:, :-1, :-1, 1:]
            + w[3] * arr[:, :-1, :-1, :-1]
        )
    return arr[:, 0, 0, 0].astype(float)


@pytest.mark.parametrize("equation", ["x^3-2*x*y*z+0.5*z^2-0.1", "(x^2+y^2+z^2)^2-3*x*y+z-0.2"])
def test_the_homogeneous_block_at_q_and_1_is_f_at_q(equation):
    from addon.core.polynomial import expand

    c = expand(equation, {}).to_array()
    q = RNG.uniform(-2, 2, (50, 3))
    got = bb.de_casteljau(inner.homogeneous_block(c), homogeneous(q))
    assert np.allclose(got, evaluate(c, q), rtol=1e-12, atol=1e-12)


def test_the_homogeneous_block_gives_the_segments_univariate_coefficients():
    """Lemma 1 on the homogeneous block: the Bernstein polynomial it gives for a segment takes
    f's values along that segment (what the shader's inner pieces search)."""
    from addon.core.polynomial import expand

    c = expand("x^4-y^3*z+2*x*y-z^2+0.3", {}).to_array()
    a, g = RNG.uniform(-1, 1, (2, 3))
    block = inner.homogeneous_block(c)
    coeffs = bb.segment_coefficients(block, homogeneous(a[None]), homogeneous(g[None]))[0]
    s = np.linspace(0, 1, 9)
    want = evaluate(c, a[None] + s[:, None] * (g - a)[None])
    assert np.allclose(bb.bernstein_eval(coeffs, s), want, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", ["barth_decic", "sarti_dodecic"])
def test_near_the_centre_float32_reads_f_far_better_from_the_ball_than_from_the_wedges(name):
    """At |q| <= 0.4 the float32 error of f from the homogeneous block is at least 100 times
    below the one from the fan's wedges (float64 truth; measured 470-59000 times); the ball
    the packing chooses is at least that large for these surfaces."""
    s = presets.get(name).surface()
    c = s.normalized_monomials() / s.cube_peak()
    axis = (3.0, -2.0, 2.0)
    tets, blocks, _ = s.fan_blocks(axis)
    assert inner.inner_radius(c, np.max(np.abs(blocks))) >= 0.4
    q = points_in_ball(400, 0.4)
    truth = evaluate(c, q)
    ball_err = np.abs(float32_de_casteljau(inner.homogeneous_block(c), homogeneous(q)) - truth)
    wedge = fan.wedge_of(q, axis)
    wedge_err = np.empty(len(q))
    for i, t in enumerate(tets):
        sel = wedge == i
        beta = bb.barycentric(t, q[sel])
        wedge_err[sel] = np.abs(float32_de_casteljau(blocks[i], beta) - truth[sel])
    assert np.median(wedge_err) >= 100 * np.median(ball_err)


@pytest.mark.parametrize("name, wanted", [("torus", False), ("dervish", False), ("labs_septic", True),
                                          ("barth_decic", True), ("sarti_dodecic", True)])  # fmt: skip
def test_the_ball_is_used_only_where_the_wedges_leave_float32_few_digits(name, wanted):
    """On: f in the ball typically below 1e-4 of the wedges' largest coefficient (and the
    ball's error bound GAIN times below it); off for the torus and the Dervish, where float32
    keeps its digits without it."""
    s = presets.get(name).surface()
    c = s.normalized_monomials() / s.cube_peak()
    _, blocks, _ = s.fan_blocks((3.0, -2.0, 2.0))
    peak = float(np.max(np.abs(blocks)))
    rho = inner.inner_radius(c, peak)
    assert (rho > 0) == wanted
    if wanted:
        assert inner.error_bound(c, rho) * inner.GAIN <= peak
        q = points_in_ball(2000, rho)
        assert np.median(np.abs(evaluate(c, q))) < peak / inner.AMPLIFICATION
