"""The preset library: facts checked numerically, every preset drawn against the reference."""

import numpy as np
import pytest

from addon.core import compare, frustum, presets, reference
from addon.core.camera import Camera
from addon.core.singular import points_at_infinity, singular_points
from addon.shadergen import generator

ALL = sorted(presets.all_presets())
WITH_COUNTS = [n for n in ALL if "singular_points" in presets.get(n).facts]


def test_library_has_the_reference_surfaces_and_teaching_ones():
    required = set(
        "sphere torus cayley_cubic clebsch_cubic dingdong kummer steiner_roman tanglecube goursat chair "
        "seed_quartic kiss togliatti dervish quintic_15_cusps barth_sextic barth_sextic_cusps heart zitrus "
        "labs_septic endrass_octic chmutov_octic barth_decic sarti_dodecic plane cylinder cone "
        "hyperboloid_one_sheet hyperboloid_two_sheets whitney_umbrella cross_cap".split()
    )
    assert required <= set(ALL) and len(ALL) >= 30


@pytest.mark.parametrize("name", ALL)
def test_preset_file_is_complete_and_its_equation_expands(name):
    p = presets.get(name)
    assert p.title and p.description and p.source and p.group in {"Basics", "Classics", "Records", "Fantasy"}
    assert p.radius > 0 and p.clip in ("sphere", "box") and len(p.camera) == 3
    for spec in p.params.values():
        assert spec.min <= spec.value <= spec.max
    assert 1 <= p.surface().degree <= 24


@pytest.mark.parametrize("name", WITH_COUNTS)
def test_claimed_singular_point_count_is_found_numerically(name):
    """Newton on grad f = 0 from random starts in the volume, f = 0 checked, duplicates merged.
    An independent truth where the preset states the literature's count for projective space
    (Barth's 65 and 345, Endrass' 168, ...) and all affine nodes lie in the volume: the nodes
    found plus those on the plane at infinity (a second method: grad f_d = f_(d-1) = 0 on the
    sphere of directions) make that count."""
    p = presets.get(name)
    s = p.surface()
    starts = int(p.facts.get("singular_starts", 20000))
    found = singular_points(s.monomials, s.radius, s.clip, starts=starts)
    assert len(found) == p.facts["singular_points"]
    if "projective_nodes" in p.facts:
        assert len(found) + len(points_at_infinity(s.monomials)) == p.facts["projective_nodes"]


def preset_views(preset, size=48):
    """The preset's own camera and two more, seeded by its name: a perspective one from a random
    direction and an orthographic one from another, all at sqrt(17) R."""
    r = preset.radius
    rng = np.random.default_rng(sum(map(ord, preset.name)))
    own = np.array(preset.camera, float)
    directions = [own, rng.normal(size=3), rng.normal(size=3)]
    for k, d in enumerate(directions):
        eye = tuple(d / np.linalg.norm(d) * np.sqrt(17.0) * r)
        yield Camera(eye, width=size, height=size, ortho_height=2.4 * r if k == 2 else None)


# The heart is a cubed ellipsoid perturbed, (x^2 + 9/4 y^2 + z^2 - 1)^3 - ..., so its roots are
# nearly triple wherever the perturbation is small: float32 places a triple root within about
# eps^(1/3) ~ 5e-3 of its scale. Measured: 8 of 847 rays off by 1.1-1.7e-3 R in one view.
DEPTH_TOLERANCE = {"heart": 1e-2}


def judged(name, depth, cam):
    """compare.judge with the preset's depth tolerance."""
    s = presets.get(name).surface()
    tolerance = DEPTH_TOLERANCE.get(name, compare.DEPTH_TOLERANCE)
    verdict = compare.judge(depth, reference.render(s.monomials, cam, s.radius, s.clip), s.radius, tolerance)
    return verdict, verdict.passes(tail=tolerance)


@pytest.mark.parametrize("name", ALL)
def test_every_preset_draws_like_the_reference_from_three_directions(gl_renderer, name):
    """compare.judge in each view: <= 0.5% of the entering rays wrong (hit/miss, or depth off by
    more than 1e-3 R, the heart 1e-2 R), p99 depth error within that tolerance."""
    s = presets.get(name).surface()
    for cam in preset_views(presets.get(name)):
        _, depth, _ = gl_renderer.render(s, cam, generator.make_key(s.degree))
        verdict, ok = judged(name, depth, cam)
        assert ok, (cam.eye, str(verdict))


@pytest.mark.parametrize("name", ALL)
def test_the_volumes_form_draws_every_preset_like_the_reference(gl_renderer, name):
    """View rays read the frustum form, but shadow rays, transparency layers and the `aa`
    effect's samples read the volume's form (its blossom, the fan, the inner ball): drawn with it
    alone (FRUSTUM=0) from the preset's own camera, the same verdict."""
    s = presets.get(name).surface()
    cam = next(iter(preset_views(presets.get(name))))
    _, depth, _ = gl_renderer.render(s, cam, generator.make_key(s.degree, FRUSTUM=frustum.NEVER))
    verdict, ok = judged(name, depth, cam)
    assert ok, str(verdict)
