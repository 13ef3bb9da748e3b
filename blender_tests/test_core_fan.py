"""The fan domain (core/fan.py): it holds the ball, keeps each eye ray in one tetrahedron, and
its coefficients (by collocation) give f back."""

import numpy as np
import pytest

from addon.core import bernstein as bb
from addon.core import fan
from addon.core.polynomial import evaluate

RNG = np.random.default_rng(8)


def points_in_ball(count):
    p = RNG.normal(size=(count, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return p * RNG.random((count, 1)) ** (1 / 3)


def barycentric_in(tets, index, points):
    out = np.empty((len(points), 4))
    for i, t in enumerate(tets):
        m = bb.barycentric_matrix(t)
        sel = index == i
        out[sel] = points[sel] @ m[:, :3].T + m[:, 3]
    return out


@pytest.mark.parametrize("axis", [(0, 0, 1), (1, -2, 0.5), (-0.3, 0.1, -4)])
def test_every_point_of_the_ball_lies_in_the_wedge_that_locates_it(axis):
    q = points_in_ball(20000)
    tets = fan.fan_tetrahedra(axis)
    beta = barycentric_in(tets, fan.wedge_of(q, axis), q)
    assert beta.min() >= -1e-12


def test_the_fan_reaches_less_far_than_the_cube_corners_and_its_faces_touch_the_ball():
    tets = fan.fan_tetrahedra((0.2, 0.7, -0.4))
    assert np.linalg.norm(tets, axis=2).max() < 1.48 < np.sqrt(3)
    for t in tets:  # outer faces: the ones not through the axis
        for face in ([0, 2, 3], [1, 2, 3]):
            a, b, c = t[face]
            normal = np.cross(b - a, c - a)
            assert 1.0 <= abs(normal @ a) / np.linalg.norm(normal) < 1.01


@pytest.mark.parametrize("eye", [(3.0, -2.0, 2.0), (0.2, 0.3, -0.1), (0.0, 0.0, 0.0)])
def test_a_ray_from_the_eye_stays_in_one_wedge_along_its_whole_segment(eye):
    """The property that makes the fan cost one blossom a ray: perspective rays from the eye
    (on the axis) and orthographic rays (parallel to it)."""
    eye = np.array(eye)
    view = -eye if np.linalg.norm(eye) > 0 else np.array([0.0, 0.0, -1.0])
    axis = fan.view_axis(eye, view, orthographic=False)
    met = 0
    for target in points_in_ball(200):  # every ray aimed at a point of the ball meets it
        t = np.linspace(0.01, 8.0, 800)[:, None]  # not the eye itself: on the axis, in every wedge
        points = eye + t * (target - eye) / np.linalg.norm(target - eye)
        inside = np.linalg.norm(points, axis=1) <= 1
        met += inside.sum() > 10
        assert len(set(fan.wedge_of(points[inside], axis))) <= 1
    assert met >= 190
    ortho_axis = fan.view_axis(eye, view, orthographic=True)
    start = eye + np.cross(view, [0.3, 0.1, 0.9]) * 0.2
    points = start + np.linspace(0, 6, 400)[:, None] * view / np.linalg.norm(view)
    inside = np.linalg.norm(points, axis=1) <= 1
    assert len(set(fan.wedge_of(points[inside], ortho_axis))) <= 1


@pytest.mark.parametrize("degree", [2, 5, 9, 12, 16])
def test_coefficients_by_collocation_reproduce_f_inside_each_wedge(degree):
    """de Casteljau on the converted form against direct float64 evaluation, relative to the
    terms' size: within 1e-13 of it (measured: 6e-17 to 8e-15, the highest at degree 16)."""
    c = np.zeros((degree + 1,) * 3)
    i, j, k = np.indices(c.shape)
    c[i + j + k <= degree] = RNG.normal(size=np.count_nonzero(i + j + k <= degree))
    axis = RNG.normal(size=3)
    tets = fan.fan_tetrahedra(axis)
    blocks = bb.monomials_to_bernstein_many(c, tets, degree)
    q = points_in_ball(500)
    index = fan.wedge_of(q, axis)
    beta = barycentric_in(tets, index, q)
    got = np.array([bb.de_casteljau(blocks[w], b[None])[0] for w, b in zip(index, beta, strict=True)])
    want = evaluate(c, q)
    scale = evaluate(np.abs(c), np.full((1, 3), fan.reach()))[0]
    assert np.max(np.abs(got - want)) <= 1e-13 * scale
