"""Surfaces even in coordinates, marched in one part of the lattice and mirrored (core/mirror.py),
judged by the whole lattice marched directly, by f's monomials, and by the reflections
themselves."""

import numpy as np
import pytest

from addon.core import polygonize, presets
from addon.core.lattice_values import LatticeValues
from addon.core.marching_cubes import CORNERS
from addon.core.mesh import bake
from addon.core.mirror import image_keys, mirror_axes
from addon.core.polynomial import value_and_gradient
from addon.core.singular import ROUNDING, term_size
from addon.core.surface import Surface


def march(surface, n, solid=False, mirror=True, monkeypatch=None):
    mono = surface.normalized_monomials()
    if not mirror:
        monkeypatch.setattr(polygonize, "mirror_axes", lambda m, n: ())
    try:
        return polygonize.polygonize(mono, n, surface.clip, solid)
    finally:
        if not mirror:
            monkeypatch.undo()


@pytest.mark.parametrize(
    "equation, axes",
    [
        ("x^2+y^2+z^2-1", (0, 1, 2)),
        ("x^3+y^2+z^2-0.5", (1, 2)),
        ("x*y+z^2-0.1", (2,)),
        ("x*y*z-0.01", ()),
        ("x^4+y^4+z^4-x^2-y^2-z^2+0.3", (0, 1, 2)),
    ],
)
def test_the_mirrored_axes_are_the_coordinates_every_monomial_has_an_even_power_of(equation, axes):
    mono = Surface(equation, {}, 1.0, "sphere").normalized_monomials()
    assert mirror_axes(mono, 48) == axes
    assert mirror_axes(mono, 47) == ()  # an odd lattice's mid-plane runs through cells


def test_kummers_quartic_is_even_in_x_and_y_only():
    assert (
        polygonize.polygonize(presets.get("kummer").surface().normalized_monomials(), 32, "sphere")[2][
            "mirrored_axes"
        ]
        == "xy"
    )


@pytest.mark.parametrize("flips", [(0,), (1,), (2,), (0, 1), (0, 1, 2)])
def test_an_image_key_names_the_mirrored_edge_and_mirroring_twice_gives_the_key_back(flips):
    lattice = polygonize.Lattice(12, "sphere")
    rng = np.random.default_rng(3)
    a = rng.integers(0, 12, (50, 3))
    step = np.eye(3, dtype=int)[rng.integers(0, 3, 50)]
    keys = lattice.edge_keys(lattice.ids(a), lattice.ids(a + step))
    cells = lattice.centre_keys(lattice.ids(rng.integers(0, 12, (20, 3))))
    both = np.concatenate([keys, cells])
    images = image_keys(lattice, both, flips)
    assert np.array_equal(image_keys(lattice, images, flips), both)
    ua, ub = lattice.edge_ends(images[:50])
    sign = np.ones(3)
    sign[list(flips)] = -1
    wa, wb = lattice.u(a) * sign, lattice.u(a + step) * sign  # the ends' images, in either order
    assert np.allclose(np.minimum(ua, ub), np.minimum(wa, wb)) and np.allclose(
        np.maximum(ua, ub), np.maximum(wa, wb)
    )
    corner = lattice.ijk(images[50:] - lattice.points**2)  # a cell's image: its centre mirrored
    centre = lattice.u(corner + 0.5)
    original = lattice.u(lattice.ijk(cells - lattice.points**2) + 0.5)
    assert np.allclose(centre, original * sign)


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
    assert len(stats["mirrored_axes"]) >= 2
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
    "name, n, solid", [("barth_sextic", 40, False), ("kummer", 36, True), ("tanglecube", 32, True)]
)
def test_a_mirrored_bake_is_its_own_image_in_each_mirrored_plane(name, n, solid):
    """Where every node is joined (the joins choose node by node: Sarti's dodecic at N = 32,
    260 of 440 joined, is not its own image after them, mirrored or not)."""
    surface = presets.get(name).surface()
    mesh = bake(surface, n, solid)
    axes = ["xyz".index(a) for a in mesh.stats["mirrored_axes"]]
    assert axes
    v = mesh.vertices / surface.radius
    for a in axes:
        image = v * np.where(np.arange(3) == a, -1.0, 1.0)
        nearest = np.concatenate([np.min(np.sum((image[s : s + 500, None] - v[None]) ** 2, axis=2), axis=1)
                                  for s in range(0, len(v), 500)])  # fmt: skip
        assert np.sqrt(nearest.max()) < 1e-9


def test_lattice_values_read_a_point_at_its_image_in_the_marched_part():
    surface = presets.get("barth_sextic").surface()
    lattice = polygonize.Lattice(20, "sphere")
    values = LatticeValues(surface.normalized_monomials(), lattice, (0, 1, 2))
    ijk = np.random.default_rng(5).integers(0, 21, (200, 3))
    assert np.array_equal(values.points(ijk), values.points(20 - ijk))
