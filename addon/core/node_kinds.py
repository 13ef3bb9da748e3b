"""What kind of singular point each found one is: a node, an isolated cusp, or a point of a curve.

The joins (nodes.py) make a node's two cones, or a cusp's one sheet, meet in one vertex; a point
of a curve of singular points (sheets crossing along a line, a line of the surface standing
alone, a curve where grad f vanishes on a smooth sheet) is no such point, and curves.snap puts
the sheets that cross on their curve instead. Told apart by the Hessian (degenerate or not), the
other points found along its null space, and Newton from beside the point.
"""

import numpy as np

from .node_search import DEGENERATE, NEAR_SINGULAR, seed_side
from .singular import crossed, newton_across, reach_crossings, value_gradient_hessian, vanishes
from .symmetric3 import eigh

CURVE_REACH, CURVE_ALIGNED = 4.0, 0.8  # seed boxes, and the cosine with the Hessian's null space
# _crossing_either_side: cells either way along the null direction, Newton's steps, its last step
PROBE_CELLS, PROBE_ITERATIONS, PROBE_CONVERGED = 1.0, 12, 1e-12
VANISHED = 0.01  # kinds: H this small against H a cell away vanishes at the point
APART_CELLS = 0.25  # _singular_beside: a point Newton reached this far from the probed one is another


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
    reach = CURVE_REACH * seed_side(cell)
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
