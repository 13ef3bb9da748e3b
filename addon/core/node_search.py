"""The isolated singular points the joins (nodes.py) make mesh vertices, found from the mesh.

Newton on grad f = 0 (singular.refine) from the vertex of least |grad f| in each seed box, then
with held steps from the seeds a cell or two off a point no found one explains, then from beside
the seeds along a cone's axis (where the lattice lost a flat cone's tips), and last from the
found points' images under f's symmetries (symmetry.py). Where the lattice was marched in part
(mirror.py), Newton goes from the seeds' sources in that part and what it reaches is mapped by
the mirror maps. What Newton reaches is kept where it is a critical point on f = 0 as far as
the lattice can tell (_on_the_surface): close sheets have critical points between them that are
no points of the surface.
"""

import numpy as np

from .boxes import any_within, box_pairs, least_in_each_box
from .singular import ROUNDING, SAME_BASIN, distinct, pseudo_solve, refine, term_size, value_gradient_hessian
from .symmetric3 import eigh
from .symmetry import symmetries
from .threads import split_rows
from .volume_map import inside

STEP_CELLS, DAMPED_SEED_CELLS, EXPLAINED_SHARE, DAMPED_ITERATIONS = 0.5, 0.5, 0.5, 30  # _damped_starts
DAMPED_REACH_CELLS = 3.0
SEED_CELL = 1 / 48  # one seed per box of this side (in R), whatever the resolution
# f and grad f below this share of their terms' sizes: a node, also where a parameter is a
# float32 (Blender's properties) away from the record value and the node has opened into a neck
# of width ~sqrt(1e-8) R, far below any lattice cell.
NEAR_SINGULAR = 1e-6
CRITICAL_CELLS, NECK_CELLS = 0.01, 0.25  # _on_the_surface
AXIS_SEED_CELLS = 0.4  # _axis_starts: seeds whose |grad f| / |H| is below this many cells
AXIS_STEP_CELLS = (2.0, 4.0, 6.0)  # and their starts these many cells along the axis, either way
AXIS_ITERATIONS = 12
SAME_POINT_CELLS = 0.01  # an axis start's point this near a found one is that one
# Newton's starts this near each other (in cells), stepping less, go on as one: points nearer
# each other than a few tenths of a cell cannot be joined apart (nodes.CLOSE_RIM_CELLS) anyway.
BASIN_CELLS = 0.05
DEGENERATE = 1e-3  # a Hessian's eigenvalue ratio below which a point may be a cusp (node_kinds.kinds)


def find_singular(mono, q, grad, clip, cell, source=None, maps=None):
    """Singular points (M, 3) in q: Newton on grad f = 0 (singular.refine) from the vertex of
    least |grad f| in each box of side SEED_CELL (or two cells, if larger), then from beside
    those seeds along a cone's axis (_axis_starts), and last from the found points' images under
    f's symmetries (_images). A node is where |grad f| falls to 0, so its
    box's least is beside it; a global threshold would not do, as |grad f| spans orders of
    magnitude across the volume at high degree. Where the mesh is its own image under maps
    (mirror.Mirrors: the lattice marched in part), source gives each vertex of q the one of the
    marched part it is an image of: Newton goes from the seeds' sources alone, and what it
    reaches is mapped by every map (_mapped), as Newton from a seed's image would reach the
    image of the point (the maps keep f, and take its gradient and Hessian along)."""
    side = seed_side(cell)
    seeds = least_in_each_box(q, np.einsum("ij,ij->i", grad, grad), side)
    seeds = q[seeds if maps is None else np.unique(source[seeds])]
    # grad f and the Hessian at the seeds: Newton's first step's, and _axis_starts'
    g, h = split_rows(lambda p: value_gradient_hessian(mono, p)[1:], seeds)
    basin = BASIN_CELLS * cell
    # A node's seeds lie in its box or the next: one that leaves for farther is given up.
    found = refine(mono, 1.0, clip, seeds, 30, NEAR_SINGULAR, reach=3 * side, basin=basin, first=(g, h))
    found = _mapped(found[_on_the_surface(mono, found, cell)], maps)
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
        found = np.concatenate([found, _mapped(more[_on_the_surface(mono, more, cell)], maps)])
    starts = _axis_starts(seeds, g, h, found, side, cell)
    points = found
    if len(starts):
        more = _new_points(mono, clip, starts, found, cell, side, basin)
        points = np.concatenate([found, _mapped(more, maps)])
    points = np.concatenate([points, _images(mono, points, clip, cell, basin)])
    # Newton's arrivals at a degenerate point stop a step short (linear convergence), and from
    # either side of it: kiss's A3 point x^2 + y^2 = z^4 was found twice, 1.7e-6 R apart across
    # a basin's grid line, and each then lay on the other's null line (kinds: a curve)
    return distinct(points, BASIN_CELLS * cell)


def _mapped(points, maps):
    """The points and their images under each of the maps (mirror.Mirrors), or the points
    alone where there are none."""
    if maps is None:
        return points
    return np.concatenate([maps.apply(points, m) for m in range(len(maps.perms))])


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
    images = images[~any_within(images, points, SAME_POINT_CELLS * cell)]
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
        more = more[~any_within(more, known, SAME_POINT_CELLS * cell)]
    return more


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
    (a pinch point; two double lines crossing; the Steiner surface's triple point, H = 0):
    rounding of the terms within SAME_BASIN of the point, as singular.vanishes measures it, for
    Newton stops a step short where every term vanishes (x^2 y - y^3 + z^2's D4 point, reached
    at y = 2.4e-35, where f is -y^3, all of its own terms' size)."""
    if not len(points):
        return np.zeros(0, bool)
    f, g, h = value_gradient_hessian(mono, points)
    size = term_size(mono, np.abs(points) + SAME_BASIN)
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


def seed_side(cell):
    return max(2 * cell, SEED_CELL)


def _axis_starts(seeds, g, h, found, side, cell):
    """Starts AXIS_STEP_CELLS either way along the axis of a cone that a seed may lie on, for the
    seeds no found point explains. Where a node's cone is flat (Endrass's octic has nodes whose
    Hessian has eigenvalues -8686, -511 and 248: the nappes 0.17 by 0.7 of their distance from
    the node across) the lattice misses each nappe's tip for about three cells at N = 128, and
    Newton from the nearest vertices lands on a neighbouring node; those vertices lie on the cone
    near its axis, the eigenvector of the Hessian's eigenvalue of the odd sign, and two cells
    along it is about a cell from the node, where Newton reaches it (three starts in four from
    two cells off, one in four from three). The lattice loses the tips over a length of the
    cone, not of cells: Endrass's orbit of 8 flattest ones (eigenvalues in the ratios -1, -0.06,
    0.03) at 0.18 R had its nearest vertex 3.2 cells off at N = 104, and was found only from 4
    cells along the axis, at N = 152 from 6 (136 of 144 found at both with 2 cells alone). A
    seed is taken when |grad f| is within AXIS_SEED_CELLS cells of the Hessian's largest
    eigenvalue (near a node grad f ~ H (p - s)); g and h: grad f and the Hessian at the seeds."""
    w, v = eigh(h)
    minority = np.where(np.sum(np.sign(w), axis=1, keepdims=True) > 0, w < 0, w > 0)
    pick = (np.sum(minority, axis=1) == 1) & (
        np.linalg.norm(g, axis=1) <= AXIS_SEED_CELLS * cell * np.max(np.abs(w), axis=1)
    )
    pick = np.nonzero(pick)[0]
    if len(found) and len(pick):  # explained: a found point within a box's side
        pick = pick[~any_within(seeds[pick], found, side)]
    axis = v[pick, :, np.argmax(minority[pick], axis=1)]
    steps = [k * cell * axis for k in AXIS_STEP_CELLS]
    return np.concatenate([seeds[pick] + step for step in steps] + [seeds[pick] - step for step in steps])
