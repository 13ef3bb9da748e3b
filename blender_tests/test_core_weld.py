"""Short edges collapsed (core/weld.py): vertices at one point made one, the mesh kept a manifold."""

import numpy as np
import pytest
from test_core_mesh import assert_closed, edge_counts, preset_surface

from addon.core import weld
from addon.core.mesh import bake
from addon.core.surface import Surface


def _corners_apart(mesh, radius):
    """The least distance between two corners of one triangle, in units of radius."""
    c = mesh.vertices[mesh.triangles]
    gaps = [np.linalg.norm(c[:, a] - c[:, b], axis=1) for a, b in ((0, 1), (1, 2), (2, 0))]
    return float(np.min(gaps)) / radius


@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
@pytest.mark.parametrize(
    "surface, n",
    [
        (preset_surface("sphere"), 48),
        (Surface("x^2+y^2+z^2-1", {}, 1.5, "box"), 48),
        (preset_surface("torus"), 128),
        (preset_surface("plane"), 48),
    ],
    ids=["sphere_in_ball", "sphere_in_box", "torus", "plane"],
)
def test_no_triangle_has_two_corners_at_one_point(surface, n, solid):
    """Newton takes crossings along their gradient lines, radially onto a sphere: the unit
    sphere at N = 48 had 190 triangles with two corners within 1e-12 R of each other (104 to
    the bit), the torus 888 at N = 128, the plane x + y + z = 0.5 72. Now no triangle's corners
    are within weld.WELD (3e-7 R); the mesh is closed (solid) or closed up to the boundary, and for the
    sphere every surface vertex is on it (closed form)."""
    mesh = bake(surface, n, solid)
    assert _corners_apart(mesh, surface.radius) > weld.WELD
    assert_closed(surface, mesh, solid)
    if surface.equation == "x^2+y^2+z^2-1":
        r = np.linalg.norm(mesh.vertices[mesh.triangles[~mesh.cap].ravel()], axis=1)
        assert np.max(np.abs(r - 1.0)) <= 1e-12


def test_no_triangle_has_two_corners_at_one_point_of_blender_s_float32_mesh():
    """Blender keeps a mesh's coordinates in float32, and STL writes them so: two corners less
    than sqrt(3) float32 steps apart (2.1e-7 R at R) may round to one point, a triangle with no
    area there (a degenerate facet to a slicer). The Labs septic's solid at N = 128 had 8 such
    (edges down to 4.5e-12 R). Now every triangle's corners are three points in float32 (numpy's
    rounding, Blender's), and the solid is closed."""
    surface = preset_surface("labs_septic")
    mesh = bake(surface, 128, True)
    c = mesh.vertices.astype(np.float32)[mesh.triangles]
    same = [np.all(c[:, a] == c[:, b], axis=1) for a, b in ((0, 1), (1, 2), (2, 0))]
    assert not np.any(same)
    assert_closed(surface, mesh, True)


def _split_pole_octahedron(gap):
    """An octahedron whose north pole is two vertices `gap` apart joined by an edge: six
    triangles round that edge (two on it), closed and oriented outward."""
    equator = [[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]]
    q = np.array([[0, 0, 1], [gap, 0, 1], *equator, [0, 0, -1]], float)
    a, b, e0, e1, e2, e3, s = range(7)
    tris = [(a, e0, e1), (a, e1, e2), (a, e2, b), (b, e2, e3), (b, e3, e0), (b, e0, a)]
    tris += [(s, e1, e0), (s, e2, e1), (s, e3, e2), (s, e0, e3)]
    return q, np.array(tris)


def test_a_short_edge_is_collapsed_and_its_two_triangles_dropped():
    q, tris = _split_pole_octahedron(1e-14)
    label = weld.survivors(q, tris, np.array([1]), np.zeros(len(q), bool))  # a node's vertex stays
    assert label.tolist() == [1, 1, 2, 3, 4, 5, 6]
    out = label[tris]
    kept = out[(out[:, 0] != out[:, 1]) & (out[:, 1] != out[:, 2]) & (out[:, 0] != out[:, 2])]
    assert len(kept) == 8 and set(kept.ravel().tolist()) == {1, 2, 3, 4, 5, 6}
    assert set(edge_counts(kept)[1].tolist()) == {2}  # the octahedron, closed


def test_an_edge_longer_than_the_weld_stays():
    q, tris = _split_pole_octahedron(2 * weld.WELD)
    label = weld.survivors(q, tris, np.zeros(0, int), np.zeros(len(q), bool))
    assert np.array_equal(label, np.arange(len(q)))


def _around(tris):
    around = {}
    for t, corners in enumerate(tris):
        for v in corners:
            around.setdefault(v, set()).add(t)
    return around


def test_an_edge_whose_collapse_would_pinch_the_mesh_is_not_collapsed():
    """Ends a, b of a short edge that both neighbour c outside the edge's own triangles (the
    collapse would make their edges to c one edge of four triangles), or that are both on the
    border where the edge between them is not (it would pinch the border in a vertex); the
    octahedron's split pole collapses."""
    a, b, c, x, y, z, w = range(7)
    tris = [[a, b, x], [b, a, y], [a, c, z], [c, b, w]]
    assert not weld._link_holds(tris, _around(tris), a, b)
    assert not weld._link_holds(tris[:2], _around(tris[:2]), a, b)
    _, pole = _split_pole_octahedron(1e-14)
    pole = pole.tolist()
    assert weld._link_holds(pole, _around(pole), 0, 1)


def test_a_cap_triangle_with_a_welded_corner_keeps_the_face_s_normal():
    """2yz + 2y + xz = 5 in the box of radius 2 at N = 48, solid (found by a fuzz of random
    polynomials): a surface vertex 1e-13 R inside the face z = 2 was welded into the cap's corner
    beside it, and the cap triangle, whose corners no longer all held z at 1, got a normal of
    length 0. Every corner normal is a unit vector, each cap triangle's the outward axis of the
    face it lies on (closed form)."""
    surface = Surface("2*y*z+2*y+x*z-5", {}, 2.0, "box")
    mesh = bake(surface, 48, True)
    assert np.allclose(np.linalg.norm(mesh.normals, axis=-1), 1.0, atol=1e-6)
    corners = mesh.vertices[mesh.triangles[mesh.cap]] / surface.radius
    axis = np.argmax(np.abs(corners.mean(axis=1)), axis=1)
    expected = np.zeros((len(axis), 3))
    expected[np.arange(len(axis)), axis] = np.sign(corners.mean(axis=1)[np.arange(len(axis)), axis])
    assert np.allclose(np.abs(corners[np.arange(len(axis)), :, axis]), 1.0, atol=1e-12)
    assert np.array_equal(mesh.normals[mesh.cap], np.broadcast_to(expected[:, None], (len(axis), 3, 3)))
