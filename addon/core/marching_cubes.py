"""Marching cubes' triangles per cell, made consistent across cells by a rule on each face.

A cell's corner c is (x, y, z) = the bits of c (c = x + 2y + 4z). f = 0 crosses a cell edge whose
ends differ in sign; on each of the cell's six faces the crossings are joined by segments that
cut the face into its negative and positive parts. A face whose diagonal corners agree and whose
neighbours differ is ambiguous: its two negative corners are either joined across the face or
cut off one by one. That is decided on the face alone (``negatives_joined``, the asymptotic
decider: the bilinear interpolant's saddle value has the sign of the diagonal with the larger
product), so the two cells on a face, and the solid's cap on a boundary face, cut it alike and
the surface is a closed manifold inside the lattice.

The segments, each directed with the face's negative part on its left seen from outside the
cell, chain into closed loops (each crossed edge is on two faces, one segment on each); a loop
of n crossings gives n - 2 triangles, the triangulation that leans least against f's rise (a
loop wound round the cell, n triangles fanned from a vertex of the cell's own). The faces alone
fix the topology: inside a cell nothing more is decided (no tunnel joins two loops). The table
is indexed by ``case << 6 | face bits`` (``cell_index``), each row built when a cell first needs it.
"""

import functools
import math
import threading

import numpy as np

from .loops import closed_loops

CORNERS = np.array([[(c >> 0) & 1, (c >> 1) & 1, (c >> 2) & 1] for c in range(8)], int)

# The 12 cell edges as corner pairs a < b (so a's lattice id is below b's), four along each axis.
CELL_EDGES = np.array([(c, c | 1 << a) for a in range(3) for c in range(8) if not c >> a & 1], int)
EDGE_AXES = [e // 4 for e in range(len(CELL_EDGES))]


def _faces():
    """(6, 4) corners of each face in cyclic order, and each face's outward normal (6, 3)."""
    faces, normals = [], []
    for axis in range(3):
        b, c = [x for x in range(3) if x != axis]
        for side in (0, 1):
            cycle = [(0, 0), (1, 0), (1, 1), (0, 1)]
            faces.append([side << axis | i << b | j << c for i, j in cycle])
            normal = np.zeros(3)
            normal[axis] = 1.0 if side else -1.0
            normals.append(normal)
    return np.array(faces, int), np.array(normals)


FACES, FACE_NORMALS = _faces()
_CORNER_LIST = CORNERS.tolist()
_NORMAL_LIST = FACE_NORMALS.tolist()
_EDGE_LIST = CELL_EDGES.tolist()
# Whether two cell edges lie on one face: their four corners span a face (one coordinate shared).
_SHARE_FACE = [
    [bool(np.any(np.all(CORNERS[[a, b, c, d]] == CORNERS[a], axis=0))) for c, d in _EDGE_LIST]
    for a, b in _EDGE_LIST
]
CENTRE = len(CELL_EDGES)  # in cell_rows: the cell's own vertex (_loop_triangles)


def negatives_joined(f0, f1, f2, f3):
    """On faces with corners f0..f3 in cyclic order, all ambiguous (f0, f2 of one sign, f1, f3
    of the other): whether the two negative corners are joined across the face. The bilinear
    interpolant's saddle joins the diagonal whose product is the larger; the products are
    formed per diagonal whatever order the corners are given in, so every caller decides a face
    alike (a tie cuts the negatives off)."""
    first, second = f0 * f2, f1 * f3
    first_negative = f0 < 0
    return np.where(first_negative, first > second, second > first)


def ambiguous(n0, n1, n2, n3):
    """Whether a face whose corners, in cyclic order, are negative or not (bools or bool
    arrays) is ambiguous: diagonal corners agree, neighbours differ."""
    return (n0 == n2) & (n1 == n3) & (n0 != n1)


def face_bits(f):
    """(M,) the bits of ``cell_index`` for cells with corner values f (M, 8): bit k set where
    face k is ambiguous and its negative corners are joined."""
    neg = f < 0
    bits = np.zeros(len(f), np.int64)
    for k, (p0, p1, p2, p3) in enumerate(FACES):
        m = np.nonzero(ambiguous(neg[:, p0], neg[:, p1], neg[:, p2], neg[:, p3]))[0]
        if len(m):
            joined = negatives_joined(f[m, p0], f[m, p1], f[m, p2], f[m, p3])
            bits[m[joined]] |= 1 << k
    return bits


def cell_index(f):
    """``cell_rows``' index for cells with corner values f (M, 8)."""
    case = (f < 0).astype(np.int64) @ (1 << np.arange(8))
    return case << 6 | face_bits(f)


_EDGE_OF = {(int(a), int(b)): e for e, (a, b) in enumerate(CELL_EDGES)}
_MIDPOINTS = [tuple(0.5 * (CORNERS[a] + CORNERS[b]).astype(float)) for a, b in CELL_EDGES]


def _edge_of(p, q):
    return _EDGE_OF[min(p, q), max(p, q)]


@functools.cache
def _face_segments(face, signs, joined):
    """One face's segments, directed (tail, head) with the face's negative part on their left
    seen from outside the cell; signs: whether each of its corners (FACES order) is negative."""
    corners = FACES[face].tolist()
    sides = [(corners[i], corners[(i + 1) % 4]) for i in range(4)]
    crossed = [i for i in range(4) if signs[i] != signs[(i + 1) % 4]]
    if len(crossed) == 2:  # the corners i + 1 .. j lie on one side
        i, j = crossed
        cut = [(_edge_of(*sides[i]), _edge_of(*sides[j]), corners[i + 1 : j + 1], signs[j])]
    elif len(crossed) == 4:  # each corner of the sign not joined is cut off alone
        cut = [
            (_edge_of(*sides[(i - 1) % 4]), _edge_of(*sides[i]), [corners[i]], signs[i])
            for i in range(4)
            if signs[i] != joined
        ]
    else:
        cut = []
    return [_directed(x, y, group, negative, _NORMAL_LIST[face]) for x, y, group, negative in cut]


def _directed(x, y, group, negative, normal):
    """Segment x - y as (tail, head) with the face's negative part on its left seen from outside,
    given the corners on one side of it (group) and whether they are negative."""
    mx, my = _MIDPOINTS[x], _MIDPOINTS[y]
    d = [b - a for a, b in zip(mx, my, strict=True)]
    centre = [sum(_CORNER_LIST[c][i] for c in group) / len(group) for i in range(3)]
    towards = [c - 0.5 * (a + b) for c, a, b in zip(centre, mx, my, strict=True)]
    left = sum(a * b for a, b in zip(_cross(normal, d), towards, strict=True)) > 0
    return (x, y) if left == negative else (y, x)


def _loops(case, bits):
    """The cell's loops of crossed edges, each turning counter-clockwise seen from f > 0."""
    negative = [bool(case >> c & 1) for c in range(8)]
    nxt = {}
    for face in range(6):
        signs = tuple(negative[c] for c in FACES[face].tolist())
        for tail, head in _face_segments(face, signs, bool(bits >> face & 1)):
            assert tail not in nxt
            nxt[tail] = head
    loops = closed_loops(nxt)
    assert loops is not None, "a face's segments that do not close"
    return [loop[::-1] for loop in loops]  # negative part on the right: counter-clockwise seen from f > 0


def _cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


@functools.cache
def _lean_table():
    """For crossings given as 2 edge + (1 if the edge's lower corner is the negative end), per
    ordered triple: the cosine between the triangle's normal (crossings at the midpoints) and
    the sum of its edges' negative-to-positive directions (f's rise), a triangle's lean."""
    mid = np.repeat(np.array(_MIDPOINTS), 2, axis=0)
    along = (CORNERS[CELL_EDGES[:, 1]] - CORNERS[CELL_EDGES[:, 0]]).astype(float)
    rise = np.stack([-along, along], axis=1).reshape(-1, 3)  # lower end positive, negative
    a, b, c = np.meshgrid(*[np.arange(24)] * 3, indexing="ij")
    normal = np.cross(mid[b] - mid[a], mid[c] - mid[a])
    up = rise[a] + rise[b] + rise[c]
    with np.errstate(invalid="ignore", divide="ignore"):
        lean = np.einsum("...i,...i", normal, up) / (
            np.linalg.norm(normal, axis=-1) * np.linalg.norm(up, axis=-1)
        )
    return np.nan_to_num(lean, nan=-1.0).tolist()


@functools.cache
def _triangulated(loop, negative):
    """The loop's n - 2 triangles (loop positions): of all its triangulations, the one whose
    worst triangle leans least against f's rise (_lean_table), so that no triangle folds over
    where the loop is far from flat. A dynamic programme over the loop's sub-polygons i .. j.
    No chord joins two crossings on one face (an ambiguous face's two segments in one loop): the
    cell across that face could draw the same chord, and four triangles would share it."""
    n, lean = len(loop), _lean_table()
    code = [2 * e + negative[_EDGE_LIST[e][0]] for e in loop]
    best = {(i, i + 1): (math.inf, ()) for i in range(n - 1)}
    for span in range(2, n):
        for i in range(n - span):
            j = i + span
            if j - i < n - 1 and _SHARE_FACE[loop[i]][loop[j]]:
                best[i, j] = (-math.inf, ())
                continue
            best[i, j] = max(
                (min(best[i, k][0], best[k, j][0], lean[code[i]][code[k]][code[j]]),
                 best[i, k][1] + best[k, j][1] + ((i, k, j),))
                for k in range(i + 1, j)
            )  # fmt: skip
    return best[0, n - 1][1] if best[0, n - 1][0] > -math.inf else None


def _loop_triangles(loop, negative):
    """The loop's triangles as cell edges; a loop that has no triangulation without a chord on a
    face (one wound round the cell through ambiguous faces) is fanned from a vertex of its own
    inside the cell (CENTRE)."""
    triangles = _triangulated(tuple(loop), tuple(negative))
    if triangles is None:
        return [[loop[i], loop[(i + 1) % len(loop)], CENTRE] for i in range(len(loop))]
    return [[loop[a], loop[b], loop[c]] for a, b, c in triangles]


def cell_rows(index):
    """One cell_index's triangles (k, 3) as cell edges (CELL_EDGES) or CENTRE, counter-clockwise
    seen from f > 0 (none for a cell that f = 0 does not cross)."""
    case, bits = index >> 6, index & 63
    if case in (0, 255):
        return np.empty((0, 3), np.int64)
    negative = tuple(bool(case >> c & 1) for c in range(8))
    rows = [tri for loop in _loops(case, bits) for tri in _loop_triangles(loop, negative)]
    return np.array(rows, np.int64).reshape(-1, 3)


class _Table:
    """cell_rows packed for the indices met so far, filled as cells meet new ones (a bake meets a
    few hundred of the 16384: building all on first use cost a tenth of a second, each process).
    state: (known (16384,) bool, count per index, first row per index, the rows (R, 3)),
    replaced whole under the lock, so a worker reads one consistent state without it."""

    def __init__(self):
        size = 256 << 6
        self.lock = threading.Lock()
        self.state = (np.zeros(size, bool), np.zeros(size, np.int64), np.zeros(size, np.int64),
                      np.empty((0, 3), np.int64))  # fmt: skip

    def get(self, index):
        state = self.state
        if not state[0][index].all():
            with self.lock:
                state = self._add(self.state, index)
        return state

    def _add(self, state, index):
        known, counts, starts, rows = state
        new = np.unique(index[~known[index]])
        if not len(new):
            return state
        known, counts, starts = known.copy(), counts.copy(), starts.copy()
        parts = [rows]
        at = len(rows)
        for i in new.tolist():
            part = cell_rows(i)
            known[i], counts[i], starts[i] = True, len(part), at
            parts.append(part)
            at += len(part)
        self.state = (known, counts, starts, np.concatenate(parts))
        return self.state


_TABLE = _Table()


def cell_triangles(index):
    """The triangles of cells with these cell_index values: (cell (T,), its edges (T, 3)), the
    edges as in cell_rows."""
    _, counts, starts, rows = _TABLE.get(index)
    n = counts[index]
    cell = np.repeat(np.arange(len(index)), n)
    within = np.arange(len(cell)) - np.repeat(np.cumsum(n) - n, n)
    return cell, rows[starts[index][cell] + within]
