"""The frustum form (core/frustum.py) against f evaluated directly along the view's rays."""

import numpy as np
import pytest

from addon.core import frustum, presets
from addon.core.bernstein import bernstein_eval
from addon.core.camera import Camera
from addon.core.polynomial import evaluate

WIDTH = 64  # the viewport's pixel columns


def view_of(surface, eye, target=(0.0, 0.0, 0.0), ortho=None, fov=40.0):
    cam = Camera(tuple(eye), tuple(target), fov=fov, ortho_height=ortho, width=WIDTH, height=WIDTH)
    near, far = cam.clip_range(surface.radius, surface.clip)
    projection = cam.projection_matrix(near, far)
    world_from_q = np.diag([surface.radius] * 3 + [1.0])
    q_from_view = np.linalg.inv(cam.view_matrix() @ world_from_q)
    return q_from_view, projection


def f_along(surface, q_from_view, projection, x, y, depths):
    points = frustum.view_points(projection, x, y, depths) @ q_from_view[:3, :3].T + q_from_view[:3, 3]
    return evaluate(surface.normalized_monomials(), points)


VIEWS = {
    "perspective": dict(eye=(3.0, -2.0, 2.0)),
    "orthographic": dict(eye=(3.0, -2.0, 2.0), ortho=2.5),
    "inside": dict(eye=(0.2, -0.3, 0.1), target=(1.0, 1.0, 0.0)),
}


@pytest.mark.parametrize("name", ["cayley_cubic", "barth_sextic", "sarti_dodecic"])
@pytest.mark.parametrize("view", VIEWS)
def test_every_strip_is_f_along_the_rays_through_it(name, view):
    """At random pixels of the volume's rectangle and every slab: a stored strip's univariate
    polynomial is f along the ray through the pixel column's centre (up to the strip's scale,
    to 1e-6 of its peak), and f has one sign along rays through strips that are not stored (the
    hull property)."""
    surface = presets.get(name).surface()
    spec = dict(VIEWS[view])
    spec["eye"] = np.multiply(spec["eye"], surface.radius)
    if "target" in spec:
        spec["target"] = np.multiply(spec["target"], surface.radius)
    if "ortho" in spec:
        spec["ortho"] *= surface.radius
    q_from_view, projection = view_of(surface, **spec)
    form = frustum.frustum_form(surface.normalized_monomials(), q_from_view, projection, surface.clip, WIDTH)
    rng = np.random.default_rng(3)
    taus = np.linspace(0, 1, 9)
    stored = 0
    x0, y0, x1, y1 = form.rect
    columns = rng.integers(form.first, form.first + form.columns, 12)
    for column, y in zip(columns, rng.uniform(y0, y1, 12), strict=True):
        x = (2 * column + 1) / WIDTH - 1  # the column's centre
        for slab in range(len(form.depths) - 1):
            depths = form.depths[slab] + (form.depths[slab + 1] - form.depths[slab]) * taus
            f = f_along(surface, q_from_view, projection, x, y, depths)
            c = frustum.ray_coefficients(form, slab, column, y)
            if c is None:
                assert np.all(f >= 0) or np.all(f <= 0)
                continue
            stored += 1
            got = np.array([bernstein_eval(c, tau) for tau in taus])
            scale = np.dot(got, f) / np.dot(got, got)  # the strip's scale factor, least squares
            assert np.max(np.abs(scale * got - f)) <= 1e-6 * np.max(np.abs(f))
    assert stored > 0


def test_the_columns_are_the_pixel_centres_inside_the_rectangle():
    """Pixel c of a viewport w wide has its centre at NDC (2c + 1) / w - 1."""
    first, count = frustum.pixel_columns((-0.5, -1.0, 0.25, 1.0), 8)  # centres -7/8, -5/8, ... 7/8
    centres = (2 * np.arange(8) + 1) / 8 - 1
    assert list(range(first, first + count)) == [c for c in range(8) if -0.5 <= centres[c] <= 0.25]
    assert frustum.pixel_columns((-1.0, -1.0, 1.0, 1.0), 8) == (0, 8)
    assert frustum.pixel_columns((0.3, -1.0, 0.31, 1.0), 8)[1] == 0  # between two centres


def test_subdivision_matrix_gives_the_coefficients_on_the_subinterval():
    d, a, b = 7, 0.3, 0.55
    c = np.random.default_rng(1).normal(size=d + 1)
    sub = frustum.subdivision_matrix(d, a, b) @ c
    s = np.linspace(0, 1, 11)
    assert np.allclose([bernstein_eval(sub, t) for t in s], [bernstein_eval(c, a + (b - a) * t) for t in s])


def test_close_up_strips_are_scaled_to_what_is_in_view():
    """A camera 1e-4 R from Cayley's node (1, 1, -1): the strip holding the node has
    coefficients of the size of f there (~(1e-4)^2), not of f over the volume (~1)."""
    surface = presets.get("cayley_cubic").surface()
    node = np.array([1.0, 1.0, -1.0])
    eye = node + 1e-4 * surface.radius * np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    q_from_view, projection = view_of(surface, eye, node)
    form = frustum.frustum_form(surface.normalized_monomials(), q_from_view, projection, surface.clip, WIDTH)
    nearest = form.depths[1] - form.depths[0]
    assert nearest < 1e-3 * surface.radius  # geometric slabs: the first is a close-up deep
    depths = np.linspace(form.depths[0], form.depths[1], 5)
    f = f_along(surface, q_from_view, projection, 0.0, 0.0, depths)
    assert np.max(np.abs(f)) < 1e-6  # what the first strip must resolve
