"""Singular points as mesh vertices: cones meet in one point.

Near a node the lattice cannot tell the two nappes of the cone apart (the piecewise-linear zero
set shows a thin tube or a gap there). The mesher therefore finds the singular points themselves
(node_search.py), tells the nodes and cusps from points of curves (node_kinds.py), cuts out the
triangles within ``r`` of each isolated one, and joins each rim left behind (one per nappe of
the cone) to the point by a fan of triangles. A cut is made only when its rims are a cone's —
two closed loops on opposite sides of the point, or one or two where the cut reaches the
volume's boundary; one at an isolated cusp, whose one sheet comes to a point (its Hessian
degenerate, node_kinds.kinds) — and the segment from the point to each rim vertex runs along
the surface (its midpoint within r/5 of f = 0; within 0.3 r in a last round for the points
left): the tangent cone at a node is made of lines through it, a sheet passing by is not.
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .boxes import Grid, near_any, nearest_within
from .incidence import any_corner, components, incidence, ranges
from .project import distance
from .rims import group_loops
from .volume_map import extent, on_border

RIM_CELLS = 3.0  # r in lattice cells
APART_SHARE = 0.4  # of the distance to the nearest other point (_rim_radius)
WIDE_RIM_CELLS, WIDE_SHARE = 4.0, 0.6  # the last try's radius
MIN_RIM_CELLS = 1.5
CLOSE_RIM_CELLS = 0.5  # the last round's least radius, for points nearer each other (join)
# join: a node this near the volume's boundary may have one nappe inside. Its other nappe's part
# inside lies within about this of the node, under the lattice's sight: Endrass's octic has 16
# nodes 0.21 cells inside at N = 64 (and at 96) with the cone's axis along the radius, which at
# 0.1 were left unjoined at both sizes, 0.3 and 0.5 joining them; at N = 160 to 240 they are 0.52
# to 0.78 cells inside, their outer nappes' needles (thinner than a cell) unseen, and 1.0 joins
# them at 160, 192, 208, 224 and 240 (no other preset's joins change at N = 48 to 192)
BOUNDARY_CELLS = 1.0
RETRY_SHARES = (1.0, 0.75, 0.55)  # of the largest radius: a smaller cut where a rim is pinched
MIDPOINT_SHARE = 0.2  # _cones_hold: a segment's midpoint within this share of r of f = 0
# join's last round: radii up to this share of the way to the nearest other point, these shares
# of that, and the midpoints' test at this share
LATE_APART_SHARE, LATE_SHARES, LATE_MIDPOINT_SHARE = 0.7, (1.0, 0.9, 0.8, 0.7, 0.6, 0.5), 0.3
LADDER_CELLS, LADDER_STEP = 5.0, 0.25  # _ladder: the radii the points left at last try, in cells
FAR_APART_SHARE = 0.85
# _ladder's two runs: (the share of the way to the nearest other point a radius stays under, the
# segments' test's share, the share of the way a radius must be above)
LADDERS = ((LATE_APART_SHARE, LATE_MIDPOINT_SHARE, 0.0), (FAR_APART_SHARE, MIDPOINT_SHARE, LATE_APART_SHARE))


def _sorted_unique(values):
    ordered = np.sort(values)
    return ordered[np.concatenate([[True], ordered[1:] != ordered[:-1]])] if len(ordered) else ordered


@dataclass
class _Around:
    """What the cuts read of the mesh: vertices q, triangles, the vertex grid, each vertex's
    surface triangles (tri_of[starts[v]:starts[v + 1]]: never the solid's cap) and the vertices
    on the volume's boundary."""

    q: np.ndarray
    triangles: np.ndarray
    grid: Grid
    tri_of: np.ndarray
    starts: np.ndarray
    border: np.ndarray

    def star_many(self, owner, verts):
        """The triangles around groups of vertices (owner ascending): (owner, triangle) pairs,
        each owner's triangles ascending."""
        lo = self.starts[verts]
        count = self.starts[verts + 1] - lo
        keys = np.repeat(owner.astype(np.int64), count) * len(self.triangles) + self.tri_of[ranges(lo, count)]
        keys = _sorted_unique(keys)
        return keys // len(self.triangles), keys % len(self.triangles)


def _around(q, triangles, cap, points, reach, border):
    """The _Around of the surface triangles within reach of the points (the cuts' candidates).
    The solid's cap is never cut: a cut that reaches the boundary has its rim along the
    surface's border there, as in the open surface, and the cap's triangles on those edges
    stay, each then beside a fan triangle (watertight)."""
    near = near_any(q, points, reach)
    nearby = np.flatnonzero(any_corner(near, triangles) & ~cap)
    corners = triangles[nearby]
    tri_of, starts = incidence(corners, len(q))
    grid = Grid(q, reach, np.flatnonzero(np.diff(starts)))  # the vertices of those triangles
    return _Around(q, triangles, grid, nearby[tri_of], starts, border)


def join(mono, q, triangles, cap, points, cusps, cell, clip):
    """Make each isolated singular point a vertex joined to its sheets (points: none of a curve
    of singular points; cusps: which are cusps, kinds). Returns the new vertices (q with the
    points appended), triangles, cap flags, the points' vertex indices, and the indices of the
    points left alone (clustered, or rims that are not the node's cones)."""
    border = on_border(q, clip)
    m = _around(q, triangles, cap, points, RIM_CELLS * cell, border)
    drop, added, node_ids, node_points = [], [], [], []
    taken = np.zeros(len(triangles), bool)  # cut out for a node already: balls' triangles may touch
    reaches = (
        RIM_CELLS / APART_SHARE, WIDE_RIM_CELLS / WIDE_SHARE, RIM_CELLS / LATE_APART_SHARE,
        LADDER_CELLS / LATE_APART_SHARE, LADDER_CELLS / FAR_APART_SHARE,
    )  # fmt: skip
    reach = max(reaches) * cell  # a farther point bounds no radius
    apart = nearest_within(points, points, reach, same=True)  # each point's nearest other (_rim_radius)
    limits = _rim_radius(apart, cell)
    wide = _rim_radius(apart, cell, WIDE_RIM_CELLS, WIDE_SHARE)
    cuts, left = {}, []
    # a cut of one rim is a cone's at a cusp, and at a node on the volume's boundary (within
    # BOUNDARY_CELLS), whose other nappe is outside: x^2 + y^2 = (z - 1)^2 in the unit ball
    one_rim = cusps | (extent(points, clip) >= 1.0 - BOUNDARY_CELLS * cell)
    tries = _tries(mono, points, limits, m, cell, one_rim)
    for n in range(len(points)):  # in order, each its largest cut that holds and is free
        cut = next((c for c in tries(n) if not taken[c[0]].any()), None)
        if cut is None:
            left.append(n)
            continue
        cuts[n] = cut
        taken[cut[0]] = True
    # Once the others' cuts are made, a wider one where no vertex was in reach (_rim_radius);
    # last, a point nearer another than its smallest cut's radius allows, cuts down to
    # CLOSE_RIM_CELLS (made after every other, so that none of them is lost to it).
    if left:
        m = _around(q, triangles, cap, points[left], WIDE_RIM_CELLS * cell, border)
        left = _late_round(mono, points, left, np.where(wide > limits, wide, 0.0), m, taken, cuts, one_rim)
    for share in RETRY_SHARES:
        r = limits * share
        close = (r < MIN_RIM_CELLS * cell) & (r >= CLOSE_RIM_CELLS * cell)
        if left and close[left].any():
            left = _late_round(mono, points, left, np.where(close, r, 0.0), m, taken, cuts, one_rim)
    # Last of all, the points still left try radii up to LATE_APART_SHARE of the way to their
    # nearest neighbour, in finer steps (LATE_SHARES), with the segments' test looser
    # (LATE_MIDPOINT_SHARE): near another node the surface leaves its tangent cone within a
    # cell, and the lattice shows the cone only a cell or more out. The Labs septic at N = 128
    # has two nodes 2.5 cells from others: the segments to their rim vertices near the cone's
    # axis have midpoints 0.23 to 0.43 r off f = 0 at r = 0.75 to 1.5 cells (the others' 0.01 r).
    # Balls may overlap now: no cut takes a triangle another took, and r stays below the way.
    late = _rim_radius(apart, cell, RIM_CELLS, LATE_APART_SHARE)
    for share in LATE_SHARES:
        if not left:
            break
        r = late * share
        radii = np.where(r >= CLOSE_RIM_CELLS * cell, r, 0.0)
        left = _late_round(mono, points, left, radii, m, taken, cuts, one_rim, LATE_MIDPOINT_SHARE)
    if left:  # both ladders read one _Around: their points are these or fewer
        m = _around(q, triangles, cap, points[left], LADDER_CELLS * cell, border)
    for way, share, above in LADDERS:
        if left:
            floor = above * apart if above else np.zeros(len(points))  # no 0 * inf where none is near
            left = _ladder(
                mono, points, left, (way * apart, share, floor, late), m, taken, cuts, one_rim, cell
            )
    for n, (tris, rim) in sorted(cuts.items()):
        node = len(q) + len(node_ids)
        drop.append(tris)
        added.append(np.column_stack([rim[:, 0], rim[:, 1], np.full(len(rim), node)]))
        node_ids.append(node)
        node_points.append(points[n])
    keep = np.ones(len(triangles), bool)
    if drop:
        keep[np.concatenate(drop)] = False
    new = np.concatenate(added) if added else np.zeros((0, 3), int)
    vertices = np.concatenate([q, np.reshape(node_points, (-1, 3))])
    out_tris = np.concatenate([triangles[keep], new])
    out_cap = np.concatenate([cap[keep], np.zeros(len(new), bool)])
    return vertices, out_tris, out_cap, np.array(node_ids, int), np.array(left, int)


def _ladder(mono, points, left, rungs, m, taken, cuts, one_rim, cell):
    """The points still left once those left try radii from LADDER_CELLS down to MIN_RIM_CELLS a
    LADDER_STEP at a time, cuts made as in _late_round. rungs: (each point's largest radius, the
    segments' test's share, the radius a point's must be above, the last round's largest: not
    judged again). LADDERS runs it twice, last of all: up to LATE_APART_SHARE of the way to the
    nearest other point with the last round's looser test, then from there to FAR_APART_SHARE of
    the way with the first rounds' strict one. The rounds before tried few radii, and Endrass's
    orbit of 16 nodes 0.007 R inside the ball, their outer nappes' needles thinner than a cell,
    holds at some radii and not at those: at N = 80 at 2.25 cells, at 112 at 4.5 and at 48 and
    176 at 5 cells (joined 128 of 144 at N = 80, 112 and 176 before, 88 of 136 found at 48). The
    second reaches its flattest cones at N = 104 (4.7 cells from their neighbours, their tips
    lost for 3.2 cells: 140 of 144 before) and 5 more of the Labs septic's at N = 64 (43 of 71
    before); allowed the first's looser test so far out, Endrass's fans at N = 48 stood 1.7 cells
    off f = 0 (the rest of that mesh 1.4). Each point is judged once at each radius. m: the
    _Around of the points within LADDER_CELLS."""
    limit, share, floor, late = rungs
    judged = np.full(len(points), np.inf)  # each point's last radius
    for cells in np.arange(LADDER_CELLS, MIN_RIM_CELLS - 1e-9, -LADDER_STEP):
        r = np.minimum(cells * cell, limit)
        fresh = (r < judged) & (r > floor) & (r != late) & (r >= CLOSE_RIM_CELLS * cell)
        judged = np.where(fresh, r, judged)
        left = _late_round(mono, points, left, np.where(fresh, r, 0.0), m, taken, cuts, one_rim, share)
        if not left:
            break
    return left


def _tries(mono, points, limits, m, cell, one_rim):
    """tries(n): point n's cuts that hold, at the shares of its radius (RETRY_SHARES, down to
    MIN_RIM_CELLS), largest first, each (triangles, rim). A share is judged for every point that
    has no holding cut at a larger one in one evaluation of f; one whose holding cut is taken by
    another point's has its smaller ones judged when asked."""
    first = {}  # n: (the share's index, the cut)
    pending = list(range(len(points)))
    for k, share in enumerate(RETRY_SHARES):
        radii = np.where(limits * share >= MIN_RIM_CELLS * cell, limits * share, 0.0)
        first |= {n: (k, cut) for n, cut in _judged(mono, points, pending, radii, m, one_rim).items()}
        pending = [n for n in pending if n not in first]

    def tries(n):
        if n not in first:
            return
        k, cut = first[n]
        yield cut
        for share in RETRY_SHARES[k + 1 :]:
            r = limits[n] * share
            if r >= MIN_RIM_CELLS * cell:
                cut = _judged(mono, points, [n], {n: r}, m, one_rim).get(n)
                if cut is not None:
                    yield cut

    return tries


def _judged(mono, points, which, radii, m, one_rim, avoid=None, share=MIDPOINT_SHARE):
    """{n: (triangles, rim)} of the points `which` whose cut at radii[n] (0: none) is a cone's
    (one rim may do where one_rim[n]: a cusp, or a point on the boundary, join) and holds
    (_cones_hold), judged in one evaluation of f."""
    found = [(n, g) for n, g in _cut_geometries(points, which, radii, m, one_rim, avoid) if g is not None]
    held = _cones_hold(mono, m.q, [(points[n], g[2], radii[n]) for n, g in found], share)
    return {n: (g[0], g[1]) for (n, g), ok in zip(found, held, strict=True) if ok}


def _late_round(mono, points, left, radii, m, taken, cuts, one_rim, share=MIDPOINT_SHARE):
    """A round after the first (at radii, 0: none) for the points left, judged together
    (_judged) with the cuts already made left out, so two rims may share edges, each fanned from
    its own side; in the points' order each that takes no triangle another took is made
    (cuts[n], taken marked). Returns the points still left."""
    found = _judged(mono, points, left, radii, m, one_rim, taken, share)
    for n in left:
        cut = found.get(n)
        if cut is not None and taken[cut[0]].any():  # judged again beside the cuts made since
            cut = _judged(mono, points, [n], radii, m, one_rim, taken, share).get(n)
        if cut is not None and not taken[cut[0]].any():
            cuts[n] = cut
            taken[cut[0]] = True
    return [n for n in left if n not in cuts]


def _cut_geometries(points, which, radii, m, one_rim, avoid=None):
    """[(n, (triangles, rim, loops) or None)] for the points `which` with radii[n] > 0, in that
    order: the part of a cut that needs no f, for every point at once. A cut is the triangles
    around the vertices within radii[n] of point n (avoid: triangles left out); None where it has
    no vertex, or its rims are not a cone's (_Groups.cones) even once mended
    (_mended: the kept triangles it surrounds taken too, and of pieces beyond a cone's two nappes
    the two opposite ones kept). Made one by one, the cuts took 0.12 s of the joins' 0.29 for
    Sarti's dodecic's 440 nodes at N = 256, and the mends 0.23 s of Endrass's 0.30 at N = 64
    (scratch runs)."""
    which = [n for n in which if radii[n] > 0]
    k = len(which)
    if not k:
        return []
    s, single = points[which], one_rim[which]
    owner, verts = m.grid.near_many(s, np.array([radii[n] for n in which], float))
    owner, tris = m.star_many(owner, verts)
    if avoid is not None:
        keep = ~avoid[tris]
        owner, tris = owner[keep], tris[keep]
    none = np.bincount(owner, minlength=k) == 0
    keep = ~none[owner]
    first = _Groups.of(m, owner[keep], tris[keep], k)
    cone = first.cones(s, single, m)
    mend = ~none & ~cone
    again, cone_again = first, np.zeros(k, bool)
    if mend.any():
        again = _Groups.of(m, *_mended(m, s, first, mend, avoid), k)
        cone_again = again.cones(s, single, m)  # only the mended groups have triangles in again
    return [
        (n, first.cut(j) if cone[j] else again.cut(j) if cone_again[j] else None) for j, n in enumerate(which)
    ]


@dataclass
class _Groups:
    """Cuts of k groups at once: their triangles (owner ascending, each group's ascending), the
    rims (each group's edges used once) and, where a group's rim chains (good), its loops: their
    vertices in order (loop_vertices), each loop from loop_starts, of group loop_owner (rims.py:
    in the order a walk along one group's rim gives them)."""

    k: int
    owner: np.ndarray
    tris: np.ndarray
    rim: np.ndarray
    rim_owner: np.ndarray
    good: np.ndarray
    loop_vertices: np.ndarray
    loop_starts: np.ndarray
    loop_owner: np.ndarray

    @classmethod
    def of(cls, m, owner, tris, k):
        return cls(k, owner, tris, *group_loops(m.triangles[tris], owner, k))

    def lengths(self):
        return np.diff(np.append(self.loop_starts, len(self.loop_vertices)))

    def cones(self, s, one_rim, m):
        """(k,) bool: whether each group's rims are a cone's at s: closed loops of three or more,
        two on opposite sides of s (their vertices' means), or one or two where they run along the
        surface's border (the volume's boundary); where one_rim one rim does too: at a cusp (an
        isolated point whose Hessian is degenerate, kinds) its one sheet's, x^2 + y^2 = z^3 being
        a spike, not two nappes; at a node on the boundary the nappe inside (join)."""
        k, length = self.k, self.lengths()
        loops = np.bincount(self.loop_owner, minlength=k)
        short = np.bincount(self.loop_owner, weights=length < 3, minlength=k) > 0
        border = np.bincount(self.rim_owner, weights=m.border[self.rim].any(axis=1), minlength=k) > 0
        opposite = np.zeros(k, bool)
        pairs = np.flatnonzero(loops == 2)
        if len(pairs):
            centre = _loop_means(m.q, self.loop_vertices, self.loop_starts, length)
            first = np.searchsorted(self.loop_owner, pairs)  # each pair's two loops: rows first, first + 1
            side = np.einsum("ij,ij->i", centre[first] - s[pairs], centre[first + 1] - s[pairs])
            opposite[pairs] = side < 0.0
        cone = np.where(border, loops <= 2, (one_rim & (loops == 1)) | opposite)
        return self.good & ~short & (loops > 0) & cone

    @cached_property
    def _offsets(self):
        """Where each group's triangles, rim and loops start, and their ends (k + 1 each), and
        each loop's start and end in loop_vertices."""
        groups = np.arange(self.k + 1)
        at = [np.searchsorted(o, groups).tolist() for o in (self.owner, self.rim_owner, self.loop_owner)]
        return at, np.append(self.loop_starts, len(self.loop_vertices)).tolist()

    def cut(self, j):
        """Group j's (triangles, rim, loops)."""
        (tri_at, rim_at, loop_at), bounds = self._offsets
        loops = [self.loop_vertices[bounds[i] : bounds[i + 1]] for i in range(loop_at[j], loop_at[j + 1])]
        return self.tris[tri_at[j] : tri_at[j + 1]], self.rim[rim_at[j] : rim_at[j + 1]], loops


def _loop_means(q, loop_vertices, loop_starts, length):
    """The mean of each loop's vertices, added row by row (np.add.reduceat; np.mean may round
    the last bit otherwise, which _nappes' ties tell)."""
    return np.add.reduceat(q[loop_vertices], loop_starts, axis=0) / length[:, None]


def _mended(m, s, groups, mend, avoid):
    """(owner, triangles) of the groups where mend is set, mended: with the kept triangles the
    cut surrounds (_holes), then only the pieces holding its cone's nappes (_nappes)."""
    keep = mend[groups.owner]
    owner, tris = _holes(m, groups, mend, avoid, groups.owner[keep], groups.tris[keep])
    return _nappes(m, s, owner, tris)


def _holes(m, groups, mend, avoid, owner, tris):
    """The groups' triangles with those added that a cut surrounds: a kept triangle whose three
    corners are a rim loop of three on their own (all just outside r), or its fan would be a
    third small cone. The triangles to avoid (avoid, or None) are not taken."""
    three = np.flatnonzero((groups.lengths() == 3) & mend[groups.loop_owner] & groups.good[groups.loop_owner])
    if not len(three):
        return owner, tris
    corners = groups.loop_vertices[groups.loop_starts[three, None] + np.arange(3)]  # (L, 3)
    loop, around = m.star_many(np.arange(len(three)), corners[:, 0])
    inside = (m.triangles[around][:, :, None] == corners[loop][:, None, :]).any(axis=2).all(axis=1)
    free = np.ones(len(around), bool) if avoid is None else ~avoid[around]
    take = inside & free
    count = len(m.triangles)
    keys = np.concatenate([owner * count + tris, groups.loop_owner[three][loop[take]] * count + around[take]])
    keys = _sorted_unique(keys)
    return keys // count, keys % count


def _nappes(m, s, owner, tris):
    """Of the pieces (joined by edges) each group's cut would take, those holding the two most
    opposite rims: a node's cone has two nappes, each cut across at r, and a piece beyond them
    is another sheet passing within r (Endrass's close sheets: the star of one vertex just
    inside r, whose fan to s would be a spike). A group of one piece, or with two rims or fewer,
    is kept whole."""
    piece = _pieces(m.triangles[tris], owner)  # ascending: a group's pieces in turn
    piece_owner = np.zeros(piece.max() + 1 if len(piece) else 0, np.int64)
    piece_owner[piece] = owner
    many = np.flatnonzero(np.bincount(piece_owner, minlength=int(owner.max(initial=-1)) + 1) > 1)
    if not len(many):
        return owner, tris
    split = np.isin(owner, many)
    order = np.flatnonzero(split)[np.argsort(piece[split], kind="stable")]  # by piece, each in order
    pieces = _Groups.of(m, piece[order], tris[order], len(piece_owner))
    good = pieces.good[pieces.loop_owner]  # loops of the pieces whose rims chain
    starts, ends = pieces.loop_starts[good], pieces.loop_starts[good] + pieces.lengths()[good]
    loop_piece = pieces.loop_owner[good]
    drop = np.zeros(len(tris), bool)
    for g in many:
        rows = np.flatnonzero(piece_owner[loop_piece] == g)
        if len(rows) <= 2:
            continue
        # np.mean's own sums: symmetric surfaces tie here up to the last bit (Endrass), and the
        # one-by-one cuts broke such ties by them
        loops = [pieces.loop_vertices[starts[i] : ends[i]] for i in rows]
        sides = np.array([np.mean(m.q[loop], axis=0) for loop in loops]) - s[g]
        sides /= np.maximum(np.linalg.norm(sides, axis=1, keepdims=True), 1e-300)
        cosine = sides @ sides.T
        i, j = np.unravel_index(np.argmin(cosine), cosine.shape)
        drop |= (owner == g) & ~np.isin(piece, loop_piece[rows[[i, j]]])
    return owner[~drop], tris[~drop]


def _pieces(tris, owner):
    """Each triangle's piece (T,): the triangles of a group (owner) joined by shared edges, the
    pieces numbered in the order of their first triangles (labels spread along the shared
    edges, each to the least, until they settle)."""
    count = len(tris)
    edges = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    lo, hi = np.minimum(edges[:, 0], edges[:, 1]), np.maximum(edges[:, 0], edges[:, 1])
    order = np.lexsort((hi, lo, np.tile(owner, 3)))
    same = (lo[order[1:]] == lo[order[:-1]]) & (hi[order[1:]] == hi[order[:-1]])
    same &= np.tile(owner, 3)[order[1:]] == np.tile(owner, 3)[order[:-1]]
    a, b = order[:-1][same] % count, order[1:][same] % count
    return np.unique(components(count, a, b), return_inverse=True)[1]


def _rim_radius(apart, cell, cells=RIM_CELLS, share=APART_SHARE):
    """Per point: `cells` cells, less where another singular point is nearer (`share` of the
    way; apart: each point's distance to the nearest other, so the first round's cut-out balls
    stay apart); under MIN_RIM_CELLS the point waits for the close round, which cuts down to
    CLOSE_RIM_CELLS (join). A cut may reach the boundary: its rim then runs along the surface's
    own border there, and the fan closes it just the same (the solid's cap, never cut, _around,
    keeps its side of those edges). The later rounds, made once the first
    round's cuts are (a cut never takes a triangle another took), ask for more: a point whose
    cuts found no rim of its cones tries WIDE_RIM_CELLS cells or WIDE_SHARE of the way (where the
    lattice lost a flat cone's tips, node_search._axis_starts, no vertex lies within the
    first radius), and the last round LATE_APART_SHARE of the way."""
    return np.minimum(cells * cell, share * apart)


def _cones_hold(mono, q, cuts, share=MIDPOINT_SHARE):
    """Per cut (s, loops, r): whether every rim is swept by lines through s that lie on the
    surface (each rim vertex's midpoint with s within share r of f = 0: a sheet passing by has
    its midpoints about r / 2 off), the midpoints of all the cuts in one evaluation of f."""
    mids = [0.5 * (q[loop] + s) for s, loops, _ in cuts for loop in loops]
    far = distance(mono, np.concatenate(mids)) if mids else np.zeros(0)
    out, at = [], 0
    for _, loops, r in cuts:
        ok = True
        for loop in loops:
            ok &= not np.max(far[at : at + len(loop)]) > share * r  # NaN (grad 0) passes
            at += len(loop)
        out.append(ok)
    return out
