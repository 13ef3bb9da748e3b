"""Hard cases stay stable with the default root finder (issue 5). Each test states its numbers:
compare.judge over the rays entering the volume, not ambiguous (the float64 reference flags
near-double roots): <= 0.5% wrong (hit/miss, or depth off by more than 1e-3 R), p99 depth error
<= 1e-3 R, and at most 3 isolated wrong pixels ("white dots") at 96x96; except where stated."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from addon.core import presets, reference
from addon.core.camera import Camera
from addon.core.compare import isolated_wrong, judge, wrong_pixels
from addon.core.parser import EquationError
from addon.core.surface import Surface
from addon.shadergen import generator

SIZE = 96


def check(renderer, surface, camera, min_agree=0.995, max_isolated=3, root_finder=None):
    _, depth, _ = renderer.render(surface, camera, generator.make_key(surface.degree, root_finder))
    ref = reference.render(surface.monomials, camera, surface.radius, surface.clip)
    verdict = judge(depth, ref, surface.radius)
    assert verdict.passes(share=1 - min_agree), str(verdict)
    assert isolated_wrong(wrong_pixels(depth, ref, surface.radius)) <= max_isolated
    return depth, ref


def default_view(surface, size=SIZE):
    r = surface.radius
    return Camera((3 * r, -2 * r, 2 * r), width=size, height=size)


NODES = ["cayley_cubic", "kummer", "dervish", "barth_sextic", "labs_septic", "endrass_octic", "barth_decic",
         "sarti_dodecic"]  # fmt: skip


# Measured at 96x96 (moderngl), the default view and two others: 100% / 0 isolated on all
# eight but one view of Sarti's (99.989% / 1). Above degree 6 this needs the inner ball
# (core/inner.py); without it Barth's decic gave 99.86% / 5 and Sarti's 99.60% / 10.
NODE_LIMITS = (0.999, 2)


def node_views(surface, name, size=SIZE):
    """The default view, a seeded random perspective one, a seeded orthographic one and one from
    inside the volume (at 0.4 R, looking across the centre)."""
    r = surface.radius
    rng = np.random.default_rng(sum(map(ord, name)) + 5)
    yield default_view(surface, size)
    for k in range(2):
        d = rng.normal(size=3)
        eye = tuple(d / np.linalg.norm(d) * np.sqrt(17.0) * r)
        yield Camera(eye, width=size, height=size, ortho_height=2.4 * r if k else None)
    d = rng.normal(size=3)
    d /= np.linalg.norm(d)
    yield Camera(tuple(0.4 * r * d), target=tuple(-0.4 * r * d), fov=70, width=size, height=size)


@pytest.mark.parametrize("name", NODES)
def test_no_holes_or_speckles_around_nodes_from_four_views(gl_renderer, name):
    """4 to 300 nodes in view, outside (perspective, orthographic) and inside the volume: <= 0.1%
    of the entering rays wrong at 96x96, <= 2 isolated wrong pixels."""
    s = presets.get(name).surface()
    for cam in node_views(s, name):
        check(gl_renderer, s, cam, *NODE_LIMITS)


@pytest.mark.parametrize("name", ["sphere", "torus", "seed_quartic"])
def test_tangent_rays_at_silhouettes_leave_no_white_dots(gl_renderer, name):
    """Silhouettes are tangencies: >= 99.5% agreement and at most 1 isolated wrong pixel."""
    s = presets.get(name).surface()
    check(gl_renderer, s, default_view(s, 128), max_isolated=1)


def test_seed_quartic_in_the_papers_figure_3_view_is_clean(gl_renderer):
    """The paper's Figure 3 view, where its GPU showed white dots (on llvmpipe our `seed` shows
    none here either, so this checks the default alone): no isolated wrong pixel."""
    s = presets.get("seed_quartic").surface()
    cam = Camera((0.0, -15.0, 6.0), width=128, height=128)
    check(gl_renderer, s, cam, max_isolated=0)


@pytest.mark.parametrize("equation", ["(x^2+y^2+z^2-1)^2", "x^2*(x^2+y^2+z^2-1)", "(x+y)^2*(z-0.3)"])
def test_squared_factors_are_refused_with_a_clear_message(equation):
    with pytest.raises(EquationError, match="repeated factor"):
        Surface(equation, radius=1.5)


def test_squared_factor_is_reported_on_stderr_by_the_cli(tmp_path):
    args = ["render", "--equation", "(x^2+y^2+z^2-1)^2", "--out", str(tmp_path / "a.png")]
    run = subprocess.run(
        [sys.executable, "-m", "addon", *args],
        cwd=Path(__file__).resolve().parent.parent,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 2 and "repeated factor" in run.stderr and run.stderr.startswith("error:")


def test_a_perturbed_square_is_not_a_repeated_factor(gl_renderer):
    s = Surface("(x^2+y^2+z^2-1)^2-0.01", radius=1.5)
    check(gl_renderer, s, default_view(s))


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
def test_scaled_copies_give_the_same_picture(gl_renderer, scale):
    """Kummer scaled by 1e-3 and 1e3 (coefficients spanning 1e-12 to 1e12): same hit map as at
    scale 1 (>= 99.5%) and depths that scale with it (median within 1e-5 of the radius)."""
    preset = presets.get("kummer")
    eq = preset.equation.replace("x", "(x/s)").replace("y", "(y/s)").replace("z", "(z/s)")
    s = Surface(eq, {"mu": 1.5, "s": scale}, radius=2.0 * scale)
    cam = Camera((6.0 * scale, -4.0 * scale, 4.0 * scale), width=64, height=64)
    depth, _ = check(gl_renderer, s, cam)
    unit = Surface(preset.equation, {"mu": 1.5}, radius=2.0)
    _, unit_depth, _ = gl_renderer.render(unit, Camera((6.0, -4.0, 4.0), width=64, height=64),
                                          generator.make_key(4))  # fmt: skip
    assert np.mean(np.isfinite(depth) == np.isfinite(unit_depth)) >= 0.995
    both = np.isfinite(depth) & np.isfinite(unit_depth)
    assert np.median(np.abs(depth[both] / scale - unit_depth[both])) / 2.0 <= 1e-5


def test_coefficients_spanning_many_orders_of_magnitude(gl_renderer):
    s = Surface("2000*x^4*y^2+x^2+y^2+z^2-0.8+0.001*z^5", radius=1.2)
    check(gl_renderer, s, default_view(s))


LOW_DEGREE = [("x+2*y-z-0.1", 1.0, "box"), ("x^2+y^2-z^2-0.1", 1.0, "sphere"), ("x^2+y^2-0.5", 1.0, "box")]


@pytest.mark.parametrize("equation, radius, clip", LOW_DEGREE)
def test_degree_one_and_two_and_surfaces_reaching_outside_the_volume(gl_renderer, equation, radius, clip):
    s = Surface(equation, radius=radius, clip=clip)
    check(gl_renderer, s, default_view(s), max_isolated=0)


def test_camera_inside_the_volume_among_the_nodes(gl_renderer):
    s = presets.get("dervish").surface()
    cam = Camera((0.5, -0.3, 0.2), target=(3.0, 1.0, 0.5), fov=80, width=SIZE, height=SIZE)
    check(gl_renderer, s, cam)
