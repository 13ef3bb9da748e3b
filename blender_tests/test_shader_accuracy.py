"""The moderngl renderer's depth maps against the float64 reference: compare.judge (<= 0.5% of
the entering rays wrong — hit/miss, or depth off by more than 1e-3 R — and p99.9 depth error
<= 1e-3 R at 256x256), and a median depth error <= 1e-5 R."""

import numpy as np
import pytest

from addon.core import compare, presets, reference
from addon.core.camera import Camera
from addon.shadergen import generator

SIZE = 256


def judged(renderer, surface, camera, root_finder=None):
    key = generator.make_key(surface.degree, root_finder)
    _, depth, _ = renderer.render(surface, camera, key)
    ref = reference.render(surface.monomials, camera, surface.radius, surface.clip)
    both = ~ref.ambiguous & np.isfinite(depth) & ref.hit
    err = np.abs(depth[both] - ref.depth[both]) / surface.radius
    return compare.judge(depth, ref, surface.radius), float(np.median(err)) if err.size else 0.0


def views(radius):
    yield "perspective", Camera((3 * radius, -2 * radius, 2 * radius), width=SIZE, height=SIZE)
    yield (
        "orthographic",
        Camera((3 * radius, -2 * radius, 2 * radius), ortho_height=2.2 * radius, width=SIZE, height=SIZE),
    )
    yield (
        "inside",
        Camera(
            (0.3 * radius, -0.2 * radius, 0.25 * radius),
            target=(radius, 0.1, 0),
            fov=80,
            width=SIZE,
            height=SIZE,
        ),
    )


CASES = [(name, clip) for name in ["sphere", "torus", "kummer", "dervish", "barth_sextic"]
         for clip in ["sphere", "box"]]  # fmt: skip


@pytest.mark.parametrize("name, clip", CASES)
def test_default_finder_matches_reference_in_every_view(gl_renderer, name, clip):
    preset = presets.get(name)
    surface = preset.surface()
    surface.clip = clip
    for view, camera in views(surface.radius):
        verdict, median = judged(gl_renderer, surface, camera)
        assert verdict.common > 500, (view, str(verdict))
        assert verdict.passes(), (view, str(verdict))
        assert median <= 1e-5, (view, median)


@pytest.mark.parametrize("name", ["torus", "dervish"])
def test_seed_finder_matches_reference(gl_renderer, name):
    surface = presets.get(name).surface()
    camera = Camera((3 * surface.radius, -2 * surface.radius, 2 * surface.radius), width=SIZE, height=SIZE)
    verdict, median = judged(gl_renderer, surface, camera, "seed")
    assert verdict.passes() and median <= 1e-5, str(verdict)
