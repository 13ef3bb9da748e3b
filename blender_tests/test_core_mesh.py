"""The exact mesh (core/mesh.py), judged by truths from outside the mesher: f evaluated by Horner
with finite-difference gradients, the literature's node counts and Cayley's closed-form nodes,
closed-form areas and volumes, and Monte Carlo volumes of {f <= 0}."""

import gc

import numpy as np
import pytest

from addon.core import presets
from addon.core.mesh import bake, max_distance, nodes_made_vertices
from addon.core.parser import EquationError
from addon.core.polynomial import evaluate
from addon.core.singular import singular_points
from addon.core.surface import Surface


def preset_surface(name, **changes):
    p = presets.get(name)
    values = dict(radius=p.radius, clip=p.clip) | changes
    return Surface(p.equation, p.param_values(), values["radius"], values["clip"])


def gradient(surface, points, h=1e-6):
    """Central differences of Horner's f: independent of the mesher's own gradient."""
    scale = h * surface.radius
    c = surface.monomials
    return np.stack(
        [
            (evaluate(c, points + scale * e) - evaluate(c, points - scale * e)) / (2 * scale)
            for e in np.eye(3)
        ],
        1,
    )


def on_boundary(surface, points, tol=1e-12):
    r = surface.radius
    if surface.clip == "box":
        return np.abs(np.max(np.abs(points), axis=1) - r) <= tol * r
    return np.abs(np.linalg.norm(points, axis=1) - r) <= tol * r


def edge_counts(triangles):
    edges = np.sort(
        np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1
    )
    keys, counts = np.unique(edges[:, 0].astype(np.int64) << 32 | edges[:, 1], return_counts=True)
    return keys, counts


def link_cycles(triangles, vertex):
    """The cycles formed by the edges opposite a vertex in its triangles (its link)."""
    star = triangles[np.any(triangles == vertex, axis=1)]
    opposite = [tuple(v for v in t if v != vertex) for t in star]
    neighbours = {}
    for a, b in opposite:
        neighbours.setdefault(a, []).append(b)
        neighbours.setdefault(b, []).append(a)
    assert all(len(n) == 2 for n in neighbours.values()), "the link is not a union of cycles"
    cycles, seen = [], set()
    for start in neighbours:
        if start in seen:
            continue
        cycle, prev, v = [], None, start
        while v not in seen:
            seen.add(v)
            cycle.append(v)
            a, b = neighbours[v]
            prev, v = v, (b if a == prev else a) if prev is not None else a
        cycles.append(cycle)
    return cycles


def assert_double_cone(mesh, vertex):
    cycles = link_cycles(mesh.triangles, vertex)
    assert len(cycles) == 2, f"{len(cycles)} sheets meet at the node, not the two nappes of a cone"
    apex = mesh.vertices[vertex]
    sides = [np.mean(mesh.vertices[c] - apex, axis=0) for c in cycles]
    assert np.dot(*sides) < 0, "both sheets lie on one side of the node"


def assert_singular(surface, mesh):
    """Every joined point is singular: grad f (central differences) vanishes there."""
    typical = np.median(np.linalg.norm(gradient(surface, mesh.vertices[:5000]), axis=1))
    at_nodes = np.linalg.norm(gradient(surface, mesh.vertices[mesh.nodes]), axis=1)
    assert np.all(at_nodes <= 1e-6 * typical), "a joined point is not singular"


def assert_apart(mesh):
    """No two joined points are one point counted twice."""
    apexes = mesh.vertices[mesh.nodes]
    assert np.min(np.linalg.norm(apexes[:, None] - apexes[None], axis=2) + np.eye(len(apexes)) * 9) > 1e-3


def assert_closed(surface, mesh, solid):
    """The solid: every edge has two faces; the open surface: closed up to the volume's boundary."""
    keys, counts = edge_counts(mesh.triangles)
    if solid:
        assert np.all(counts == 2), "an edge without exactly two faces"
    else:
        assert set(np.unique(counts)) <= {1, 2}
        rim = keys[counts == 1]
        assert np.all(on_boundary(surface, mesh.vertices[np.concatenate([rim >> 32, rim & 0xFFFFFFFF])]))


@pytest.mark.parametrize(
    "surface",
    [
        preset_surface("kummer"),
        preset_surface("barth_sextic"),
        preset_surface("kummer", clip="box", radius=1.6),
        Surface("x^4-y^3*z+2*x*y*z-z^2+0.3*y-0.1", {}, 1.3, "box"),
        preset_surface("cone"),  # lattice points on the surface (y = z at x = 0)
    ],
    ids=["kummer", "barth_sextic", "kummer_box", "asymmetric_box", "cone"],
)
@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
def test_every_vertex_lies_on_the_surface_or_on_the_volume_boundary(surface, solid):
    mesh = bake(surface, 48, solid)
    p = mesh.vertices
    r = surface.radius
    extent = np.max(np.abs(p), axis=1) if surface.clip == "box" else np.linalg.norm(p, axis=1)
    assert np.all(extent <= r * (1 + 1e-12)), "a vertex outside the view volume"
    cap_only = np.ones(len(p), bool)
    cap_only[mesh.triangles[~mesh.cap].ravel()] = False
    surface_vertices = ~cap_only
    surface_vertices[mesh.nodes] = False
    f = evaluate(surface.monomials, p[surface_vertices])
    distance = np.abs(f) / np.linalg.norm(gradient(surface, p[surface_vertices]), axis=1)
    assert np.max(distance) <= 1e-12 * r  # the issue asks 1e-6 R; Newton goes to float64's rounding (4e-15)
    assert np.all(on_boundary(surface, p[cap_only])), "a cap vertex off the volume's boundary"
    if not solid:
        assert not mesh.cap.any()


@pytest.mark.parametrize("n", [48, 50, 64, 96])
def test_vertices_where_f_is_a_cube_along_the_gradient_reach_the_surface(n):
    """The Taubin heart (x^2 + 9/4 y^2 + z^2 - 1)^3 = x^2 z^3 + 9/80 y^2 z^3 is f = u^3 on the
    plane z = 0 (u = x^2 + 9/4 y^2 - 1), whose lattice points at even N stay on it under Newton:
    along grad f there f has a triple root, which Newton only crawls to (a third of the way a
    step). Twelve steps left such vertices 0.9e-4 to 1.8e-4 off the ellipse x^2 + 9/4 y^2 = 1
    (closed form), 2.4e-5 R by |f| / |grad f| at N = 48 and 50 and hidden at 64 and 96. On the
    plane every surface vertex lies on the ellipse within 1e-5 R: float64 places a triple root
    no closer than the cube root of its rounding (f's terms there are ~1, so ~5e-6). And every
    vertex within 1e-6 R of f = 0 to first order."""
    surface = preset_surface("heart")
    mesh = bake(surface, n)
    on_surface = np.zeros(len(mesh.vertices), bool)
    on_surface[mesh.triangles[~mesh.cap].ravel()] = True
    on_surface[mesh.nodes] = False
    x, y, z = mesh.vertices[on_surface].T
    plane = np.abs(z) <= 1e-12 * surface.radius
    assert plane.sum() >= 100
    ellipse = np.sqrt(x[plane] ** 2 + 2.25 * y[plane] ** 2)  # 1 on the surface
    assert np.max(np.abs(ellipse - 1.0)) <= 1e-5 * surface.radius
    assert max_distance(surface, mesh) <= 1e-6 * surface.radius


def test_the_open_surface_is_closed_except_along_the_volume_boundary():
    surface = preset_surface("barth_sextic")
    mesh = bake(surface, 48)
    assert_closed(surface, mesh, solid=False)


CAYLEY_NODES = np.array([[1, 1, -1], [1, -1, 1], [-1, 1, 1], [-1, -1, -1]], float)  # x^2+y^2+z^2+2xyz = 1


@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
def test_the_cayley_cubic_nodes_are_vertices_where_two_cones_meet(solid):
    surface = preset_surface("cayley_cubic")
    assert np.allclose(evaluate(surface.monomials, CAYLEY_NODES), 0)
    mesh = bake(surface, 128, solid)
    assert len(mesh.nodes) == 4
    for node in CAYLEY_NODES:
        nearest = np.argmin(np.linalg.norm(mesh.vertices - node, axis=1))
        assert np.linalg.norm(mesh.vertices[nearest] - node) <= 1e-6 * surface.radius
        assert nearest in mesh.nodes
        assert_double_cone(mesh, nearest)


@pytest.mark.parametrize(
    "name, count",
    [("kummer", 16), ("barth_sextic", 50)],  # the maxima for degree 4 (Kummer) and 6 (65, 15 at infinity)
)
def test_record_surfaces_have_every_node_as_one_vertex_of_a_double_cone(name, count):
    surface = preset_surface(name)
    mesh = bake(surface, 128)
    assert len(mesh.nodes) == count
    assert_singular(surface, mesh)
    assert_apart(mesh)
    for vertex in mesh.nodes:
        assert_double_cone(mesh, vertex)


@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
@pytest.mark.parametrize("name", ["endrass_octic", "barth_decic", "sarti_dodecic", "labs_septic"])
def test_every_node_of_a_record_surface_is_a_double_cone_at_n_128(name, solid):
    """Every node the preset's own check counts inside the volume (Newton from 20000 to 60000
    random starts: 144, 300, 440, 71) is a mesh vertex at N = 128, each a double cone where the
    ball does not cut it, and the mesh is closed (solid) or closed up to the boundary. The hard
    ones: Endrass's flat cones (Hessian eigenvalues -8686, -511, 248), whose nappes' tips the
    lattice misses for about three cells, close sheets passing within a cut's radius of a node,
    and the Labs septic's two nodes 2.5 cells from others, where the surface leaves its tangent
    cone within a cell. The solid left Endrass's 16 nodes 0.005 R inside the ball at every N:
    its cuts were kept off the cap, nearer than any cut's radius; they now leave the cap's
    triangles alone and reach the boundary as the open surface's do."""
    surface, count = preset_surface(name), presets.get(name).facts["singular_points"]
    cell = 2 * surface.radius / 128
    open_mesh = bake(surface, 128)
    assert len(open_mesh.nodes) == count
    nodes = open_mesh.vertices[open_mesh.nodes]
    inner = np.linalg.norm(nodes, axis=1) < surface.radius - 3 * cell  # cones the ball does not cut
    assert np.sum(inner) >= 0.85 * count
    mesh = bake(surface, 128, True) if solid else open_mesh
    assert len(mesh.nodes) == count  # the solid too: Endrass's 16 nodes 0.005 R inside its cap
    assert_singular(surface, mesh)
    for node, double in zip(nodes, inner, strict=True):
        nearest = np.argmin(np.linalg.norm(mesh.vertices - node, axis=1))
        assert np.linalg.norm(mesh.vertices[nearest] - node) <= 1e-9 * surface.radius
        assert nearest in mesh.nodes
        if double:
            assert_double_cone(mesh, nearest)
    assert_closed(surface, mesh, solid)


@pytest.mark.parametrize(
    "name, n",
    [
        ("labs_septic", 144),
        ("endrass_octic", 104),
        ("endrass_octic", 112),
        ("endrass_octic", 152),
        ("barth_decic", 100),
        ("sarti_dodecic", 160),
    ],
)
def test_every_node_inside_is_a_double_cone_at_lattice_sizes_that_are_not_powers_of_two(name, n):
    """The nodes Newton reaches from the preset's random starts (singular.singular_points, the
    presets' own check), those more than three cells inside the ball, are each a mesh vertex where
    a double cone meets, at N a user may type. Before the last round's wider, looser cuts, 67 of
    the Labs septic's 71 were at N = 144 and 112 of Endrass's 128 inside at N = 112; at N = 152
    the search missed an orbit of 8 of Endrass's flattest cones before its starts along their
    axes went 4 and 6 cells out (node_search._axis_starts), and at N = 104 4 of them, found, were
    left until the joins' last ladder reached 0.85 of the way to their neighbours. Left out:
    Endrass's 16 nodes 0.007 R inside the ball, whose needle nappes (Hessian eigenvalues -2.3e7,
    -6.3e5, 4.9e4) are thinner than a cell, so the lattice sees no sheet there."""
    p = presets.get(name)
    surface = p.surface()
    r, cell = surface.radius, 2 * surface.radius / n
    truth = singular_points(
        surface.monomials, r, surface.clip, starts=int(p.facts.get("singular_starts", 20000))
    )
    assert len(truth) == p.facts["singular_points"]
    inside = truth[np.linalg.norm(truth, axis=1) < r - 3 * cell]
    mesh = bake(surface, n)
    for node in inside:
        nearest = np.argmin(np.linalg.norm(mesh.vertices - node, axis=1))
        assert np.linalg.norm(mesh.vertices[nearest] - node) <= 1e-9 * r
        assert nearest in mesh.nodes
        assert_double_cone(mesh, nearest)
    assert_closed(surface, mesh, False)


@pytest.mark.parametrize("n", [80, 112, 160, 176, 192])
def test_endrass_nodes_under_a_cell_inside_the_ball_are_vertices_with_their_inner_nappe_alone(n):
    """Endrass's 16 nodes 0.007 R inside the ball: at N = 160 and 192 they are 0.52 and 0.62
    cells inside, their outer nappes' needles thinner than a cell and unseen, and the joins took
    a cut of one rim only within half a cell of the boundary, so they were left. At N = 80, 112
    and 176 their cuts hold only at radii no round tried (2.25, 4.5 and 5 cells: nodes._ladder).
    Each is now a mesh vertex at the node Newton finds from the preset's random starts
    (singular_points)."""
    p = presets.get("endrass_octic")
    surface = p.surface()
    r = surface.radius
    truth = singular_points(
        surface.monomials, r, surface.clip, starts=int(p.facts.get("singular_starts", 20000))
    )
    near = truth[np.linalg.norm(truth, axis=1) > 0.99 * r]
    assert len(near) == 16
    mesh = bake(surface, n)
    for node in near:
        nearest = np.argmin(np.linalg.norm(mesh.vertices - node, axis=1))
        assert np.linalg.norm(mesh.vertices[nearest] - node) <= 1e-9 * r and nearest in mesh.nodes
    assert len(mesh.nodes) == 144
    assert_closed(surface, mesh, False)


@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
@pytest.mark.parametrize(
    "name, least", [("barth_decic", 300), ("sarti_dodecic", 440), ("endrass_octic", 110)]
)
def test_nodes_two_cells_apart_are_double_cones_at_n_64(name, least, solid):
    """At N = 64 Sarti's nearest nodes are two cells apart and Endrass's three: a cut that keeps
    clear of its neighbour's is under the cell and a half a first cut may be. At least `least`
    of the preset's own count (300, 440, 144: Newton from 60000 random starts) are singular
    vertices where a double cone meets (240, 314 and 92 were before the close round; Sarti's 24
    round its centre, which the search's full steps never reached and no cut of the lattice's
    mesh joined, before the held steps and the patch), and the mesh is closed (solid) or closed
    up to the boundary. A node within half a cell of the volume's boundary (Endrass's 16 at 0.21
    cells, their outer nappes leaving the volume there) may have its inner nappe alone, in the
    open surface and in the solid alike."""
    surface, count = preset_surface(name), presets.get(name).facts["singular_points"]
    mesh = bake(surface, 64, solid)
    assert least <= len(mesh.nodes) <= count
    assert_singular(surface, mesh)
    assert_apart(mesh)
    cell = 2.0 * surface.radius / 64
    for vertex in mesh.nodes:
        if np.linalg.norm(mesh.vertices[vertex]) >= surface.radius - 0.5 * cell:
            assert len(link_cycles(mesh.triangles, vertex)) in (1, 2)
        else:
            assert_double_cone(mesh, vertex)
    assert_closed(surface, mesh, solid)


@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
@pytest.mark.parametrize("n", [64, 128])
def test_every_cusp_is_a_vertex_where_its_one_sheet_comes_to_a_point(n, solid):
    """A cusp (x^2 + y^2 = z^3 up to coordinates: the Hessian degenerate) has one sheet, not a
    cone's two nappes: each of the quintic's 15 (the preset's own check) is a vertex whose
    triangles close round it in one cycle, and the mesh stays closed. Before, 2 and 4 were.
    Each is within 1e-6 R of where 200 more of Newton's steps on grad f = 0 take it (it
    converges only linearly: one was 1.7e-6 R off at N = 128 before singular._jump)."""
    surface, count = (
        preset_surface("quintic_15_cusps"),
        presets.get("quintic_15_cusps").facts["singular_points"],
    )
    mesh = bake(surface, n, solid)
    assert len(mesh.nodes) == count
    assert_singular(surface, mesh)
    apexes = mesh.vertices[mesh.nodes]
    h = 1e-4 * surface.radius  # the Hessian by central differences of the gradient: rank 2
    hessian = np.stack([(gradient(surface, apexes + h * e) - gradient(surface, apexes - h * e)) / (2 * h)
                        for e in np.eye(3)], axis=1)  # fmt: skip
    w = np.sort(np.abs(np.linalg.eigvalsh(0.5 * (hessian + hessian.transpose(0, 2, 1)))), axis=1)
    assert np.all(w[:, 0] <= 1e-3 * w[:, 2])
    from addon.core.singular import pseudo_solve, value_gradient_hessian

    mono, limit = surface.normalized_monomials(), apexes / surface.radius
    for _ in range(200):
        _, g, h = value_gradient_hessian(mono, limit)
        limit = limit - np.nan_to_num(pseudo_solve(h, g))
    assert np.max(np.linalg.norm(limit - apexes / surface.radius, axis=1)) <= 1e-6
    for vertex in mesh.nodes:
        assert len(link_cycles(mesh.triangles, vertex)) == 1
    assert_closed(surface, mesh, solid)


def distance_to_mesh(mesh, points):
    """Each point's distance to the nearest of the mesh's triangles (exact point-triangle
    distance: the nearest of the plane's foot, when inside, and the three edges)."""
    v = mesh.vertices[mesh.triangles]
    a, ab, ac = v[:, 0], v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]
    normal = np.cross(ab, ac)
    area2 = np.einsum("ij,ij->i", normal, normal)
    out = []
    for p in points:
        ap = p - a
        # barycentric coordinates of the foot of p on each triangle's plane
        s = np.einsum("ij,ij->i", np.cross(ap, ac), normal) / area2
        t = np.einsum("ij,ij->i", np.cross(ab, ap), normal) / area2
        foot = np.abs(np.einsum("ij,ij->i", ap, normal)) / np.sqrt(area2)
        best = np.min(np.where((s >= 0) & (t >= 0) & (s + t <= 1), foot, np.inf))
        for x, d in ((a, ab), (a, ac), (v[:, 1], v[:, 2] - v[:, 1])):
            u = np.clip(np.einsum("ij,ij->i", p - x, d) / np.einsum("ij,ij->i", d, d), 0, 1)
            best = min(best, float(np.min(np.linalg.norm(p - (x + u[:, None] * d), axis=1))))
        out.append(best)
    return np.array(out)


def steiner_s_double_lines(surface):
    """Points of the Roman surface's three double lines, the axes: x^2 y^2 + ... - r^2 x y z has
    the quadratic form r^2 (a^2 (y^2 + z^2) - r^2 a y z) across the x axis at x = a, of two
    signs for |a| < r^2 / 2 (its pinch points); the triple point (the origin) and the pinch
    points' neighbourhoods left out."""
    r2 = surface.params["r"] ** 2
    t = np.concatenate([np.linspace(-0.4, -0.1, 12), np.linspace(0.1, 0.4, 12)]) * r2
    return np.concatenate([np.outer(t, e) for e in np.eye(3)])


ROTATED = ("(0.8*x+0.6*y+0.05)", "(-0.6*x+0.8*y-0.03)", "(z+0.1)")  # X, Y, Z: an orthonormal frame


def rotated_umbrella_s_double_line():
    """The Whitney umbrella X^2 = Y^2 Z in the frame ROTATED: its double line X = Y = 0, Z > 0
    (the pinch point at Z = 0 left out), in general position against the lattice."""
    xy = np.linalg.solve([[0.8, 0.6], [-0.6, 0.8]], [-0.05, 0.03])
    return np.column_stack([np.full((30, 2), xy), np.linspace(0.1, 0.8, 30)])


def on_an_axis(p):
    return np.sum(np.abs(p) < 1e-9, axis=1) >= 2


def on_the_rotated_line(p):
    x, y = p[:, 0], p[:, 1]
    return (np.abs(0.8 * x + 0.6 * y + 0.05) < 1e-9) & (np.abs(-0.6 * x + 0.8 * y - 0.03) < 1e-9)


@pytest.mark.parametrize(
    "surface, line, on_line",
    [
        (
            preset_surface("steiner_roman"),
            steiner_s_double_lines(preset_surface("steiner_roman")),
            on_an_axis,
        ),
        (
            Surface("{}^2-{}^2*{}".format(*ROTATED), {}, 1.0, "sphere"),
            rotated_umbrella_s_double_line(),
            on_the_rotated_line,
        ),
    ],
    ids=["steiner", "rotated_umbrella"],
)
@pytest.mark.parametrize("n", [64, 65, 128])
def test_the_sheets_meet_along_a_double_line(surface, line, on_line, n):
    """Where two sheets cross along a curve, the lattice splits them into folded sheets that pass
    each other a cell apart (Steiner at N = 64 to 128: 0.86 cells at the median, a slit in a
    render); curves.snap moves the fold's vertices onto the curve. Judged against the curves'
    closed forms: the double line lies on the mesh (at the median to 1e-9 R, everywhere within
    0.6 cells), every vertex moved is on it (grad f vanishes), and the mesh is still closed."""
    from addon.core import mesh as core_mesh

    baked = bake(surface, n)
    cell = 2 * surface.radius / n
    d = distance_to_mesh(baked, line)
    assert np.median(d) < 1e-9 * surface.radius and np.max(d) < 0.6 * cell
    moved = baked.stats["double_curve_vertices"]
    assert moved > 0 and np.sum(on_line(baked.vertices)) >= moved  # each on the line, to 1e-9
    assert nodes_made_vertices(baked.stats).endswith(
        f", {moved} vertices put on curves where two sheets cross"
    )
    assert_closed(surface, baked, False)
    # without the step, the line stays a slit (the test can fail)
    kept = core_mesh.snap
    try:
        core_mesh.snap = lambda mono, q, grad, triangles, *rest: (q, grad, triangles, np.zeros(0, int), 0)
        before = bake(surface, n)
    finally:
        core_mesh.snap = kept
    assert np.median(distance_to_mesh(before, line)) > 0.05 * cell


def beside_steiner_s_axes(surface, p, cell):
    """(N,) bool: the points within 1.5 cells of one of the Roman surface's axes, between a tenth
    and 0.4 of the way r^2 to its pinch point (steiner_s_double_lines)."""
    r2 = surface.params["r"] ** 2
    across = np.stack([np.hypot(p[:, 1], p[:, 2]), np.hypot(p[:, 0], p[:, 2]), np.hypot(p[:, 0], p[:, 1])], 1)
    along = np.abs(p[np.arange(len(p)), np.argmin(across, axis=1)])
    return (np.min(across, axis=1) < 1.5 * cell) & (along > 0.1 * r2) & (along < 0.4 * r2)


def beside_the_rotated_umbrella_s_line(surface, p, cell):
    """(N,) bool: the points within 1.5 cells of the rotated umbrella's double line, 0.1 < Z < 0.8."""
    x, y, z = 0.8 * p[:, 0] + 0.6 * p[:, 1] + 0.05, -0.6 * p[:, 0] + 0.8 * p[:, 1] - 0.03, p[:, 2] + 0.1
    return (np.hypot(x, y) < 1.5 * cell) & (z > 0.1) & (z < 0.8)


def bridging_beside(surface, baked, beside, n):
    """How far off f = 0 (first order, in cells) each surface triangle's centroid beside a double
    line lies."""
    from addon.core.project import distance

    cell = 2 * surface.radius / n
    centroids = baked.vertices[baked.triangles[~baked.cap]].mean(axis=1)
    near = centroids[beside(surface, centroids, cell)]
    return distance(surface.normalized_monomials(), near / surface.radius) * surface.radius / cell


@pytest.mark.parametrize(
    "name, n, exact",
    [("steiner", 64, True), ("steiner", 128, True), ("steiner", 65, False), ("steiner", 97, False),
     ("rotated_umbrella", 64, False), ("rotated_umbrella", 128, False)],
)  # fmt: skip
def test_triangles_beside_a_double_line_lie_on_its_sheets_not_across_them(name, n, exact):
    """Between the vertices curves.snap puts on a double line, the fold kept quads whose diagonal
    ran from one half-sheet to the other across the wedge between them, its two triangles a
    third of a cell off f = 0 (a dark notch beside each in a Cycles render of Steiner's surface
    at N = 128); bridges.py flips it to the diagonal along the line. Judged by f: on Steiner's
    axes at N = 64 and 128, where lattice points lie on the lines, every triangle beside them
    lies on the surface; at odd N and in general position some bridges are left, where the
    lattice's fold encloses the wedge's tip (a small tube along the line), but fewer."""
    from addon.core import curves

    if name == "steiner":
        surface, beside = preset_surface("steiner_roman"), beside_steiner_s_axes
    else:
        surface, beside = (
            Surface("{}^2-{}^2*{}".format(*ROTATED), {}, 1.0, "sphere"),
            beside_the_rotated_umbrella_s_line,
        )
    baked = bake(surface, n)
    off = bridging_beside(surface, baked, beside, n)
    assert_closed(surface, baked, False)
    kept = curves.flip_bridges
    try:
        curves.flip_bridges = lambda mono, q, grad, triangles, *rest: (triangles, 0)
        before = bridging_beside(surface, bake(surface, n), beside, n)
    finally:
        curves.flip_bridges = kept
    assert len(off) > 300 and np.sum(before > 0.2) >= 5  # the test can fail
    if exact:
        assert np.max(off) < 0.05
    else:
        assert np.sum(off > 0.1) < np.sum(before > 0.1)


def one_by_one_moves(q, triangles, cap, rows, target, resting):
    """curves._moves' rule walked a vertex at a time, nearest first: none with a triangle of the
    cap, none putting a triangle's three corners on a curve, none turning a triangle over."""
    on_curve, position = resting.copy(), q.copy()
    moved = np.zeros(len(rows), bool)
    for k in np.argsort(np.linalg.norm(q[rows] - target, axis=1)):
        v = rows[k]
        around = np.flatnonzero((triangles == v).any(axis=1))
        corners = triangles[around]
        others = corners[corners != v].reshape(-1, 2)
        if cap[around].any() or np.any(on_curve[others[:, 0]] & on_curve[others[:, 1]]):
            continue
        p = position[corners]
        before = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        position[v] = target[k]
        p = position[corners]
        if np.any(np.einsum("ij,ij->i", before, np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])) <= 0):
            position[v] = q[v]
            continue
        on_curve[v] = moved[k] = True
    return moved


@pytest.mark.parametrize("name, n", [("steiner_roman", 65), ("seed_quartic", 64)])
def test_the_vertices_moved_onto_a_double_curve_are_those_a_walk_nearest_first_moves(name, n):
    """curves._moves judges the candidates in rounds, each once every nearer candidate sharing a
    triangle with it was judged: the same verdicts as judging them one at a time nearest first
    (each reads only its own triangles), on every candidate of the two surfaces' bakes."""
    from addon.core import curves

    seen, kept = [], curves._moves

    def spy(*args):
        seen.append((tuple(np.copy(a) for a in args), kept(*args)))  # the flips then work in place
        return seen[-1][1]

    curves._moves = spy
    try:
        bake(preset_surface(name), n)
    finally:
        curves._moves = kept
    ((args, rounds),) = seen
    assert len(args[3]) > 300 and 0 < rounds.sum() < len(rounds)  # some move, some stay
    assert np.array_equal(rounds, one_by_one_moves(*args))


def test_the_points_of_a_double_line_are_not_joined_as_nodes():
    """Two planes crossing in general position, (0.8 x + 0.6 y + 0.01)(-0.6 x + 0.8 y + 0.02) = 0:
    the search finds points all along their line of crossing, which are no nodes. Joined, two of
    them pinched the sheets, and their nearness kept the sheets off the line (none of its
    vertices moved); now none is joined, all count as on a curve, and the line lies on the mesh."""
    surface = Surface("(0.8*x+0.6*y+0.01)*(-0.6*x+0.8*y+0.02)", {}, 1.0, "sphere")
    baked = bake(surface, 65)
    s = baked.stats
    assert len(baked.nodes) == 0 and s["singular_points_found"] > 0
    assert s["singular_points_on_curves"] == s["singular_points_found"] and s["double_curve_vertices"] > 0
    xy = np.linalg.solve([[0.8, 0.6], [-0.6, 0.8]], [-0.01, -0.02])
    line = np.column_stack([np.full((30, 2), xy), np.linspace(-0.8, 0.8, 30)])
    assert np.median(distance_to_mesh(baked, line)) < 1e-9


def test_a_point_found_alone_on_a_double_line_is_on_a_curve_and_an_isolated_point_like_it_is_not():
    """node_kinds.kinds with no other point found beside it: a point of Steiner's x axis (|x| < r^2 / 2,
    where two sheets cross) lies on a curve of singular points; the origin of x^2 - y^2 + z^3,
    whose Hessian is the same (one null direction, two eigenvalues of opposite signs) but where
    f = z^3 along it, is an isolated cusp (closed forms)."""
    from addon.core.node_kinds import kinds

    steiner = preset_surface("steiner_roman")
    x = 0.3 * steiner.params["r"] ** 2 / steiner.radius  # in R
    cusp, curve = kinds(steiner.normalized_monomials(), np.array([[x, 0.0, 0.0]]), 2 / 64)
    assert curve.tolist() == [True] and cusp.tolist() == [False]
    a2 = Surface("x^2-y^2+z^3", {}, 1.0, "sphere")
    cusp, curve = kinds(a2.normalized_monomials(), np.zeros((1, 3)), 2 / 64)
    assert curve.tolist() == [False] and cusp.tolist() == [True]


@pytest.mark.parametrize("n", [64, 65, 97])
def test_no_point_of_steiner_s_double_lines_is_joined_as_a_node(n):
    """At these sizes the search finds a point or none on Steiner's axes: alone on its line, it
    counts as on a curve, never joined (it once pinched the sheets at N = 64)."""
    s = bake(preset_surface("steiner_roman"), n).stats
    assert s["singular_points_joined"] == 0 and s["singular_points_on_curves"] == s["singular_points_found"]


@pytest.mark.parametrize("clip", ["sphere", "box"])
@pytest.mark.parametrize("n", [47, 48, 64, 65, 96])
def test_a_cusp_at_the_origin_is_found_and_made_a_vertex(n, clip):
    """x^2 + y^2 = z^3: every term of f vanishes at its cusp, so f and grad f there, where Newton
    converges only linearly (halving its distance each step), were never small against the
    terms' sizes at the point itself, and the search found no singular point at most N (its
    spike stopped short of its tip). The terms' sizes are now taken within the search's own
    basin of the point: the cusp is one vertex, at the origin (closed form), its one sheet
    closing round it."""
    surface = Surface("x^2+y^2-z^3", {}, 1.0, clip)
    mesh = bake(surface, n)
    assert len(mesh.nodes) == 1 and np.linalg.norm(mesh.vertices[mesh.nodes[0]]) < 1e-9
    assert len(link_cycles(mesh.triangles, mesh.nodes[0])) == 1
    assert_closed(surface, mesh, False)


@pytest.mark.parametrize("n", [48, 64, 96, 128])
def test_the_kiss_surfaces_point_where_its_nappes_touch_is_one_vertex_between_them(n):
    """The kiss surface x^2 + y^2 = (1 - z) z^4 has at the origin an A3 point (x^2 + y^2 = z^4:
    two nappes touching, the Hessian null along z): Newton converges to it only linearly, from
    either nappe, and stopped 8e-7 R short on both sides, two points 1.7e-6 R apart that each
    lay on the other's null line (so on a curve, never joined), or none at all (all of f's terms
    vanish there, see the cusp above). Now it is one vertex, within 1e-6 R of the origin, where
    the two nappes meet from opposite sides."""
    surface = preset_surface("kiss")
    mesh = bake(surface, n)
    assert len(mesh.nodes) == 1 and np.linalg.norm(mesh.vertices[mesh.nodes[0]]) < 1e-6 * surface.radius
    assert mesh.stats["singular_points_found"] == 1
    assert_double_cone(mesh, mesh.nodes[0])
    assert_closed(surface, mesh, False)


@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
@pytest.mark.parametrize("clip", ["sphere", "box"])
@pytest.mark.parametrize("n", [48, 64, 97])
def test_a_node_on_the_volume_s_boundary_is_a_vertex_where_its_inside_nappe_ends(n, clip, solid):
    """x^2 + y^2 = (z - 1)^2 in the unit ball or box: its apex (0, 0, 1) lies on the boundary,
    one nappe inside, the other outside. The cut round it has one rim, not touching the
    surface's border, which the joins took for no cone's: the report called the apex finer than
    the lattice, which no resolution would cure. It is one vertex at the apex (closed form), its
    one nappe closing round it."""
    surface = Surface("x^2+y^2-(z-1)^2", {}, 1.0, clip)
    mesh = bake(surface, n, solid)
    assert len(mesh.nodes) == 1 and np.linalg.norm(mesh.vertices[mesh.nodes[0]] - [0, 0, 1]) < 1e-9
    assert len(link_cycles(mesh.triangles, mesh.nodes[0])) == 1
    assert_closed(surface, mesh, solid)


@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
@pytest.mark.parametrize("clip", ["sphere", "box"])
@pytest.mark.parametrize("depth", [0.15, 0.3, 0.45])
@pytest.mark.parametrize("n", [64, 97])
def test_a_node_a_fraction_of_a_cell_inside_the_boundary_is_a_vertex(n, depth, clip, solid):
    """x^2 + y^2 = (z - 1 + d)^2 with its apex d (a fraction of a lattice cell) inside the unit
    ball or box: the outer nappe's part inside is a cap about d across, which the lattice does
    see at every size, so the cut round the apex may have its inner nappe's rim alone. At N = 97
    the joins took only an apex within a tenth of a cell of the boundary for a cone with one
    nappe inside, and left these (Endrass's octic has 16 such nodes 0.21 cells inside at N = 64
    and 96). It is one vertex at the apex (closed form), its inner nappe closing round it, and
    the cap too where the lattice shows it."""
    d = depth * 2.0 / n
    surface = Surface(f"x^2+y^2-(z-1+{d!r})^2", {}, 1.0, clip)
    mesh = bake(surface, n, solid)
    assert len(mesh.nodes) == 1 and np.linalg.norm(mesh.vertices[mesh.nodes[0]] - [0, 0, 1 - d]) < 1e-9
    assert len(link_cycles(mesh.triangles, mesh.nodes[0])) in (1, 2)
    assert_closed(surface, mesh, solid)


@pytest.mark.parametrize("equation", ["x^2*y-y^3+z^2", "x*y*z+x^4+y^4+z^4"], ids=["D4", "xyz_quartic"])
@pytest.mark.parametrize("n", [48, 64, 97])
def test_a_higher_order_singular_point_at_the_origin_is_found_and_made_a_vertex(n, equation):
    """x^2 y - y^3 + z^2 (a D4 point) and x y z + x^4 + y^4 + z^4 have their only singular point
    at the origin, where Newton converges only linearly from vertices several cells out. Thirty
    steps left it short of the tolerance at some sizes (D4 at N = 97, the other at every size);
    Aitken's jump for arrivals still converging steadily (singular._jump) reaches it. It is one
    vertex at the origin (closed form) and the mesh stays closed."""
    surface = Surface(equation, {}, 1.0, "sphere")
    mesh = bake(surface, n)
    assert len(mesh.nodes) == 1 and np.linalg.norm(mesh.vertices[mesh.nodes[0]]) < 1e-6
    assert_closed(surface, mesh, False)


def _turned(equation, seed):
    """The equation in x, y, z turned by a random rotation (x -> row 0 of R . (x, y, z), ...)."""
    rotation = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))[0]
    names = {}
    for row, name in enumerate("XYZ"):
        names[name] = "(" + "+".join(f"({rotation[row, j]:.17g})*{'xyz'[j]}" for j in range(3)) + ")"
    return "".join(names.get(ch, ch) for ch in equation)


@pytest.mark.parametrize(
    "equation, params, radius, least",
    [
        ("X^2*Y^2+X^2*Z^2+Y^2*Z^2-r^2*X*Y*Z", {"r": 1.5}, 1.4, 6),  # Steiner's surface
        ("4*X^2*(X^2+Y^2+Z^2+Z)+Y^2*(Y^2+Z^2-1)", {}, 1.1, 2),  # the cross cap
    ],
    ids=["steiner", "cross_cap"],
)
@pytest.mark.parametrize("n", [48, 64, 73, 97, 128])
def test_pinch_points_and_triple_points_turned_anyhow_lie_on_the_curves_they_end(
    n, equation, params, radius, least
):
    """Turned by a random rotation: Steiner's six pinch points (|p| = r^2 / 2, where a double line
    ends) and its triple point (H = 0), the cross cap's two pinch points (z = 0 and 1) and its
    z = -1, where its lone axis's quadratic form vanishes whole (H = 0, found 1e-7 R off it) have
    two or three null directions, or none that rounding lets the eigenvalues' ratios tell; each
    was joined as an isolated cusp or left as a node "finer than the lattice". They lie on the
    curves of singular points they end or join, so no point is joined and the report counts
    every one on a curve (the axis-aligned presets' terms all vanish along their axes, which
    hid most of them from the search before)."""
    surface = Surface(_turned(equation, 4 if "r" in params else 7), params, radius, "sphere")
    s = bake(surface, n).stats
    assert s["singular_points_found"] >= least
    assert s["singular_points_joined"] == 0 and s["singular_points_on_curves"] == s["singular_points_found"]


@pytest.mark.parametrize(
    "name, beside, taken",
    [
        ("steiner_roman", (0.3, 0.01, -0.012), True),  # beside the x axis, where two sheets cross
        ("cross_cap", (0.01, -0.012, -0.5), False),  # beside its axis below the pinch point: alone
        ("cross_cap", (0.01, -0.012, 0.5), True),  # above it: the cross cap's double line
        ("kummer", None, False),  # beside a node (the preset's own points)
    ],
)
def test_only_points_where_two_sheets_cross_take_a_vertex(name, beside, taken):
    """curves._onto_crossings from a point a third of a cell off each: Steiner's axis and the
    cross cap's z axis above its pinch point (0, 0, 0) have f's quadratic form of two signs
    across them (4 x^2 (z^2 + z) + y^2 (z^2 - 1) there), the cross cap's axis below it of one
    sign (a line of the real surface standing alone in space, no sheet through it), a node of
    Kummer's no null direction: only the first two are crossings."""
    from addon.core.curves import _onto_crossings

    surface = preset_surface(name)
    mono, cell = surface.normalized_monomials(), 2.0 / 64
    if beside is None:
        node = singular_points(surface.monomials, surface.radius, surface.clip, starts=2000)[0]
        beside = node + np.array([0.01, -0.012, 0.008]) * surface.radius
    start = np.array([beside], float) / surface.radius
    point, ok = _onto_crossings(mono, start, cell, surface.clip)
    assert bool(ok[0]) is taken
    if taken:  # on the axis, to rounding
        assert np.sum(np.abs(point[0] * surface.radius) < 1e-9) >= 2


@pytest.mark.parametrize("name", ["kummer", "barth_sextic", "endrass_octic", "sarti_dodecic"])
def test_surfaces_with_only_isolated_singular_points_have_no_vertex_moved_onto_a_double_curve(name):
    """Their singular points are isolated (the presets' checked counts): no vertex is taken for
    a double curve's."""
    assert bake(preset_surface(name), 64).stats["double_curve_vertices"] == 0


def test_a_smooth_sheet_where_grad_f_vanishes_along_a_curve_is_left_as_it_is():
    """The Taubin heart's f = (x^2 + 9/4 y^2 + z^2 - 1)^3 - x^2 z^3 - 9/80 y^2 z^3 has grad f = 0
    along the ellipse x^2 + 9/4 y^2 = 1, z = 0, where the surface itself is smooth (a sheet
    through it, f vanishing to third order): its points have degenerate Hessians too, but only
    the two isolated singular points (0, 0, +-1) are made vertices, not the curve's."""
    surface = preset_surface("heart")
    mesh = bake(surface, 96)
    apexes = mesh.vertices[mesh.nodes]
    assert len(apexes) == 2
    assert np.allclose(np.sort(apexes[:, 2]), [-1.0, 1.0], atol=1e-6) and np.allclose(
        apexes[:, :2], 0, atol=1e-6
    )


def signed_volume(mesh):
    p = mesh.vertices[mesh.triangles]
    return np.sum(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))) / 6.0


def monte_carlo_volume(surface, samples=400_000, seed=5):
    r = surface.radius
    p = np.random.default_rng(seed).uniform(-r, r, (samples, 3))
    inside = np.linalg.norm(p, axis=1) <= r if surface.clip == "sphere" else np.ones(samples, bool)
    return (2 * r) ** 3 * np.mean(inside & (evaluate(surface.monomials, p) <= 0))


@pytest.mark.parametrize(
    "surface, exact",
    [
        (Surface("x^2+y^2-0.5", {}, 1.0, "box"), np.pi),  # a cylinder of radius sqrt(1/2), height 2
        (Surface("x^2+y^2+z^2-0.64", {}, 1.0, "sphere"), 4 / 3 * np.pi * 0.512),
        (Surface("x^2+y^2+z^2-0.64", {}, 1.0, "box"), 4 / 3 * np.pi * 0.512),
        (preset_surface("kummer"), None),
        (preset_surface("barth_sextic"), None),
    ],
    ids=["cylinder_in_box", "ball", "ball_in_box", "kummer", "barth_sextic"],
)
def test_the_solid_is_watertight_outward_and_holds_the_volume_of_f_at_most_zero(surface, exact):
    mesh = bake(surface, 64, solid=True)
    _, counts = edge_counts(mesh.triangles)
    assert np.all(counts == 2), "an edge without exactly two faces"
    t = mesh.triangles
    directed = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]).astype(np.int64)
    assert len(np.unique(directed[:, 0] << 32 | directed[:, 1])) == len(directed), "faces not oriented alike"
    truth = exact if exact is not None else monte_carlo_volume(surface)
    tolerance = 0.002 if exact is not None else 0.01
    assert signed_volume(mesh) == pytest.approx(truth, rel=tolerance)


def test_the_mesh_of_a_sphere_has_the_sphere_s_area():
    mesh = bake(Surface("x^2+y^2+z^2-0.64", {}, 1.0, "sphere"), 64)
    p = mesh.vertices[mesh.triangles]
    area = 0.5 * np.sum(np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1))
    assert area == pytest.approx(4 * np.pi * 0.64, rel=2e-3)


def test_normals_are_the_gradient_s_direction_and_the_cap_s_outward_normal():
    surface = preset_surface("kummer")
    mesh = bake(surface, 48, solid=True)
    corners = mesh.vertices[mesh.triangles]
    at_node = np.isin(mesh.triangles, mesh.nodes)
    surface_corners = ~mesh.cap[:, None] & ~at_node
    g = gradient(surface, corners[surface_corners])
    g /= np.linalg.norm(g, axis=1, keepdims=True)
    assert np.min(np.einsum("ij,ij->i", g, mesh.normals[surface_corners])) > 1 - 1e-6
    radial = corners[mesh.cap] / surface.radius
    assert np.allclose(mesh.normals[mesh.cap], radial, atol=1e-9)


@pytest.mark.parametrize("n", [48, 96])
def test_corners_on_a_double_line_shade_with_their_own_sheet_s_faces(n):
    """The seed paper's quartic crosses itself along x = +-y, z = 0 (there f = (x^2 - y^2)^2 - ...
    and grad f = 0): no gradient gives a normal on those lines, and what float64 leaves of it
    there points anywhere (a third of their corners were more than 60 degrees from their faces,
    some right round, and the stat read such vertices as 0.5 R off the surface); within 1e-4 R
    of them the lattice's faces bridge the sheets, and exact normals turned from them drew dark
    stars along the lines."""
    surface = preset_surface("seed_quartic")
    mesh = bake(surface, n)
    q = mesh.vertices / surface.radius
    to_line = np.hypot(q[:, 2], (np.abs(q[:, 0]) - np.abs(q[:, 1])) / np.sqrt(2))
    p = mesh.vertices[mesh.triangles]
    face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    area = np.linalg.norm(face, axis=1)
    on_line = (to_line[mesh.triangles] < 1e-4) & (area[:, None] > 0) & ~mesh.cap[:, None]
    assert on_line.sum() > 100
    cosine = np.einsum("tcj,tj->tc", mesh.normals, face / np.maximum(area, 1e-300)[:, None])
    assert np.all(cosine[on_line] > 0.5)
    assert np.allclose(np.linalg.norm(mesh.normals, axis=2), 1.0, atol=1e-6)
    # beside the lines f has a double root along grad f (f = (x^2 - y^2)^2 in the plane z = 0),
    # where Newton only halves the distance: twelve passes left vertices 1e-5 R off; the lines'
    # own read 0.5 R when they were counted
    assert max_distance(surface, mesh) < 1e-12 * surface.radius


def test_ten_concentric_spheres_have_no_singular_point_and_each_stays_a_closed_sphere():
    """Degree 20, f = prod(r^2 - r_k^2): smooth, its sheets 0.05 R apart, and its terms up to a
    million times f, so a tolerance on f relative to them took critical points between the
    sheets for nodes (2400 found at N = 48, one joined, pinching a sphere)."""
    radii = 0.3 + 0.05 * np.arange(10)
    surface = Surface("*".join(f"(x^2+y^2+z^2-{r * r:.4f})" for r in radii), {}, 1.0, "sphere")
    mesh = bake(surface, 48)
    assert mesh.stats["singular_points_found"] == 0 and len(mesh.nodes) == 0
    r = np.linalg.norm(mesh.vertices, axis=1)
    assert np.max(np.min(np.abs(r[:, None] - np.sqrt(np.round(radii**2, 4))[None]), axis=1)) < 1e-9
    assert np.all(edge_counts(mesh.triangles)[1] == 2)  # every sphere closed, none pinched
    assert len(np.unique(np.round(r, 6))) == len(radii)


def test_two_spheres_closer_than_a_cell_are_not_pinched_together():
    """r = 0.5 and 0.5001: between them a whole sphere of critical points where f = -2.5e-9,
    within a neck of 0, which the lattice (cells of 0.03 R) cannot tell from nodes: 840 were
    found and 138 joined, each a vertex pinching the pair."""
    surface = Surface("(x^2+y^2+z^2-0.25)*(x^2+y^2+z^2-0.2501)", {}, 1.0, "sphere")
    mesh = bake(surface, 64)
    assert mesh.stats["singular_points_found"] == 0 and len(mesh.nodes) == 0
    r = np.linalg.norm(mesh.vertices, axis=1)
    assert np.all((np.abs(r - 0.5) < 1e-9) | (np.abs(r - np.sqrt(0.2501)) < 1e-9))


def test_the_hull_test_skips_cells_but_no_crossing():
    surface = preset_surface("barth_sextic")
    exhaustive, pruned = bake(surface, 64, hull=False), bake(surface, 64, hull=True)
    assert exhaustive.stats["mirrored_axes"] == "xyz"  # even in x, y and z: an eighth marched
    assert pruned.stats["cells_visited"] < exhaustive.stats["cells_visited"] == 32**3
    assert pruned.stats["cells_crossed"] == exhaustive.stats["cells_crossed"]
    assert np.array_equal(np.sort(pruned.vertices, axis=0), np.sort(exhaustive.vertices, axis=0))


@pytest.mark.parametrize("clip", ["sphere", "box"])
@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
def test_a_surface_that_misses_the_volume_is_refused_in_either_mode(clip, solid):
    """f < 0 all over the volume (the sphere of radius 10 about the unit volume): the solid
    {f <= 0} is then the volume itself, its cap with no surface, and the bake is refused as the
    open surface's is, not made into a plain ball or cube (nor crash on no crossings). So is a
    plane touching the box at a corner only, whose three crossings there are one vertex (an
    empty mesh before the refusal; one triangle with no area before the weld)."""
    with pytest.raises(EquationError, match="does not meet the view volume"):
        bake(Surface("x^2+y^2+z^2-100", {}, 1.0, clip), 16, solid)
    with pytest.raises(EquationError, match="does not meet the view volume"):
        bake(Surface("100-x^2-y^2-z^2", {}, 1.0, clip), 16, solid)
    # touching it at one point only, the box's corner: three crossings there, one vertex
    with pytest.raises(EquationError, match="does not meet the view volume"):
        bake(Surface("x+y+z-3", {}, 1.0, "box"), 16, solid)


def test_bad_requests_are_refused_with_a_clear_error():
    with pytest.raises(ValueError, match="resolution"):
        bake(Surface("x^2+y^2+z^2-0.5", {}, 1.0, "sphere"), 2)
    with pytest.raises(EquationError, match="repeated factor"):
        Surface("(x^2+y^2+z^2-0.5)^2", {}, 1.0, "sphere")


def test_a_parameter_rounded_to_float32_still_gives_every_record_node():
    """Blender stores parameters in float32: the Barth sextic's golden ratio is then 3e-8 off and
    its nodes open into necks far thinner than a cell; they are still joined, each within
    1e-4 R of the exact node (the other nodes of the float64 surface)."""
    p = presets.get("barth_sextic")
    values = p.param_values() | {"p": float(np.float32(p.param_values()["p"]))}
    rounded = Surface(p.equation, values, p.radius, p.clip)
    exact_nodes = bake(preset_surface("barth_sextic"), 128)
    mesh = bake(rounded, 128)
    assert len(mesh.nodes) == 50
    exact = exact_nodes.vertices[exact_nodes.nodes]
    gaps = np.min(np.linalg.norm(mesh.vertices[mesh.nodes][:, None] - exact[None], axis=2), axis=1)
    assert np.max(gaps) <= 1e-4 * p.radius


def test_a_node_closer_to_the_boundary_than_its_cut_is_still_joined_in_the_open_surface():
    """Cayley's nodes lie 0.07 R inside the sphere of R = 1.8, 1.2 lattice cells at N = 64: the
    cut around each reaches the boundary, and the rim runs along the surface's border there."""
    surface = preset_surface("cayley_cubic")
    mesh = bake(surface, 64)
    assert len(mesh.nodes) == 4
    for vertex in mesh.nodes:
        assert_double_cone(mesh, vertex)
    keys, counts = edge_counts(mesh.triangles)
    rim = keys[counts == 1]
    assert set(np.unique(counts)) == {1, 2}
    assert np.all(on_boundary(surface, mesh.vertices[np.concatenate([rim >> 32, rim & 0xFFFFFFFF])]))


def _hand_written(q):
    """f = x^3 - 2 y^2 z + 0.5 x y - z + 0.25, written out (not from monomials)."""
    x, y, z = q[..., 0], q[..., 1], q[..., 2]
    return x**3 - 2 * y**2 * z + 0.5 * x * y - z + 0.25


@pytest.mark.parametrize("clip", ["sphere", "box"])
@pytest.mark.parametrize("tables", [True, False])
def test_lattice_values_are_f_at_the_lattice_points_mapped_into_the_volume(clip, tables):
    from addon.core import lattice_values
    from addon.core.polygonize import Lattice
    from addon.core.volume_map import to_volume

    mono = np.zeros((4, 4, 4))
    mono[3, 0, 0], mono[0, 2, 1], mono[1, 1, 0], mono[0, 0, 1], mono[0, 0, 0] = 1, -2, 0.5, -1, 0.25
    lattice = Lattice(20, clip)
    values = lattice_values.LatticeValues(mono, lattice)
    if not tables:
        values.tables = None  # as past TABLE_BUDGET: f at the points themselves
    lower = np.array([[0, 0, 0], [12, 4, 8], [16, 16, 16]])
    got = values.blocks(lower, (5, 4, 5))
    i, j, k = np.meshgrid(np.arange(5), np.arange(4), np.arange(5), indexing="ij")
    ijk = lower[:, None, None, None, :] + np.stack([i, j, k], -1)[None]
    truth = _hand_written(to_volume(lattice.u(ijk), clip))
    assert np.allclose(got, truth, rtol=0, atol=1e-14)
    assert np.allclose(values.points(ijk.reshape(-1, 3)), truth.ravel(), rtol=0, atol=1e-14)


def test_a_lattice_point_gets_the_same_bits_from_every_block_and_from_the_cap():
    """Blocks meet on shared lattice planes and the solid's cap reads the boundary's points: a
    sign read twice must agree, or the surface opens (a dense random octic: rounding everywhere)."""
    from addon.core.lattice_values import LatticeValues
    from addon.core.polygonize import Lattice

    rng = np.random.default_rng(5)
    mono = rng.normal(size=(9, 9, 9)) * (np.add.outer(np.add.outer(*[np.arange(9)] * 2), np.arange(9)) <= 8)
    values = LatticeValues(mono, Lattice(32, "sphere"))
    a = values.blocks(np.array([[0, 8, 24], [8, 8, 24]]), (9, 9, 9))
    b = values.blocks(np.array([[8, 8, 24]]), (9, 9, 9))
    assert np.array_equal(a[0, -1], a[1, 0])  # the plane the two blocks share
    assert np.array_equal(a[1], b[0])  # a block alone or in a batch
    face = np.stack(np.meshgrid(np.arange(8, 17), np.arange(8, 17), indexing="ij"), -1).reshape(-1, 2)
    on_cap = np.column_stack([face, np.full(len(face), 32)])  # the boundary plane z = +1
    block = values.blocks(np.array([[8, 8, 24]]), (9, 9, 9))[0, :, :, -1]
    assert np.array_equal(values.points(on_cap), block.ravel())


@pytest.mark.parametrize("name", ["cayley_cubic", "sarti_dodecic"])
def test_the_singular_point_search_uses_the_derivatives_of_horner_s_f(name):
    """singular.value_gradient_hessian against central differences of Horner's f (evaluate)."""
    from addon.core.singular import value_gradient_hessian

    c = presets.get(name).surface().normalized_monomials()
    p = np.random.default_rng(2).uniform(-0.8, 0.8, (50, 3))
    f, g, h = value_gradient_hessian(c, p)
    step, eye = 1e-4, np.eye(3)
    scale = np.sum(np.abs(c))
    assert np.allclose(f, evaluate(c, p), rtol=0, atol=1e-14 * scale)
    for a in range(3):
        fd = (evaluate(c, p + step * eye[a]) - evaluate(c, p - step * eye[a])) / (2 * step)
        assert np.allclose(g[:, a], fd, rtol=0, atol=1e-6 * scale)
        for b in range(3):
            fd2 = (
                evaluate(c, p + step * (eye[a] + eye[b])) - evaluate(c, p + step * (eye[a] - eye[b]))
                - evaluate(c, p - step * (eye[a] - eye[b])) + evaluate(c, p - step * (eye[a] + eye[b]))
            ) / (4 * step * step)  # fmt: skip
            assert np.allclose(h[:, a, b], fd2, rtol=0, atol=1e-5 * scale)


def _greedy_distinct(points, tol):
    """Of the points in order, those with no point kept before them within tol (all pairs)."""
    kept = []
    for p in points:
        if all(np.linalg.norm(p - k) > tol for k in kept):
            kept.append(p)
    return np.array(kept).reshape(-1, 3)


@pytest.mark.parametrize("seed", range(6))
def test_points_merged_within_a_tolerance_are_those_a_greedy_pass_over_all_pairs_keeps(seed):
    """singular.distinct: clusters of Newton's arrivals (spread a tenth to three times tol) about
    random centres, and points in the corners of grid cells, each kept unless a kept point before
    it is within tol. The per-cell first pass keeps the first point of each cell of side tol, so
    the reference runs over those."""
    from addon.core.singular import distinct, first_per_cell

    rng = np.random.default_rng(seed)
    tol = 10.0 ** rng.uniform(-7, -2)
    centres = rng.uniform(-1, 1, (40, 3))
    points = centres[rng.integers(40, size=500)] + rng.normal(scale=tol * rng.uniform(0.1, 3), size=(500, 3))
    corners = np.floor(centres / tol) * tol + tol * rng.choice([1e-9, 1 - 1e-9], size=(40, 3))
    points = np.concatenate([points, corners, corners + tol * 0.9])
    merged, one_per_cell = distinct(points, tol), points[first_per_cell(points, tol)]
    assert np.array_equal(merged, _greedy_distinct(one_per_cell, tol))
    assert 40 <= len(merged) < len(one_per_cell) - 10  # merges across cells were made
    assert len(distinct(np.zeros((0, 3)), tol)) == 0 and len(distinct(points[:1], tol)) == 1


def test_a_root_on_a_lattice_edge_is_at_the_end_where_f_vanishes_when_f_keeps_its_sign():
    """Unfolding puts a crossing at f's root on its lattice edge; where an end is on the surface
    (f = 0 to rounding, as at the cone's lattice points with y = z) f may keep one sign along the
    edge in float64. The root is then that end, not the other (Illinois without a bracket walked
    there: a vertex 0.02 R off the cone at N = 48)."""
    from addon.core.project import onto_edges

    mono = np.zeros((3, 3, 3))
    mono[2, 0, 0] = 1.0  # x^2: a double root at x = 0, no sign change
    ua, ub = np.array([[1e-9, 0.2, -0.3], [-0.5, 0.1, 0.1]]), np.array([[0.5, 0.2, -0.3], [-1e-9, 0.1, 0.1]])
    q, _ = onto_edges(mono, ua, ub, "box")
    assert np.allclose(q, [[1e-9, 0.2, -0.3], [-1e-9, 0.1, 0.1]], atol=1e-12)


def test_beside_close_sheets_few_triangles_fold_over_and_the_solid_stays_closed():
    """Endrass's octic at N = 64 has sheets closer than a cell: the share of triangles whose face
    normal is against grad f (central differences of Horner's f at the centroid) stays under 4%
    (Geometry Nodes' Volume to Mesh: 2.9% on the same lattice, bench/bake.md), and the flips that
    repair folds keep the solid closed and oriented."""
    surface = preset_surface("endrass_octic")
    mesh = bake(surface, 64, solid=True)
    inner = ~mesh.cap & ~np.isin(mesh.triangles, mesh.nodes).any(axis=1)
    p = mesh.vertices[mesh.triangles[inner]]
    face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    along = np.einsum("ij,ij->i", face, gradient(surface, p.mean(axis=1))) > 0
    assert min(along.mean(), 1 - along.mean()) < 0.04
    _, counts = edge_counts(mesh.triangles)
    assert np.all(counts == 2), "an edge without exactly two faces"
    t = mesh.triangles
    directed = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]).astype(np.int64)
    assert len(np.unique(directed[:, 0] << 32 | directed[:, 1])) == len(directed), "faces not oriented alike"


@pytest.mark.parametrize("same", [False, True])
def test_the_nearest_point_through_boxes_is_the_nearest_of_all_pairs_within_reach(same):
    """boxes.nearest_within (boxes of the reach's side) against every pair measured: the same
    distance where the nearest is within reach, inf where it is not; with same, a point's
    distance to itself left out. Binary fractions make the distances exact: points on a lattice
    an eighth of the reach apart put many on a box's side, and the shifted copies' nearest lies
    exactly at the reach."""
    from addon.core.boxes import nearest_within

    rng = np.random.default_rng(3)
    r = 1 / 16
    points = rng.integers(-40, 41, (400, 3)) / 128
    shifted = points[:50] + [r, 0.0, 0.0]
    q = points if same else np.concatenate([rng.integers(-60, 61, (300, 3)) / 128, shifted])
    d = np.linalg.norm(q[:, None] - points[None], axis=-1)
    if same:
        d[np.arange(len(q)), np.arange(len(q))] = np.inf
    truth = d.min(axis=1)
    truth[truth > r] = np.inf
    got = nearest_within(q, points, r, same=same)
    assert np.array_equal(got, truth)
    assert np.isinf(got).any() and np.isfinite(got).any() and (same or np.any(got == r))


def test_the_search_s_seed_in_each_box_is_its_vertex_of_least_gradient():
    """boxes.least_in_each_box against a walk over the points: per box of the side (binary
    fractions, so many points lie on boxes' sides), the first point of least value, the boxes
    in their keys' order; values with ties in a box."""
    from addon.core.boxes import box_keys, least_in_each_box

    rng = np.random.default_rng(5)
    side = 1 / 8
    q = rng.integers(-64, 65, (3000, 3)) / 64
    values = rng.integers(0, 6, len(q)).astype(float)  # ties within boxes
    best = {}
    for i, key in enumerate(box_keys(q, side).tolist()):
        if key not in best or values[i] < values[best[key]]:
            best[key] = i
    truth = [best[key] for key in sorted(best)]
    assert least_in_each_box(q, values, side).tolist() == truth
    assert len(truth) > 100 and len(set(values[truth])) > 1


def test_the_vertices_near_the_points_are_those_in_the_boxes_around_theirs():
    """boxes.near_any against the boxes compared point by point: a vertex is marked where a
    point's box is its own or a neighbour (27 boxes), also far beyond the points' boxes."""
    from addon.core.boxes import near_any

    rng = np.random.default_rng(6)
    r = 1 / 16
    points = rng.uniform(-0.3, 0.2, (40, 3))
    q = rng.uniform(-1.0, 1.0, (4000, 3))
    box = np.floor(q / r)[:, None, :] - np.floor(points / r)[None, :, :]
    truth = np.any(np.all(np.abs(box) <= 1, axis=-1), axis=1)
    got = near_any(q, points, r)
    assert np.array_equal(got, truth) and 0 < truth.sum() < len(q) // 2


@pytest.mark.parametrize("solid", [False, True], ids=["open", "solid"])
def test_a_bake_leaves_nothing_for_the_cyclic_collector(solid):
    """Arrays held in a reference cycle live until Python's cyclic collector runs, and it counts
    objects, not bytes: a closure that called itself in the lattice's evaluation kept each
    chunk's powers of kappa, and Sarti's bake at N = 512 peaked at 1.96 GB where it now takes
    1.42. A bake of the ball's lattice (kappa's powers), nodes joined, makes no cycle at all."""
    surface = preset_surface("kummer")
    bake(surface, 24, solid)  # the pool's threads and the case table made first
    gc.collect()
    gc.set_debug(gc.DEBUG_SAVEALL)
    try:
        mesh = bake(surface, 40, solid)
        gc.collect()
        garbage = [type(o).__name__ for o in gc.garbage]
    finally:
        gc.set_debug(0)
        gc.garbage.clear()
    assert len(mesh.nodes) == 16
    assert garbage == []


def on_the_heart_s_ellipse(p):
    """The Taubin heart's grad f = 0 along the ellipse x^2 + 9/4 y^2 = 1, z = 0 of a smooth sheet
    (f vanishes to third order there: Newton's points converge slowly, to 1e-4 or so)."""
    return (np.abs(p[:, 0] ** 2 + 2.25 * p[:, 1] ** 2 - 1) < 1e-3) & (np.abs(p[:, 2]) < 1e-3)


def on_the_cross_cap_s_axis(p):
    """The cross cap's axis x = y = 0, singular all along (f and grad f are of degree 2 or more in
    x and y): below its pinch point at the origin a line of the real surface standing alone in
    space (4 x^2 (z^2 + z) + y^2 (z^2 - 1) of one sign across it, vanishing whole at z = -1,
    H = 0), between it and the pinch point at z = 1 its double line, above a lone line again."""
    return (np.abs(p[:, :2]) < 1e-6).all(axis=1)


@pytest.mark.parametrize(
    "name, on_curve", [("heart", on_the_heart_s_ellipse), ("cross_cap", on_the_cross_cap_s_axis)]
)
def test_the_bake_report_tells_points_on_curves_of_singular_points_from_nodes_finer_than_the_lattice(
    name, on_curve
):
    """Points of a curve along which grad f vanishes are not isolated nodes, which a higher
    resolution could join: the report counts them apart ("lie on curves of singular points"), and
    the points node_kinds.on_curves calls so are the curves' (closed forms), the others not."""
    from addon.core.node_kinds import on_curves

    surface = preset_surface(name)
    s = bake(surface, 96).stats
    curves = s["singular_points_on_curves"]
    assert 0 < curves <= s["singular_points_found"] - s["singular_points_joined"]
    line = nodes_made_vertices(s)
    assert f"{curves} lie on curves of singular points, not made single vertices" in line
    points = singular_points(surface.monomials, surface.radius, surface.clip, starts=4000)
    mono, cell = surface.normalized_monomials(), 2.0 / 96
    called = on_curves(mono, points / surface.radius, cell)
    assert called.any()
    assert np.array_equal(called, on_curve(points))


def test_the_bake_report_says_how_many_singular_points_are_left_and_what_may_join_them():
    """The line the command line prints and Blender reports: at N = 64 Endrass's octic has
    nodes the lattice does not resolve (114 of the 140 found are joined), at N = 128 none."""
    coarse, fine = (bake(preset_surface("endrass_octic"), n).stats for n in (64, 128))
    left = coarse["singular_points_found"] - coarse["singular_points_joined"]
    assert left > 0
    joined, found = coarse["singular_points_joined"], coarse["singular_points_found"]
    assert nodes_made_vertices(coarse) == (
        f"{joined} of {found} singular points made vertices "
        f"(the other {left} are finer than the lattice: a higher resolution may join them)"
    )
    assert nodes_made_vertices(fine) == "144 of 144 singular points made vertices"
