"""Double curves: the sheets of the mesh made to meet along the curves where the surface crosses
itself.

Where two sheets cross along a curve (Steiner's Roman surface along its three axes, the Whitney
umbrella's handle, the seed paper's quartic) every point of the curve is singular: grad f
vanishes there and f is about a quadratic form of two opposite signs across it,
f ~ (p - c)^T H (p - c) / 2 with H of rank 2, null along the curve. The lattice cannot show the
crossing: its piecewise-linear zero set splits the four half-sheets into two folded sheets that
pass each other, and after projection the fold's triangles bridge them about a cell from the
curve (Steiner's at N = 128: 0.86 cells at the median, a dark slit along each axis in a
render). Here the vertices the curve attracts are moved onto it:
1. the candidates: vertices where |grad f| is small (under CANDIDATE of its median) and turns
   by more than 60 degrees to a neighbour's (the fold), not within POINT_CELLS of a singular
   point the search found (the joins' business), nor on the boundary;
2. of those, the ones whose grad f and Hessian look as they do beside a crossing
   (_beside_a_crossing) take Newton's steps on grad f = 0 across the curve (step_across: the
   Hessian's pseudo-inverse in the plane of its two largest eigenvalues, which from a quadratic
   f lands on the curve in one step);
3. a vertex moves where Newton converged within SNAP_CELLS cells of it, to a singular point
   whose Hessian has one null direction and two eigenvalues of opposite signs (a crossing: not a
   node, whose Hessian has none; not a line standing alone in space, whose two are of one sign;
   not a curve of a smooth sheet, where it vanishes);
4. nearest first, and not where that would put a triangle's three corners on the curve (no
   triangle loses its area) or turn one of its triangles over.
The triangles stay as they are, so the mesh stays closed: each folded sheet becomes two
half-sheets meeting on the curve, and the four meet there as the surface's do. Last, a quad
between two of the curve's vertices whose diagonal still runs across from one half-sheet to the
other has it swapped for the one along the curve (bridges.py).
"""

import numpy as np

from .boxes import any_within
from .bridges import BESIDE_CELLS, flip_bridges
from .incidence import any_corner
from .polynomial import value_and_gradient
from .project import face_normals, row_norm
from .singular import reach_crossings, step_across, value_gradient_hessian
from .symmetric3 import eigh
from .volume_map import inside

SNAP_CELLS = 1.5  # a vertex moves onto the curve from at most this far (in lattice cells)
CANDIDATE = 0.25  # |grad f| under this share of its median over the vertices: tried
POINT_CELLS = 4.0  # no vertex this near a singular point the search found is tried
BESIDE = 0.2  # _beside_a_crossing's shares
FOLD = 0.5  # _folding: the cosine between neighbours' gradients under which a vertex is tried
ITERATIONS = 12
CONVERGED = 1e-12  # Newton's last step, in R
RESTING = 1e-6  # |grad f| under this share of its median: a vertex on a singular curve already


def snap(mono, q, grad, triangles, cap, fixed, points, cell, clip):
    """(q, grad, triangles, the moved vertices' indices, how many bridges were flipped) with the
    vertices on double curves' reach moved onto them (module docstring), and then the diagonals
    left bridging the sheets beside them flipped onto the curve (bridges.py; the triangles in
    place). fixed (V,) bool: vertices that stay (the boundary's, the nodes'); points: the
    singular points the search found, near which (POINT_CELLS) nothing is tried: the joins have
    seen to them, and Newton from beside a node goes to the node."""
    length = row_norm(grad)  # 0 at the cap's lattice points (not computed)
    computed = length > 0
    none = np.zeros(0, int)
    if not computed.any():
        return q, grad, triangles, none, 0
    scale = np.median(length[computed])
    small = computed & ~fixed & (length < CANDIDATE * scale)
    surface = triangles[~cap] if cap.any() else triangles
    touching = any_corner(small, surface)
    rows = np.flatnonzero(small & _folding(grad, length, surface[touching], len(q)))
    if len(rows) and len(points):
        rows = rows[~any_within(q[rows], points, POINT_CELLS * cell)]
    # on a singular curve already: a lattice point on it (f = 0 there to the bit), or a node
    resting = length < RESTING * scale
    resting[fixed & ~computed] = True
    q, grad, moved = _snapped(mono, q, grad, triangles, cap, rows, resting, cell, clip)
    # the curve's vertices, for the bridges: those moved and those resting (nodes and the
    # points the search found aside)
    on_curve = resting & computed
    if len(points) and on_curve.any():
        rest = np.flatnonzero(on_curve)
        on_curve[rest[any_within(q[rest], points, POINT_CELLS * cell)]] = False
    on_curve[moved] = True
    if not len(rows) or not on_curve.any():
        return q, grad, triangles, moved, 0
    ends = rows[~on_curve[rows]]
    ends = ends[any_within(q[ends], q[on_curve], BESIDE_CELLS * cell)]
    triangles, flips = flip_bridges(mono, q, grad, triangles, cap, ends, FOLD)
    return q, grad, triangles, moved, flips


def _snapped(mono, q, grad, triangles, cap, rows, resting, cell, clip):
    """(q, grad, the moved vertices) with those of the candidates rows that Newton takes to a
    crossing moved there (steps 2 to 4 of the module docstring)."""
    none = np.zeros(0, int)
    if not len(rows):
        return q, grad, none
    target, ok = _onto_crossings(mono, q[rows], cell, clip)
    rows, target = rows[ok], target[ok]
    if not len(rows):
        return q, grad, none
    moved = _moves(q, triangles, cap, rows, target, resting)
    q = q.copy()
    grad = grad.copy()
    q[rows[moved]] = target[moved]
    grad[rows[moved]] = value_and_gradient(mono, target[moved])[1]
    return q, grad, rows[moved]


def _folding(grad, length, triangles, count):
    """(count,) bool: the vertices of the triangles with a neighbour whose grad f is more than 60
    degrees from theirs (cosine under FOLD): where the lattice's sheets fold over beside a
    crossing, the fold's two sides' normals are far apart; on a sheet the lattice resolves,
    neighbours' nearly agree. Unit gradients in float32, three components as rows: the gathers
    over the triangles' edges are this step's cost (Sarti at N = 512: 0.30 s in float64 rows)."""
    corners = np.zeros(count, bool)
    corners[triangles.ravel()] = True
    rows = np.flatnonzero(corners)
    unit = np.zeros((3, count), np.float32)
    unit[:, rows] = (grad[rows] / np.where(length[rows] > 0, length[rows], 1.0)[:, None]).T  # nodes' 0: 0
    out = np.zeros(count, bool)
    for a, b in ((0, 1), (1, 2), (2, 0)):
        i, j = triangles[:, a], triangles[:, b]
        cosine = np.take(unit[0], i) * np.take(unit[0], j)
        cosine += np.take(unit[1], i) * np.take(unit[1], j)
        cosine += np.take(unit[2], i) * np.take(unit[2], j)
        turned = cosine < FOLD
        out[i[turned]] = True
        out[j[turned]] = True
    return out


def _onto_crossings(mono, starts, cell, clip):
    """Newton on grad f = 0 from the starts: (the points reached, whether each is a crossing's,
    reached within SNAP_CELLS cells and inside the volume)."""
    _, g, h = value_gradient_hessian(mono, starts)
    w, v = eigh(h)
    first = step_across(g, w, v)
    keep = np.flatnonzero(_beside_a_crossing(g, w, v) & (row_norm(first) <= 2 * SNAP_CELLS * cell))
    out, ok = starts.copy(), np.zeros(len(starts), bool)
    if len(keep):
        out[keep] = starts[keep] - first[keep]
        out[keep], ok[keep] = _newton(mono, out[keep], starts[keep], cell, clip)
    return out, ok


def _newton(mono, p, starts, cell, clip):
    """Newton's steps across the curve from p (singular.reach_crossings); (the points, whether each
    is a crossing's point within SNAP_CELLS cells of its start and inside the volume)."""
    p, ok = reach_crossings(mono, p, starts, SNAP_CELLS * cell, ITERATIONS, CONVERGED)
    return p, ok & inside(p, clip)


def _beside_a_crossing(g, w, v):
    """(N,) bool: where grad f and the Hessian look as they do beside a double curve, where
    f ~ (p - c)^T H (p - c) / 2: the Hessian's least |eigenvalue| small against its largest
    (BESIDE), the other two of opposite signs, and grad f ~ H (p - c) nearly across the curve
    (its share along the least one's eigenvector under BESIDE). Most of the candidates are
    nowhere near a curve: on Sarti's dodecic at N = 256 a quarter of the vertices have |grad f|
    under CANDIDATE of its median, and Newton from all of them took 0.7 s. w, v: the Hessian's
    eigenvalues (ascending) and eigenvectors."""
    order = np.argsort(np.abs(w), axis=1)
    rows = np.arange(len(g))
    least, mid, most = (w[rows, order[:, k]] for k in range(3))
    along = np.abs(np.einsum("nj,nj->n", v[rows, :, order[:, 0]], g))
    return (
        (np.abs(least) <= BESIDE * np.abs(most))
        & (mid * most < 0)
        & (along <= BESIDE * np.linalg.norm(g, axis=1))
    )


def _moves(q, triangles, cap, rows, target, resting):
    """Which of the vertices rows (to go to target) move: nearest first, none that would put all
    three corners of a triangle on a curve, counting those resting on one already (a triangle
    of three points of a line has no area and no normal: the seed quartic's, at N = 48, whose
    lines pass through lattice points), or turn a triangle over, nor any with a triangle of the
    cap. A vertex's checks read only its own triangles' corners, so it is judged, all at once
    with others, in the round after every nearer candidate sharing a triangle with it was: what
    it reads is then what it read in the one-by-one walk nearest first, and no two judged in one
    round share a triangle. The walk, a Python loop, took 0.12 and 0.16 s of Steiner's and the
    seed quartic's bakes at N = 128 (0.44 and 0.36 s), the rounds 0.02 and 0.01, with the same
    bits (scratch runs)."""
    count = len(rows)
    rank = np.empty(count, np.int64)
    rank[np.argsort(np.linalg.norm(q[rows] - target, axis=1))] = np.arange(count)  # the walk's order
    slot = np.full(len(q), -1)
    slot[rows] = np.arange(count)
    near = np.flatnonzero(any_corner(slot >= 0, triangles))
    corners = triangles[near]
    held = slot[corners]  # (S, 3): the candidate at each corner, -1 for none
    tri, corner = np.nonzero(held >= 0)  # every (triangle, corner) of a candidate
    owner = held[tri, corner]
    pending = np.ones(count, bool)
    pending[owner[cap[near[tri]]]] = False  # a triangle of the cap: it stays
    on_curve = resting.copy()
    position = q.copy()
    moved = np.zeros(count, bool)
    last = np.iinfo(np.int64).max
    alive = np.flatnonzero(pending[owner])  # the pending candidates' (triangle, corner) pairs
    while len(alive):
        a_tri, a_owner = tri[alive], owner[alive]
        least = np.full(len(near), last)
        np.minimum.at(least, a_tri, rank[a_owner])
        behind = rank[a_owner] > least[a_tri]  # a nearer candidate pending in that triangle
        ready = pending & (np.bincount(a_owner[behind], minlength=count) == 0)
        take = alive[ready[a_owner]]
        k, t, c = owner[take], corners[tri[take]], corner[take]
        rows_k = np.arange(len(k))
        one, two = t[rows_k, (c + 1) % 3], t[rows_k, (c + 2) % 3]
        after = position[t]
        after[rows_k, c] = target[k]
        before = position[t]
        turned = np.einsum("ij,ij->i", face_normals(before), face_normals(after)) <= 0
        fails = (on_curve[one] & on_curve[two]) | turned
        go = ready & (np.bincount(k[fails], minlength=count) == 0)
        moved |= go
        on_curve[rows[go]] = True
        position[rows[go]] = target[go]
        pending &= ~ready
        alive = alive[pending[a_owner]]
    return moved
