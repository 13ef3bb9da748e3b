"""The float64 reference ray caster against closed-form intersections (to 1e-9)."""

import math

import numpy as np
import pytest

from addon.core.camera import Camera, intersect_volume
from addon.core.polynomial import expand
from addon.core.reference import cast, render


def depth(equation, camera, radius, clip="sphere", params=None):
    return render(expand(equation, params).to_array(), camera, radius, clip)


def assert_depths_match(ref, exact, tol=1e-9):
    hit = np.isfinite(exact)
    assert np.array_equal(np.isfinite(ref.depth) | ref.ambiguous, hit | ref.ambiguous)
    ok = hit & ~ref.ambiguous
    assert ok.sum() > 100
    assert np.max(np.abs(ref.depth[ok] - exact[ok])) < tol


def sphere_exact(starts, dirs, r):
    b = np.sum(starts * dirs, -1)
    c = np.sum(starts * starts, -1) - r * r
    disc = b * b - c
    with np.errstate(invalid="ignore"):
        t = -b - np.sqrt(disc)
    t = np.where(t < 0, -b + np.sqrt(np.maximum(disc, 0)), t)
    return np.where(disc > 0, t, np.nan)


@pytest.mark.parametrize("ortho", [None, 2.5])
def test_sphere_depth_matches_the_quadratic_formula(ortho):
    cam = Camera((3.0, -2.0, 2.0), ortho_height=ortho, width=96, height=80)
    ref = depth("x^2+y^2+z^2-1", cam, 1.5)
    starts, dirs = cam.rays()
    assert_depths_match(ref, sphere_exact(starts, dirs, 1.0))


def test_camera_inside_the_sphere_sees_the_wall_from_inside():
    cam = Camera((0.2, -0.1, 0.3), target=(1, 0, 0), fov=90, width=64, height=64)
    ref = depth("x^2+y^2+z^2-1", cam, 1.2)
    starts, dirs = cam.rays()
    assert_depths_match(ref, sphere_exact(starts, dirs, 1.0))


def test_torus_depth_matches_circle_sections_in_an_orthographic_side_view():
    # Looking along +x, the pixel at (u, v) is the line y=u, z=v; it meets the torus at the
    # outer circle rho = R0 + sqrt(r^2 - v^2), or, if it misses that, nothing.
    r0, r = 1.0, 0.5
    cam = Camera((-5.0, 0, 0), target=(0, 0, 0), up=(0, 0, 1), ortho_height=3.2, width=100, height=60)
    ref = depth("(x^2+y^2+z^2+R0^2-r^2)^2-4*R0^2*(x^2+y^2)", cam, 2.0, params={"R0": r0, "r": r})
    starts, _ = cam.rays()
    u, v = starts[..., 1], starts[..., 2]
    with np.errstate(invalid="ignore"):
        rho = r0 + np.sqrt(r * r - v * v)
        x = -np.sqrt(rho * rho - u * u)
    assert_depths_match(ref, x + 5.0)


def test_plane_depth_is_the_line_plane_intersection():
    cam = Camera((2.0, -3.0, 1.5), width=64, height=64)
    ref = depth("x+2*y-z-0.3", cam, 1.0, "box")
    starts, dirs = cam.rays()
    n = np.array([1.0, 2.0, -1.0])
    t = (0.3 - starts @ n) / (dirs @ n)
    p = starts + t[..., None] * dirs
    inside = np.all(np.abs(p) <= 1.0, axis=-1) & (t > 0)
    assert_depths_match(ref, np.where(inside, t, np.nan))


def test_cylinder_depth_clipped_to_a_box():
    cam = Camera((3.0, 2.0, 0.7), width=64, height=64)
    ref = depth("x^2+y^2-0.5", cam, 1.0, "box")
    starts, dirs = cam.rays()
    a = np.sum(dirs[..., :2] ** 2, -1)
    b = np.sum(starts[..., :2] * dirs[..., :2], -1)
    c = np.sum(starts[..., :2] ** 2, -1) - 0.5
    with np.errstate(invalid="ignore"):
        t = (-b - np.sqrt(b * b - a * c)) / a
    p = starts + t[..., None] * dirs
    t0, _ = intersect_volume(starts, dirs, 1.0, "box")
    inside = np.all(np.abs(p) <= 1.0 + 1e-12, axis=-1) & np.isfinite(t)
    # Rays that enter the box through the cylinder's inside see the far wall first.
    entry = starts + t0[..., None] * dirs
    inner = np.sum(entry[..., :2] ** 2, -1) < 0.5
    with np.errstate(invalid="ignore"):
        t_far = (-b + np.sqrt(b * b - a * c)) / a
    p_far = starts + t_far[..., None] * dirs
    far_inside = np.all(np.abs(p_far) <= 1.0 + 1e-12, axis=-1)
    exact = np.where(inner, np.where(far_inside, t_far, np.nan), np.where(inside, t, np.nan))
    assert_depths_match(ref, exact)


def test_double_roots_are_flagged_ambiguous():
    # A ray tangent to the unit sphere: f = (t - t*)^2 along it.
    starts = np.array([[-3.0, 1.0, 0.0], [-3.0, 0.0, 0.0]])
    dirs = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    ref = cast(expand("x^2+y^2+z^2-1").to_array(), starts, dirs, 2.0)
    assert ref.ambiguous[0] and not ref.ambiguous[1]
    assert math.isclose(ref.depth[1], 2.0, abs_tol=1e-12)
