"""Singular points as mesh vertices: cones meet in one point.

Near a node the lattice cannot tell the two nappes of the cone apart (the piecewise-linear zero
set shows a thin tube or a gap there). The mesher therefore finds the singular points themselves
(Newton on grad f = 0, singular.refine, started from the vertices where |grad f| is least), cuts
out the triangles within ``r`` of each, and joins each rim left behind (one per sheet through the
point) to the point by a fan of triangles. A rim is joined only when it is a closed loop and the
segment from the point to each rim vertex runs along the surface (its midpoint within r/5 of
f = 0): the tangent cone at a node is made of lines through it, a sheet passing by is not.
"""

import numpy as np

from .loops import closed_loops
from .project import distance
from .singular import refine

SEED_CELL = 1 / 48  # one seed per box of this side (in R), whatever the resolution
# f and grad f below this share of their terms' sizes: a node, also where a parameter is a
# float32 (Blender's properties) away from the record value and the node has opened into a neck
# of width ~sqrt(1e-8) R, far below any lattice cell.
NEAR_SINGULAR = 1e-6
RIM_CELLS = 3.0  # r in lattice cells
MIN_RIM_CELLS = 1.5
RETRY_SHARES = (1.0, 0.75, 0.55)  # of the largest radius: a smaller cut where a rim is pinched
MIDPOINT_SHARE = 0.2


def find_singular(mono, q, grad, clip, cell):
    """Singular points (M, 3) in q: Newton on grad f = 0 (singular.refine) from the vertex of
    least |grad f| in each box of side SEED_CELL (or two cells, if larger). A node is where
    |grad f| falls to 0, so its box's least is beside it; a global threshold would not do, as
    |grad f| spans orders of magnitude across the volume at high degree."""
    side = max(2 * cell, SEED_CELL)
    order = np.argsort(np.einsum("ij,ij->i", grad, grad))  # least |grad f| first
    _, first = np.unique(_box_keys(q[order], side), return_index=True)  # each box's first
    first = order[first]
    # A node's seeds lie in its box or the next: one that leaves for farther is given up.
    return refine(mono, 1.0, clip, q[first], iterations=30, tolerance=NEAR_SINGULAR, reach=3 * side)


def _cell_keys(cells):
    """One int64 per integer box index (..., 3), |index| < 2^20."""
    c = cells + (1 << 20)
    return (c[..., 0] << 42) | (c[..., 1] << 21) | c[..., 2]


def _box_keys(q, side):
    """The key of the box of the given side holding each point."""
    return _cell_keys(np.floor(q / side).astype(np.int64))


def _near_any(q, points, r):
    """(V,) bool: the vertices in the boxes of side r around the points' boxes (a superset of
    those within r of a point), from a dense table of the boxes: no sort over the mesh."""
    if not len(points):
        return np.zeros(len(q), bool)
    lo = np.floor(points.min(axis=0) / r).astype(np.int64) - 1
    hi = np.floor(points.max(axis=0) / r).astype(np.int64) + 1
    marked = np.zeros(tuple(hi - lo + 1), bool)
    base = np.floor(points / r).astype(np.int64) - lo
    for offset in np.stack(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1], indexing="ij"), -1).reshape(-1, 3):
        i = base + offset
        marked[i[:, 0], i[:, 1], i[:, 2]] = True
    box = np.floor(q / r).astype(np.int64) - lo
    inside = np.all((box >= 0) & (box <= hi - lo), axis=1)
    out = np.zeros(len(q), bool)
    b = box[inside]
    out[inside] = marked[b[:, 0], b[:, 1], b[:, 2]]
    return out


class _VertexGrid:
    """Vertices (of those listed, default all) bucketed in cubes of side r, for the ones within r
    of a point."""

    def __init__(self, q, r, listed=None):
        self.q, self.r = q, r
        listed = np.arange(len(q)) if listed is None else listed
        keys = _box_keys(q[listed], r)
        order = np.argsort(keys)
        self.order, self.sorted = listed[order], keys[order]

    def near(self, p, radius):
        """Indices of the vertices within radius (<= r) of p."""
        base = np.floor(p / self.r).astype(np.int64)
        offsets = np.stack(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1], indexing="ij"), -1).reshape(-1, 3)
        keys = _cell_keys(base + offsets)
        lo, hi = np.searchsorted(self.sorted, keys), np.searchsorted(self.sorted, keys, side="right")
        idx = np.concatenate([self.order[a:b] for a, b in zip(lo, hi, strict=True)])
        return idx[np.sum((self.q[idx] - p) ** 2, axis=1) <= radius**2]


def _incidence(triangles, count):
    corners = triangles.ravel()
    order = np.argsort(corners, kind="stable")
    starts = np.searchsorted(corners[order], np.arange(count + 1))
    return order // 3, starts


def _rims(removed):
    """Closed loops of the directed edges that the removed triangles share with kept ones (edges
    used once among the removed), or None where they do not chain into simple loops."""
    edges = np.concatenate([removed[:, [0, 1]], removed[:, [1, 2]], removed[:, [2, 0]]])
    undirected = np.sort(edges, axis=1).astype(np.int64)
    _, inverse, counts = np.unique(
        undirected[:, 0] << 32 | undirected[:, 1], return_inverse=True, return_counts=True
    )
    rim = edges[counts[inverse] == 1]
    nxt = {}
    for a, b in rim:
        if a in nxt:
            return None, rim
        nxt[int(a)] = int(b)
    return closed_loops(nxt), rim


def join(mono, q, triangles, cap, points, cell, clip):
    """Make each isolated singular point a vertex joined to its sheets. Returns the new vertices
    (q with the points appended), triangles, cap flags, the points' vertex indices, and a count of
    the points left alone (clustered, at the boundary, or rims that are not the node's cones)."""
    reach = RIM_CELLS * cell
    nearby = np.nonzero(_near_any(q, points, reach)[triangles].any(axis=1))[0]  # the cuts' candidates
    grid = _VertexGrid(q, reach, np.unique(triangles[nearby]))
    tri_of, starts = _incidence(triangles[nearby], len(q))
    tri_of = nearby[tri_of]
    drop, added, node_ids, node_points, skipped = [], [], [], [], 0
    taken = np.zeros(len(triangles), bool)  # cut out for a node already: balls' triangles may touch
    solid = bool(cap.any())
    limits = [_rim_radius(s, np.delete(points, n, axis=0), clip, cell, solid) for n, s in enumerate(points)]
    first = _first_cuts(mono, points, limits, q, triangles, cap, grid, tri_of, starts, cell)
    for n, s in enumerate(points):
        cut = first[n]
        if cut is not None and taken[cut[0]].any():
            cut = None
        if cut is None:  # the smaller radii, one by one
            for r in (limits[n] * f for f in RETRY_SHARES[1:] if limits[n] * f >= MIN_RIM_CELLS * cell):
                cut = _cut(mono, s, r, q, triangles, cap, taken, grid, tri_of, starts)
                if cut is not None:
                    break
        if cut is None:
            skipped += 1
            continue
        tris, rim = cut
        taken[tris] = True
        node = len(q) + len(node_ids)
        drop.append(tris)
        added.append(np.column_stack([rim[:, 0], rim[:, 1], np.full(len(rim), node)]))
        node_ids.append(node)
        node_points.append(s)
    keep = np.ones(len(triangles), bool)
    if drop:
        keep[np.concatenate(drop)] = False
    new = np.concatenate(added) if added else np.zeros((0, 3), int)
    vertices = np.concatenate([q, np.reshape(node_points, (-1, 3))])
    out_tris = np.concatenate([triangles[keep], new])
    out_cap = np.concatenate([cap[keep], np.zeros(len(new), bool)])
    return vertices, out_tris, out_cap, np.array(node_ids, int), skipped


def _cut(mono, s, r, q, triangles, cap, taken, grid, tri_of, starts):
    """The triangles within r of s and the rim they leave (directed edges), or None where the
    rim is not made of closed loops swept by lines through s (or touches the cap or another
    point's cut)."""
    found = _cut_geometry(s, r, q, triangles, cap, grid, tri_of, starts)
    if found is None or taken[found[0]].any():
        return None
    tris, rim, loops = found
    return (tris, rim) if _cones_hold(mono, q, [(s, loops, r)])[0] else None


def _cut_geometry(s, r, q, triangles, cap, grid, tri_of, starts):
    """_cut's part that needs no f: (triangles, rim, loops), or None (no vertex, the cap, or a rim
    that is not closed loops of three or more)."""
    verts = grid.near(s, r)
    if not len(verts):
        return None
    tris = np.unique(np.concatenate([tri_of[starts[v] : starts[v + 1]] for v in verts]))
    if cap[tris].any():
        return None
    loops, rim = _rims(triangles[tris])
    if not loops or any(len(loop) < 3 for loop in loops):
        return None
    return tris, rim, loops


def _first_cuts(mono, points, limits, q, triangles, cap, grid, tri_of, starts, cell):
    """Every point's cut at its full radius (RETRY_SHARES[0]), the cone test of all of them in
    one evaluation of f: per point (triangles, rim) or None (also where the radius is below
    MIN_RIM_CELLS). Whether another point's cut took its triangles is the caller's to check."""
    found = []
    for s, limit in zip(points, limits, strict=True):
        r = limit * RETRY_SHARES[0]
        geometry = None
        if r >= MIN_RIM_CELLS * cell:
            geometry = _cut_geometry(s, r, q, triangles, cap, grid, tri_of, starts)
        found.append((s, geometry, r))
    tested = [(s, g[2], r) for s, g, r in found if g is not None]
    held = iter(_cones_hold(mono, q, tested))
    return [None if g is None or not next(held) else (g[0], g[1]) for _, g, _ in found]


def _rim_radius(s, others, clip, cell, solid):
    """RIM_CELLS cells, less where another singular point is nearer (the cut-out balls stay
    apart) and, for the solid, where the boundary is (its cap is not cut); under MIN_RIM_CELLS
    the point is left alone. In the open surface a cut may reach the boundary: its rim then runs
    along the surface's own border there, and the fan closes it just the same."""
    apart = np.min(np.linalg.norm(others - s, axis=1)) if len(others) else np.inf
    r = min(RIM_CELLS * cell, 0.4 * apart)
    if solid:
        r = min(r, (1.0 - (np.max(np.abs(s)) if clip == "box" else np.linalg.norm(s))) / 1.25)
    return r


def _cones_hold(mono, q, cuts):
    """Per cut (s, loops, r): whether every rim is swept by lines through s that lie on the
    surface (each rim vertex's midpoint with s within MIDPOINT_SHARE r of f = 0), the midpoints
    of all the cuts in one evaluation of f."""
    mids = [0.5 * (q[loop] + s) for s, loops, _ in cuts for loop in loops]
    far = distance(mono, np.concatenate(mids)) if mids else np.zeros(0)
    out, at = [], 0
    for _, loops, r in cuts:
        ok = True
        for loop in loops:
            ok &= not np.max(far[at : at + len(loop)]) > MIDPOINT_SHARE * r  # NaN (grad 0) passes
            at += len(loop)
        out.append(ok)
    return out
