"""A view-dependent domain: a bipyramid around the unit ball cut into tetrahedra by planes
through one axis, chosen through the eye.

Every ray from a point on the axis lies in a plane that contains the axis, so it stays in one
wedge of the fan: one tetrahedron, one blossom per ray (the cube's five cost a ray 2-3). With
W wedges the bipyramid has apexes at +-h on the axis and a regular W-gon of circumradius h
around the equator; its faces touch the ball when h cos(pi/W) / sqrt(1 + cos^2(pi/W)) = 1,
so h = sqrt(1 + c^2) / c with c = cos(pi/W): 1.474 for W = 8, against sqrt(3) = 1.732 for
the cube's corners and 3 for one regular tetrahedron. The Bernstein coefficients grow like
that reach to the d-th power relative to f in the ball (see cube_tetrahedra), so at degree 12
the fan leaves float32 up to (1.732/1.474)^12 = 7 times more room than the cube (measured on
the record surfaces: their largest coefficient is 0.14-0.9 of the cube's).
"""

import math

import numpy as np

WEDGES = 8  # even (opposite wedge boundaries share a plane: a ray crosses at most W/2 of them), <= 8
SAFETY = 1.001  # the ball strictly inside


def reach(wedges=WEDGES):
    c = math.cos(math.pi / wedges)
    return SAFETY * math.sqrt(1.0 + c * c) / c


def frame(axis):
    """Orthonormal (u, v, w) with w along axis; u, v span the equator (any fixed choice)."""
    w = np.asarray(axis, float)
    w = w / np.linalg.norm(w)
    helper = np.eye(3)[int(np.argmin(np.abs(w)))]
    u = np.cross(w, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(w, u), w


def fan_tetrahedra(axis, wedges=WEDGES):
    """Vertices (wedges, 4, 3): wedge i is (apex +h w, apex -h w, P_i, P_i+1), P_i at angle
    2 pi i / wedges from u in the equator."""
    u, v, w = frame(axis)
    h = reach(wedges)
    angles = 2 * np.pi * np.arange(wedges + 1) / wedges
    ring = h * (np.cos(angles)[:, None] * u + np.sin(angles)[:, None] * v)
    return np.array([[h * w, -h * w, ring[i], ring[i + 1]] for i in range(wedges)])


def plane_normals(u, v, wedges=WEDGES):
    """(wedges/2, 3): normals of the planes through the axis at angles 2 pi m / wedges from u,
    so that dot(q, normal m) = r sin(angle of q - that angle)."""
    angles = 2 * np.pi * np.arange(wedges // 2) / wedges
    return np.cos(angles)[:, None] * v - np.sin(angles)[:, None] * u


def wedge_of(points, axis, wedges=WEDGES):
    """Index of the wedge holding each point (..., 3), as the shader finds it (route_block):
    with c of the plane products non-negative, wedge c - 1 where plane 0's is, else W - 1 - c."""
    u, v, _ = frame(axis)
    sides = np.asarray(points, float) @ plane_normals(u, v, wedges).T >= 0
    c = sides.sum(axis=-1)
    return np.where(sides[..., 0], c - 1, wedges - 1 - c)


def view_axis(eye_q, view_dir_q, orthographic):
    """The fan's axis for one camera: through the eye (perspective) or along the view
    direction (orthographic); the view direction when the eye is at the centre."""
    eye_q = np.asarray(eye_q, float)
    if orthographic or np.linalg.norm(eye_q) < 1e-9:
        return np.asarray(view_dir_q, float)
    return -eye_q
