"""Close sheets at high degree (issue 14): concentric spheres, r = 0.5 + 0.04 k, the product
of n of them (degree 2n), from outside and from inside the volume, against the float64
reference, judged by compare.judge with a relative tolerance of 1e-3: <= 0.5% of the entering
rays wrong. Measured (64x64, llvmpipe): the frustum form (the default from degree 10 on) 100% and 0 at
degrees 14, 16 and 18; the volume's form 26%, 38% and 69% off from outside. Not met yet: degree
20 from outside (7.8% off) and 24 (44%): float32 cannot hold those roots' slopes whatever the box."""

import pytest

from addon.core import compare, reference
from addon.core.camera import Camera
from addon.core.surface import Surface
from addon.shadergen import generator

SIZE = 64
VIEWS = {"outside": ((3.0, -2.0, 2.0), (0.0, 0.0, 0.0)), "inside": ((0.1, 0.05, 0.02), (1.0, 0.3, 0.2))}


def spheres(n):
    return Surface("*".join(f"(x^2+y^2+z^2-{(0.5 + 0.04 * k) ** 2:.4f})" for k in range(n)))


def scores(renderer, surface, view, **settings):
    eye, target = VIEWS[view]
    cam = Camera(eye, target, width=SIZE, height=SIZE)
    _, depth, _ = renderer.render(surface, cam, generator.make_key(surface.degree, **settings))
    ref = reference.render(surface.monomials, cam, surface.radius, surface.clip)
    return compare.judge(depth, ref, surface.radius, tolerance=1e-3, relative=True)


@pytest.mark.parametrize("view", VIEWS)
@pytest.mark.parametrize("sheets", [7, 8, 9])
def test_close_sheets_at_high_degree_give_the_first_root(gl_renderer, sheets, view):
    verdict = scores(gl_renderer, spheres(sheets), view)
    assert verdict.common > SIZE * SIZE / 8
    assert verdict.passes(tail=1e-3), str(verdict)


def test_the_volumes_own_form_picks_wrong_sheets_at_degree_16(gl_renderer):
    """What the test above guards against."""
    verdict = scores(gl_renderer, spheres(8), "outside", FRUSTUM=0)
    assert verdict.wrong_share > 0.1, str(verdict)
