"""The one accuracy measure (core/compare.py) against renderers broken on purpose: the float64
reference itself with a tenth of its hits moved to the next root behind, or missed."""

import numpy as np

from addon.core import compare, presets, reference
from addon.core.camera import Camera


def _view(name, size=48):
    p = presets.get(name)
    s = p.surface()
    direction = np.array(p.camera) / np.linalg.norm(p.camera)
    cam = Camera(tuple(direction * np.sqrt(17.0) * s.radius), width=size, height=size)
    return s, cam, reference.render(s.monomials, cam, s.radius, s.clip)


def _second_roots(s, cam, ref):
    """The next root behind each hit (NaN where there is none), cast from just past the first."""
    starts, dirs = cam.rays()
    past = np.where(ref.hit, ref.depth, 0.0)[..., None] + 1e-4 * s.radius
    behind = reference.cast(s.monomials, starts + past * dirs, dirs, s.radius, s.clip)
    return np.where(ref.hit, past[..., 0] + behind.depth, np.nan)


def test_the_reference_itself_passes():
    s, _, ref = _view("torus")
    verdict = compare.judge(ref.depth.astype(np.float32), ref, s.radius)
    assert verdict.passes() and verdict.wrong == 0


def test_the_farther_root_on_a_tenth_of_the_hits_fails():
    """Kummer's quartic: on a tenth of the hit pixels (seeded), the root behind the first."""
    s, cam, ref = _view("kummer")
    second = _second_roots(s, cam, ref)
    rng = np.random.default_rng(0)
    chosen = ref.hit & (rng.random(ref.hit.shape) < 0.1) & np.isfinite(second)
    assert chosen.sum() > 0.05 * ref.hit.sum()
    broken = np.where(chosen, second, ref.depth)
    verdict = compare.judge(broken, ref, s.radius)
    assert not verdict.passes(), str(verdict)
    assert verdict.hit_miss == 0  # hit/miss alone, the old measure, could not see it


def test_a_tenth_of_a_small_surfaces_hits_missed_fails():
    """Shares count the rays that enter the volume, not the whole picture: a sphere of radius
    0.3 R seen from sqrt(17) R covers a few percent of the picture."""
    s = presets.get("sphere").surface()
    cam = Camera((3.0 * s.radius, -2.0 * s.radius, 2.0 * s.radius), width=48, height=48)
    from addon.core.surface import Surface

    small = Surface(f"x^2+y^2+z^2-{(0.3 * s.radius) ** 2}", radius=s.radius)
    ref = reference.render(small.monomials, cam, small.radius, small.clip)
    rng = np.random.default_rng(1)
    dropped = ref.hit & (rng.random(ref.hit.shape) < 0.1)
    broken = np.where(dropped, np.nan, ref.depth)
    assert np.mean(np.isfinite(broken) == ref.hit) > 0.995  # over the whole picture: unseen
    assert not compare.judge(broken, ref, small.radius).passes()
