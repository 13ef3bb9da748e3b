"""Regions the lattice is too coarse for, meshed again on a finer one (patches).

The joins (nodes.join) leave a singular point where no cut round it is a cone's: other points
or another sheet lie within a cell or two of it. There the mesh is made again: the triangles
with a vertex within R of the points (one ball for points whose balls meet) are cut out; the
surface in the ball of radius rho = R - BAND_CELLS cells about the same centre is baked on its
own, from f's Taylor form there (polynomial.translated: the ball becomes the unit ball), on a
lattice FINER times finer, with its own singular points found and joined; and each loop of its
border, which lies on the ball's sphere, is zipped to the cut's rim loop beside it by a band of
triangles (_zip).

A region is patched only where all of this holds, else it is left as it was: the ball inside
the volume and clear of the cap, the cut's rim closed loops matched one to one with the
patch's border loops, the band's triangles facing along grad f and its edges along the surface,
every point joined before within the ball joined again, and more of the points joined than
before. Sarti's dodecic at N = 64 has 24 nodes two cells apart, 3.2 cells round its centre:
one patch 5.7 cells round makes them vertices, each a double cone. Endrass's octic at N = 64
has ten left whose neighbouring sheets run within a cell of their cones for cells on end: the
lattice's rims there are not the patch's borders (two loops against three), and they stay."""

import numpy as np

from .incidence import components
from .parser import EquationError
from .polynomial import translated, value_and_gradient
from .project import distance, face_normals
from .rims import group_loops
from .singular import ROUNDING, term_size
from .volume_map import extent

PATCH_CELLS = 2.5  # R about each point left, in lattice cells
MAX_PATCH_CELLS = 8.0  # a region wider than this is left (its patch's lattice would be large)
BAND_CELLS = 0.5  # the patch's ball this far inside the cut
FINER = 4  # the patch's lattice cells per lattice cell
CLEAR_CELLS = 1.0  # the ball this far inside the volume's boundary
# a band edge's midpoint within this share of its length of f = 0: one across two sheets has
# about half; Sarti's thin tubes four vertices round, at N = 64, 0.42
BAND_SHARE = 0.45
SAME_POINT = 1e-7  # of R: a joined point the patch joins again
MAX_POINTS = 2000  # more points left than this are left as they are
MAX_LOOPS = 64  # a cut whose rim has more loops is left (_matched measures every pair)


def patch_steps(mono, mesh, points, cell, clip, bake):
    """Generator: patch the regions about the points left (their positions (P, 3)), yielding
    progress in [0, 1] after each region (a host may cancel between them). mesh: (q, grad,
    triangles, cap, nodes) with nodes the joined points' vertices; bake(mono, n): (q, grad,
    triangles, cap, nodes) of the open surface in the unit ball. Returns the mesh, the points
    still left (positions), how many singular points the patches found that were not among them
    or the joined, and how many regions were patched."""
    left = np.ones(len(points), bool)
    more = patched = 0
    if len(points) > MAX_POINTS:  # _regions measures every pair
        return mesh, points, 0, 0
    regions = list(_regions(points, cell, clip))
    for done, (centre, radius, members) in enumerate(regions):
        out = _patched(mono, mesh, centre, radius, points[members], cell, bake)
        if out is not None:
            mesh, joined, new = out
            left[members[joined]] = False
            more, patched = more + new, patched + 1
        yield (done + 1) / len(regions)
    return mesh, points[left], more, patched


def _regions(points, cell, clip):
    """(centre, R, members) of the balls about the points: points whose balls of PATCH_CELLS
    meet share one, about the centre of their bounding box; those too wide, or not well inside
    the volume, are left out."""
    r0 = PATCH_CELLS * cell
    a, b = np.nonzero(np.linalg.norm(points[:, None] - points[None], axis=2) < 2 * r0)
    label = components(len(points), a, b)
    for group in np.unique(label):
        members = np.flatnonzero(label == group)
        p = points[members]
        centre = 0.5 * (p.min(axis=0) + p.max(axis=0))
        radius = float(np.max(np.linalg.norm(p - centre, axis=1))) + r0
        if radius > MAX_PATCH_CELLS * cell or extent(centre, clip) + radius > 1.0 - CLEAR_CELLS * cell:
            continue
        yield centre, radius, members


def _patched(mono, mesh, centre, radius, members, cell, bake):
    """The mesh with the region (the ball of `radius` about centre) patched, which of the members
    (points left in it) are joined now and how many other singular points were found; None
    where a check fails (the module's docstring)."""
    q, grad, triangles, cap, nodes = mesh
    within = np.sum((q - centre) ** 2, axis=1) < radius**2
    cut = within[triangles].any(axis=1)
    if cap[cut].any():
        return None
    rims = _loops(triangles[cut])
    if rims is None or len(rims) > MAX_LOOPS:
        return None
    rho = radius - BAND_CELLS * cell
    if _sphere_loops(mono, centre, rho, cell / FINER) != len(rims):  # the patch's border would not pair
        return None
    n = int(np.ceil(2 * rho * FINER / cell))
    try:
        x, x_grad, x_tris, _, x_nodes = bake(_taylor_form(mono, centre, rho), n)
    except EquationError:  # nothing to mesh in the ball
        return None
    v = centre + rho * x
    border = _loops(x_tris)
    if border is None or len(border) != len(rims):
        return None
    pairs = _matched(q, rims, v, border)
    if pairs is None:
        return None
    base = len(q)
    all_q = np.concatenate([q, v])
    band = np.concatenate([_zip(mono, rims[a], base + border[b], all_q) for a, b in pairs])
    if not _band_holds(mono, all_q, band):
        return None
    was = nodes[within[nodes]]
    new_nodes = v[x_nodes]
    if not all(_near(q[w], new_nodes, SAME_POINT) for w in was):
        return None
    joined = np.array([_near(p, new_nodes, SAME_POINT) for p in members], bool)
    if not joined.any():
        return None
    known = np.concatenate([members, q[was]])
    found = sum(not _near(p, known, SAME_POINT) for p in new_nodes)
    g = value_and_gradient(mono, v)[1]
    g[x_nodes] = 0.0
    out = (
        all_q,
        np.concatenate([grad, g]),
        np.concatenate([triangles[~cut], base + x_tris, band]),
        np.concatenate([cap[~cut], np.zeros(len(x_tris) + len(band), bool)]),
        np.concatenate([nodes[~within[nodes]], base + x_nodes]),
    )
    return out, np.flatnonzero(joined), found


def _taylor_form(mono, centre, rho):
    """f's Taylor form at centre scaled by rho (polynomial.translated), with its constant term,
    f(centre), set to 0 where f vanishes there to float64's rounding (under ROUNDING of its
    terms): a region of one point left is centred on that point, and in the Taylor form its
    rounding is the only term there, with nothing to measure it against (the singular-point
    search compares f with its terms' size), so the patch's own search found no point at its
    centre (Endrass's octic at N = 64: its ten regions, even four and eight times finer)."""
    local = translated(mono, centre, rho)
    f = value_and_gradient(mono, centre[None], False)[0]
    if np.abs(f[0]) <= ROUNDING * term_size(mono, centre[None])[0]:
        local[0, 0, 0] = 0.0
    return local


def _sphere_loops(mono, centre, rho, spacing):
    """How many closed curves f = 0 meets the sphere of radius rho about centre in, as f's signs
    at points about `spacing` apart on it tell (a grid in latitude and longitude, each pole one
    point joined to its row): on a sphere k disjoint closed curves leave k + 1 regions, so k is
    the count of regions of one sign, joined through neighbours of that sign, less one. The
    patch's border has a loop for each, so where the cut's rim has not as many the patch's
    bake, a few hundredths of a second, is spared (Endrass's ten at N = 64)."""
    rows = max(4, int(np.ceil(np.pi * rho / spacing)))
    cols = 2 * rows
    theta = (np.arange(rows) + 0.5) * np.pi / rows
    phi = np.arange(cols) * 2 * np.pi / cols
    t, p = np.meshgrid(theta, phi, indexing="ij")
    ring = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], axis=-1).reshape(-1, 3)
    points = np.concatenate([ring, [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]])
    positive = value_and_gradient(mono, centre + rho * points, gradient=False)[0] > 0
    index = np.arange(rows * cols).reshape(rows, cols)
    north, south = rows * cols, rows * cols + 1
    pairs = np.concatenate(
        [
            np.stack([index.ravel(), np.roll(index, -1, axis=1).ravel()], axis=1),  # along a row
            np.stack([index[:-1].ravel(), index[1:].ravel()], axis=1),  # down a column
            np.stack([np.full(cols, north), index[0]], axis=1),
            np.stack([np.full(cols, south), index[-1]], axis=1),
        ]
    )
    pairs = pairs[positive[pairs[:, 0]] == positive[pairs[:, 1]]]
    return len(np.unique(components(len(points), pairs[:, 0], pairs[:, 1]))) - 1


def _near(p, points, tol):
    return bool(len(points)) and float(np.min(np.linalg.norm(points - p, axis=1))) <= tol


def _loops(tris):
    """The closed loops (lists of vertex arrays, each along its directed edges) of the edges the
    triangles use once; None where they do not chain, or there are none."""
    _, _, good, vertices, starts, _ = group_loops(tris, np.zeros(len(tris), np.int64), 1)
    return np.split(vertices, starts[1:]) if good[0] else None


def _matched(q, rims, v, border):
    """[(rim loop, border loop)]: each of the cut's rim loops with the patch's border loop nearest
    it (the mean distance from its vertices to the other's nearest), where that pairs them one to
    one; else None."""
    cost = np.array(
        [
            [np.mean(np.min(np.linalg.norm(q[a][:, None] - v[b][None], axis=2), axis=1)) for b in border]
            for a in rims
        ]
    )
    choice = np.argmin(cost, axis=1)
    if len(set(choice.tolist())) != len(rims):
        return None
    return list(enumerate(choice.tolist()))


def _zip(mono, a, b, p):
    """Triangles (m + k, 3) of the band between the rim loop a (m vertices, along the cut's
    triangles' edges) and the border loop b (k, along the patch's triangles' edges): both run the
    same way round, a on the outside, so each of a's edges is used forward and each of b's
    backward, as the triangles either side use them the other way. The band is a walk of m steps
    along a and k along b from a's first vertex and b's nearest (_steps); where a triangle of it
    faces against grad f, an a step and the b step beside it are swapped (the quad's other
    diagonal) if that leaves both of the two triangles facing along, SWAP_ROUNDS times at most."""
    b = np.roll(b, -int(np.argmin(np.linalg.norm(p[b] - p[a[0]], axis=1))))
    steps = _steps(p[a], p[b])
    for _ in range(SWAP_ROUNDS):
        tris = _walk(a, b, steps)
        against = ~_facing(mono, p, tris)
        swapped = False
        for n in np.flatnonzero(against):
            for m in (n - 1, n + 1):  # the step before or after, of the other loop
                if 0 < min(n, m) and max(n, m) < len(steps) - 1 and steps[n] != steps[m]:
                    trial = steps.copy()
                    trial[n], trial[m] = steps[m], steps[n]
                    pair = _walk(a, b, trial)[[min(n, m), max(n, m)]]
                    if _facing(mono, p, pair).all():
                        steps, swapped = trial, True
                        break
            if swapped:
                break
        if not swapped:
            break
    return _walk(a, b, steps)


SWAP_ROUNDS = 8


def _steps(pa, pb):
    """(m + k,) bool, True for a step along a: the two loops' vertices in the order of their
    share of their loop's length from the first (a merge), each step moving the loop whose next
    vertex comes first. So no diagonal is used by more than two triangles (a greedy walk by the
    shorter diagonal could come round to the first vertex's diagonals from the other side)."""
    s, t = _shares(pa), _shares(pb)
    out, i, j = [], 0, 0
    while i < len(pa) or j < len(pb):
        along_a = i < len(pa) and (j == len(pb) or s[i + 1] <= t[j + 1])
        out.append(along_a)
        i, j = i + along_a, j + (not along_a)
    return np.array(out, bool)


def _walk(a, b, steps):
    """The band's triangles for the steps (_steps), in order."""
    m, k = len(a), len(b)
    i = np.concatenate([[0], np.cumsum(steps)[:-1]])
    j = np.arange(len(steps)) - i
    step_a = np.stack([a[i % m], a[(i + 1) % m], b[j % k]], axis=1)
    step_b = np.stack([a[i % m], b[(j + 1) % k], b[j % k]], axis=1)
    return np.where(steps[:, None], step_a, step_b)


def _facing(mono, p, tris):
    """(T,) bool: the triangles counter-clockwise seen from f > 0, as the mesh's are."""
    c = p[tris]
    return np.einsum("ij,ij->i", face_normals(c), value_and_gradient(mono, c.mean(axis=1))[1]) > 0


def _shares(loop):
    """(L + 1,): each vertex's share of the closed loop's length from its first, and 1 for the
    first again."""
    steps = np.linalg.norm(np.roll(loop, -1, axis=0) - loop, axis=1)
    return np.concatenate([[0.0], np.cumsum(steps) / np.sum(steps)])


def _band_holds(mono, p, band):
    """Whether the band's triangles face along grad f (counter-clockwise seen from f > 0, as the
    mesh's) and each of their edges' midpoints lies within BAND_SHARE of its length of f = 0."""
    if not _facing(mono, p, band).all():
        return False
    ends = np.concatenate([band[:, [0, 1]], band[:, [1, 2]], band[:, [2, 0]]])
    length = np.linalg.norm(p[ends[:, 0]] - p[ends[:, 1]], axis=1)
    off = distance(mono, 0.5 * (p[ends[:, 0]] + p[ends[:, 1]]))
    return bool(np.all(~(off > BAND_SHARE * length)))  # NaN (grad 0) passes
