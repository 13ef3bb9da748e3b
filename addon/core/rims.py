"""The rims of many cuts at once: for groups of triangles (one group a cut), the edges each group
uses once, and the closed loops they chain into.

A cut's rim is made of the directed edges of its triangles that no other of its triangles
shares (an edge and its reverse are the same edge). It chains into closed loops exactly where
every rim vertex is the tail of one rim edge and the head of one: the successor map is then a
permutation of the rim's vertices, and its cycles are the loops. The loops are labelled by
pointer doubling (each edge takes the least label among the 2^k edges after it, k = 0, 1, ...,
so a loop of L edges settles in log2 L rounds) and each edge ranked by its distance from its
loop's first edge (list ranking, by doubling too), so that each group's loops and their
vertices come in the order a walk along one group's rim (loops.closed_loops) gives them, one group at a
time: loops by their first edge in the rim's order, each from that edge's tail on.
"""

import numpy as np


def group_edges(tris, owner):
    """The directed edges (3P, 2) of the triangles (P, 3) of groups owner (P,) (ascending), and
    each edge's group: per group its triangles' first edges (0 -> 1) in order, then their second
    (1 -> 2), then their third (2 -> 0), as nodes._edges orders one group's. Each edge is put
    where that order has it (group g's triangles from start_g, c_g of them: triangle p's edge k
    at 3 start_g + k c_g + p - start_g), without a sort."""
    start = np.concatenate([[0], np.cumsum(np.bincount(owner))])[owner]
    size = np.bincount(owner)[owner]
    place = 2 * start + np.arange(len(owner))  # 3 start + (p - start)
    edges = np.empty((3 * len(tris), 2), tris.dtype)
    for k, (a, b) in enumerate(((0, 1), (1, 2), (2, 0))):
        edges[place + k * size, 0], edges[place + k * size, 1] = tris[:, a], tris[:, b]
    return edges, np.repeat(owner, 3)


def once_in_group(edges, owners):
    """(E,) bool: the edges whose undirected edge occurs once in its group (equal keys found by
    one sort of a key per edge and group: a third of the time of sorting by the three)."""
    lo, hi = np.minimum(edges[:, 0], edges[:, 1]), np.maximum(edges[:, 0], edges[:, 1])
    span = int(hi.max()) + 1 if len(hi) else 1
    key = lo.astype(np.int64) * span + hi
    groups = int(owners.max()) + 1 if len(owners) else 1
    if groups * span * span < 2**62:
        key += owners.astype(np.int64) * (span * span)
        order = np.argsort(key)
        same = key[order[1:]] == key[order[:-1]]
    else:  # too many vertices and groups for one int64
        order = np.lexsort((key, owners))
        same = (key[order[1:]] == key[order[:-1]]) & (owners[order[1:]] == owners[order[:-1]])
    repeated = np.zeros(len(edges), bool)
    repeated[1:] |= same
    repeated[:-1] |= same
    once = np.empty(len(edges), bool)
    once[order] = ~repeated
    return once


def chained(rim, owners, groups):
    """(groups,) bool, and each rim edge's successor (the edge whose tail is its head: meaningful
    in the groups that chain): a group's rim chains into closed loops where its tails are
    distinct and are its heads (then so are the heads: as many as the tails). The rim of an
    oriented manifold's triangles has as many heads as tails at each vertex, so there only a
    vertex that is the tail of two (a bow tie) stops it; the heads are compared all the same. A
    group with no rim edge does not chain."""
    span = int(rim.max()) + 1 if len(rim) else 1
    tails, heads = owners * span + rim[:, 0], owners * span + rim[:, 1]
    by_tail = np.argsort(tails, kind="stable")
    sorted_tails, sorted_heads = tails[by_tail], np.sort(heads)
    bad = np.zeros(groups, bool)
    bad[sorted_tails[np.flatnonzero(sorted_tails[1:] == sorted_tails[:-1])] // span] = True
    bad[sorted_tails[sorted_tails != sorted_heads] // span] = True
    bad |= np.bincount(owners, minlength=groups) == 0
    at = np.minimum(np.searchsorted(sorted_tails, heads), max(len(rim) - 1, 0))
    return ~bad, by_tail[at]


def loop_order(successor, good):
    """Each edge's loop label (the index of the loop's first edge, the least in it) and rank
    (edges from that first edge), over the edges where good; others are their own loop of one."""
    count = len(successor)
    index = np.arange(count)
    nxt = np.where(good, successor, index)
    label, jump = index.copy(), nxt
    while True:
        new = np.minimum(label, label[jump])
        if np.array_equal(new, label):
            break
        label, jump = new, jump[jump]
    root = label == index
    pred = index.copy()
    pred[nxt[good]] = index[good]
    pred[root] = index[root]
    rank = np.where(root, 0, 1)
    while not np.array_equal(pred, pred[pred]):
        rank = rank + rank[pred]
        pred = pred[pred]
    return label, rank


def group_loops(tris, owner, groups):
    """The rims and loops of groups of triangles (tris (P, 3), owner (P,) ascending, of groups
    groups): (rim edges, each one's group, whether each group's rim chains, the loops' vertices
    in order, each loop's first row in them, each loop's group), the groups' loops in turn, each
    from its first edge's tail, as a walk along one group's rim gives them."""
    edges, edge_owner = group_edges(tris, owner)
    once = once_in_group(edges, edge_owner)
    rim, rim_owner = edges[once], edge_owner[once]
    good, successor = chained(rim, rim_owner, groups)
    label, rank = loop_order(successor, good[rim_owner])
    order = np.lexsort((rank, label, rim_owner))  # each group's loops in turn, each from its start
    loop_starts = np.flatnonzero(np.diff(label[order], prepend=-1))  # each loop's first row
    return rim, rim_owner, good, rim[order, 0], loop_starts, rim_owner[order][loop_starts]
