"""f's symmetries (core/symmetry.py), and the singular points their images give the search."""

import numpy as np
import pytest
from test_core_mesh import preset_surface

from addon.core import presets
from addon.core.mesh import bake
from addon.core.polynomial import value_and_gradient
from addon.core.surface import Surface
from addon.core.symmetry import symmetries


@pytest.mark.parametrize(
    "surface, order",
    [
        (Surface("x^4+y^4+z^4-1", {}, 1.0, "sphere"), 48),  # the cube's group, reflections too
        (preset_surface("endrass_octic"), 32),  # the octagon's dihedral group, and z -> -z
        (preset_surface("labs_septic"), 14),  # the heptagon's dihedral group
        (preset_surface("kummer"), 8),  # a quarter turn about z with z -> -z, and x -> -x
        (Surface("x^2+y^3+z-0.2", {}, 1.0, "sphere"), 2),  # x -> -x only
        (Surface("x^4-y^3*z+2*x*y*z-z^2+0.3*y-0.1", {}, 1.0, "box"), 1),
    ],
    ids=["quartic_cube", "endrass", "labs", "kummer", "one_mirror", "none"],
)
def test_the_symmetries_found_are_the_surface_s_group(surface, order):
    """The group's order by the closed forms of these surfaces' symmetries; each map orthogonal
    and keeping f at other points of the ball to rounding."""
    mono = surface.normalized_monomials()
    maps = symmetries(mono)
    assert len(maps) + 1 == order
    if len(maps):
        assert np.allclose(np.einsum("gji,gjk->gik", maps, maps), np.eye(3), atol=1e-12)
        p = np.random.default_rng(7).uniform(-0.6, 0.6, (50, 3))
        f = value_and_gradient(mono, p, False)[0]
        for m in maps:
            assert np.allclose(value_and_gradient(mono, p @ m.T, False)[0], f, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("n", [64, 96])
def test_a_node_the_search_misses_is_found_from_its_symmetric_partners(n):
    """Endrass's four flat cones at (+-0.127, +-0.127, 0) R: the seeds beside them lie three cells
    off, and Newton from there went to a neighbour, at N = 64 and 96 (140 of 144 found). Their
    partners under the octagon's quarter turn, (+-0.18, 0, 0) and (0, +-0.18, 0), are found, and
    their images give the four: all 144 of the preset's count (Newton from 60000 random starts)
    are found, the four made vertices at both sizes, and at N = 96 all 144."""
    surface = preset_surface("endrass_octic")
    count = presets.get("endrass_octic").facts["singular_points"]
    mesh = bake(surface, n)
    assert mesh.stats["singular_points_found"] == count
    diagonal = np.abs(np.abs(mesh.vertices[mesh.nodes]) / surface.radius - [0.1269, 0.1269, 0.0])
    assert np.sum(np.all(diagonal < 1e-4, axis=1)) == 4  # the four, made vertices
    if n == 96:
        assert len(mesh.nodes) == count
