"""Diagonals that bridge two sheets beside a double curve, flipped onto the curve.

curves.snap moves the fold's vertices onto the curve; each folded sheet of the lattice then has
a row of vertices on it, a cell or so apart, and between two of them a quad whose other two
corners lie one on each half-sheet. Where the quad's diagonal runs between those two, across the
wedge between the half-sheets, its two triangles bridge the sheets, their centroids a third of a
cell off f = 0 (Steiner's surface at N = 128: 101 triangles within 1.5 cells of its axes over a
tenth of a cell off, up to 0.36, a dark notch beside each in a Cycles render). The quad's
other diagonal runs along the curve, and its two triangles lie one on each half-sheet: the edge
is flipped to it (flips.unfold_by_flips: the same corners, orientation kept, no edge doubled,
neither new triangle facing against grad f).

A diagonal a - b bridges where both ends are candidates of curves.snap's (|grad f| small, its
neighbours' turned, not fixed, nor near a point the search found), neither on a curve but each
within BESIDE_CELLS of a vertex on one, their gradients are more than 60 degrees apart
(curves.FOLD: the fold's two sides) and its midpoint lies off f = 0 by more than BRIDGE of its
length (an edge along one sheet: a few hundredths, the chord's sag); it is flipped to c1 - c2
where that one's midpoint lies off by under BRIDGE of its length. A surface with no vertex on a
curve (curves.snap moved none, none rests on one) has no bridge to look for, and pays nothing.
"""

import numpy as np

from .flips import unfold_by_flips
from .project import distance, row_norm

BRIDGE = 0.15  # an edge's midpoint this share of its length off f = 0: it bridges two sheets
BESIDE_CELLS = 2.0  # a bridge's ends lie within this of a vertex on the curve (Steiner's: 1.03)


def flip_bridges(mono, q, grad, triangles, cap, ends, fold):
    """(triangles, how many diagonals were flipped) with the bridging diagonals flipped onto the
    curve (module docstring), in place. ends: the vertices a bridge may run between (curves.snap's
    candidates within BESIDE_CELLS of a vertex on a curve, not on one themselves); fold: the
    cosine between its ends' gradients, at most (curves.FOLD)."""
    tried = np.zeros(len(q), bool)
    tried[ends] = True
    unit = np.zeros_like(grad)  # read at the ends alone, whose grad f is small but not 0
    unit[ends] = grad[ends] / row_norm(grad[ends])[:, None]

    def off(a, b):
        """Each edge's midpoint's distance to f = 0, and BRIDGE of its length: NaN for the
        first where grad f vanishes there (on the curve itself)."""
        return distance(mono, 0.5 * (q[a] + q[b])), BRIDGE * row_norm(q[b] - q[a])

    def bridging(a, b):
        """(E,) bool: which of the edges a - b bridge two sheets."""
        maybe = np.flatnonzero(tried[a] & tried[b])
        maybe = maybe[np.einsum("ij,ij->i", unit[a[maybe]], unit[b[maybe]]) < fold]
        far, limit = off(a[maybe], b[maybe])
        out = np.zeros(len(a), bool)
        out[maybe] = far > limit
        return out

    def along(c1, c2):
        """(E,) bool: which of the edges c1 - c2 lie along the surface: a length, and the
        midpoint within BRIDGE of it of f = 0, or on the curve."""
        far, limit = off(c1, c2)
        return (limit > 0) & ~(far > limit)

    surface = np.flatnonzero(~cap)
    tris = triangles[surface]
    bad = np.flatnonzero(np.any([bridging(tris[:, k], tris[:, (k + 1) % 3]) for k in range(3)], axis=0))
    if not len(bad):
        return triangles, 0
    worth = lambda a, b, c1, c2: bridging(a, b) & along(c1, c2)  # noqa: E731
    return unfold_by_flips(q.T.copy(), grad.T.copy(), triangles, cap, bad, worth)
