"""The solid's cap: the volume's boundary where f < 0, cut as the surface's cells cut it.

The cube's boundary squares, with f at their corners from the blocks' own evaluator (so the cap
and the surface agree on every sign), each cut as the cell behind it cuts that face
(marching_cubes.negatives_joined on an ambiguous square), so the cap's border is made of the
surface's own crossings and the solid {f <= 0} is closed (watertight). The cap's lattice points
stay where they are (they are on the boundary); its crossings are keyed by their lattice edges,
as the blocks' are, so merging shares them.
"""

import numpy as np

from .marching_cubes import ambiguous, negatives_joined
from .project import face_normals
from .raw_mesh import unique_vertices


def boundary_squares(lattice_values):
    """The cube's boundary squares: corner ids (S, 4) in cyclic order, f at the corners (S, 4),
    each square's outward axis and side (+-1). f comes from the blocks' own evaluator, so the
    cap and the surface agree on every sign."""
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
        return unique_vertices(
            np.concatenate(self.keys), np.concatenate(self.u), np.concatenate(self.fixed),
            np.concatenate(self.tris), np.concatenate(self.cap),
        )[0]  # fmt: skip


def _orient_by_points(slots, p, reference):
    flip = np.einsum("ij,ij->i", face_normals(p), reference) < 0
    slots = slots.copy()
    slots[flip] = slots[flip][:, [0, 2, 1]]
    return slots


def _square_polygons():
    """The cap {f < 0} on a boundary square with corners 0..3 in cyclic order: per sign case
    (bit n: corner n has f < 0) and whether an ambiguous square's negative corners are joined
    (marching_cubes.negatives_joined, as the cell behind the square decides), its polygons as
    corners ("v", n) and side crossings ("e", n, n + 1 mod 4): walking the sides, or a corner
    triangle for each negative corner cut off."""
    table = {}
    for case in range(1, 16):
        neg = [case >> n & 1 for n in range(4)]
        walk = []
        for n in range(4):
            if neg[n]:
                walk.append(("v", n))
            if neg[n] != neg[(n + 1) % 4]:
                walk.append(("e", n, (n + 1) % 4))
        cut = [[("e", (n - 1) % 4, n), ("v", n), ("e", n, (n + 1) % 4)] for n in range(4) if neg[n]]
        table[case, True] = [walk]
        table[case, False] = cut if ambiguous(*neg) else [walk]
    return table


SQUARE_POLYGONS = _square_polygons()


def march_cap(builder, squares, f_all, axes, sides):
    """The cap: the parts of the boundary squares where f < 0, cut as the cells behind them cut
    their faces (so the cap's border is the surface's)."""
    lat = builder.lattice
    keep = (f_all < 0).any(axis=1)
    squares, axes, sides, f_all = squares[keep], axes[keep], sides[keep], f_all[keep]
    case = np.sum((f_all < 0) << np.arange(4), axis=1)
    joined = negatives_joined(*f_all.T)  # meaningful on ambiguous squares only
    for (c, join), polygons in SQUARE_POLYGONS.items():
        sel = np.nonzero((case == c) & (joined == join))[0]
        if not len(sel):
            continue
        ids, fv = squares[sel], f_all[sel]
        normal = np.zeros((len(sel), 3))
        normal[np.arange(len(sel)), axes[sel]] = sides[sel]
        for polygon in polygons:
            slots = []
            for item in polygon:
                if item[0] == "v":
                    slots.append(builder.lattice_points(ids[:, item[1]]))
                else:
                    _, p, q = item
                    slots.append(builder.crossings(ids[:, p], ids[:, q], fv[:, p], fv[:, q]))
            for k in range(
                1, len(polygon) - 1
            ):  # a fan: the polygon is convex (corners on the square's sides)
                fan = (0, k, k + 1)
                tri = np.stack([slots[i] for i in fan], axis=1)
                pos = np.stack([_slot_u(lat, ids, polygon[i]) for i in fan], axis=1)
                builder.triangles(_orient_by_points(tri, pos, normal), True)


def _slot_u(lat, ids, item):
    """Where a cap polygon's corner is, for orientation: a lattice point, or its edge's midpoint."""
    if item[0] == "v":
        return lat.u(lat.ijk(ids[:, item[1]]))
    _, p, q = item
    return 0.5 * (lat.u(lat.ijk(ids[:, p])) + lat.u(lat.ijk(ids[:, q])))


def cap_part(lattice_values):
    """The cap's part of the mesh (a RawMesh; None where f >= 0 on the whole boundary)."""
    builder = _Builder(lattice_values.lattice)
    march_cap(builder, *boundary_squares(lattice_values))
    return builder.part()
