"""Marching cubes' output before projection, and the chunks' parts merged into one mesh."""

from dataclasses import dataclass

import numpy as np


@dataclass
class RawMesh:
    """Marching-cubes output before projection: cube coordinates u of each vertex, whether
    it is a lattice point (of the cap: it stays) rather than an edge's crossing (it is moved onto
    f = 0), triangles, and which triangles are the cap; keys: each vertex's lattice edge
    a (N+1)^3 + b (a == b for a lattice point; Lattice.centre_keys for a cell's own vertex), what
    merges the chunks' vertices (a chunk's part may repeat a key; merged, they are unique and
    sorted). Where the lattice was marched in part and mirrored (mirror.py): mirrors, the maps
    (mirror.Mirrors); sources, each vertex's source in the marched part (itself for those in
    it); maps_by, the map taking the source to it; part_triangles, how many triangles each copy
    has (copy m's are the m-th run of them, each map m's image of the part's, the first run;
    the solid's cap's come after them all). Else all four None."""

    u: np.ndarray
    lattice_point: np.ndarray
    triangles: np.ndarray
    cap: np.ndarray
    keys: np.ndarray
    sources: np.ndarray | None = None
    maps_by: np.ndarray | None = None
    mirrors: object = None
    part_triangles: int | None = None


def unique_vertices(keys, u, lattice_point, slots, cap):
    """One vertex per key (a crossing is met by every cell around its edge, and by the
    chunks on both sides of a block's face), the triangles' slots renumbered to them; and each
    given vertex's index among them."""
    keys, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    raw = RawMesh(np.take(u, first, axis=0), lattice_point[first], np.take(inverse, slots), cap, keys)
    return raw, inverse


def merge(parts, inverse=False):
    """One RawMesh of the chunks' parts: vertices shared across chunks (same lattice edge) merged
    (unique_vertices). Each field is let go from the parts once gathered (the parts are
    emptied), so that the parts and their concatenation are not whole at once: Sarti's bake at
    N = 1024 peaked here at 2.45 GB of arrays, and so at 1.80, below the later steps' 2.1.
    inverse: also return each of the parts' vertices' index in the merged mesh (in order)."""
    parts = [p for p in parts if p is not None]
    if not parts:
        empty = RawMesh(
            np.zeros((0, 3)), np.zeros(0, bool), np.zeros((0, 3), int), np.zeros(0, bool), np.zeros(0, int)
        )
        return (empty, np.zeros(0, int)) if inverse else empty
    offsets = np.cumsum([0] + [len(p.keys) for p in parts[:-1]])
    for p, offset in zip(parts, offsets, strict=True):
        p.triangles += offset  # slots into the gathered vertices
    fields = [_gathered(parts, name) for name in ("keys", "u", "lattice_point", "triangles", "cap")]
    raw, where = unique_vertices(*fields)
    return (raw, where) if inverse else raw


def _gathered(parts, name):
    """The parts' field `name` concatenated, and let go from each part."""
    out = np.concatenate([getattr(p, name) for p in parts])
    for p in parts:
        setattr(p, name, None)
    return out
