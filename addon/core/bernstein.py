"""Trivariate Bernstein–Bézier form over a tetrahedron, de Casteljau, blossom (seed eq. 1–3).

Bernstein coefficients of degree d are stored in a dense array ``b[a1, a2, a3]`` of shape
(d+1,)*3; the fourth index is implied, a4 = d - a1 - a2 - a3, and entries with
a1 + a2 + a3 > d are unused. Barycentric coordinates are (beta1, beta2, beta3, beta4).
"""

import functools
import math

import numpy as np

from .polynomial import evaluate

# Unit directions of a regular tetrahedron's vertices; the face opposite u_n has outward
# normal -u_n and the tetrahedron's inradius is a third of its circumradius.
UNIT_TETRAHEDRON = np.array(
    [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]]
) / math.sqrt(3.0)


def enclosing_tetrahedron(radius, clip="sphere"):
    """Vertices (4, 3) of the smallest regular tetrahedron enclosing the view volume.

    Conditioning: Bernstein coefficients bound f on the whole tetrahedron, so the smaller the
    tetrahedron around the volume, the closer the coefficients are to the values of f that
    matter, and the fewer digits float32 loses between them and the roots. A regular one treats
    every view direction alike. For the sphere |p| <= R the inradius is R (circumradius 3R);
    for the box max|p_i| <= R the faces x+y+z = -3R etc. touch four corners of the cube
    (inradius sqrt(3) R, the best a regular tetrahedron can do around a cube).
    """
    circumradius = 3.0 * radius if clip == "sphere" else 3.0 * math.sqrt(3.0) * radius
    return UNIT_TETRAHEDRON * circumradius


def barycentric_matrix(vertices):
    """M (4, 4) with beta = M @ (p, 1) for the tetrahedron's vertices."""
    a = np.vstack([np.asarray(vertices, float).T, np.ones(4)])
    return np.linalg.inv(a)


def barycentric(vertices, points):
    m = barycentric_matrix(vertices)
    points = np.asarray(points, float)
    return points @ m[:, :3].T + m[:, 3]


def _times_linear(h, form):
    """Homogeneous polynomial h (degree m) in beta times sum_n form[n] * beta_n."""
    m1 = h.shape[0] + 1
    out = np.zeros((m1,) * 3)
    out[1:, :-1, :-1] += form[0] * h
    out[:-1, 1:, :-1] += form[1] * h
    out[:-1, :-1, 1:] += form[2] * h
    out[:-1, :-1, :-1] += form[3] * h
    return out


def _compose(c, d, forms):
    """sum c[i,j,k] X^i Y^j Z^k W^(d-i-j-k) with X, Y, Z, W linear forms in beta (Horner)."""
    lx, ly, lz, lw = forms
    w_powers = [np.ones((1, 1, 1))]
    for _ in range(d):
        w_powers.append(_times_linear(w_powers[-1], lw))
    n = c.shape[0]

    def coef(i, j, k):
        return c[i, j, k] if max(i, j, k) < n else 0.0

    def in_z(i, j):
        m = d - i - j
        h = np.full((1, 1, 1), coef(i, j, m))
        for k in range(m - 1, -1, -1):
            h = _times_linear(h, lz) + coef(i, j, k) * w_powers[m - k]
        return h

    def in_yz(i):
        m = d - i
        h = in_z(i, m)
        for j in range(m - 1, -1, -1):
            h = _times_linear(h, ly) + in_z(i, j)
        return h

    h = in_yz(d)
    for i in range(d - 1, -1, -1):
        h = _times_linear(h, lx) + in_yz(i)
    return h


@functools.cache
def multinomials(d):
    """d! / (a1! a2! a3! a4!) on the index cube (0 where a1 + a2 + a3 > d); computed once per
    degree and read-only."""
    out = np.zeros((d + 1,) * 3)
    f = [math.factorial(k) for k in range(d + 1)]
    for a1 in range(d + 1):
        for a2 in range(d + 1 - a1):
            for a3 in range(d + 1 - a1 - a2):
                out[a1, a2, a3] = f[d] / (f[a1] * f[a2] * f[a3] * f[d - a1 - a2 - a3])
    out.flags.writeable = False
    return out


def monomial_to_bernstein(c, vertices, degree=None):
    """Bernstein coefficients of degree d over the tetrahedron for monomials c[i, j, k].

    With p = sum_n beta_n v_n and sum_n beta_n = 1, each monomial of degree m < d is
    homogenised by (beta_1 + ... + beta_4)^(d-m); the coefficient of beta^a is then
    b_a * d!/a! (seed eq. 1).
    """
    c = np.asarray(c, float)
    d = c.shape[0] - 1 if degree is None else degree
    v = np.asarray(vertices, float)
    forms = [v[:, 0], v[:, 1], v[:, 2], np.ones(4)]
    return from_homogeneous(_compose(c, d, forms))


def from_homogeneous(h):
    """b_a = h_a a!/d! for the homogeneous form sum_a h_a beta^a of degree d (seed eq. 1):
    its coefficients in the blocks' format."""
    weights = multinomials(h.shape[0] - 1)
    return np.where(weights > 0, h / np.where(weights > 0, weights, 1.0), 0.0)


# Above this degree the collocation matrix is too ill-conditioned for float64 (cond ~1e6
# at 16, ~1e9 at 24): monomial_to_bernstein is used instead.
COLLOCATION_MAX_DEGREE = 16


@functools.cache
def _collocation(d):
    """Domain points (barycentric a/d) and the inverse of B_a(domain point) for degree d."""
    idx = packed_index(d)
    a = np.column_stack([idx, d - idx.sum(axis=1)])
    beta = a / d
    log_f = [math.lgamma(k + 1) for k in range(d + 1)]
    mult = np.array([math.exp(log_f[d] - sum(log_f[x] for x in row)) for row in a])
    with np.errstate(divide="ignore", invalid="ignore"):
        powers = np.where(a[None] == 0, 1.0, beta[:, None, :] ** a[None])
    return beta, np.linalg.inv(mult[None, :] * np.prod(powers, axis=2))


def monomials_to_bernstein_many(c, tetrahedra, degree):
    """Bernstein coefficients (n, d+1, d+1, d+1) over each tetrahedron (n, 4, 3).

    A Bernstein form is fixed by its values at the domain points (the interpolation matrix
    does not depend on the tetrahedron's shape), so each tetrahedron costs one evaluation of
    f at C(d+3, 3) points and one matrix product: a millisecond at degree 12, where the
    Horner composition takes 15.
    """
    if degree > COLLOCATION_MAX_DEGREE:
        return np.array([monomial_to_bernstein(c, t, degree) for t in tetrahedra])
    beta, inverse = _collocation(degree)
    idx = packed_index(degree)
    out = np.zeros((len(tetrahedra),) + (degree + 1,) * 3)
    for n, t in enumerate(tetrahedra):
        out[n][idx[:, 0], idx[:, 1], idx[:, 2]] = inverse @ evaluate(c, beta @ np.asarray(t, float))
    return out


def bernstein_indices(d):
    """(a1, a2, a3) in the packed order: a1, then a2, then a3 (a4 implied)."""
    return [(a1, a2, a3) for a1 in range(d + 1) for a2 in range(d + 1 - a1) for a3 in range(d + 1 - a1 - a2)]


@functools.cache
def packed_index(d):
    """bernstein_indices(d) as a read-only (N, 3) array, for fancy indexing."""
    idx = np.array(bernstein_indices(d))
    idx.flags.writeable = False
    return idx


def _step(b, beta):
    """One de Casteljau / blossom level (seed eq. 2, 3) for a batch: b (N, m+1, m+1, m+1)."""
    w = [beta[:, n, None, None, None] for n in range(4)]
    return (
        w[0] * b[:, 1:, :-1, :-1]
        + w[1] * b[:, :-1, 1:, :-1]
        + w[2] * b[:, :-1, :-1, 1:]
        + w[3] * b[:, :-1, :-1, :-1]
    )


def _batch(b, count):
    return np.broadcast_to(b, (count,) + b.shape)


def blossom(b, betas):
    """B(f)(beta_1, ..., beta_d) for a batch: betas is a list of d arrays (N, 4)."""
    betas = [np.atleast_2d(np.asarray(x, float)) for x in betas]
    if len(betas) != b.shape[0] - 1:
        raise ValueError("the blossom of degree d takes d points")
    arr = _batch(b, betas[0].shape[0]) if betas else b[None]
    for beta in betas:
        arr = _step(arr, beta)
    return arr[:, 0, 0, 0]


def de_casteljau(b, beta):
    """f at barycentric points beta (N, 4): the blossom on the diagonal."""
    beta = np.atleast_2d(np.asarray(beta, float))
    return blossom(b, [beta] * (b.shape[0] - 1)) if b.shape[0] > 1 else np.full(len(beta), b[0, 0, 0])


def segment_coefficients(b, alpha, gamma):
    """Lemma 1: univariate Bernstein coefficients (N, d+1) of f from alpha to gamma.

    c_k = B(f)(alpha^(d-k), gamma^k); the k gamma steps are shared between coefficients.
    """
    alpha = np.atleast_2d(np.asarray(alpha, float))
    gamma = np.atleast_2d(np.asarray(gamma, float))
    d = b.shape[0] - 1
    arr = _batch(b, alpha.shape[0])
    out = np.empty((alpha.shape[0], d + 1))
    for k in range(d + 1):
        tmp = arr
        for _ in range(d - k):
            tmp = _step(tmp, alpha)
        out[:, k] = tmp[:, 0, 0, 0]
        if k < d:
            arr = _step(arr, gamma)
    return out


def bernstein_eval(c, t):
    """Univariate Bernstein polynomial with coefficients c (..., d+1) at t (...)."""
    c = np.array(c, float)
    t = np.asarray(t, float)[..., None]
    while c.shape[-1] > 1:
        c = (1 - t) * c[..., :-1] + t * c[..., 1:]
    return c[..., 0]


# The cube [-1, 1]^3 as five tetrahedra: a regular one on the even corners and four corner
# ones; corner m is the part of the cube where CUBE_CORNERS[m] . q >= 1.
CUBE_CORNERS = np.array([[-1.0, -1.0, -1.0], [-1.0, 1.0, 1.0], [1.0, -1.0, 1.0], [1.0, 1.0, -1.0]])
_EVEN = np.array([[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]])


def cube_tetrahedra():
    """Vertices (5, 4, 3): four corner tetrahedra (corner m first), then the central one.

    Conditioning: a single tetrahedron around the unit sphere reaches 3 from the centre (5.2
    around the cube), and the Bernstein coefficients grow like that ratio to the d-th power
    relative to f in the volume; these five never leave the cube (sqrt 3 at most), which
    leaves float32 some 3^d/sqrt(3)^d = 3^(d/2) times more digits (243 at degree 10).
    """
    tets = []
    for corner in CUBE_CORNERS:
        neighbours = [v for v in _EVEN if np.sum(v != corner) == 1]
        tets.append(np.array([corner, *neighbours]))
    tets.append(_EVEN.copy())
    return np.array(tets)


def cube_tetrahedron_of(points):
    """Index (0..4) of the cube tetrahedron holding each point (..., 3)."""
    points = np.asarray(points, float)
    index = np.full(points.shape[:-1], 4)
    for m, corner in enumerate(CUBE_CORNERS):
        index = np.where(points @ corner > 1.0, m, index)
    return index
