"""The joins' rims found for many cuts at once (core/rims.py, nodes._cut_geometries) against a
walk over each cut's edges on its own, and against the cuts made one by one."""

from collections import Counter

import numpy as np
import pytest

from addon.core import mesh, nodes, presets
from addon.core.loops import closed_loops
from addon.core.rims import chained, group_edges, loop_order, once_in_group


def _walk(tris):
    """One group's rim (directed edges used once, in the order of its triangles' first, second,
    third edges) and its loops as a walk along them finds them (_walk_rim)."""
    edges = [tuple(t[pair]) for pair in ([0, 1], [1, 2], [2, 0]) for t in tris]
    count = Counter(frozenset(e) for e in edges)
    rim = [e for e in edges if count[frozenset(e)] == 1]
    return rim, _walk_rim(rim)


def _walk_rim(rim):
    """The loops a walk along the directed edges finds (loops.closed_loops, one vertex after
    another, as the joins chained one cut's rim), or None where a vertex is the tail of two edges
    or a walk does not come back to its start."""
    successor = {}
    for a, b in rim:
        if a in successor:
            return None
        successor[a] = b
    return closed_loops(successor) or None


def _groups():
    """Groups of a torus mesh's triangles: the stars of balls about random vertices (closed
    rims: one loop, or two on a band round the tube), their unions, and groups whose rims do not
    chain: a bow tie (two triangles meeting in a vertex) and the whole closed torus (no rim);
    two far triangles (two loops of three) and a vertex's fan (one loop)."""
    surface = presets.get("torus").surface()
    m = mesh.bake(surface, 24)
    q, tris = m.vertices / surface.radius, m.triangles.astype(np.int64)
    rng = np.random.default_rng(7)
    groups = []
    for _ in range(40):
        centre = q[rng.integers(len(q))]
        r = rng.uniform(0.05, 0.6)
        near = np.linalg.norm(q - centre, axis=1) <= r
        groups.append(np.flatnonzero(near[tris].any(axis=1)))
    groups.append(np.union1d(groups[0], groups[1]))
    corner = tris[0, 0]
    at_corner = np.flatnonzero((tris == corner).any(axis=1))
    shares_edge = [t for t in at_corner[1:] if len(set(tris[t]) & set(tris[at_corner[0]])) == 2]
    bow_tie = [t for t in at_corner[1:] if t not in shares_edge][:1]
    groups.append(np.array(sorted([at_corner[0], *bow_tie])))
    groups.append(np.array([0, len(tris) // 2]))
    groups.append(np.arange(len(tris)))
    groups.append(np.array(sorted(at_corner)))
    return tris, [g for g in groups if len(g)]


def test_rims_found_at_once_are_each_group_s_edges_used_once_chained_as_a_walk_finds_them():
    tris, groups = _groups()
    owner = np.concatenate([np.full(len(g), k) for k, g in enumerate(groups)])
    edges, edge_owner = group_edges(tris[np.concatenate(groups)], owner)
    once = once_in_group(edges, edge_owner)
    rim, rim_owner = edges[once], edge_owner[once]
    good, successor = chained(rim, rim_owner, len(groups))
    label, rank = loop_order(successor, good[rim_owner])
    order = np.lexsort((rank, label, rim_owner))
    kinds = Counter()
    for k, g in enumerate(groups):
        truth_rim, truth_loops = _walk(tris[g])
        assert [tuple(e) for e in rim[rim_owner == k].tolist()] == truth_rim
        assert good[k] == (truth_loops is not None), k
        if truth_loops is None:
            kinds["no loops"] += 1
            continue
        rows = order[rim_owner[order] == k]
        starts = np.flatnonzero(np.diff(label[rows], prepend=-1))
        loops = [v.tolist() for v in np.split(rim[rows, 0], starts[1:])]
        assert loops == truth_loops
        kinds[f"{len(loops)} loops"] += 1
    assert kinds["no loops"] >= 2 and kinds["1 loops"] >= 10 and kinds["2 loops"] >= 1, kinds


@pytest.mark.parametrize(
    "rim",
    [
        [(0, 2), (1, 2), (2, 0)],  # a head met twice: 1 runs into the loop 0, 2
        [(0, 1), (1, 2)],  # open: 2 has no successor
        [(0, 1), (1, 0), (0, 2), (2, 0)],  # 0 the tail of two
        [(5, 6), (6, 7), (7, 5), (1, 3), (3, 2), (2, 1)],  # two loops
        [(4, 9), (9, 8), (8, 4)],
    ],
)
def test_a_rim_chains_into_loops_exactly_where_a_walk_along_it_closes(rim):
    """Rims no oriented manifold's triangles have too (a head met twice, an open path), each
    group beside a closed loop of three that must stay one whatever its neighbours."""
    groups = [np.array(rim), np.array([(20, 21), (21, 22), (22, 20)])]
    edges = np.concatenate(groups)
    owners = np.concatenate([np.full(len(g), k) for k, g in enumerate(groups)])
    good, successor = chained(edges, owners, 2)
    label, rank = loop_order(successor, good[owners])
    truth = _walk_rim([tuple(e) for e in rim])
    assert good.tolist() == [truth is not None, True]
    order = np.lexsort((rank, label, owners))
    for k, loops in enumerate([truth, [[20, 21, 22]]]):
        rows = order[owners[order] == k]
        if loops is not None:
            starts = np.flatnonzero(np.diff(label[rows], prepend=-1))
            assert [v.tolist() for v in np.split(edges[rows, 0], starts[1:])] == loops


def _join_inputs(name, n, solid=False):
    """What join is handed in a bake of the preset at N = n, caught on its way in (its first
    call: a patch's own bake joins its points too, patches.py)."""
    caught = {}

    def catch(*args):
        caught.setdefault("args", args)
        return original(*args)

    original = mesh.join
    mesh.join = catch
    try:
        mesh.bake(presets.get(name).surface(), n, solid)
    finally:
        mesh.join = original
    return caught["args"]


def _cut_alone(s, r, m, cusp, avoid, cap):
    """A cut made on its own, by brute force and walks, as the joins made them one at a time
    (nodes.py before session 22): the surface triangles (not the cap's) with a corner within r
    of s (avoid left out); None with none, or where the rims are no cone's even once mended (the
    kept triangles a rim loop of three surrounds added, then only the pieces holding the two
    most opposite rims kept); with whether it was mended."""
    within = np.sum((m.q - s) ** 2, axis=1) <= r * r
    tris = np.flatnonzero(within[m.triangles].any(axis=1) & ~cap)
    if avoid is not None:
        tris = tris[~avoid[tris]]
    if not len(tris):
        return None
    rim, loops = _walk(m.triangles[tris])
    mended = not _a_cone(loops, rim, m, s, cusp)
    if mended:
        holes = [
            t
            for loop in loops or ()
            if len(loop) == 3
            for t in np.flatnonzero(np.isin(m.triangles, loop).all(axis=1))
            if not cap[t] and (avoid is None or not avoid[t])
        ]
        tris = _two_nappes(np.union1d(tris, np.array(holes, int)), m, s)
        rim, loops = _walk(m.triangles[tris])
        if not _a_cone(loops, rim, m, s, cusp):
            return None
    return tris, np.array(rim).reshape(-1, 2), loops, mended


def _a_cone(loops, rim, m, s, cusp):
    """Closed loops of three or more: one or two along the volume's boundary, one at a cusp, or
    two on opposite sides of s."""
    if not loops or any(len(loop) < 3 for loop in loops):
        return False
    if m.border[np.array(rim)].any():
        return len(loops) <= 2
    if cusp and len(loops) == 1:
        return True
    sides = [np.mean(m.q[loop], axis=0) - s for loop in loops]
    return len(loops) == 2 and float(np.dot(*sides)) < 0.0


def _two_nappes(tris, m, s):
    """Of the cut's pieces (triangles joined by edges, found by a flood fill), those holding the
    two rims whose directions from s are the most opposite, where there are more than two."""
    by_edge = {}
    for t in tris.tolist():
        a, b, c = m.triangles[t].tolist()
        for edge in ((a, b), (b, c), (c, a)):
            by_edge.setdefault(frozenset(edge), []).append(t)
    pieces, left = [], set(tris.tolist())
    while left:
        piece, front = set(), [min(left)]
        while front:
            t = front.pop()
            if t in left:
                left.discard(t)
                piece.add(t)
                a, b, c = m.triangles[t].tolist()
                front += [u for edge in ((a, b), (b, c), (c, a)) for u in by_edge[frozenset(edge)]]
        pieces.append(np.array(sorted(piece)))
    rims = [(k, loop) for k, p in enumerate(pieces) for loop in (_walk(m.triangles[p])[1] or [])]
    if len(pieces) == 1 or len(rims) <= 2:
        return tris
    sides = np.array([np.mean(m.q[loop], axis=0) - s for _, loop in rims])
    sides /= np.linalg.norm(sides, axis=1, keepdims=True)
    i, j = np.unravel_index(np.argmin(sides @ sides.T), (len(rims), len(rims)))
    return np.sort(np.concatenate([pieces[k] for k in sorted({rims[i][0], rims[j][0]})]))


@pytest.mark.parametrize(
    "name, n, mends, solid",
    [
        ("sarti_dodecic", 64, 20, False),
        ("endrass_octic", 64, 20, False),
        ("endrass_octic", 64, 20, True),  # 16 nodes 0.005 R inside the cap, whose triangles stay
        ("barth_sextic_cusps", 48, 0, False),
    ],
)
def test_cuts_made_at_once_are_the_cuts_made_one_by_one(name, n, mends, solid):
    _, q, triangles, cap, points, cusps, cell, clip = _join_inputs(name, n, solid)
    assert cap.any() == solid
    border = nodes.on_border(q, clip)
    m = nodes._around(q, triangles, cap, points, nodes.WIDE_RIM_CELLS * cell, border)
    rng = np.random.default_rng(3)
    radii = rng.uniform(0.5, nodes.WIDE_RIM_CELLS, len(points)) * cell
    radii[rng.random(len(points)) < 0.1] = 0.0  # not tried
    avoid = rng.random(len(triangles)) < 0.002  # as if another cut took these
    kinds = Counter()
    for taken in (None, avoid):
        at_once = dict(nodes._cut_geometries(points, range(len(points)), radii, m, cusps, taken))
        assert sorted(at_once) == [n for n in range(len(points)) if radii[n] > 0]
        # each point twice in one batch: the two cuts share every edge, and are each the same cut
        twice = nodes._cut_geometries(np.repeat(points, 2, axis=0), range(2 * len(points)),
                                      np.repeat(radii, 2), m, np.repeat(cusps, 2), taken)  # fmt: skip
        for (n, cut), (_, again) in zip(twice[::2], twice[1::2], strict=True):
            for copy in (cut, again):
                assert (copy is None) == (at_once[n // 2] is None)
                assert copy is None or np.array_equal(copy[0], at_once[n // 2][0])
        for n, cut in at_once.items():
            alone = _cut_alone(points[n], radii[n], m, cusps[n], taken, cap)
            if n % 7 == 0:  # a point tried on its own (the joins' retries) is cut as among the others
                single = dict(nodes._cut_geometries(points, [n], radii, m, cusps, taken))[n]
                assert (single is None) == (cut is None) and (
                    cut is None or np.array_equal(single[0], cut[0])
                )
            assert (cut is None) == (alone is None), n
            kinds["none" if cut is None else f"{len(cut[2])} loops"] += 1
            if cut is None:
                continue
            kinds["mended"] += alone[3]
            assert np.array_equal(cut[0], alone[0]) and np.array_equal(cut[1], alone[1])
            assert [list(loop) for loop in cut[2]] == [list(loop) for loop in alone[2]]
    assert kinds["none"] >= 5 and kinds["1 loops"] + kinds["2 loops"] >= 40, kinds
    assert kinds["mended"] >= mends, kinds


@pytest.mark.parametrize("offset", [0, 2**31])  # the second past one int64 key per edge and group
def test_edges_used_once_in_their_group_are_found_however_large_the_vertex_ids(offset):
    rng = np.random.default_rng(11)
    owners = np.concatenate([np.sort(rng.integers(0, 30, 3000)), [30, 31]])  # the last two: an edge
    edges = np.concatenate([rng.integers(0, 40, (3000, 2)), [(1, 2), (2, 1)]]) + offset  # once in each
    truth = Counter((o, frozenset(e)) for o, e in zip(owners.tolist(), edges.tolist(), strict=True))
    expected = [truth[o, frozenset(e)] == 1 for o, e in zip(owners.tolist(), edges.tolist(), strict=True)]
    once = once_in_group(edges, owners)
    assert once.tolist() == expected and 0 < once.sum() < len(once)
