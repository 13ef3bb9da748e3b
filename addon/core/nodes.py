"""Singular points as mesh vertices: cones meet in one point.

Near a node the lattice cannot tell the two nappes of the cone apart (the piecewise-linear zero
set shows a thin tube or a gap there). The mesher therefore finds the singular points themselves
(Newton on grad f = 0, singular.refine, started from the vertices where |grad f| is least and
from beside them along a cone's axis), cuts out the triangles within ``r`` of each, and joins
each rim left behind (one per nappe of the cone) to the point by a fan of triangles. A cut is made
only when its rims are a cone's — two closed loops on opposite sides of the point, or one or two
where the cut reaches the volume's boundary; one at an isolated cusp, whose one sheet comes to a
point (its Hessian degenerate, kinds) — and the segment from the point to each rim vertex runs
along the surface (its midpoint within r/5 of f = 0; within 0.3 r in a last round for the points
left): the tangent cone at a node is made of lines through it, a sheet passing by is not.
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .boxes import NEIGHBOURS, Grid, box_pairs, cell_keys
from .incidence import components, incidence, ranges
from .project import distance
from .rims import group_loops
from .singular import (
    crossed,
    distinct,
    newton_across,
    pseudo_solve,
    reach_crossings,
    refine,
    term_size,
    value_gradient_hessian,
    vanishes,
)
from .symmetric3 import eigh
from .symmetry import symmetries
from .threads import split_rows
from .volume_map import extent, inside, on_border

STEP_CELLS, DAMPED_SEED_CELLS, EXPLAINED_SHARE, DAMPED_ITERATIONS = 0.5, 0.5, 0.5, 30  # _damped_starts
DAMPED_REACH_CELLS = 3.0
SEED_CELL = 1 / 48  # one seed per box of this side (in R), whatever the resolution
# f and grad f below this share of their terms' sizes: a node, also where a parameter is a
# float32 (Blender's properties) away from the record value and the node has opened into a neck
# of width ~sqrt(1e-8) R, far below any lattice cell.
NEAR_SINGULAR = 1e-6
CRITICAL_CELLS, NECK_CELLS, ROUNDING = 0.01, 0.25, 1e-12  # _on_the_surface
RIM_CELLS = 3.0  # r in lattice cells
APART_SHARE = 0.4  # of the distance to the nearest other point (_rim_radius)
WIDE_RIM_CELLS, WIDE_SHARE = 4.0, 0.6  # the last try's radius
MIN_RIM_CELLS = 1.5
CLOSE_RIM_CELLS = 0.5  # the last round's least radius, for points nearer each other (join)
# join: a node this near the volume's boundary may have one nappe inside. Its other nappe's part
# inside lies within about this of the node, under the lattice's sight: Endrass's octic has 16
# nodes 0.21 cells inside at N = 64 (and at 96) with the cone's axis along the radius, which at
# 0.1 were left unjoined at both sizes, 0.3 and 0.5 joining them
BOUNDARY_CELLS = 0.5
RETRY_SHARES = (1.0, 0.75, 0.55)  # of the largest radius: a smaller cut where a rim is pinched
MIDPOINT_SHARE = 0.2  # _cones_hold: a segment's midpoint within this share of r of f = 0
# join's last round: radii up to this share of the way to the nearest other point, these shares
# of that, and the midpoints' test at this share
LATE_APART_SHARE, LATE_SHARES, LATE_MIDPOINT_SHARE = 0.7, (1.0, 0.9, 0.8, 0.7, 0.6, 0.5), 0.3
AXIS_SEED_CELLS = 0.4  # _axis_starts: seeds whose |grad f| / |H| is below this many cells
AXIS_STEP_CELLS = 2.0  # and their starts this many cells along the axis, either way
AXIS_ITERATIONS = 12
SAME_POINT_CELLS = 0.01  # an axis start's point this near a found one is that one
# Newton's starts this near each other (in cells), stepping less, go on as one: points nearer
# each other than a few tenths of a cell cannot be joined apart (CLOSE_RIM_CELLS) anyway.
BASIN_CELLS = 0.05
DEGENERATE = 1e-3  # a Hessian's eigenvalue ratio below which a point may be a cusp (kinds)
CURVE_REACH, CURVE_ALIGNED = 4.0, 0.8  # seed boxes, and the cosine with the Hessian's null space
# _crossing_either_side: cells either way along the null direction, Newton's steps, its last step
PROBE_CELLS, PROBE_ITERATIONS, PROBE_CONVERGED = 1.0, 12, 1e-12
VANISHED = 0.01  # kinds: H this small against H a cell away vanishes at the point
APART_CELLS = 0.25  # _singular_beside: a point Newton reached this far from the probed one is another


def find_singular(mono, q, grad, clip, cell):
    """Singular points (M, 3) in q: Newton on grad f = 0 (singular.refine) from the vertex of
    least |grad f| in each box of side SEED_CELL (or two cells, if larger), then from beside
    those seeds along a cone's axis (_axis_starts), and last from the found points' images under
    f's symmetries (_images). A node is where |grad f| falls to 0, so its
    box's least is beside it; a global threshold would not do, as |grad f| spans orders of
    magnitude across the volume at high degree."""
    side = _seed_side(cell)
    seeds = q[_least_in_each_box(q, np.einsum("ij,ij->i", grad, grad), side)]
    # grad f and the Hessian at the seeds: Newton's first step's, and _axis_starts'
    g, h = split_rows(lambda p: value_gradient_hessian(mono, p)[1:], seeds)
    basin = BASIN_CELLS * cell
    # A node's seeds lie in its box or the next: one that leaves for farther is given up.
    found = refine(mono, 1.0, clip, seeds, 30, NEAR_SINGULAR, reach=3 * side, basin=basin, first=(g, h))
    found = found[_on_the_surface(mono, found, cell)]
    damped = _damped_starts(seeds, g, h, found, side, cell)
    if len(damped):
        more = refine(
            mono,
            1.0,
            clip,
            damped,
            DAMPED_ITERATIONS,
            NEAR_SINGULAR,
            reach=3 * side,
            basin=basin,
            step=STEP_CELLS * cell,
        )
        found = np.concatenate([found, more[_on_the_surface(mono, more, cell)]])
    starts = _axis_starts(seeds, g, h, found, side, cell)
    points = found
    if len(starts):
        points = np.concatenate([found, _new_points(mono, clip, starts, found, cell, side, basin)])
    points = np.concatenate([points, _images(mono, points, clip, cell, basin)])
    # Newton's arrivals at a degenerate point stop a step short (linear convergence), and from
    # either side of it: kiss's A3 point x^2 + y^2 = z^4 was found twice, 1.7e-6 R apart across
    # a basin's grid line, and each then lay on the other's null line (kinds: a curve)
    return distinct(points, BASIN_CELLS * cell)


def _images(mono, points, clip, cell, basin):
    """Singular points the found ones' images under f's symmetries (symmetry.py) give, that the
    search missed: each image in the volume and not at a found point is refined by Newton
    (rounding puts it off by ~1e-16) and kept where it is a critical point on f = 0. Endrass's
    octic at N = 64 and 96 had 4 of its 144 left (flat cones 0.18 R out, whose seeds lie three
    cells off), Chmutov's 16 at N = 48 203 of 1344, the Labs septic at N = 64 9 of 71."""
    none = np.zeros((0, 3))
    maps = symmetries(mono) if len(points) else none
    if not len(maps):
        return none
    images = np.einsum("gij,pj->gpi", maps, points).reshape(-1, 3)
    images = images[inside(images, clip)]
    images = images[~_any_within(images, points, SAME_POINT_CELLS * cell)]
    if not len(images):
        return none
    return _new_points(mono, clip, distinct(images, basin), points, cell, cell, basin)


def _new_points(mono, clip, starts, known, cell, reach, basin):
    """The critical points on f = 0 that Newton (AXIS_ITERATIONS steps, given up beyond reach)
    reaches from starts beside the points sought, those at a known point left out: a degenerate
    point (a cusp) converges linearly, so the same point is reached less near (SAME_POINT_CELLS)."""
    more = refine(mono, 1.0, clip, starts, AXIS_ITERATIONS, NEAR_SINGULAR, reach=reach, basin=basin)
    more = more[_on_the_surface(mono, more, cell)]
    if len(known) and len(more):
        more = more[~_any_within(more, known, SAME_POINT_CELLS * cell)]
    return more


def _least_in_each_box(q, values, side):
    """The index of the point of least value in each box of the given side that holds one (the
    first of equals), boxes in _box_keys' order: by a minimum into a dense table of the boxes
    (at most 97^3: side >= SEED_CELL), not a sort of the points (Sarti's 520 000 vertices at
    N = 256: 0.08 s by an argsort and np.unique, 0.016 s so; a scratch run)."""
    lowest, highest = _bounds(q)
    lo = np.floor(lowest / side).astype(np.int64)
    shape = np.floor(highest / side).astype(np.int64) - lo + 1
    flat = _flat_boxes(q, side, lo, shape)
    least = np.full(int(np.prod(shape)), np.inf)  # per box, its least value
    np.minimum.at(least, flat, values)
    winners = np.flatnonzero(values == least.take(flat))[::-1]
    chosen = np.full(len(least), -1)
    chosen[flat[winners]] = winners  # repeated boxes: the last written, the first of equals, stays
    return chosen[chosen >= 0]


def _on_the_surface(mono, points, cell):
    """(M,) bool: the points Newton reached that are critical points of f (its next step under
    CRITICAL_CELLS) on f = 0 as far as the lattice can tell. NEAR_SINGULAR compares f and grad f
    with the size of f's terms, and where those cancel (twelve concentric spheres 0.05 R apart:
    f = prod(r^2 - r_k^2), its terms a million times f) it took points between the sheets too:
    3000 at N = 48, each cut and judged (10 s), one joined, pinching a sphere. Near a critical
    point f ~ f(c) + (p - c)^T H (p - c) / 2, so f = 0 is no nearer than sqrt(2 |f(c)| / |H|): a
    node, or one opened by a rounded parameter into a neck ~1e-4 R wide, has that far below a
    cell; those between the spheres half their spacing. Where the Hessian is null on a plane the
    neck says nothing: two spheres 1e-4 R apart have a sphere of such critical points between
    them (840 found at N = 64, 138 joined, each pinching the pair), so there f itself must
    vanish to float64's rounding, as it does at any point of the surface where grad f vanishes
    (a pinch point; two double lines crossing; the Steiner surface's triple point, H = 0)."""
    if not len(points):
        return np.zeros(0, bool)
    f, g, h = value_gradient_hessian(mono, points)
    size = term_size(mono, points)
    w = np.abs(eigh(h)[0])
    flat = np.sum(w <= DEGENERATE * w.max(axis=1, keepdims=True), axis=1) >= 2
    with np.errstate(divide="ignore", invalid="ignore"):
        critical = np.linalg.norm(pseudo_solve(h, g), axis=1) <= CRITICAL_CELLS * cell
        neck = np.sqrt(2.0 * np.abs(f) / np.linalg.norm(h, axis=(1, 2)))
    return critical & (((neck <= NECK_CELLS * cell) & ~flat) | (np.abs(f) <= ROUNDING * size))


def _damped_starts(seeds, g, h, found, side, cell):
    """The seeds where a singular point may be within a cell or so (|grad f| under
    DAMPED_SEED_CELLS cells times the Hessian's size, as near a node grad f ~ H (p - s)), whose
    own Newton step (H^-1 grad f) is more than a cell (a shorter one the full steps took) but
    under DAMPED_REACH_CELLS (beside a flat cone |grad f| is small against |H| cells off: at
    N = 256 Endrass's octic had 2800 such seeds, none near a point not found, 96 so), and that no
    found point explains (_explained): Newton from them again, its steps held to STEP_CELLS.
    Where f's higher terms bend grad f within a cell of a node, Newton's later steps from a seed
    a cell off leave for another point: Sarti's dodecic at N = 64 has 24 nodes two cells apart,
    3.2 cells from its centre, that the full steps found none of and the held ones 16 (a scratch
    run)."""
    size = np.linalg.norm(h, axis=(1, 2))  # between the largest |eigenvalue| and sqrt(3) times it
    with np.errstate(all="ignore"):
        step = np.linalg.norm(pseudo_solve(h, g), axis=1)
    near = np.linalg.norm(g, axis=1) <= DAMPED_SEED_CELLS * cell * size
    pick = np.flatnonzero(near & (step > cell) & (step <= DAMPED_REACH_CELLS * cell))
    if len(found) and len(pick):
        pick = pick[~_explained(seeds[pick], g[pick], h[pick], found, side)]
    return seeds[pick]


def _explained(s, g, h, found, r):
    """(N,) bool: whether a found point p within r of each seed s explains its gradient g as
    the Hessian h there says a critical point at p would: |g - h (s - p)| <= EXPLAINED_SHARE |g|
    (near a node grad f ~ H (s - p)). Nearness alone would not do: Sarti's nodes two cells
    apart lie within a seed box's side of each other."""
    out = np.zeros(len(s), bool)
    for pairs, other in box_pairs(s, found, r):
        d = s[pairs] - found[other]
        miss = g[pairs] - np.einsum("nij,nj->ni", h[pairs], d)
        fits = np.linalg.norm(miss, axis=1) <= EXPLAINED_SHARE * np.linalg.norm(g[pairs], axis=1)
        out[pairs[fits & (np.linalg.norm(d, axis=1) <= r)]] = True
    return out


def _seed_side(cell):
    return max(2 * cell, SEED_CELL)


def _axis_starts(seeds, g, h, found, side, cell):
    """Starts AXIS_STEP_CELLS either way along the axis of a cone that a seed may lie on, for the
    seeds no found point explains. Where a node's cone is flat (Endrass's octic has nodes whose
    Hessian has eigenvalues -8686, -511 and 248: the nappes 0.17 by 0.7 of their distance from
    the node across) the lattice misses each nappe's tip for about three cells at N = 128, and
    Newton from the nearest vertices lands on a neighbouring node; those vertices lie on the cone
    near its axis, the eigenvector of the Hessian's eigenvalue of the odd sign, and two cells
    along it is about a cell from the node, where Newton reaches it (three starts in four from
    two cells off, one in four from three). A seed is taken when |grad f| is within
    AXIS_SEED_CELLS cells of the Hessian's largest eigenvalue (near a node grad f ~ H (p - s));
    g and h: grad f and the Hessian at the seeds."""
    w, v = eigh(h)
    minority = np.where(np.sum(np.sign(w), axis=1, keepdims=True) > 0, w < 0, w > 0)
    pick = (np.sum(minority, axis=1) == 1) & (
        np.linalg.norm(g, axis=1) <= AXIS_SEED_CELLS * cell * np.max(np.abs(w), axis=1)
    )
    pick = np.nonzero(pick)[0]
    if len(found) and len(pick):  # explained: a found point within a box's side
        pick = pick[~_any_within(seeds[pick], found, side)]
    axis = v[pick, :, np.argmax(minority[pick], axis=1)]
    step = AXIS_STEP_CELLS * cell * axis
    return np.concatenate([seeds[pick] + step, seeds[pick] - step])


def _nearest_within(q, points, r, same=False):
    """The distance from each of q (N, 3) to the nearest of points (M, 3) where that is at most r,
    inf where none is that near, from the points bucketed in boxes of side r (such a point is in
    one of the 27 boxes around q's): measuring every pair took 1.0 s of the Chmutov octodecic's
    1.4 s search at N = 128 (18 000 seeds against 1344 points). same: q is points, and each
    point's distance to itself is left out."""
    out = np.full(len(q), np.inf)
    if not len(q) or not len(points):
        return out
    for pairs, other in box_pairs(q, points, r):
        if same:
            pairs, other = pairs[pairs != other], other[pairs != other]
        d = np.linalg.norm(q[pairs] - points[other], axis=1)
        d = np.where(d <= r, d, np.inf)
        np.minimum.at(out, pairs, d)
    return out


def _any_within(q, points, r):
    """(N,) bool: whether one of the points lies within r of each of q."""
    return _nearest_within(q, points, r) <= r


def _box_keys(q, side):
    """The key of the box of the given side holding each point (boxes counted from the origin)."""
    return cell_keys(np.floor(q / side).astype(np.int64))


def _near_any(q, points, r):
    """(V,) bool: the vertices in the boxes of side r around the points' boxes (a superset of
    those within r of a point), from a dense table of the boxes, with a margin of unmarked
    boxes where every vertex beyond it is clipped to: no sort over the mesh, and one gather of
    the flat table (per component, as reductions over a last axis of 3 are several times
    slower)."""
    if not len(points):
        return np.zeros(len(q), bool)
    least, most = _bounds(points)
    lo = np.floor(least / r).astype(np.int64) - 2
    shape = np.floor(most / r).astype(np.int64) + 3 - lo
    marked = np.zeros(tuple(shape), bool)
    base = np.floor(points / r).astype(np.int64) - lo
    for offset in NEIGHBOURS:
        i = base + offset
        marked[i[:, 0], i[:, 1], i[:, 2]] = True
    return marked.ravel().take(_flat_boxes(q, r, lo, shape))


def _bounds(q):
    """The least and the largest of each component of the points (N, 3), column by column: a
    reduction over the first axis of (N, 3) took 7 times as long (20 ms for Sarti's 520 000
    vertices at N = 256, a scratch run)."""
    return np.array([q[:, a].min() for a in range(3)]), np.array([q[:, a].max() for a in range(3)])


def _flat_boxes(q, side, lo, shape):
    """Each point's box of the given side as a flat index into a table of the boxes from lo
    (3,), shape (3,), a point beyond it clipped to its edge; per component, as numpy's
    reductions and gathers over a last axis of 3 are several times slower."""
    flat = np.zeros(len(q), np.int64)
    for a in range(3):
        box = np.floor(q[:, a] / side).astype(np.int64)
        box -= lo[a]
        np.clip(box, 0, shape[a] - 1, out=box)
        flat *= shape[a]
        flat += box
    return flat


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
    near = _near_any(q, points, reach)
    nearby = np.flatnonzero((near[triangles[:, 0]] | near[triangles[:, 1]] | near[triangles[:, 2]]) & ~cap)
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
    reaches = (RIM_CELLS / APART_SHARE, WIDE_RIM_CELLS / WIDE_SHARE, RIM_CELLS / LATE_APART_SHARE)
    reach = max(reaches) * cell  # a farther point bounds no radius
    apart = _nearest_within(points, points, reach, same=True)  # each point's nearest other (_rim_radius)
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


def on_curves(mono, points, cell):
    """Per point: whether it lies on a curve of singular points (kinds)."""
    return kinds(mono, points, cell)[1]


def kinds(mono, points, cell):
    """Per point, (an isolated cusp or worse, not a node's cone; on a curve of singular points).
    Both have a degenerate Hessian (least |eigenvalue| below DEGENERATE of its largest); a point
    is on a curve where another point found lies along its null space (the eigenvectors of such
    eigenvalues) within CURVE_REACH seed boxes, as the search finds a curve's other points a box
    or two away. Such curves: where sheets cross along a line (x y z = 0's axes), a line of the
    real surface standing alone in space (the cross cap's axis below its pinch point), or where
    grad f vanishes along a curve of a smooth sheet (the Taubin heart's ellipse). A point found
    alone on a curve where two sheets cross is told by its Hessian and its neighbourhood
    (_crossing_either_side). Their points are not isolated: the joins, which make a point's
    cones meet in it, take none of them (curves.snap puts the sheets that cross on their
    curve)."""
    if not len(points):
        return np.zeros(0, bool), np.zeros(0, bool)
    f, g, h = value_gradient_hessian(mono, points)
    signed, v = eigh(h)
    w = np.abs(signed)
    # H itself vanishes (a triple point; the cross cap's z = -1, where it grows linearly off the
    # point, and found 1e-7 to 1e-5 R off it: eigenvalues 1e-8 to 1e-4 against terms of 35):
    # its eigenvalues are rounding's or the point's offset's, their ratios say nothing, and
    # every direction is null. Told by H's size against the same a cell away (a node's changes
    # by a fraction there), not against its terms' (Chmutov's 16 nodes: 4e-5 of theirs).
    vanished = w.max(axis=1) <= VANISHED * _hessian_around(mono, points, cell)
    degenerate = vanished | (w.min(axis=1) <= DEGENERATE * w.max(axis=1))
    curve = np.zeros(len(points), bool)
    reach = CURVE_REACH * _seed_side(cell)
    for n in np.nonzero(degenerate)[0]:
        null = v[n] if vanished[n] else v[n][:, w[n] <= DEGENERATE * w[n].max()]  # a line, a plane, all
        d = points - points[n]
        far = np.linalg.norm(d, axis=1)
        near = (far > 0) & (far < reach)
        curve[n] = np.any(np.linalg.norm(d[near] @ null, axis=1) > CURVE_ALIGNED * far[near])
    lone = np.flatnonzero(degenerate & ~curve)
    if len(lone):
        crossing = crossed(f[lone], g[lone], signed[lone]) & ~vanished[lone]
        least = np.argmin(w[lone[crossing]], axis=1)
        curve[lone[crossing]] = _crossing_either_side(
            mono, points[lone[crossing]], v[lone[crossing], :, least], cell
        )
        other = lone[~crossing]  # a cusp, or a pinch point, a triple point (not a crossing)
        curve[other] = _singular_beside(mono, points[other], v[other], cell)
    return degenerate & ~curve, curve


def _hessian_around(mono, points, cell):
    """(M,) the least of the Hessian's largest |eigenvalue| a cell from each point along the axes."""
    around = (points[:, None, :] + cell * np.concatenate([np.eye(3), -np.eye(3)])[None]).reshape(-1, 3)
    w = np.abs(eigh(value_gradient_hessian(mono, around)[2])[0]).max(axis=1)
    return w.reshape(len(points), 6).min(axis=1)


def _crossing_either_side(mono, points, null, cell):
    """(M,) bool: of points where two sheets cross (singular.crossings) with the Hessian's null
    direction `null` (M, 3), those with more such points PROBE_CELLS either way along it: the
    curve of a crossing runs on (Steiner's axes, found at one point at N = 64, 65 and 97 and
    joined as a node once), where an isolated point whose Hessian is the same, as
    x^2 - y^2 + z^3's origin, has none (there f = z^3 and grad f = (0, 0, 3 z^2) off it).
    Newton across the curve (singular.reach_crossings) from either side must land within
    PROBE_CELLS of where it starts."""
    step = PROBE_CELLS * cell * null
    starts = np.concatenate([points + step, points - step])
    reach = PROBE_CELLS * cell
    ok = reach_crossings(mono, starts.copy(), starts, reach, PROBE_ITERATIONS, PROBE_CONVERGED)[1]
    return ok[: len(points)] | ok[len(points) :]


def _singular_beside(mono, points, v, cell):
    """(M,) bool: of degenerate points that are not crossings (v: their Hessians' eigenvectors),
    those with other singular points beside them: Newton across (singular.newton_across) from
    PROBE_CELLS along each eigenvector and halfway between each two, either way, lands within
    PROBE_CELLS of its start where f and grad f vanish (singular.vanishes, as the search's own
    points), at least
    APART_CELLS from the point. Such points end curves of singular points or join them: a pinch
    point, where a curve of crossing sheets goes on as a line of the surface standing alone
    (Steiner's six; the cross cap's two), a triple point where three cross (Steiner's origin,
    H = 0), a point where a lone line's quadratic form vanishes whole (the cross cap's z = -1).
    All directions are tried, not only the null ones: where H is all rounding (H = 0) eigh's
    basis and which of its values count as null are rounding's, and a pinch point's null plane
    is turned in it as rounding has it, hence the diagonals too. Beside an isolated point
    Newton lands back on it (a cusp, x^2 + y^2 = z^3, from beside its axis), comes back to it
    (x^2 = y^4 + z^4's origin) or stays off the surface (on the cusp's axis)."""
    if not len(points):
        return np.zeros(0, bool)
    basis = np.transpose(v, (0, 2, 1))  # (M, 3, 3): each point's eigenvectors as rows
    diagonals = [
        basis[:, i] + sign * basis[:, j] for i in range(3) for j in range(i + 1, 3) for sign in (1, -1)
    ]
    directions = np.concatenate([basis, np.stack(diagonals, axis=1) / np.sqrt(2.0)], axis=1)  # (M, 9, 3)
    directions = np.concatenate([directions, -directions], axis=1).reshape(-1, 3)
    owner = np.repeat(np.arange(len(points)), 18)
    starts = points[owner] + PROBE_CELLS * cell * directions
    p, _ = newton_across(mono, starts.copy(), PROBE_ITERATIONS, PROBE_CONVERGED)
    near = np.linalg.norm(p - starts, axis=1) <= PROBE_CELLS * cell
    apart = np.linalg.norm(p - points[owner], axis=1) >= APART_CELLS * cell
    beside = vanishes(mono, p, NEAR_SINGULAR) & near & apart
    return np.any(beside.reshape(len(points), 18), axis=1)


def _rim_radius(apart, cell, cells=RIM_CELLS, share=APART_SHARE):
    """Per point: `cells` cells, less where another singular point is nearer (`share` of the
    way; apart: each point's distance to the nearest other, so the first round's cut-out balls
    stay apart); under MIN_RIM_CELLS the point waits for the close round, which cuts down to
    CLOSE_RIM_CELLS (join). A cut may reach the boundary: its rim then runs along the surface's
    own border there, and the fan closes it just the same (the solid's cap, never cut, _around,
    keeps its side of those edges). The later rounds, made once the first
    round's cuts are (a cut never takes a triangle another took), ask for more: a point whose
    cuts found no rim of its cones tries WIDE_RIM_CELLS cells or WIDE_SHARE of the way (where the
    lattice lost a flat cone's tips, find_singular's _axis_starts, no vertex lies within the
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
