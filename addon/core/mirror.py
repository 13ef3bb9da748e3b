"""Surfaces symmetric in the cube's mid-planes: marched in one part of the lattice, the rest its
mirror images.

Where f is even in a coordinate (every monomial has an even power of it: Kummer's quartic,
Barth's sextic, Endrass's octic and Sarti's dodecic in all three), f(q) = f(q') for q' its image
in that coordinate's plane through the centre, and the volume (ball or cube about the centre) is
symmetric too. With N even that plane is a plane of the lattice (point index N/2), so the cells
with index N/2 and up along each such axis hold one part of the surface and the others their
images: the marching visits 1/2, 1/4 or 1/8 of the cells, and its mesh is copied across the
planes (``mirrored``) with each copy's cube coordinates flipped, its keys those of the edges'
images and its triangles' winding reversed for an odd number of flips (a reflection turns
counter-clockwise to clockwise). A crossing or lattice point on a plane keeps its key in the
copy across it, so merging (raw_mesh.unique_vertices) makes the two one vertex, and the copies
join along the plane as the cells either side of a face always do: the face's four values are
the same points'.

f at any lattice point is read at its image in the marched part (``fold``), so a point and its
images get the same bits, hence the same sign, whether a block, a copy or the solid's cap reads
them: the whole lattice's signs are exactly symmetric, which the copies need.
"""

import itertools

import numpy as np

from .raw_mesh import RawMesh


def mirror_axes(mono, n):
    """The axes (0, 1, 2 for x, y, z) in which f (dense monomials in the volume's coordinates) is
    even, for an even lattice size n; () for an odd one, whose mid-planes run through cells."""
    if n % 2:
        return ()
    d = mono.shape[0] - 1
    odd = range(1, d + 1, 2)
    return tuple(a for a in range(3) if not np.any(np.take(mono, odd, axis=a)))


def start(n, axes):
    """The marched part's lowest cell index along each axis: n/2 along the mirrored ones."""
    return tuple(n // 2 if a in axes else 0 for a in range(3))


def fold(ijk, n, axes):
    """Lattice indices (M, 3) of the points' images in the marched part (index n/2 and up along
    the mirrored axes)."""
    if not axes:
        return ijk
    ijk = np.array(ijk, copy=True)
    for a in axes:
        ijk[:, a] = np.maximum(ijk[:, a], n - ijk[:, a])
    return ijk


def mirrored(raw, lattice, axes):
    """The RawMesh of the marched part and its images across the planes of the mirrored axes:
    one copy per set of those axes flipped (the part itself first), unmerged (vertices on a plane
    come once per copy, with one key)."""
    if not axes:
        return [raw]
    parts = []
    for count in range(len(axes) + 1):
        for flips in itertools.combinations(axes, count):
            sign = np.ones(3)
            sign[list(flips)] = -1.0
            triangles = raw.triangles[:, [0, 2, 1]] if count % 2 else raw.triangles.copy()
            keys = image_keys(lattice, raw.keys, flips)
            parts.append(RawMesh(raw.u * sign, raw.lattice_point, triangles, raw.cap, keys))
    return parts


def image_keys(lattice, keys, flips):
    """The keys (Lattice.edge_keys, Lattice.centre_keys) of the images of the vertices with these
    keys across the planes of the axes `flips`: an edge's ends go to n - i along each (the edge
    keyed by its lower id again), a cell to the cell whose lower corner is n - 1 - i."""
    if not flips:
        return keys.copy()
    n, out = lattice.n, np.empty_like(keys)
    centre = lattice.is_centre(keys)
    corner = lattice.ijk(keys[centre] - lattice.points**2)
    corner[:, list(flips)] = n - 1 - corner[:, list(flips)]
    out[centre] = lattice.centre_keys(lattice.ids(corner))
    a, b = np.divmod(keys[~centre], lattice.points)
    ends = []
    for e in (a, b):
        ijk = lattice.ijk(e)
        ijk[:, list(flips)] = n - ijk[:, list(flips)]
        ends.append(lattice.ids(ijk))
    out[~centre] = lattice.edge_keys(np.minimum(*ends), np.maximum(*ends))
    return out


def sources(where, size, count, vertices):
    """(vertices,): each merged vertex's image in the marched part, from the merge's index
    `where` of the copies' vertices (``mirrored``: count copies of `size` vertices, the part
    itself first, then anything else merged with them): copy k's vertex i is the image of the
    part's vertex i; a vertex of no copy (the solid's cap's own) is its own."""
    out = np.arange(vertices)
    out[where[: size * count]] = np.tile(where[:size], count)
    return out
