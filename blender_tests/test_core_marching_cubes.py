"""Marching cubes (core/marching_cubes.py, polygonize.py) judged by truths from outside the table:
the topology of the bilinear interpolant on a face, and what a closed oriented surface is (every
edge on two triangles, run once each way; every vertex's link one cycle; a positive volume), on
lattices of random signs where nearly every face is ambiguous."""

import numpy as np
import pytest

from addon.core import marching_cubes
from addon.core.cap import _Builder, boundary_squares, march_cap
from addon.core.polygonize import Lattice, march_blocks
from addon.core.raw_mesh import merge


def _bilinear_negatives_joined(f0, f1, f2, f3, samples=401):
    """Whether the bilinear interpolant's set {f < 0} on the unit square (corners 0..3 at (0, 0),
    (1, 0), (1, 1), (0, 1)) joins the two negative corners: a flood fill on a fine grid."""
    s = np.linspace(0, 1, samples)
    x, y = np.meshgrid(s, s, indexing="ij")
    f = f0 * (1 - x) * (1 - y) + f1 * x * (1 - y) + f2 * x * y + f3 * (1 - x) * y
    negative = f < 0
    corners = [(0, 0), (samples - 1, 0), (samples - 1, samples - 1), (0, samples - 1)]
    start, goal = [corners[n] for n in range(4) if (f0, f1, f2, f3)[n] < 0]
    seen = np.zeros_like(negative)
    stack = [start]
    while stack:
        i, j = stack.pop()
        if not (0 <= i < samples and 0 <= j < samples) or seen[i, j] or not negative[i, j]:
            continue
        seen[i, j] = True
        stack += [(i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)]
    return bool(seen[goal])


def test_an_ambiguous_face_is_cut_as_its_bilinear_interpolant_joins_its_negative_corners():
    rng = np.random.default_rng(3)
    decided = []
    for _ in range(60):
        a, b = rng.uniform(0.05, 1.0, 2), rng.uniform(0.05, 1.0, 2)
        if abs(a[0] * a[1] - b[0] * b[1]) < 0.02:  # too near the saddle's tie for the grid
            continue
        values = (-a[0], b[0], -a[1], b[1]) if rng.random() < 0.5 else (b[0], -a[0], b[1], -a[1])
        joined = bool(marching_cubes.negatives_joined(*np.array(values)))
        assert joined == _bilinear_negatives_joined(*values), values
        decided.append(joined)
    assert 10 < sum(decided) < len(decided) - 10  # both ways were met


class _TableValues:
    """f at the lattice points from a table, in LatticeValues' interface (points, lattice)."""

    def __init__(self, lattice, table):
        self.lattice, self.table = lattice, table

    def points(self, ijk):
        return self.table[ijk[:, 0], ijk[:, 1], ijk[:, 2]]


def _random_solid(n, seed):
    lattice = Lattice(n, "box")
    rng = np.random.default_rng(seed)
    table = rng.choice([-1.0, 1.0], (n + 1,) * 3) * rng.uniform(0.1, 1.0, (n + 1,) * 3)
    cells = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), -1).reshape(-1, 3)
    f = np.stack([table[tuple((cells + c).T)] for c in marching_cubes.CORNERS], axis=1)
    neg = f < 0
    crossed = neg.any(axis=1) & ~neg.all(axis=1)
    builder = _Builder(lattice)
    march_cap(builder, *boundary_squares(_TableValues(lattice, table)))
    halves = [(0, n // 2), (n // 2, n)]  # two blocks, so that a face between blocks is met too
    parts = [march_blocks(lattice, np.array([[lo, 0, 0]]), table[None, lo : hi + 1])[0] for lo, hi in halves]
    return merge(parts + [builder.part()]), f[crossed]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_on_random_signs_the_cells_and_the_cap_close_into_an_oriented_manifold(seed):
    mesh, f = _random_solid(8, seed)
    # a cell's ambiguous faces: its negatives joined (bits of f) or cut off (bits of -f)
    joined, cut = (sum(marching_cubes.face_bits(g) >> k & 1 for k in range(6)).sum() for g in (f, -f))
    assert joined > 100 and cut > 100, "the lattice does not exercise both cuts of an ambiguous face"
    t = mesh.triangles
    directed = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]).astype(np.int64)
    forward = directed[:, 0] << 32 | directed[:, 1]
    backward = directed[:, 1] << 32 | directed[:, 0]
    assert len(np.unique(forward)) == len(forward), "an edge run twice the same way"
    assert np.all(np.isin(forward, backward)), "an edge without its opposite: a hole"
    for vertex in range(len(mesh.u)):
        star = t[np.any(t == vertex, axis=1)]
        nxt = {}
        for a, b, c in star:  # the link's edge, turned by the triangle's orientation
            x, y = (b, c) if a == vertex else (c, a) if b == vertex else (a, b)
            assert x not in nxt, f"vertex {vertex} is pinched"
            nxt[x] = y
        v, steps = next(iter(nxt)), 0
        while True:
            v, steps = nxt[v], steps + 1
            if v == next(iter(nxt)):
                break
        assert steps == len(nxt), f"vertex {vertex}'s link is more than one cycle"
    p = mesh.u[t]
    volume = np.sum(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))) / 6.0
    assert volume > 0, "triangles turn inward"


def test_a_crossing_starts_at_the_root_of_the_cubic_through_the_four_lattice_values_along_its_edge():
    """edge_root against closed forms: on f(t) = (t - 0.3)(t + 2)(t - 5), sampled at t = -1, 0, 1,
    2, the cubic through the four is f itself and its root in [0, 1] is 0.3 (to 1e-9 of the edge
    after three Newton steps on it); with one neighbour the quadratic through three is exact for a
    quadratic; where the interpolant bends more than half its rise (beside a node) the line's
    root is kept, f0 / (f0 - f1)."""
    from addon.core.polygonize import edge_root

    cubic = lambda t: (t - 0.3) * (t + 2.0) * (t - 5.0)  # noqa: E731
    quadratic = lambda t: (t - 0.3) * (t + 2.0)  # noqa: E731

    def root(f, before, after):
        values = [np.array([f(t)]) for t in (-1.0, 0.0, 1.0, 2.0)]
        return float(edge_root(*values, np.array([before]), np.array([after]))[0])

    assert root(cubic, True, True) == pytest.approx(0.3, abs=1e-9)
    assert root(quadratic, True, False) == pytest.approx(0.3, abs=1e-9)
    assert root(quadratic, False, True) == pytest.approx(0.3, abs=1e-9)
    line = quadratic(0.0) / (quadratic(0.0) - quadratic(1.0))
    assert root(quadratic, False, False) == line
    bent = lambda t: 3.0 * t * t - 0.1  # noqa: E731  (a bend 3, a rise 3: the line is kept)
    assert root(bent, True, True) == bent(0.0) / (bent(0.0) - bent(1.0))
