"""Lattice points on lines of singular points (core/zero_signs.py), judged by closed forms: the
Hessians of the cross cap, the seed quartic and others at points of their singular lines, each
triangle's area from its corners, and a lone line, where f has one sign all round."""

import numpy as np
import pytest
from test_core_mesh import assert_closed, preset_surface

from addon.core.lattice_values import LatticeValues
from addon.core.mesh import NothingToMesh, bake
from addon.core.polygonize import Lattice
from addon.core.polynomial import evaluate
from addon.core.surface import Surface
from addon.core.zero_signs import singular_and_negative


def _flat_triangles(mesh):
    """How many triangles have an area under 1e-6 of their longest edge's square: no normal,
    what a 3D print's checks call degenerate."""
    c = mesh.vertices[mesh.triangles]
    area = 0.5 * np.linalg.norm(np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0]), axis=1)
    longest = np.max(np.linalg.norm(c - np.roll(c, 1, axis=1), axis=2), axis=1)
    return int(np.sum(area <= 1e-6 * longest**2))


@pytest.mark.parametrize(
    "name, n, solid",
    [
        ("cross_cap", 48, False),
        ("cross_cap", 64, True),
        ("cross_cap", 128, False),
        ("seed_quartic", 40, False),
        ("seed_quartic", 48, True),
        ("seed_quartic", 80, False),
    ],
)
def test_no_triangle_is_left_flat_on_a_singular_line_through_lattice_points(name, n, solid):
    """The cross cap's lone segment of the z axis and the seed quartic's double lines pass
    through lattice points, where f is 0 or its rounding: those points took the wrong sign and
    left triangles with no area on the lines (the cross cap 126 at N = 48, 174 at 64, 348 at 128;
    the seed quartic 80 at N = 40, 67 at 48, 192 at 80). Now none, and the mesh stays closed."""
    surface = preset_surface(name)
    mesh = bake(surface, n, solid)
    assert _flat_triangles(mesh) == 0
    assert_closed(surface, mesh, solid)


CROSS_CAP = "4*x^2*(x^2+y^2+z^2+z)+y^2*(y^2+z^2-1)"


@pytest.mark.parametrize(
    "equation, point, singular, negative",
    [
        # on the axis: the Hessian diag(8 z (1 + z), 2 (z^2 - 1), 0)
        (CROSS_CAP, (0, 0, -0.5), True, True),  # diag(-2, -1.5, 0): the lone segment, f < 0 round it
        (CROSS_CAP, (0, 0, 0.5), True, False),  # diag(6, -1.5, 0): the double line
        (CROSS_CAP, (0, 0, -1.05), True, False),  # diag(0.42, 0.205, 0): a lone line with f > 0 round it
        ("-(x^2+y^2+z^2)", (0, 0, 0), True, True),  # an isolated point, f < 0 round it
        ("x^2+y^2+z^2", (0, 0, 0), True, False),
        ("x^2+y^2-z^2", (0, 0, 0), True, False),  # a node
        # the seed quartic's double line x = y, z = 0: H = [[8, -8, 0], [-8, 8, 0], [0, 0, -40]] at (1, 1, 0)
        ("x^4-2*x^2*y^2+y^4-2*x^2*z^2-2*y^2*z^2-16*z^2+z^4", (1, 1, 0), True, False),
        ("x^2-y^2*z", (0, 0, -0.5), True, False),  # Whitney's handle: diag(2, 1, 0)
        ("x^2+y^2+z^2-1", (1, 0, 0), False, False),  # a smooth point
        ("x^2+y^2+z^2-1", (0.5, 0, 0), False, False),  # off the surface
    ],
)
def test_a_singular_point_counts_negative_only_where_f_is_negative_all_round_it(
    equation, point, singular, negative
):
    c = Surface(equation, {}, 1.0, "sphere").monomials
    q = np.array([point], float)
    got_singular, got_negative = singular_and_negative(c, q, evaluate(c, q))
    assert got_singular.tolist() == [singular] and got_negative.tolist() == [negative]


@pytest.mark.parametrize("clip", ["box", "sphere"])
@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
def test_a_lone_line_alone_is_nothing_to_mesh(clip, solid):
    """f = -(y^2 + z^2) (x^2 + 1) is negative but on the x axis: no change of sign anywhere,
    no surface bounding anything, refused as a surface thinner than a cell. The axis's lattice
    points made a tube of 96 triangles with no area (the solid: the whole volume's cap with the
    tube inside it)."""
    with pytest.raises(NothingToMesh):
        bake(Surface("-(y^2+z^2)*(x^2+1)", {}, 1.0, clip), 16, solid)


def test_a_lone_line_s_points_read_negative_from_every_block_and_from_the_cap():
    """The sign at a singular lattice point is decided from the point alone: the x axis of
    f = -(y^2 + z^2) in the box, read from blocks of two sizes and, on the faces x = +-1, as the
    solid's cap reads them."""
    mono = Surface("-(y^2+z^2)", {}, 1.0, "box").normalized_monomials()
    values = LatticeValues(mono, Lattice(16, "box"))
    axis = np.column_stack([np.arange(17), np.full(17, 8), np.full(17, 8)])
    whole = values.blocks(np.array([[0, 4, 4]]), (17, 9, 9))[0, :, 4, 4]
    halves = values.blocks(np.array([[0, 8, 8], [8, 0, 0]]), (9, 9, 9))
    from_points = values.points(axis)
    assert np.all(whole < 0) and np.all(from_points < 0)
    assert np.array_equal(whole, from_points)
    assert np.array_equal(np.concatenate([halves[0, :, 0, 0], halves[1, 1:, 8, 8]]), from_points)
    assert values.points(np.array([[0, 8, 7], [16, 9, 8]])).max() < -1e-3  # beside it: f itself
