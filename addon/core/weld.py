"""Vertices at one point, to float32, made one: the triangles between them have no area.

Newton moves each crossing along its own gradient line onto f = 0, and where the lines of two
crossings of a triangle meet the surface at one point (radially onto a sphere, along a plane's
normal) the two land there to the last bits: the unit sphere at N = 48 had 190 triangles with
two corners within 1e-12 R of each other, the torus 888 at N = 128, Steiner's surface 144 beside
its double lines. Such a triangle has no normal, and a 3D print's checks call it degenerate.
Blender keeps a mesh's coordinates in float32, and STL writes them so: two corners less than
sqrt(3) float32 steps apart at R (2^-23 R each, 2.1e-7 R) may round to one point there. The
Labs septic's solid at N = 128 had 4 edges under 1e-9 R (down to 4.5e-12) and 8 triangles with
two corners at one float32 point.

An edge shorter than WELD (in R) is collapsed, its two ends made one vertex (a node's, if either
is one, else one on the volume's boundary, whose cap triangles take their normal from it), where
that keeps the mesh a manifold (the link condition: the two ends share no neighbour but the
third corners of the edge's own triangles, and two ends on the surface's border only along a
border edge); the triangles on the edge then have a repeated corner and are dropped
(mesh._drop_degenerate). Vertices at one point that no collapse could make one while keeping a
manifold (four at a point round a tube the lattice flattened onto the cross cap's lone line, two
in one cell on the seed quartic's double lines) came from lattice points on those lines given the
wrong sign; zero_signs.py gives them the right one.
"""

import numpy as np

from .incidence import any_corner

WELD = 3e-7  # of R: past sqrt(3) float32 steps at R, so no two corners of a triangle round to one point


def survivors(q, triangles, nodes, border):
    """(V,) each vertex's id once the short edges' ends are made one vertex (the module's
    docstring): its own, or the one it went into (map triangles and nodes by it). border (V,)
    bool: the vertices on the volume's boundary."""
    label = np.arange(len(q))
    edges = _short_edges(q, triangles)
    if not len(edges):
        return label
    touched = np.zeros(len(q), bool)
    touched[edges.ravel()] = True
    rows = np.flatnonzero(any_corner(touched, triangles))
    rank = border.astype(int)  # which end stays: a node's, then one on the boundary
    rank[nodes] = 2
    into = _collapse(triangles[rows].tolist(), edges, rank)
    for b, a in into.items():
        label[b] = _end(into, a)  # a survivor may itself have gone into another: its last
    return label


def _short_edges(q, triangles):
    """(E, 2) the triangles' edges shorter than WELD, each once, shortest first: compared by x
    first (one gather per corner), the few that close then in full."""
    corners = [np.take(np.ascontiguousarray(q[:, 0]), triangles[:, k]) for k in range(3)]
    found = []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        gap = corners[a] - corners[b]
        close = np.flatnonzero(np.abs(gap, out=gap) <= WELD)
        ends = triangles[close][:, [a, b]]
        short = np.linalg.norm(q[ends[:, 0]] - q[ends[:, 1]], axis=1) <= WELD
        found.append(ends[short & (ends[:, 0] != ends[:, 1])])
    edges = np.unique(np.sort(np.concatenate(found), axis=1), axis=0)
    return edges[np.argsort(np.linalg.norm(q[edges[:, 0]] - q[edges[:, 1]], axis=1), kind="stable")]


def _collapse(tris, edges, rank):
    """{gone: survivor} collapsing the edges in turn on the triangles round them (tris: lists of
    three ids, every triangle with a corner on an edge), each where the link condition holds on
    the mesh as the collapses before it left it; the end of higher rank stays (two nodes stay
    two)."""
    around = {}  # vertex: indices into tris of its triangles
    for t, corners in enumerate(tris):
        for v in corners:
            around.setdefault(v, set()).add(t)
    into = {}
    for a, b in edges.tolist():
        a, b = _end(into, a), _end(into, b)
        if a == b or rank[a] == rank[b] == 2:
            continue
        if rank[b] > rank[a]:
            a, b = b, a
        if not _link_holds(tris, around, a, b):
            continue
        for t in around.pop(b):
            tris[t] = [a if v == b else v for v in tris[t]]
            if len(set(tris[t])) < 3:  # the edge's own triangle: gone
                for v in set(tris[t]):
                    around.get(v, set()).discard(t)
            else:
                around[a].add(t)
        into[b] = a
    return into


def _end(into, v):
    while v in into:
        v = into[v]
    return v


def _link_holds(tris, around, a, b):
    """Whether collapsing the edge (a, b) keeps the mesh a manifold: the ends' common neighbours
    are the third corners of the triangles on the edge (at most two), and ends both on the
    border (an edge used by one triangle) only where the edge is one."""
    shared = around[a] & around[b]
    if not shared or len(shared) > 2:
        return False
    third = {v for t in shared for v in tris[t] if v not in (a, b)}
    neighbours = [{v for t in around[x] for v in tris[t]} - {x} for x in (a, b)]
    if (neighbours[0] & neighbours[1]) != third:
        return False
    on_border = [_on_border(tris, around, x) for x in (a, b)]
    return not (on_border[0] and on_border[1] and len(shared) == 2)


def _on_border(tris, around, v):
    """Whether an edge at v is used by one triangle only."""
    uses = {}
    for t in around[v]:
        corners = tris[t]
        i = corners.index(v)
        for w in (corners[(i + 1) % 3], corners[(i + 2) % 3]):
            uses[w] = uses.get(w, 0) + 1
    return any(count == 1 for count in uses.values())
