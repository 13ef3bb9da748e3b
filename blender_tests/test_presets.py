"""The preset library: facts checked numerically, every preset drawn against the reference."""

import numpy as np
import pytest

from addon.core import presets, reference
from addon.core.camera import Camera
from addon.core.singular import singular_points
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
    """Newton on grad f = 0 from random starts in the volume, f = 0 checked, duplicates merged."""
    p = presets.get(name)
    s = p.surface()
    starts = int(p.facts.get("singular_starts", 20000))
    found = singular_points(s.monomials, s.radius, s.clip, starts=starts)
    assert len(found) == p.facts["singular_points"]


@pytest.mark.parametrize("name", ALL)
def test_every_preset_draws_like_the_reference(gl_renderer, name):
    p = presets.get(name)
    s = p.surface()
    direction = np.array(p.camera) / np.linalg.norm(p.camera)
    cam = Camera(tuple(direction * np.sqrt(17.0) * s.radius), width=48, height=48)
    _, depth, _ = gl_renderer.render(s, cam, generator.make_key(s.degree))
    ref = reference.render(s.monomials, cam, s.radius, s.clip)
    ok = ~ref.ambiguous
    assert np.mean((np.isfinite(depth) == ref.hit)[ok]) >= 0.995
