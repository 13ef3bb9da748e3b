"""Points bucketed in boxes of a given side, for the points within a distance of others: each
query against the points in the 27 boxes around its own."""

import numpy as np

from .incidence import ranges

NEIGHBOURS = np.stack(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1], indexing="ij"), -1).reshape(-1, 3)
KEY_BITS = 20  # box indices a key holds a component of: |index| < 2^20


def cell_keys(cells):
    """One int64 per integer box index (..., 3), |index| < 2^KEY_BITS."""
    c = cells + (1 << KEY_BITS)
    return (c[..., 0] << 42) | (c[..., 1] << 21) | c[..., 2]


class Grid:
    """Points (of those listed, default all) bucketed in boxes of side r or more, counted from
    the points' least corner: at most 2^KEY_BITS a side across them, so that a box's key fits
    one int64 however small r is against their spread (Newton's arrivals merged within 1e-6 R
    lie up to 4 R out)."""

    def __init__(self, points, r, listed=None):
        listed = np.arange(len(points)) if listed is None else listed
        self.points = points
        self.origin = points[listed].min(axis=0) if len(listed) else np.zeros(3)
        spread = float(np.max(points[listed].max(axis=0) - self.origin)) if len(listed) else 0.0
        self.side = max(r, spread / 2**KEY_BITS)
        keys = cell_keys(self.cells(points[listed]))
        order = np.argsort(keys)
        self.order, self.sorted = listed[order], keys[order]

    def cells(self, q):
        """The integer box index (..., 3) of each of q."""
        return np.floor((q - self.origin) / self.side).astype(np.int64)

    def boxes(self, cells):
        """Where the points of each box (integer indices (..., 3)) lie in order: (first, count)."""
        keys = cell_keys(cells)
        lo = np.searchsorted(self.sorted, keys)
        return lo, np.searchsorted(self.sorted, keys, side="right") - lo

    def near_many(self, q, radii):
        """The points within radii (K,) (each <= r) of q (K, 3): (owner, index) pairs, owner
        ascending."""
        lo, count = self.boxes(self.cells(q)[:, None, :] + NEIGHBOURS)
        idx = self.order[ranges(lo.ravel(), count.ravel())]
        owner = np.repeat(np.arange(len(q)), count.sum(axis=1))
        keep = np.sum((self.points[idx] - q[owner]) ** 2, axis=1) <= radii[owner] ** 2
        return owner[keep], idx[keep]


def box_pairs(q, points, r):
    """(i, j) index arrays, one pair of them for each of the 27 boxes around q's own (boxes of
    side r or more, Grid): q[i] and points[j] in boxes that touch, so every pair within r is
    among them."""
    grid = Grid(points, r)
    cells = grid.cells(q)
    for offset in NEIGHBOURS:
        lo, count = grid.boxes(cells + offset)
        rows = np.flatnonzero(count)
        if len(rows):
            yield np.repeat(rows, count[rows]), grid.order[ranges(lo[rows], count[rows])]


def least_in_each_box(q, values, side):
    """The index of the point of least value in each box of the given side that holds one (the
    first of equals), boxes in box_keys' order: by a minimum into a dense table of the boxes
    (at most 97^3: side >= SEED_CELL), not a sort of the points (Sarti's 520 000 vertices at
    N = 256: 0.08 s by an argsort and np.unique, 0.016 s so; a scratch run)."""
    lowest, highest = bounds(q)
    lo = np.floor(lowest / side).astype(np.int64)
    shape = np.floor(highest / side).astype(np.int64) - lo + 1
    flat = flat_boxes(q, side, lo, shape)
    least = np.full(int(np.prod(shape)), np.inf)  # per box, its least value
    np.minimum.at(least, flat, values)
    winners = np.flatnonzero(values == least.take(flat))[::-1]
    chosen = np.full(len(least), -1)
    chosen[flat[winners]] = winners  # repeated boxes: the last written, the first of equals, stays
    return chosen[chosen >= 0]


def nearest_within(q, points, r, same=False):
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


def any_within(q, points, r):
    """(N,) bool: whether one of the points lies within r of each of q."""
    return nearest_within(q, points, r) <= r


def box_keys(q, side):
    """The key of the box of the given side holding each point (boxes counted from the origin)."""
    return cell_keys(np.floor(q / side).astype(np.int64))


def near_any(q, points, r):
    """(V,) bool: the vertices in the boxes of side r around the points' boxes (a superset of
    those within r of a point), from a dense table of the boxes, with a margin of unmarked
    boxes where every vertex beyond it is clipped to: no sort over the mesh, and one gather of
    the flat table (per component, as reductions over a last axis of 3 are several times
    slower)."""
    if not len(points):
        return np.zeros(len(q), bool)
    least, most = bounds(points)
    lo = np.floor(least / r).astype(np.int64) - 2
    shape = np.floor(most / r).astype(np.int64) + 3 - lo
    marked = np.zeros(tuple(shape), bool)
    base = np.floor(points / r).astype(np.int64) - lo
    for offset in NEIGHBOURS:
        i = base + offset
        marked[i[:, 0], i[:, 1], i[:, 2]] = True
    return marked.ravel().take(flat_boxes(q, r, lo, shape))


def bounds(q):
    """The least and the largest of each component of the points (N, 3), column by column: a
    reduction over the first axis of (N, 3) took 7 times as long (20 ms for Sarti's 520 000
    vertices at N = 256, a scratch run)."""
    return np.array([q[:, a].min() for a in range(3)]), np.array([q[:, a].max() for a in range(3)])


def flat_boxes(q, side, lo, shape):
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
