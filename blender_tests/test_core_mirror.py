"""Surfaces kept by flips of coordinates (and a swap of two with the third flipped), marched in
one part of the lattice and mirrored (core/mirror.py), judged by the whole lattice marched
directly, by Horner's f at the maps' images, and by the maps themselves."""

import numpy as np
import pytest

from addon.core import mesh as mesh_module
from addon.core import polygonize, presets
from addon.core.lattice_values import LatticeValues
from addon.core.marching_cubes import CORNERS
from addon.core.mesh import bake
from addon.core.mirror import mirrors
from addon.core.node_search import find_singular
from addon.core.polynomial import value_and_gradient
from addon.core.project import folded
from addon.core.singular import ROUNDING, term_size
from addon.core.surface import Surface


def march(surface, n, solid=False, mirror=True, monkeypatch=None):
    mono = surface.normalized_monomials()
    if not mirror:
        monkeypatch.setattr(polygonize, "mirrors", lambda m, n: None)
    try:
        return polygonize.polygonize(mono, n, surface.clip, solid)
    finally:
        if not mirror:
            monkeypatch.undo()


@pytest.mark.parametrize(
    "equation, halved, swap",
    [
        ("x^2+y^2+z^2-1", (0, 1, 2), None),
        ("x^3+y^2+z^2-0.5", (1, 2), None),
        ("x*y+z^2-0.1", (2,), None),  # (y, x, -z) keeps it too, but z is flipped already
        ("x*y*z-0.01", None, None),
        ("x^2*z-y^2*z+x^2+y^2+z^2-1", (0, 1, 2), (0, 1, 2)),  # odd in z, kept by (y, x, -z)
        ("x*z-y*z+x^2+y^2+z^2-0.5", (2,), (0, 1, 2)),  # no flip, the swap alone
        ("x^4+y^4+z^4-x^2-y^2-z^2+0.3", (0, 1, 2), None),
    ],
)
def test_the_maps_are_the_flips_f_is_even_in_and_a_swap_with_a_flip_that_keeps_it(equation, halved, swap):
    mono = Surface(equation, {}, 1.0, "sphere").normalized_monomials()
    maps = mirrors(mono, 48)
    assert (maps and maps.halved) == halved and (maps and maps.swap) == swap
    assert mirrors(mono, 47) is None  # an odd lattice's mid-plane runs through cells
    if maps is not None:  # each map keeps f (Horner's, at random points)
        p = np.random.default_rng(1).uniform(-1, 1, (50, 3))
        f = value_and_gradient(mono, p, False)[0]
        for m in range(len(maps.perms)):
            assert np.allclose(value_and_gradient(mono, maps.apply(p, m), False)[0], f, atol=1e-12)
        assert len(maps.perms) == 2 ** len(halved)


def test_kummers_quartic_is_marched_in_an_eighth_by_its_flips_of_x_and_y_and_y_x_minus_z():
    mono = presets.get("kummer").surface().normalized_monomials()
    maps = mirrors(mono, 32)
    assert maps.halved == (0, 1, 2) and maps.swap == (0, 1, 2) and len(maps.perms) == 8
    assert polygonize.polygonize(mono, 32, "sphere")[2]["mirrored_axes"] == "xyz"


@pytest.mark.parametrize(
    "equation", ["x^2+y^2+z^2-1", "x^2*z-y^2*z+x^2+y^2+z^2-1", "x*z-y*z+x^2+y^2+z^2-0.5"]
)
def test_an_image_key_names_the_edge_and_the_cell_the_map_takes_them_to(equation):
    maps = mirrors(Surface(equation, {}, 1.0, "sphere").normalized_monomials(), 12)
    lattice = polygonize.Lattice(12, "sphere")
    rng = np.random.default_rng(3)
    a = rng.integers(0, 12, (50, 3))
    step = np.eye(3, dtype=int)[rng.integers(0, 3, 50)]
    keys = lattice.edge_keys(lattice.ids(a), lattice.ids(a + step))
    cells = rng.integers(0, 12, (20, 3))
    both = np.concatenate([keys, lattice.centre_keys(lattice.ids(cells))])
    for m in range(len(maps.perms)):
        images = maps.image_keys(lattice, both, m)
        ua, ub = lattice.edge_ends(images[:50])
        wa, wb = maps.apply(lattice.u(a), m), maps.apply(lattice.u(a + step), m)  # in either order
        forward = np.all(np.isclose(ua, wa), axis=1) & np.all(np.isclose(ub, wb), axis=1)
        backward = np.all(np.isclose(ua, wb), axis=1) & np.all(np.isclose(ub, wa), axis=1)
        assert np.all(forward | backward)
        corner = lattice.ijk(images[50:] - lattice.points**2)  # a cell's image: its centre mapped
        assert np.allclose(lattice.u(corner + 0.5), maps.apply(lattice.u(cells + 0.5), m))


@pytest.mark.parametrize(
    "name, n", [("barth_sextic", 48), ("sarti_dodecic", 40), ("kummer", 48), ("sphere", 48)]
)
def test_the_mirrored_march_crosses_the_lattice_edges_the_whole_lattices_march_does(name, n, monkeypatch):
    """The direct march over every cell is the truth: the same crossed edges, but where an end's f
    is float64's rounding of 0 (the sphere through lattice points), whose sign the direct march
    reads anew at each image and the mirrored one once."""
    surface = presets.get(name).surface()
    mirrored, lattice, stats = march(surface, n)
    direct, _, whole = march(surface, n, mirror=False, monkeypatch=monkeypatch)
    assert stats["cells_visited"] * 2 ** len(stats["mirrored_axes"]) <= whole["cells_visited"] + 1
    assert len(stats["mirrored_axes"]) == 3
    differ = np.setxor1d(mirrored.keys, direct.keys)
    centre = lattice.is_centre(differ)
    ends = np.stack(lattice.edge_ends(differ[~centre]), axis=1)  # (E, 2, 3)
    corners = lattice.u(lattice.ijk(differ[centre] - lattice.points**2)[:, None] + CORNERS[None])
    for points in (ends, corners):  # each differing edge, and each differing cell, has a 0 of f
        assert _has_a_rounded_zero(surface, points)
    if name != "sphere":  # which passes through lattice points: 380 of its 6294 keys at N = 48
        assert len(differ) <= 0.01 * len(direct.keys)


def _has_a_rounded_zero(surface, points):
    """Whether each row of points (K, M, 3), cube coordinates, has one where f is float64's
    rounding of 0 (under 1000 times ROUNDING of its terms: Horner's sums, not the lattice's)."""
    flat = points.reshape(-1, 3)
    q = flat if surface.clip == "box" else flat * _kappa(flat)[:, None]
    mono = surface.normalized_monomials()
    f = value_and_gradient(mono, q, False)[0].reshape(points.shape[:2])
    size = term_size(mono, q).reshape(points.shape[:2])
    return bool(np.all(np.any(np.abs(f) <= 1e3 * ROUNDING * size, axis=1)))


def _kappa(u):
    return np.max(np.abs(u), axis=1) / np.maximum(np.linalg.norm(u, axis=1), 1e-300)


@pytest.mark.parametrize(
    "name, n, solid",
    [("barth_sextic", 40, False), ("kummer", 36, True), ("tanglecube", 32, True), ("kummer", 40, False)],
)
def test_a_mirrored_bake_is_its_own_image_under_each_map(name, n, solid):
    """Where every node is joined (the joins choose node by node: Sarti's dodecic at N = 32,
    260 of 440 joined, is not its own image after them, mirrored or not)."""
    surface = presets.get(name).surface()
    mesh = bake(surface, n, solid)
    maps = mirrors(surface.normalized_monomials(), n)
    assert mesh.stats["mirrored_axes"] == maps.axes_text()
    v = mesh.vertices / surface.radius
    for m in range(1, len(maps.perms)):
        image = maps.apply(v, m)
        nearest = np.concatenate([np.min(np.sum((image[s : s + 500, None] - v[None]) ** 2, axis=2), axis=1)
                                  for s in range(0, len(v), 500)])  # fmt: skip
        assert np.sqrt(nearest.max()) < 1e-9


@pytest.mark.parametrize("name", ["barth_sextic", "kummer"])
def test_lattice_values_read_a_point_and_its_images_alike(name):
    mono = presets.get(name).surface().normalized_monomials()
    lattice = polygonize.Lattice(20, "sphere")
    maps = mirrors(mono, 20)
    values = LatticeValues(mono, lattice, maps)
    ijk = np.random.default_rng(5).integers(0, 21, (200, 3))
    ijk[:60, 2] = 10  # on the plane z = 0, which Kummer's swap maps to itself
    for m in range(len(maps.perms)):
        assert np.array_equal(values.points(ijk), values.points(maps.image_points(ijk, m)))
    lower = np.array([[10, 10, 10], [10, 14, 10], [14, 10, 10], [12, 15, 14]])  # blocks of the marched part
    blocks = values.blocks(lower, (5, 5, 5))
    ids = lower[:, None, None, None, :] + np.stack(np.indices((5, 5, 5)), axis=-1)[None]
    assert np.array_equal(blocks.reshape(-1), values.points(ids.reshape(-1, 3)))


@pytest.mark.parametrize(
    "name, n, all_found",
    [
        ("chmutov_16", 48, False),
        ("sarti_dodecic", 48, False),
        ("kummer", 40, True),
        ("endrass_octic", 64, True),
    ],
)
def test_the_mirrored_search_finds_the_whole_searchs_singular_points(name, n, all_found, monkeypatch):
    """Newton from the seeds' sources in the marched part, its points mapped by each map
    (node_search.find_singular), against Newton from every seed, the maps unused. Seeds taken
    from the marched part's boxes alone missed 168 of Chmutov's 16-tic's 1260 at N = 48 (its
    boxes' faces are lattice planes, whose vertices a flip takes to the next box's). Isolated
    points only: on a curve of singular points (the heart's) Newton lands anywhere along it. Each
    is a point of f = 0 by Horner's f against its terms' size, and where the lattice shows them
    all, they are the preset's checked count (Newton from random starts, presets/*.toml)."""
    arguments = []

    def keep(*args):
        arguments.append(args)
        return find_singular(*args)

    monkeypatch.setattr(mesh_module, "find_singular", keep)
    surface = presets.get(name).surface()
    bake(surface, n)
    mono, q, grad, clip, cell, source, maps = arguments[0]
    assert maps is not None and np.all(source[source] == source)  # a source is its own
    mirrored = find_singular(mono, q, grad, clip, cell, source, maps)
    whole = find_singular(mono, q, grad, clip, cell)
    assert len(mirrored) == len(whole)
    for a, b in ((mirrored, whole), (whole, mirrored)):
        gap = np.min(np.linalg.norm(a[:, None] - b[None], axis=2), axis=1)
        assert gap.max() < 1e-9
    f = value_and_gradient(mono, mirrored, False)[0]
    assert np.all(np.abs(f) <= 1e-9 * term_size(mono, mirrored))
    if all_found:
        assert len(mirrored) == presets.get(name).facts["singular_points"]


@pytest.mark.parametrize(
    "name, n, solid", [("endrass_octic", 64, False), ("kummer", 40, False), ("sarti_dodecic", 48, True)]
)
def test_the_mirrored_unfold_leaves_folded_what_judging_every_triangle_finds(name, n, solid, monkeypatch):
    """mesh._unfold judges the marched part's triangles and gives each copy's its part
    triangle's verdict: against every surface triangle judged where it lies after the unfolding,
    the same, but where the triple product is float64's rounding of 0 (a sliver). The solid's
    cap comes after the copies and is not judged."""
    out = []

    def keep(mono, raw, lattice, q, grad):
        result = unfold(mono, raw, lattice, q, grad)
        out.append((raw.triangles[~raw.cap], raw, (result[0], result[1].copy(), result[2].copy())))
        return result  # the flips change triangles and q_rows in place

    unfold = mesh_module._unfold
    monkeypatch.setattr(mesh_module, "_unfold", keep)
    bake(presets.get(name).surface(), n, solid)
    surface, raw, (still, q_rows, grad_rows) = out[0]
    assert raw.part_triangles * len(raw.mirrors.perms) == len(surface)
    judged = np.flatnonzero(folded(q_rows, grad_rows, surface))
    assert len(still) % len(raw.mirrors.perms) == 0
    c = q_rows.T[surface]
    g = grad_rows.T[surface].sum(axis=1)
    product = np.einsum("ij,ij->i", np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]), g)
    scale = np.linalg.norm(c[:, 1] - c[:, 0], axis=1) * np.linalg.norm(c[:, 2] - c[:, 0], axis=1)
    scale *= np.linalg.norm(g, axis=1)
    differ = np.setxor1d(still, judged)
    assert np.all(np.abs(product[differ]) <= 1e-12 * scale[differ])
    maps, part = raw.mirrors, raw.part_triangles
    for m in range(1, len(maps.perms)):  # each copy's corners where its part triangle's map to
        copy = c[m * part : (m + 1) * part]
        image = maps.apply(c[:part].reshape(-1, 3), m).reshape(-1, 3, 3)
        assert np.abs((copy[:, [0, 2, 1]] if maps.reverses(m) else copy) - image).max() < 1e-12
