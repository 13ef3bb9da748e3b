"""Marching tetrahedra of f = 0 on a lattice over the cube [-1, 1]^3, mapped into the volume.

The lattice has N cells a side. Each cell is cut into Freudenthal's six tetrahedra (the paths
000 -> e_a -> e_a + e_b -> 111), which fit across neighbouring cells, so the piecewise-linear
zero set is a closed manifold inside the cube: every crossing vertex is keyed by its lattice edge
and shared by every tetrahedron around that edge. With ``solid`` the cube's faces where f < 0
are added (the cap): they are faces of the boundary tetrahedra, so the crossings on them are the
surface's own and the solid {f <= 0} is closed (watertight).

Cells are visited only where the Bernstein form over their block can vanish (``hull``): the
cube is split into blocks, blocks whose coefficients have one sign are dropped whole, the rest
are split again down to LEAF cells, so the work follows the surface, not the volume. f at the
blocks' lattice points comes from lattice_values (tables over the lattice's planes, the same
bits for a point whichever block or cap reads it).
"""

from dataclasses import dataclass

import numpy as np

from .hull import may_vanish
from .lattice_values import LatticeValues
from .threads import pool, split_rows
from .volume_map import image_bounds

LEAF = 8  # cells a side of the smallest block the hull test sees
FIRST_BLOCKS = 4  # blocks a side at the first level
CHUNK_CELLS = 200_000

# Freudenthal's tetrahedra as cube-corner indices (corner = x + 2y + 4z).
_PATHS = [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]
TETRAHEDRA = np.array(
    [[0, 1 << a, (1 << a) | (1 << b), 7] for a, b, _ in _PATHS],
    int,
)
CORNERS = np.array([[(c >> 0) & 1, (c >> 1) & 1, (c >> 2) & 1] for c in range(8)], int)
TET_EDGES = np.array([(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)], int)


def _edge(p, q):
    return int(np.nonzero([(a == p and b == q) or (a == q and b == p) for a, b in TET_EDGES])[0][0])


def _tet_table():
    """For each of the 16 sign cases (bit n: vertex n has f < 0): up to two triangles as tet edges."""
    table = []
    for case in range(16):
        neg = [n for n in range(4) if case >> n & 1]
        pos = [n for n in range(4) if not case >> n & 1]
        if len(neg) in (0, 4):
            table.append([])
        elif len(neg) in (1, 3):
            lone, others = (neg[0], pos) if len(neg) == 1 else (pos[0], neg)
            table.append([[_edge(lone, o) for o in others]])
        else:
            (a, b), (c, d) = neg, pos
            ac, ad, bd, bc = _edge(a, c), _edge(a, d), _edge(b, d), _edge(b, c)
            table.append([[ac, ad, bd], [ac, bd, bc]])
    return table


TET_TABLE = _tet_table()


@dataclass
class Lattice:
    """N cells a side over [-1, 1]^3; a lattice point's id is i + (N+1) (j + (N+1) k)."""

    n: int
    clip: str

    @property
    def side(self):
        return self.n + 1

    @property
    def points(self):
        return self.side**3

    def ids(self, ijk):
        s = self.side
        return ijk[..., 0] + s * (ijk[..., 1] + s * ijk[..., 2])

    def ijk(self, ids):
        s = self.side
        return np.stack([ids % s, (ids // s) % s, ids // (s * s)], axis=-1)

    def u(self, ijk):
        """Cube coordinates; exactly +-1 on the faces."""
        return -1.0 + 2.0 * np.asarray(ijk, float) / self.n

    def edge_keys(self, a, b):
        """A crossing's key: the lattice edge (point ids a, b) it lies on; a lattice point's own
        key is that of the edge (id, id)."""
        return a * self.points + b

    def edge_ends(self, keys):
        """Cube coordinates (K, 3) of the two ends of the edges with these keys (edge_keys)."""
        a, b = np.divmod(keys, self.points)
        return self.u(self.ijk(a)), self.u(self.ijk(b))


def candidate_blocks(mono, lattice, hull=True):
    """Leaf blocks (K, 2, 3) of cell indices [lo, hi) where f may vanish, and test counts."""
    n = lattice.n
    edges = np.unique(np.linspace(0, n, min(FIRST_BLOCKS, n) + 1).round().astype(int))
    grid = np.stack(
        np.meshgrid(range(len(edges) - 1), range(len(edges) - 1), range(len(edges) - 1), indexing="ij"), -1
    )
    grid = grid.reshape(-1, 3)
    blocks = np.stack([edges[grid], edges[grid + 1]], axis=1)
    leaves, tested = [], 0
    while len(blocks):
        if hull:
            lo, hi = image_bounds(lattice.u(blocks[:, 0]), lattice.u(blocks[:, 1]), lattice.clip)
            keep = split_rows(lambda a, b: may_vanish(mono, a, b), lo, hi, minimum=2048)
            tested += len(blocks)
            blocks = blocks[keep]
        size = blocks[:, 1] - blocks[:, 0]
        leaf = np.all(size <= LEAF, axis=1)
        leaves.append(blocks[leaf])
        blocks = _split(blocks[~leaf])
    return np.concatenate(leaves) if leaves else np.zeros((0, 2, 3), int), tested


def _split(blocks):
    """Each block into up to 8 halves (axes longer than LEAF are halved)."""
    if not len(blocks):
        return blocks
    lo, hi = blocks[:, 0], blocks[:, 1]
    mid = np.where(hi - lo > LEAF, (lo + hi) // 2, hi)
    out = []
    for bits in range(8):
        pick = np.array([(bits >> a) & 1 for a in range(3)], bool)
        new_lo = np.where(pick, mid, lo)
        new_hi = np.where(pick, hi, mid)
        ok = np.all(new_hi > new_lo, axis=1)
        out.append(np.stack([new_lo[ok], new_hi[ok]], axis=1))
    return np.concatenate(out)


def leaf_groups(blocks):
    """The leaf blocks grouped by size: (size (3,), block lower corners (K, 3))."""
    sizes = blocks[:, 1] - blocks[:, 0]
    for size in np.unique(sizes, axis=0):
        yield size, blocks[np.all(sizes == size, axis=1), 0]


def boundary_squares(lattice_values):
    """The cube's boundary squares: corner ids (S, 4) in the order A, B, C, D (the diagonal A-C
    is the Freudenthal one), f at the corners (S, 4), each square's outward axis and side (+-1).
    f comes from the blocks' own evaluator, so the cap and the surface agree on every sign."""
    lattice = lattice_values.lattice
    n = lattice.n
    j, k = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    j, k = j.ravel(), k.ravel()
    squares, values, axes, sides = [], [], [], []
    for a in range(3):
        b, c = [x for x in range(3) if x != a]
        for side, plane in ((-1, 0), (1, n)):
            face = np.zeros((n + 1, n + 1, 3), int)
            face[..., a] = plane
            face[..., b], face[..., c] = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
            f = lattice_values.points(face.reshape(-1, 3)).reshape(n + 1, n + 1)
            corners = [(j + dj, k + dk) for dj, dk in ((0, 0), (1, 0), (1, 1), (0, 1))]
            squares.append(np.stack([lattice.ids(face[cj, ck]) for cj, ck in corners], axis=1))
            values.append(np.stack([f[cj, ck] for cj, ck in corners], axis=1))
            axes.append(np.full(len(j), a))
            sides.append(np.full(len(j), side))
    return np.concatenate(squares), np.concatenate(values), np.concatenate(axes), np.concatenate(sides)


@dataclass
class RawMesh:
    """Marching-tetrahedra output before projection: cube coordinates u of each vertex, whether
    it is a lattice point (of the cap: it stays) rather than an edge's crossing (it is moved onto
    f = 0), triangles, and which triangles are the cap; keys: each vertex's lattice edge
    a (N+1)^3 + b (a == b for a lattice point), sorted, what merges the chunks' vertices."""

    u: np.ndarray
    lattice_point: np.ndarray
    triangles: np.ndarray
    cap: np.ndarray
    keys: np.ndarray


def _unique_vertices(keys, u, lattice_point, slots, cap):
    """One vertex per key (a crossing is met by every tetrahedron around its edge, and by the
    chunks on both sides of a block's face), the triangles' slots renumbered to them."""
    keys, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return RawMesh(u[first], lattice_point[first], inverse[slots], cap, keys)


class _Builder:
    def __init__(self, lattice):
        self.lattice = lattice
        self.keys, self.u, self.fixed = [], [], []
        self.tris, self.cap = [], []
        self.count = 0

    def crossings(self, a, b, fa, fb):
        """Corner slots for the crossings of lattice edges (a, b) (arrays), f(a) and f(b) of opposite sign."""
        t = fa / (fa - fb)
        lat = self.lattice
        ua, ub = lat.u(lat.ijk(a)), lat.u(lat.ijk(b))
        u = ua + t[:, None] * (ub - ua)
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        return self._add(lat.edge_keys(lo, hi), u, False)

    def lattice_points(self, ids):
        lat = self.lattice
        return self._add(lat.edge_keys(ids, ids), lat.u(lat.ijk(ids)), True)

    def _add(self, keys, u, fixed):
        slots = np.arange(self.count, self.count + len(keys))
        self.count += len(keys)
        self.keys.append(keys)
        self.u.append(u)
        self.fixed.append(np.full(len(keys), fixed))
        return slots

    def triangles(self, slots, cap=False):
        self.tris.append(slots)
        self.cap.append(np.full(len(slots), cap))

    def part(self):
        """This chunk's mesh, each vertex once; None if it has no triangle."""
        if not self.tris:
            return None
        return _unique_vertices(
            np.concatenate(self.keys), np.concatenate(self.u), np.concatenate(self.fixed),
            np.concatenate(self.tris), np.concatenate(self.cap),
        )  # fmt: skip


def merge(parts):
    """One RawMesh of the chunks' parts: vertices shared across chunks (same lattice edge) merged."""
    parts = [p for p in parts if p is not None]
    if not parts:
        return RawMesh(
            np.zeros((0, 3)), np.zeros(0, bool), np.zeros((0, 3), int), np.zeros(0, bool), np.zeros(0, int)
        )
    offsets = np.cumsum([0] + [len(p.keys) for p in parts[:-1]])
    return _unique_vertices(
        np.concatenate([p.keys for p in parts]), np.concatenate([p.u for p in parts]),
        np.concatenate([p.lattice_point for p in parts]),
        np.concatenate([p.triangles + o for p, o in zip(parts, offsets, strict=True)]),
        np.concatenate([p.cap for p in parts]),
    )  # fmt: skip


def _crossed_cells(values, size):
    """The cells of the blocks' lattices (K, sx+1, sy+1, sz+1) whose corners differ in sign:
    block index, cell offset in the block (M, 3), corner values (M, 8)."""
    neg = values < 0
    sx, sy, sz = (int(v) for v in size)
    corners = [neg[:, cx : cx + sx, cy : cy + sy, cz : cz + sz] for cx, cy, cz in CORNERS]
    some, every = np.logical_or.reduce(corners), np.logical_and.reduce(corners)
    b, i, j, k = np.nonzero(some & ~every)
    f = np.stack([values[b, i + cx, j + cy, k + cz] for cx, cy, cz in CORNERS], axis=1)
    return b, np.stack([i, j, k], axis=1), f


# The lattice edges of one cell that its tetrahedra use (12 cube edges, 6 face diagonals, the
# body diagonal) as corner pairs a < b (so a's lattice id is below b's), and each tetrahedron's
# six edges (TET_EDGES order) as indices into them.
CELL_EDGES = np.array(sorted({tuple(sorted((t[p], t[q]))) for t in TETRAHEDRA for p, q in TET_EDGES}), int)
TET_CELL_EDGES = np.array(
    [[int(np.nonzero((CELL_EDGES == sorted((t[p], t[q]))).all(1))[0][0]) for p, q in TET_EDGES]
     for t in TETRAHEDRA]
)  # fmt: skip


def _oriented_triangles():
    """(6, 16, 2, 3): per tetrahedron and sign case, its triangles as tetrahedron edges, -1 where
    there is none. Each is ordered so that the triangle of its edges' midpoints turns
    counter-clockwise seen from the f > 0 side (its normal along the centroid of the positive
    corners minus that of the negative ones): the lattice is uniform in u, so this depends on
    the tetrahedron and the case only, and holds wherever the crossings' triangle has an area;
    where crossings coincide (f = 0 exactly at a lattice point) it stays consistent."""
    table = np.full((len(TETRAHEDRA), 16, 2, 3), -1)
    for k, tet in enumerate(TETRAHEDRA):
        corner = CORNERS[tet].astype(float)
        for case in range(1, 15):
            inside = np.array([case >> n & 1 for n in range(4)], bool)
            reference = corner[~inside].mean(0) - corner[inside].mean(0)
            for slot, tri in enumerate(TET_TABLE[case]):
                mid = 0.5 * corner[TET_EDGES[tri]].sum(axis=1)
                normal = np.cross(mid[1] - mid[0], mid[2] - mid[0])
                table[k, case, slot] = tri if normal @ reference >= 0 else [tri[0], tri[2], tri[1]]
    return table


ORIENTED_TRIANGLES = _oriented_triangles()


def _cell_table():
    """(256, 12, 3): per sign case of a cell's 8 corners (bit c: corner c has f < 0), the
    triangles of its six tetrahedra as cell edges (CELL_EDGES), oriented; -1 rows pad."""
    table = np.full((256, 12, 3), -1)
    for case in range(256):
        rows = []
        for k, tet in enumerate(TETRAHEDRA):
            tet_case = sum(((case >> int(c)) & 1) << n for n, c in enumerate(tet))
            rows += [TET_CELL_EDGES[k, tri] for tri in ORIENTED_TRIANGLES[k, tet_case] if tri[0] >= 0]
        if rows:
            table[case, : len(rows)] = rows
    return table


CELL_TABLE = _cell_table()


def march_cells(lattice, cells, f):
    """RawMesh of f = 0 in the cells (M, 3) (lower corners, every one crossed) with corner values
    f (M, 8), each crossing once: a crossing is computed per lattice edge, not per tetrahedron,
    and a cell's triangles come from its corners' signs at once (CELL_TABLE)."""
    s = lattice.side
    offsets = CORNERS @ np.array([1, s, s * s])  # lattice id of each corner past the cell's
    base = lattice.ids(cells)
    neg = f < 0
    a, b = CELL_EDGES[:, 0], CELL_EDGES[:, 1]
    crossed = neg[:, a] != neg[:, b]  # (M, 19)
    cell, edge = np.nonzero(crossed)
    ida, idb = base[cell] + offsets[a[edge]], base[cell] + offsets[b[edge]]
    unique, first, inverse = np.unique(lattice.edge_keys(ida, idb), return_index=True, return_inverse=True)
    cell, edge = cell[first], edge[first]
    fa, fb = f[cell, a[edge]], f[cell, b[edge]]
    ua = lattice.u(cells[cell] + CORNERS[a[edge]])
    u = ua + (fa / (fa - fb))[:, None] * (2.0 / lattice.n) * (CORNERS[b[edge]] - CORNERS[a[edge]])
    slot = np.full(crossed.shape, -1)
    slot[crossed] = inverse
    case = neg.astype(np.int64) @ (1 << np.arange(8))
    rows = CELL_TABLE[case]  # (M, 12, 3)
    present = rows[..., 0] >= 0
    m = np.nonzero(present)[0]
    triangles = np.take_along_axis(slot[m], rows[present], axis=1)
    return RawMesh(u, np.zeros(len(u), bool), triangles, np.zeros(len(triangles), bool), unique)


def _orient_by_points(slots, p, reference):
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    flip = np.einsum("ij,ij->i", normal, reference) < 0
    slots = slots.copy()
    slots[flip] = slots[flip][:, [0, 2, 1]]
    return slots


# Marching triangles for the cap {f < 0} on a boundary triangle (v0, v1, v2): walking its edges,
# keep a vertex inside and the crossing of an edge whose ends differ.
def _cap_polygons():
    table = []
    for case in range(8):
        poly = []
        for n in range(3):
            m = (n + 1) % 3
            if case >> n & 1:
                poly.append(("v", n))
            if (case >> n & 1) != (case >> m & 1):
                poly.append(("e", n, m))
        table.append(poly)
    return table


CAP_TABLE = _cap_polygons()


def march_cap(builder, squares, f_all, axes, sides):
    """The cap: the parts of the boundary squares' two triangles where f < 0."""
    lat = builder.lattice
    keep = (f_all < 0).any(axis=1)
    squares, axes, sides, f_all = squares[keep], axes[keep], sides[keep], f_all[keep]
    for corners in ((0, 1, 2), (0, 2, 3)):
        ids = squares[:, corners]
        fv = f_all[:, corners]
        case = np.sum((fv < 0) << np.arange(3), axis=1)
        for c in range(1, 8):
            sel = np.nonzero(case == c)[0]
            if not len(sel):
                continue
            slots = []
            for item in CAP_TABLE[c]:
                if item[0] == "v":
                    slots.append(builder.lattice_points(ids[sel, item[1]]))
                else:
                    _, p, q = item
                    slots.append(builder.crossings(ids[sel, p], ids[sel, q], fv[sel, p], fv[sel, q]))
            fans = [(0, 1, 2)] if len(slots) == 3 else [(0, 1, 2), (0, 2, 3)]
            normal = np.zeros((len(sel), 3))
            normal[np.arange(len(sel)), axes[sel]] = sides[sel]
            for fan in fans:
                tri = np.stack([slots[i] for i in fan], axis=1)
                pos = np.stack([_slot_u(lat, ids[sel], CAP_TABLE[c][i]) for i in fan], axis=1)
                builder.triangles(_orient_by_points(tri, pos, normal), True)


def _slot_u(lat, ids, item):
    """Where a cap polygon's corner is, for orientation: a lattice point, or its edge's midpoint."""
    if item[0] == "v":
        return lat.u(lat.ijk(ids[:, item[1]]))
    _, p, q = item
    return 0.5 * (lat.u(lat.ijk(ids[:, p])) + lat.u(lat.ijk(ids[:, q])))


def _chunks(blocks):
    """(size, lower corners) of about CHUNK_CELLS cells each, over the leaf groups."""
    for size, lower in leaf_groups(blocks):
        step = max(1, CHUNK_CELLS // int(np.prod(size)))
        for s in range(0, len(lower), step):
            yield size, lower[s : s + step]


def _march_chunk(lattice_values, size, lower):
    """Worker: f on the chunk's blocks, their crossed cells marched; (part, crossed, evaluated)."""
    lattice = lattice_values.lattice
    values = lattice_values.blocks(lower, tuple(int(s) + 1 for s in size))
    b, cell, f = _crossed_cells(values, size)
    part = march_cells(lattice, lower[b] + cell, f) if len(b) else None
    return part, len(b), values.size, len(lower) * int(np.prod(size))


def polygonize_steps(mono, n, clip, solid=False, hull=True):
    """Generator: yields progress in [0, 1], returns (RawMesh, Lattice, stats) of f = 0 (monomials
    in q) on an n-cell lattice. Chunks are marched on the CPU's cores (threads.pool)."""
    lattice = Lattice(int(n), clip)
    blocks, tested = candidate_blocks(mono, lattice, hull)
    total = max(1, int(np.prod(blocks[:, 1] - blocks[:, 0], axis=1).sum()))
    parts, done, crossed, evaluated = [], 0, 0, 0
    lattice_values = LatticeValues(mono, lattice)
    jobs = [pool().submit(_march_chunk, lattice_values, size, lower) for size, lower in _chunks(blocks)]
    try:
        for job in jobs:
            part, c, e, cells = job.result()
            parts.append(part)
            crossed, evaluated, done = crossed + c, evaluated + e, done + cells
            yield 0.9 * done / total
    finally:
        for job in jobs:
            job.cancel()  # a host that stops the generator (Esc) stops the queued chunks
    if solid:
        squares, f, axes, sides = boundary_squares(lattice_values)
        evaluated += 6 * (lattice.n + 1) ** 2
        builder = _Builder(lattice)
        march_cap(builder, squares, f, axes, sides)
        parts.append(builder.part())
    stats = {
        "blocks_tested": tested,
        "cells_visited": done,
        "cells_total": lattice.n**3,
        "cells_crossed": crossed,
        "points_evaluated": evaluated,
    }
    yield 1.0
    return merge(parts), lattice, stats


def run(steps):
    """The value a step generator returns, its progress ignored."""
    while True:
        try:
            next(steps)
        except StopIteration as done:
            return done.value


def polygonize(mono, n, clip, solid=False, hull=True):
    return run(polygonize_steps(mono, n, clip, solid, hull))
