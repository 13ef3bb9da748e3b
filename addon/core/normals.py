"""Per-corner normals of the baked mesh: the exact gradient's direction where it has one.

On the surface a corner's normal is grad f / |grad f| at its vertex; on the cap, the volume's
outward normal; at a node's apex (a fan of a hundred faces or so), its own face's. On a singular
curve (a double line, as on the cross cap, the Whitney umbrella or the seed paper's quartic)
grad f vanishes, and what float64 leaves of it there (|grad f| ~ 1e-13 of its size elsewhere)
points anywhere: a third of those corners were turned more than 60 degrees from their own
faces, some right round. There a corner takes the faces around its vertex that are within 60
degrees of its own (each sheet through the curve apart), weighted by area: smooth along each
sheet, creased between them, as Blender's Auto Smooth does. Near such a point or curve (|grad f|
under NEAR_SINGULAR of its median) the gradient turns within a triangle's width, and the
lattice's triangles bridge the sheets: a corner whose exact normal is more than 60 degrees from
its own face takes its sheet's faces too (the quartic's double lines drew dark stars without).
"""

import numpy as np

from .incidence import any_corner, incidence, ranges
from .project import face_normals, row_norm

# |grad f| under this share of its median over the surface's vertices: no tangent plane. Such a
# vertex is within about that share of R of a singular curve, where float64 reads f = 0 over a
# tube about the curve (f ~ |H| r^2 there), not on either sheet, and grad f ~ H r points across
# the tube: the seed paper's quartic had vertices 5e-9 R off its double line x = -y, z = 0 whose
# gradient was along z, between its sheets' normals (before the projection's double-root
# step). A vertex farther off is on one sheet, and its gradient is that sheet's normal.
NO_TANGENT = 1e-6
SAME_SHEET = 0.5  # the cosine between a corner's face and a face around its vertex, to share it
NEAR_SINGULAR = 1e-3  # |grad f| under this share of its median: grad f turns within a triangle


def no_tangent_plane(grad, nodes):
    """(V,) bool: the vertices whose gradient gives no normal: the singular points joined
    (nodes), and where |grad f| is 0 or at float64's noise (on a singular curve). The cap's
    lattice points are among them (grad f is not computed there) but take the cap's normal."""
    return _no_tangent(*_lengths(grad), nodes)


def _lengths(grad):
    """|grad f| per vertex, and its median over the vertices where it was computed (not 0)."""
    length = row_norm(grad)
    computed = length > 0
    return length, (np.median(length[computed]) if computed.any() else 0.0)


def _no_tangent(length, scale, nodes):
    out = (length < NO_TANGENT * scale) | (length == 0) | ~np.isfinite(length)
    out[nodes] = True
    return out


def corner_normals(q, grad, triangles, cap, nodes, clip):
    """(T, 3, 3) unit normals per corner (float32): grad f / |grad f| on the surface, the
    boundary's outward normal on the cap, the faces around the vertex where grad f gives none
    or, near a singular point or curve, turns away from the corner's own face (_turned)."""
    length, scale = _lengths(grad)
    bad_vertex = _no_tangent(length, scale, nodes)
    vertex = (grad / np.where(bad_vertex, 1.0, length)[:, None]).astype(np.float32)
    out = np.take(vertex, triangles, axis=0)  # (T, 3, 3); a take of rows, several times a gather's speed
    if cap.any():
        out[cap] = _cap_normals(q[triangles[cap]], clip)
    near_vertex = length < NEAR_SINGULAR * scale  # the bad vertices among them
    # the surface's triangles at those vertices: every face around each, so the rest is theirs
    near = near_vertex | bad_vertex
    rows = np.flatnonzero(any_corner(near, triangles) & ~cap)
    if not len(rows):
        return out
    sub = triangles[rows]
    face, unit = _faces(q, sub)
    block = out[rows]
    apex = np.zeros(len(q), bool)
    apex[nodes] = True
    # a node's corners: their own face's (a fan of a hundred faces or so), where it has an area
    apex = np.take(apex, sub) & np.any(unit != 0, axis=1)[:, None]
    redo = (np.take(bad_vertex, sub) | _turned(block, unit, np.take(near_vertex, sub))) & ~apex
    block[apex] = np.broadcast_to(unit[:, None, :], block.shape)[apex]
    if redo.any():
        block[redo] = _sheet_normals(len(q), sub, face, unit, np.nonzero(redo))
    out[rows] = block
    return out


def _turned(normals, unit, near):
    """(K, 3) bool: corners (their normals (K, 3, 3), their faces' unit normals (K, 3)) whose
    vertex is near a singular point or curve (near: |grad f| under NEAR_SINGULAR of its median,
    where grad f turns within a triangle's width) and whose normal is more than 60 degrees from
    their own face: the lattice's triangles bridge the sheets there, and shading such a face
    with its corners' exact normals draws dark stars."""
    return near & (np.einsum("tcj,tj->tc", normals, unit) <= SAME_SHEET)


def _faces(q, triangles):
    """The triangles' normals scaled by twice their areas, and their unit normals (zero where they
    have no area)."""
    face = face_normals(q[triangles])
    return face, face / np.maximum(row_norm(face), 1e-300)[:, None]


def _cap_normals(corners, clip):
    """The outward normal at each corner (K, 3, 3) of the cap's triangles (K, 3 corners, 3)."""
    if clip == "box":
        # the face's outward axis: the coordinate the three corners hold at +-1, the largest in
        # size on average (a corner may be a surface vertex welded there, 1e-12 off the face)
        mean = corners.mean(axis=1)
        axis = np.argmax(np.abs(mean), axis=1)
        outward = np.zeros((len(corners), 3))
        outward[np.arange(len(axis)), axis] = np.sign(mean[np.arange(len(axis)), axis])
        return outward[:, None, :]
    return corners / np.linalg.norm(corners, axis=2, keepdims=True)


def _sheet_normals(count, triangles, face, unit, where):
    """Unit normals (K, 3) for the corners where = (triangle indices, corner slots) of the
    triangles (which hold every face around those corners' vertices, of count vertices; face and
    unit: their normals by twice their areas, and unit): each the area-weighted sum of the faces
    around its vertex within SAME_SHEET of its own face (all of them where its own has no area,
    and +z where they add up to nothing: faces with no area)."""
    t, c = where
    tri_of, starts = incidence(triangles, count)
    v = triangles[t, c]
    size = starts[v + 1] - starts[v]
    rep = np.repeat(np.arange(len(v)), size)  # every (corner, face around its vertex) pair
    mine, theirs = t[rep], tri_of[ranges(starts[v], size)]
    agree = np.einsum("ij,ij->i", unit[mine], unit[theirs]) > SAME_SHEET
    total = np.zeros((len(v), 3))
    np.add.at(total, rep[agree], face[theirs[agree]])
    alone = row_norm(total) == 0
    if alone.any():
        keep = alone[rep]
        np.add.at(total, rep[keep], face[theirs[keep]])
    total[row_norm(total) == 0] = (0.0, 0.0, 1.0)
    return total / row_norm(total)[:, None]
