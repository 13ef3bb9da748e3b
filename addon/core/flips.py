"""Edge flips where triangles are folded over (face against grad f): the mesh's own repair of
the folds that projection and the lattice leave, before the nodes are joined.

Two triangles (a, b, c1) and (b, a, c2) on an edge a - b become (a, c2, c1) and (b, c1, c2): the
same four corners and outer edges, the diagonal swapped, orientation kept, so the surface stays a
closed manifold with the same vertices (all on f = 0). A flip is made where one of the two is
folded and neither new one is, where c1 - c2 is not an edge already (a flip must not double an
edge), and at most once per triangle a round (each round takes, for every triangle, its
lowest-numbered candidate only).
"""

import numpy as np

from .incidence import marked_corners
from .project import folded

ROUNDS = 3


def _edge_keys(a, b):
    return np.minimum(a, b).astype(np.int64) << 32 | np.maximum(a, b)


def _near(triangles, vertices, count):
    """Indices of the triangles with two corners or more among the vertices."""
    mark = np.zeros(count, bool)
    mark[vertices] = True
    return np.flatnonzero(marked_corners(mark, triangles) >= 2)


def _among(values, pool):
    """(N,) bool: which values are in pool, by a binary search of the sorted pool (np.isin sorts
    both together: 9.3 ms against 0.7 for 3000 keys in 60 000, a scratch run)."""
    pool = np.sort(pool)
    if not len(pool):
        return np.zeros(len(values), bool)
    return pool[np.minimum(np.searchsorted(pool, values), len(pool) - 1)] == values


def _candidates(q_rows, grad_rows, triangles, bad, every, worth=None):
    """The flips worth making around the bad triangles (indices into triangles, the surface's):
    (each pair's two triangles (P, 2), their flipped triangles (P, 2, 3)); every: all the mesh's
    triangles, the cap's too (an edge c1 - c2 may be one of theirs); worth(a, b, c1, c2): (P,)
    bool, which of the flips of a - b to c1 - c2 to judge further (None: all)."""
    count = q_rows.shape[1]
    local = _near(triangles, triangles[bad].ravel(), count)
    t = triangles[local]
    edges = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    opposite = np.concatenate([t[:, 2], t[:, 0], t[:, 1]])
    owner = np.tile(local, 3)
    keys = _edge_keys(edges[:, 0], edges[:, 1])
    order = np.argsort(keys, kind="stable")
    k = keys[order]
    pair = np.nonzero(k[1:] == k[:-1])[0]
    once = np.ones(len(pair), bool)  # an edge met by exactly two of these triangles
    once[1:] &= k[pair[1:]] != k[pair[:-1]]
    once[:-1] &= k[pair[:-1]] != k[pair[1:]]
    first, second = order[pair[once]], order[pair[once] + 1]
    a, b = edges[first, 0], edges[first, 1]
    c1, c2 = opposite[first], opposite[second]
    ok = (edges[second, 0] == b) & (edges[second, 1] == a) & (c1 != c2)  # oriented alike, a true quad
    is_bad = np.zeros(len(triangles), bool)
    is_bad[bad] = True
    ok &= is_bad[owner[first]] | is_bad[owner[second]]
    a, b, c1, c2, first, second = (x[ok] for x in (a, b, c1, c2, first, second))
    if worth is not None:
        ok = worth(a, b, c1, c2)
        a, b, c1, c2, first, second = (x[ok] for x in (a, b, c1, c2, first, second))
    new = np.stack([np.stack([a, c2, c1], axis=1), np.stack([b, c1, c2], axis=1)], axis=1)
    fine = ~folded(q_rows, grad_rows, new[:, 0]) & ~folded(q_rows, grad_rows, new[:, 1])
    around = every[_near(every, np.concatenate([c1, c2]), count)]  # each edge c1 - c2 is in one of these
    present = np.concatenate([_edge_keys(around[:, i], around[:, (i + 1) % 3]) for i in range(3)])
    fine &= ~_among(_edge_keys(c1, c2), present)
    pairs = np.stack([owner[first], owner[second]], axis=1)
    return pairs[fine], new[fine]


def unfold_by_flips(q_rows, grad_rows, triangles, cap, bad, worth=None):
    """Triangles (T, 3) with flips made where they unfold triangles (module docstring), ROUNDS
    rounds at most, in place (a copy of the mesh's triangles was 0.4 GB at N = 1024); cap
    triangles (cap (T,) True) and their edges are left alone. q_rows, grad_rows: the vertices and
    grad f there, in folded's layout (3, V); bad: the folded triangles, as indices among those
    not the cap's. Returns the triangles and how many flips were made. A flip moves no vertex,
    so only the triangles it replaces change, and both of its new ones are unfolded: bad stays
    true. worth: as _candidates' (bridges.py: the flips that take a diagonal off a fold)."""
    if not len(bad):
        return triangles, 0
    surface = np.nonzero(~cap)[0] if cap.any() else None
    t = triangles if surface is None else triangles[surface]
    flips = 0
    for _ in range(ROUNDS):
        if not len(bad):
            break
        every = t if surface is None else np.concatenate([t, triangles[cap]])
        pairs, new = _candidates(q_rows, grad_rows, t, bad, every, worth)
        if not len(pairs):
            break
        # one flip per triangle: a pair is made only where it is each of its triangles' first
        first = np.full(len(t), len(pairs))
        index = np.arange(len(pairs))
        np.minimum.at(first, pairs[:, 0], index)
        np.minimum.at(first, pairs[:, 1], index)
        take = (first[pairs[:, 0]] == index) & (first[pairs[:, 1]] == index)
        new_keys = _edge_keys(new[take, 0, 1], new[take, 0, 2])
        _, unique = np.unique(new_keys, return_index=True)  # two flips must not make one edge
        chosen = np.nonzero(take)[0][unique]
        t[pairs[chosen, 0]], t[pairs[chosen, 1]] = new[chosen, 0], new[chosen, 1]
        bad = np.setdiff1d(bad, pairs[chosen].ravel())
        flips += len(chosen)
    if surface is not None:
        triangles[surface] = t
    return triangles, flips
