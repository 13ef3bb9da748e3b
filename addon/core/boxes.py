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
