"""The view volume as the image of the cube [-1, 1]^3 (normalized coordinates q = p / R).

The mesher works on a lattice over the cube u in [-1, 1]^3 and maps it into the volume, so the
volume's boundary is made of lattice faces and is met exactly: the box is the cube itself; the
ball is the cube's radial image phi(u) = u max_i|u_i| / |u|, which sends each face of the cube onto
the unit sphere (|phi(u)| = max_i|u_i|). phi is homogeneous of degree 1 with
kappa(u) = max_i|u_i| / |u| in [1/sqrt 3, 1] homogeneous of degree 0, so det D phi = kappa^3 > 0:
it keeps orientation, and cells are stretched by at most sqrt 3.
"""

import numpy as np

INV_SQRT3 = 1.0 / np.sqrt(3.0)


def to_volume(u, clip):
    """q = phi(u) for points u (..., 3) of the cube."""
    u = np.asarray(u, float)
    if clip == "box":
        return u.copy()
    return u * kappa(u[..., 0], u[..., 1], u[..., 2])[..., None]


def kappa(x, y, z):
    """kappa(u) = max_i|u_i| / |u| from the components (arrays broadcast; per component because
    numpy's reductions over a last axis of 3 are several times slower); 0 at the centre, which
    phi maps to itself."""
    norm = np.sqrt(x * x + y * y + z * z)
    peak = np.maximum(np.maximum(np.abs(x), np.abs(y)), np.abs(z))
    return peak / np.where(norm == 0, 1.0, norm)


def image_bounds(lo, hi, clip):
    """Axis-aligned bounds (lo, hi) in q of phi over the boxes [lo, hi] (B, 3) of the cube.

    For the ball phi_i = u_i kappa(u), and over a box u_i and kappa lie in intervals that are
    computed exactly (the nearest and farthest points of the box, its largest |u_i|), so the
    product's interval holds phi's image: conservative, which is all the hull test needs."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    if clip == "box":
        return lo, hi
    near = np.where((lo <= 0) & (hi >= 0), 0.0, np.minimum(np.abs(lo), np.abs(hi)))
    far = np.maximum(np.abs(lo), np.abs(hi))
    n_min, n_max = np.linalg.norm(near, axis=1), np.linalg.norm(far, axis=1)
    m_min, m_max = near.max(axis=1), far.max(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        k_lo = np.where(n_max > 0, np.maximum(m_min / n_max, INV_SQRT3), INV_SQRT3)
        k_hi = np.where(n_min > 0, np.minimum(m_max / n_min, 1.0), 1.0)
    k_lo, k_hi = k_lo[:, None], k_hi[:, None]
    products = np.stack([lo * k_lo, lo * k_hi, hi * k_lo, hi * k_hi])
    return products.min(axis=0), products.max(axis=0)


def extent(p, clip):
    """The volume's own gauge of points p (..., 3): max |p_i| for the box, |p| for the ball (the
    volume of radius r is extent <= r). By components, as kappa is (the same bits as a reduction
    over the last axis, in a third of the time)."""
    p = np.asarray(p, float)
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    if clip == "box":
        return np.maximum(np.maximum(np.abs(x), np.abs(y)), np.abs(z))
    return np.sqrt(x * x + y * y + z * z)


def inside(p, clip, radius=1.0):
    """Whether points p (..., 3) lie in the volume of that radius (the unit one in q)."""
    return extent(p, clip) <= radius


BORDER = 1e-9  # a vertex this near the unit volume's boundary (in R) is on it (held there)


def on_border(q, clip):
    """(V,) bool: the vertices on the unit volume's boundary (projection held them on it)."""
    return extent(q, clip) >= 1.0 - BORDER
