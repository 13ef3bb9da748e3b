"""Marching cubes of f = 0 on a lattice over the cube [-1, 1]^3, mapped into the volume.

The lattice has N cells a side. f = 0 crosses a lattice edge whose ends differ in sign; each
crossing is keyed by its lattice edge and shared by the four cells around it, and each cell's
triangles join its crossings as marching_cubes.cell_rows says, every face cut by a rule of that
face alone, so neighbouring cells agree and the piecewise-linear zero set is a closed manifold
inside the cube. With ``solid`` the cube's faces where f < 0 are added (the cap, cap.py), cut by the same
rule, so the crossings on them are the surface's own and the solid {f <= 0} is closed
(watertight).

Cells are visited only where the Bernstein form over their block can vanish (``hull``): the
cube is split into blocks, blocks whose coefficients have one sign are dropped whole, the rest
are split again down to leaf_cells(d) cells a side, so the work follows the surface, not the
volume. f at the blocks' lattice points comes from lattice_values (tables over the lattice's
planes, the same bits for a point whichever block or cap reads it). Where maps of the lattice
keep f (mirror.py), only the part from N/2 up along the halved axes is marched and its mesh
copied by each map.
"""

from dataclasses import dataclass
from functools import cache

import numpy as np

from .cap import cap_part
from .hull import may_vanish
from .lattice_values import LatticeValues
from .marching_cubes import (
    CELL_EDGES,
    CENTRE,
    CORNERS,
    EDGE_AXES,
    cell_index,
    cell_triangles,
)
from .mirror import mirrors, sources
from .raw_mesh import RawMesh, merge
from .threads import pool, split_rows
from .volume_map import image_bounds


def leaf_cells(degree):
    """Cells a side of the smallest block the hull test sees. A test costs about (d + 1)^4 (the
    tensor form over the block), a cell about d (f at its points), so at high degree a larger
    leaf is cheaper. Polygonizing at N = 256 on one core (a scratch run), leaves of 8 / 16:
    Kummer (4) 1.6 / 2.3 s, Barth sextic (6) 1.9 / 2.3, Endrass (8) 3.4 / 3.1, Barth decic
    (10) 3.8 / 3.7, Sarti (12) 5.3 / 4.1."""
    return 8 if degree < 8 else 16


FIRST_BLOCKS = 4  # blocks a side at the first level
CHUNK_CELLS = 200_000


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

    def centre_keys(self, ids):
        """The key of a vertex of a cell's own (marching_cubes.CENTRE), by its lower corner's id:
        past every edge's key."""
        return self.points**2 + ids

    def is_centre(self, keys):
        return keys >= self.points**2

    def edge_ends(self, keys):
        """Cube coordinates (K, 3) of the two ends of the edges with these keys (edge_keys)."""
        a, b = np.divmod(keys, self.points)
        return self.u(self.ijk(a)), self.u(self.ijk(b))


def candidate_blocks(mono, lattice, hull=True, start=(0, 0, 0)):
    """Leaf blocks (K, 2, 3) of cell indices [lo, hi) where f may vanish, of the cells from
    `start` up along each axis (mirror.start), and test counts."""
    n, leaf_size = lattice.n, leaf_cells(np.asarray(mono).shape[0] - 1)
    edges = [_first_edges(lo, n) for lo in start]
    grid = np.stack(np.meshgrid(*(range(len(e) - 1) for e in edges), indexing="ij"), -1).reshape(-1, 3)
    lower = np.stack([edges[a][grid[:, a]] for a in range(3)], axis=1)
    upper = np.stack([edges[a][grid[:, a] + 1] for a in range(3)], axis=1)
    blocks = np.stack([lower, upper], axis=1)
    leaves, tested = [], 0
    while len(blocks):
        if hull:
            lo, hi = image_bounds(lattice.u(blocks[:, 0]), lattice.u(blocks[:, 1]), lattice.clip)
            keep = split_rows(lambda a, b: may_vanish(mono, a, b), lo, hi, minimum=2048)
            tested += len(blocks)
            blocks = blocks[keep]
        size = blocks[:, 1] - blocks[:, 0]
        leaf = np.all(size <= leaf_size, axis=1)
        leaves.append(blocks[leaf])
        blocks = _split(blocks[~leaf], leaf_size)
    return np.concatenate(leaves) if leaves else np.zeros((0, 2, 3), int), tested


def _first_edges(lo, n):
    """The first level's block edges along an axis from cell lo to n: FIRST_BLOCKS over the
    whole axis (so as many over half of it, the same blocks)."""
    count = max(1, min(n - lo, round(FIRST_BLOCKS * (n - lo) / n)))
    return np.unique(np.linspace(lo, n, count + 1).round().astype(int))


def _split(blocks, leaf_size):
    """Each block into up to 8 halves (axes longer than leaf_size are halved)."""
    if not len(blocks):
        return blocks
    lo, hi = blocks[:, 0], blocks[:, 1]
    mid = np.where(hi - lo > leaf_size, (lo + hi) // 2, hi)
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


def _crossed_cells(neg):
    """Flat indices (into the blocks' points, (K, X, Y, Z)) of the lower corners of the cells
    whose corners are not all of one sign: whether some and whether every corner is negative,
    reduced one axis at a time (six operations, where the eight corners at once took fourteen),
    each over the flat array against itself shifted by the axis's stride (one contiguous loop;
    over the blocks' short rows numpy's loops took three times as long: Kummer at N = 256). A
    block's points last along an axis get their neighbours' from the next row or block, and are
    no cell's lower corner (_inside)."""
    some = every = neg.ravel()
    for stride in _strides(neg.shape):
        some, every = some[:-stride] | some[stride:], every[:-stride] & every[stride:]
    mixed = np.zeros(neg.size, bool)
    mixed[: len(some)] = some != every
    return np.flatnonzero(mixed.reshape(len(neg), -1) & _inside(neg.shape[1:], (0, 1, 2)))


@cache
def _inside(shape, axes):
    """(X * Y * Z,) bool over a block's points (a block's shape (X, Y, Z)), flat: those not
    last along any of the axes (0, 1, 2 for x, y, z)."""
    keep = np.ones(shape, bool)
    for axis in axes:
        last = [slice(None)] * 3
        last[axis] = -1
        keep[tuple(last)] = False
    return keep.ravel()


def _strides(shape):
    """Flat distance between neighbouring points of blocks (K, X, Y, Z) along x, y and z."""
    return np.cumprod((1,) + tuple(shape[:0:-1]))[::-1][1:]


def _points_ijk(lower, shape, flat):
    """Lattice indices (M, 3) of the blocks' points with these flat indices into (K, X, Y, Z):
    the block's lower corner plus the point's place in it, from a table over one block (a
    divmod and two takes, where unravel_index over the four axes and indexing took twice as long)."""
    block, place = np.divmod(flat, int(np.prod(shape[1:])))
    return np.take(lower, block, axis=0) + np.take(_places(tuple(shape[1:])), place, axis=0)


@cache
def _places(shape):
    """(X * Y * Z, 3): each point's (i, j, k) in a block of that shape, flat."""
    return np.stack(np.unravel_index(np.arange(int(np.prod(shape))), shape), axis=1)


SMOOTH_SHARE = 0.5  # edge_root: the interpolant is trusted where its bend is below this share of its rise


def edge_root(f_before, f0, f1, f_after, before, after, steps=3):
    """The root in [0, 1] of f on the lattice edge from t = 0 to 1 (f0, f1 of opposite signs),
    from the cubic through f at t = -1, 0, 1, 2 where the points beside the edge are in the block
    (before, after), the quadratic through three where one is, the line where none: Newton on
    that interpolant from the line's root, kept where it stays in [0, 1] and nearer zero. In
    Newton's form on the nodes 0, 1, -1, 2,
        p(t) = f0 + t (f1 - f0) + t (t - 1) c2 + t (t - 1) (t + 1) c3
    (divided differences). The start of each crossing's projection onto f = 0 is then about h^4
    from the surface instead of h^2 (project.project_free's first step: Sarti's dodecic at
    N = 256, 3e-4 R at the median from the line's root)."""
    line = f0 / (f0 - f1)
    back = 0.5 * (f1 - 2.0 * f0 + f_before)  # [0, 1, -1]
    ahead = 0.5 * (f_after - 2.0 * f1 + f0)  # [0, 1, 2] in the same form (t (t - 1) c2)
    c2 = np.where(before, back, np.where(after, ahead, 0.0))
    third = (f_after - f_before) / 3.0 - 0.5 * (f1 - f_before)  # [1, -1, 2]
    c3 = np.where(before & after, 0.5 * (third - back), 0.0)
    slope = f1 - f0
    t = line.copy()
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(steps):
            p = f0 + t * slope + t * (t - 1.0) * (c2 + (t + 1.0) * c3)
            dp = slope + (2.0 * t - 1.0) * c2 + (3.0 * t * t - 1.0) * c3
            t = t - p / dp
        p_line = f0 + line * slope + line * (line - 1.0) * (c2 + (line + 1.0) * c3)
        p_t = f0 + t * slope + t * (t - 1.0) * (c2 + (t + 1.0) * c3)
        good = np.isfinite(t) & (t >= 0.0) & (t <= 1.0) & (np.abs(p_t) <= np.abs(p_line))
        good &= np.abs(c2) + np.abs(c3) <= SMOOTH_SHARE * np.abs(slope)
    return np.where(good, t, line)


def _block_crossings(lattice, lower, values, neg):
    """Every lattice edge of the blocks (lower corners (K, 3), f at their points (K, X, Y, Z))
    whose ends differ in sign, once a block: per axis a table over the blocks' points (flat) of
    the slot of the crossing on the edge from that point along the axis (-1 where none), and the
    crossings' cube coordinates u and keys. f = 0 on the edge from p to p + e_a is at the root
    of the interpolant through f at p - e_a, p, p + e_a, p + 2 e_a where those are in the block
    (edge_root). neg: values < 0."""
    flat_values, flat_neg = values.ravel(), neg.ravel()
    strides = _strides(values.shape)
    slots, u, keys, count = [], [], [], 0
    for axis in range(3):
        stride = strides[axis]  # the edge from a point to the next along the axis (as _crossed_cells)
        crossed = np.zeros(flat_neg.shape, bool)
        crossed[:-stride] = flat_neg[:-stride] != flat_neg[stride:]
        at_point = np.flatnonzero(crossed.reshape(len(values), -1) & _inside(values.shape[1:], (axis,)))
        table = np.full(flat_neg.shape, -1, np.int32)
        table[at_point] = count + np.arange(len(at_point))
        count += len(at_point)
        ijk = _points_ijk(lower, values.shape, at_point)
        step = np.zeros(3, int)
        step[axis] = 1
        along = values.shape[axis + 1]
        fa, fb = flat_values.take(at_point), flat_values.take(at_point + stride)
        rel = (at_point // stride) % along  # the edge's start along the axis within its block
        before, after = rel > 0, rel < along - 2
        f_before = flat_values.take(np.where(before, at_point - stride, at_point))
        f_after = flat_values.take(np.where(after, at_point + 2 * stride, at_point))
        at = lattice.u(ijk)
        at[:, axis] += edge_root(f_before, fa, fb, f_after, before, after) * (2.0 / lattice.n)
        slots.append(table)
        u.append(at)
        keys.append(lattice.edge_keys(lattice.ids(ijk), lattice.ids(ijk + step)))
    return slots, np.concatenate(u), np.concatenate(keys)


def march_blocks(lattice, lower, values):
    """(RawMesh, cells crossed) of f = 0 in the blocks (lower corners (K, 3), f at their points
    (K, X, Y, Z)): each crossing computed once a block (_block_crossings), and each crossed
    cell's triangles from its corners' signs and its faces' decisions at once
    (marching_cubes.cell_rows); the mesh is None where no cell is crossed. A crossing on a face
    two blocks share comes twice, with one key: merge makes it one vertex. Points are addressed
    by their flat index into (K, X, Y, Z): a cell's corners are its lower corner's plus fixed
    offsets, so every gather is a 1-D take."""
    values = np.ascontiguousarray(values)
    neg = values < 0
    base = _crossed_cells(neg)
    if not len(base):
        return None, 0
    offsets = CORNERS @ _strides(values.shape)  # (8,): each corner's flat offset from the cell's lower corner
    f = values.ravel().take(base[:, None] + offsets)  # (M, 8)
    tables, u, keys = _block_crossings(lattice, lower, values, neg)
    slot = np.full((len(base), CENTRE + 1), -1, np.int64)
    for e, (c, _) in enumerate(CELL_EDGES):  # edge e runs from corner c along EDGE_AXES[e]
        slot[:, e] = tables[EDGE_AXES[e]].take(base + offsets[c])
    cell, edges = cell_triangles(cell_index(f))
    u, keys = _cell_vertices(
        lattice, lattice.ids(_points_ijk(lower, values.shape, base)), cell, edges, slot, u, keys
    )
    triangles = slot[cell[:, None], edges]
    return RawMesh(u, np.zeros(len(u), bool), triangles, np.zeros(len(triangles), bool), keys), len(base)


def _cell_vertices(lattice, base, cell, edges, slot, u, keys):
    """A vertex for each cell that fans a loop from CENTRE (marching_cubes._loop_triangles), at
    the mean of that loop's crossings, keyed past every lattice edge (Lattice.centre_keys): its
    slot set in place, the vertices' u and keys returned with them appended. base: the cells'
    lower corners' ids; cell, edges: the cells' triangles (cell_triangles)."""
    fan = np.nonzero(edges[:, 2] == CENTRE)[0]  # the fans' triangles, CENTRE last
    if not len(fan):
        return u, keys
    cells, inverse = np.unique(cell[fan], return_inverse=True)
    first = u[slot[cell[fan], edges[fan, 0]]]  # each crossing of the loop once
    centre = np.zeros((len(cells), 3))
    np.add.at(centre, inverse, first)
    centre /= np.bincount(inverse)[:, None]
    slot[cells, CENTRE] = len(u) + np.arange(len(cells))
    return np.concatenate([u, centre]), np.concatenate([keys, lattice.centre_keys(base[cells])])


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
    part, crossed = march_blocks(lattice, lower, values)
    return part, crossed, values.size, len(lower) * int(np.prod(size))


def polygonize_steps(mono, n, clip, solid=False, hull=True):
    """Generator: yields progress in [0, 1], returns (RawMesh, Lattice, stats) of f = 0 (monomials
    in q) on an n-cell lattice. Chunks are marched on the CPU's cores (threads.pool)."""
    lattice = Lattice(int(n), clip)
    maps = mirrors(mono, lattice.n)
    blocks, tested = candidate_blocks(mono, lattice, hull, (0, 0, 0) if maps is None else maps.start())
    total = max(1, int(np.prod(blocks[:, 1] - blocks[:, 0], axis=1).sum()))
    parts, done, crossed, evaluated = [], 0, 0, 0
    lattice_values = LatticeValues(mono, lattice, maps)
    cell_triangles(np.zeros(0, np.int64))  # the case table built here, not by every worker at once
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
    copies = parts if maps is None else maps.copies(merge(parts), lattice)
    if solid:
        copies.append(cap_part(lattice_values))
        evaluated += 6 * (lattice.n + 1) ** 2
    stats = {
        "blocks_tested": tested,
        "cells_visited": done,
        "cells_total": lattice.n**3,
        "cells_crossed": crossed,
        "points_evaluated": evaluated,
        "mirrored_axes": "" if maps is None else maps.axes_text(),
    }
    yield 1.0
    if maps is None:
        return merge(copies), lattice, stats
    size, count, part_triangles = len(copies[0].keys), len(maps.perms), len(copies[0].triangles)
    raw, where = merge(copies, inverse=True)
    raw.sources, raw.maps_by = sources(where, size, count, len(raw.keys))
    raw.mirrors, raw.part_triangles = maps, part_triangles
    return raw, lattice, stats


def run(steps):
    """The value a step generator returns, its progress ignored."""
    while True:
        try:
            next(steps)
        except StopIteration as done:
            return done.value


def polygonize(mono, n, clip, solid=False, hull=True):
    return run(polygonize_steps(mono, n, clip, solid, hull))
