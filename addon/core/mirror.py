"""Surfaces symmetric in the cube's mid-planes: marched in one part of the lattice, the rest its
mirror images.

Where f is even in a coordinate (every monomial has an even power of it: Barth's sextic,
Endrass's octic and Sarti's dodecic in all three), f(q) = f(q') for q' its image in that
coordinate's plane through the centre, and the volume (ball or cube about the centre) is
symmetric too. With N even that plane is a plane of the lattice (point index N/2). Where f is
odd in a coordinate c but keeps its value when the other two are swapped and c flipped
(Kummer's quartic: (x, y, z) -> (y, x, -z), its tetrahedron's planes exchanged), that map
takes the half c >= 0 onto c <= 0, and the other two's quadrant to itself when both or neither
are mirrored. So the cells with index N/2 and up along each halved axis hold one part of the
surface and the others its images under the maps (``Mirrors``): the marching visits 1/2, 1/4
or 1/8 of the cells, and its mesh is copied by each map (``Mirrors.copies``) with its cube
coordinates mapped, its keys those of the edges' images and its triangles' winding reversed
for a map that reverses orientation. A crossing or lattice point a map keeps keeps its key in
that copy, so merging (raw_mesh.unique_vertices) makes the two one vertex, and the copies join
as the cells either side of a face always do: the face's four values are the same points'.

f at any lattice point is read at its image in the marched part (``Mirrors.fold``; on the
plane c = 0 the one of the point and its image whose first swapped index is the larger), so a
point and its images get the same bits, hence the same sign, whether a block, a copy or the
solid's cap reads them: the whole lattice's signs are exactly symmetric, which the copies need.

The steps after the marching work on the marched part and follow its images (mesh.py): only its
crossings go through Newton and only its triangles are judged for folds, each copy's crossings
put at their sources' images (RawMesh.sources, maps_by) and each copy's triangles taking their
part triangles' verdicts (RawMesh.part_triangles); the singular-point search (node_search.py)
goes from the seeds' sources and maps what it reaches.
"""

import itertools
from dataclasses import dataclass

import numpy as np

from .raw_mesh import RawMesh


@dataclass
class Mirrors:
    """The maps of the lattice onto itself that keep f: each u -> (sign * u[perm]) (perm, sign
    (3,) each), the identity first; halved: the axes from whose index N/2 up the part is marched;
    swap: (a, b, c) for the map that swaps a and b and flips c, or None."""

    n: int
    perms: list
    signs: list
    halved: tuple
    swap: tuple | None

    def start(self):
        """The marched part's lowest cell index along each axis: n/2 along the halved ones."""
        return tuple(self.n // 2 if a in self.halved else 0 for a in range(3))

    def fold(self, ijk):
        """Lattice indices (M, 3) of the points' images in the marched part."""
        n, ijk = self.n, np.array(ijk, copy=True)
        for a in self.halved:
            if self.swap is None or a != self.swap[2]:
                ijk[:, a] = np.maximum(ijk[:, a], n - ijk[:, a])
        if self.swap is not None:
            a, b, c = self.swap
            low = (ijk[:, c] < n // 2) | ((ijk[:, c] == n // 2) & (ijk[:, a] < ijk[:, b]))
            ijk[low, a], ijk[low, b] = ijk[low, b], ijk[low, a].copy()
            ijk[low, c] = n - ijk[low, c]
        return ijk

    def image_points(self, ijk, m):
        """Lattice indices of the points' images under map m."""
        ijk = ijk[:, self.perms[m]]
        return np.where(self.signs[m] < 0, self.n - ijk, ijk)

    def image_cells(self, corner, m):
        """Lower corners of the cells' images under map m."""
        corner = corner[:, self.perms[m]]
        return np.where(self.signs[m] < 0, self.n - 1 - corner, corner)

    def reverses(self, m):
        """Whether map m turns orientation (a reflection: counter-clockwise to clockwise)."""
        matrix = np.eye(3)[self.perms[m]] * self.signs[m][:, None]
        return np.linalg.det(matrix) < 0

    def apply(self, points, m):
        """Coordinates (M, 3) (cube or volume: the maps are linear) mapped by map m."""
        return points[:, self.perms[m]] * self.signs[m]

    def copies(self, raw, lattice):
        """The RawMesh of the marched part and its images under each map (the part itself
        first), unmerged (a vertex a map keeps comes once per copy, with one key)."""
        parts = []
        for m in range(len(self.perms)):
            triangles = raw.triangles[:, [0, 2, 1]] if self.reverses(m) else raw.triangles.copy()
            keys = self.image_keys(lattice, raw.keys, m)
            parts.append(RawMesh(self.apply(raw.u, m), raw.lattice_point, triangles, raw.cap, keys))
        return parts

    def image_keys(self, lattice, keys, m):
        """The keys (Lattice.edge_keys, Lattice.centre_keys) of the images under map m of the
        vertices with these keys: an edge's ends mapped (the edge keyed by its lower id
        again), a cell to the cell its image is."""
        if m == 0:
            return keys.copy()
        out = np.empty_like(keys)
        centre = lattice.is_centre(keys)
        corner = self.image_cells(lattice.ijk(keys[centre] - lattice.points**2), m)
        out[centre] = lattice.centre_keys(lattice.ids(corner))
        a, b = np.divmod(keys[~centre], lattice.points)
        ends = [lattice.ids(self.image_points(lattice.ijk(e), m)) for e in (a, b)]
        out[~centre] = lattice.edge_keys(np.minimum(*ends), np.maximum(*ends))
        return out

    def axes_text(self):
        return "".join("xyz"[a] for a in self.halved)


def mirrors(mono, n):
    """The Mirrors of f (dense monomials in the volume's coordinates) on an n-cell lattice, or
    None: for an odd n (its mid-planes run through cells) or an f with none."""
    if n % 2:
        return None
    c = np.asarray(mono, float)
    d = c.shape[0] - 1
    odd = range(1, d + 1, 2)
    flips = [a for a in range(3) if not np.any(np.take(c, odd, axis=a))]
    swap = next((s for s in _swaps() if _keeps(c, s) and ((s[0] in flips) == (s[1] in flips))), None)
    if swap is not None and swap[2] in flips:
        swap = None  # c is mirrored already
    if not flips and swap is None:
        return None
    perms, signs = [], []
    for count in range(len(flips) + 1):
        for subset in itertools.combinations(flips, count):
            sign = np.ones(3)
            sign[list(subset)] = -1.0
            perms.append(np.arange(3))
            signs.append(sign)
    if swap is not None:
        a, b, c_axis = swap
        perm = np.arange(3)
        perm[a], perm[b] = b, a
        for p, s in list(zip(perms, signs, strict=True)):
            # the swap after the flips: u -> G (F u), G's sign on c
            new_sign = s[perm].copy()
            new_sign[c_axis] *= -1.0
            perms.append(p[perm])
            signs.append(new_sign)
    halved = tuple(sorted(flips + ([swap[2]] if swap is not None else [])))
    return Mirrors(n, perms, signs, halved, swap)


def _swaps():
    """(a, b, c): swap a and b, flip c."""
    return [(0, 1, 2), (1, 2, 0), (0, 2, 1)]


def _keeps(c, swap):
    """Whether f keeps its value, to the bit, when coordinates a and b are swapped and c flipped:
    c_(.. i_a .. i_b ..) = (-1)^(i_c) c_(.. i_b .. i_a ..)."""
    a, b, axis = swap
    order = np.arange(3)
    order[a], order[b] = b, a
    d = c.shape[0] - 1
    sign = (-1.0) ** np.arange(d + 1)
    shape = [1, 1, 1]
    shape[axis] = d + 1
    return bool(np.array_equal(np.transpose(c, order) * sign.reshape(shape), c))


def sources(where, size, count, vertices):
    """(each merged vertex's source in the marched part (itself for the part's own), the map
    taking the source to it (0 for those)), from the merge's index `where` of the copies'
    vertices (``Mirrors.copies``: count copies of `size` vertices, the part itself first, then
    anything else merged with them): copy m's vertex i is map m's image of the part's vertex i.
    A vertex of the part itself, or of no copy (the solid's cap's own), is its own."""
    source, by = np.arange(vertices), np.zeros(vertices, int)
    own = np.zeros(vertices, bool)
    own[where[:size]] = True
    for m in range(1, count):
        at = where[m * size : (m + 1) * size]
        new = ~own[at]
        source[at[new]], by[at[new]] = where[:size][new], m
    return source, by
