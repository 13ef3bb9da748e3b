"""Close sheets at high degree (issue 14): concentric spheres, r = 0.5 + 0.04 k, the product
of n of them (degree 2n), from outside and from inside the volume, against the float64
reference, judged by compare.judge with a relative tolerance of 1e-3: <= 0.5% of the entering
rays wrong. Measured (64x64, llvmpipe), entering rays wrong from outside: the frustum form (the
default at degrees 10-18) 0 at degrees 14, 16 and 18, the volume's form 26%, 38% and 69%; at 20
and 24 float32 6.5% and 46% whatever the form, the double path (the default from degree 19) 0."""

import numpy as np
import pytest

from addon.core import compare, reference
from addon.core.camera import Camera
from addon.core.surface import Surface
from addon.shadergen import generator

SIZE = 64
VIEWS = {"outside": ((3.0, -2.0, 2.0), (0.0, 0.0, 0.0)), "inside": ((0.1, 0.05, 0.02), (1.0, 0.3, 0.2))}


def spheres(n):
    return Surface("*".join(f"(x^2+y^2+z^2-{(0.5 + 0.04 * k) ** 2:.4f})" for k in range(n)))


def camera(view):
    eye, target = VIEWS[view]
    return Camera(eye, target, width=SIZE, height=SIZE)


def judged(depth, surface, cam):
    ref = reference.render(surface.monomials, cam, surface.radius, surface.clip)
    return compare.judge(depth, ref, surface.radius, tolerance=1e-3, relative=True)


def scores(renderer, surface, view, **settings):
    cam = camera(view)
    _, depth, _ = renderer.render(surface, cam, generator.make_key(surface.degree, **settings))
    return judged(depth, surface, cam)


@pytest.mark.parametrize("view", VIEWS)
@pytest.mark.parametrize("sheets", [7, 8, 9, 10, 11, 12])
def test_close_sheets_at_degrees_14_to_24_give_the_first_root(gl_renderer, sheets, view):
    verdict = scores(gl_renderer, spheres(sheets), view)
    assert verdict.common > SIZE * SIZE / 8
    assert verdict.passes(tail=1e-3), str(verdict)


def test_the_volumes_own_form_picks_wrong_sheets_at_degree_16(gl_renderer):
    """What the frustum form guards against at degrees 10-18."""
    verdict = scores(gl_renderer, spheres(8), "outside", FRUSTUM=0)
    assert verdict.wrong_share > 0.1, str(verdict)


def test_single_precision_picks_wrong_sheets_at_degree_24(gl_renderer):
    """What the double path guards against: float32 with the frustum form."""
    verdict = scores(gl_renderer, spheres(12), "outside", ISOLATE_DOUBLE=0)
    assert verdict.wrong_share > 0.1, str(verdict)


def test_degree_19_and_above_draw_in_double_precision_by_default():
    for degree, double in ((18, False), (19, True), (24, True)):
        key = generator.make_key(degree)
        assert generator.double_precision(key) is double
        assert "#define REAL double" in generator.fragment_source(key) or not double


@pytest.mark.parametrize("view", VIEWS)
def test_close_sheets_at_degree_24_are_shaded_from_the_side_where_f_is_positive(gl_renderer, view):
    """Both views look at the first sheet from where f > 0 (outside the outermost sphere: all 12
    factors positive; inside the innermost: all negative), SURFER's front side: every hit is
    the front colour (orange: red above blue), not the back's. The gradient that picks the side
    is in double precision with the search; in float32 its sign was noise (measured: the rim from
    outside, the whole picture from inside)."""
    surface = spheres(12)
    color, depth, _ = gl_renderer.render(surface, camera(view), generator.make_key(24))
    hits = np.isfinite(depth)
    back = color[..., 2].astype(int) > color[..., 0].astype(int)
    assert hits.sum() > SIZE * SIZE / 8
    assert np.mean(back[hits]) < 0.01, np.mean(back[hits])
