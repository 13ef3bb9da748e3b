"""The patches (core/patches.py): regions the lattice is too coarse for, meshed again finer and
zipped in. The zip and the loop count are checked against closed forms: polygons' areas by the
shoelace formula, and the curves planes, cylinders and spheres meet a sphere in."""

import numpy as np
import pytest

from addon.core.patches import _sphere_loops, _zip


@pytest.mark.parametrize("m, k, turn", [(7, 12, 0.0), (12, 7, 0.4), (5, 5, 2.5), (9, 30, 1.0)])
def test_a_band_zipped_between_two_loops_tiles_the_annulus_between_them(m, k, turn):
    """patches._zip between an outer loop of m points on a circle of radius 2 and an inner one of
    k on radius 1 (both counter-clockwise, the inner turned), on the plane f = z: m + k
    triangles, each of the outer loop's edges used once forward and each of the inner's once
    backward (as the triangles beside them use them the other way), every other edge twice,
    every triangle facing +z (grad f), and their areas summing to the area between the two
    polygons (shoelace formula): the band covers the annulus once, with no fold or overlap."""
    mono = np.zeros((2, 2, 2))
    mono[0, 0, 1] = 1.0  # f = z
    outer = [(2 * np.cos(2 * np.pi * i / m), 2 * np.sin(2 * np.pi * i / m), 0.0) for i in range(m)]
    inner = [(np.cos(2 * np.pi * j / k + turn), np.sin(2 * np.pi * j / k + turn), 0.0) for j in range(k)]
    p = np.array(outer + inner)
    a, b = np.arange(m), m + np.arange(k)
    band = _zip(mono, a, b, p)
    assert band.shape == (m + k, 3)
    directed = {(int(t[i]), int(t[(i + 1) % 3])) for t in band for i in range(3)}
    assert all((int(a[i]), int(a[(i + 1) % m])) in directed for i in range(m))
    assert all((int(b[(j + 1) % k]), int(b[j])) in directed for j in range(k))
    edges = np.sort(np.concatenate([band[:, [0, 1]], band[:, [1, 2]], band[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert counts.sum() == 3 * (m + k) and np.all(counts <= 2) and np.sum(counts == 1) == m + k
    c = p[band]
    normal_z = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])[:, 2]
    assert np.all(normal_z > 0)

    def shoelace(v):
        return 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])

    assert np.isclose(0.5 * normal_z.sum(), shoelace(p[a]) - shoelace(p[b]), rtol=1e-12)


def _quadric(coefficients):
    """Dense monomials (3, 3, 3) from {(i, j, k): c} (x^i y^j z^k)."""
    mono = np.zeros((3, 3, 3))
    for key, c in coefficients.items():
        mono[key] = c
    return mono


@pytest.mark.parametrize(
    "surface, loops",
    [
        ({(0, 0, 1): 1.0}, 1),  # the plane z = 0 through the centre: one great circle
        ({(0, 0, 2): 1.0, (0, 0, 0): -0.25}, 2),  # z = +-0.5: two circles
        ({(2, 0, 0): 1.0, (0, 2, 0): 1.0, (0, 0, 0): -0.09}, 2),  # a cylinder of radius 0.3: two
        ({(2, 0, 0): 1.0, (0, 2, 0): 1.0, (0, 0, 2): 1.0, (0, 0, 0): -0.25}, 0),  # a sphere inside
        ({(2, 0, 0): 1.0, (0, 2, 0): 1.0, (0, 0, 2): 1.0, (0, 0, 0): -4.0}, 0),  # one outside
    ],
    ids=["plane", "two_planes", "cylinder", "sphere_inside", "sphere_outside"],
)
@pytest.mark.parametrize("spacing", [0.05, 0.02])
def test_the_loops_a_surface_meets_a_sphere_in_are_counted(surface, loops, spacing):
    """patches._sphere_loops on the unit sphere about the origin, by the closed forms: a plane
    through it meets it in one great circle, two parallel planes or a cylinder across it in two,
    a sphere inside or outside it in none; and so off the origin, scaled."""
    mono = _quadric(surface)
    assert _sphere_loops(mono, np.zeros(3), 1.0, spacing) == loops
    from addon.core.polynomial import translated

    shifted = translated(mono, np.array([-0.3, 0.2, 0.1]), 1.0)  # f(p - c) about c, radius 2
    scaled = translated(shifted, np.zeros(3), 0.5)
    assert _sphere_loops(scaled, np.array([0.6, -0.4, -0.2]), 2.0, 2 * spacing) == loops


def test_a_bake_yields_after_each_patch_so_that_a_host_may_cancel_there():
    """Sarti's dodecic at N = 64 patches one region, round its centre (its 24 nodes two cells
    apart there): the bake's generator yields after it, between the joins' 0.93 and the
    patches' end at 0.95 (so a host's Esc stops the bake between regions), its progress never
    going back."""
    from addon.core import presets
    from addon.core.mesh import bake_steps

    seen = list(bake_steps(presets.get("sarti_dodecic").surface(), 64))
    assert all(b >= a for a, b in zip(seen, seen[1:], strict=False))
    assert sum(0.93 < p <= 0.95 for p in seen) == 2  # one region, and the step's own end


def test_a_patch_about_a_node_left_finds_that_node_at_its_centre():
    """A region of one point left is centred on it, where f is float64's rounding (3e-14 at one
    of Endrass's nodes) and, in f's Taylor form there, the only term: the patch's own search,
    which compares f with its terms' size, took no point there, even on lattices four and eight
    times finer. With that rounding dropped (patches._taylor_form) the patch's bake finds the
    node at its centre, the origin of its own frame, and makes it a vertex."""
    from addon.core import presets
    from addon.core.mesh import surface_steps
    from addon.core.patches import _taylor_form
    from addon.core.polygonize import run
    from addon.core.polynomial import value_and_gradient
    from addon.core.singular import refine

    mono = presets.get("endrass_octic").surface().normalized_monomials()
    start = np.array([[-0.2538, -0.1051, -0.1269]])
    node = refine(mono, 1.0, "sphere", start, 30, 1e-6, reach=0.05, basin=1e-4)[0]
    assert value_and_gradient(mono, node[None], False)[0][0] != 0.0  # the rounding at issue
    q, _, _, _, nodes, _ = run(surface_steps(_taylor_form(mono, node, 4 / 64), 16, "sphere", patched=False))
    assert len(nodes) == 1 and np.linalg.norm(q[nodes[0]]) < 1e-9
