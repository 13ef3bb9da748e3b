"""The frustum form (Reimers & Seland 2008): f in tensor Bernstein form over the view frustum.

A pixel's ray is a line of the view's pencil: with (x, y) its normalized device coordinates
and t its view depth (-z in view space),

    perspective   q(x, y, t) = Q (t (x + p20) / p00, t (y + p21) / p11, -t, 1)
    orthographic  q(x, y, t) = Q ((x - p30) / p00, (y - p31) / p11, -t, 1)

(Q = q_from_view, p the projection matrix). g(x, y, t) = f(q(x, y, t)) has degree at most d
in each of x, y and t, so over a box of the frustum — the screen rectangle the volume covers
times a slab of depths — it is a tensor Bernstein polynomial of degree (d, d, d):

    g = sum_{k,i,j} b_kij B_k(tau) B_i(u) B_j(v),   u, v, tau in [0, 1] across the box   (1)

and a pixel's univariate Bernstein coefficients along its ray are c_k = sum_ij b_kij B_i(u) B_j(v):
(d + 1)^3 multiply-adds, with no blossom. The boxes are computed here in float64 once per view,
each scaled to its own largest coefficient, so float32 keeps the digits of the part of the
surface in that box: a close-up of a node is a box a close-up wide.

The depth range is cut into slabs — geometric in perspective (even where far / near is below
EVEN_RATIO), even in orthographic views — as many as make a slab about as deep as the view is
wide there (slab_count): a box's coefficients are then of the size of f across what the box
shows, whether the view is a close-up inside the volume or a narrow field of view from outside.
The screen rectangle is cut into tiles; a box is a tile times a slab, its coefficients found
from the slab's by subdivision (exact in float64). A box whose coefficients have one sign holds
no zero of f (the hull property): it is not stored, and the shader skips it without reading any.
"""

import math
from dataclasses import dataclass

import numpy as np

from .polynomial import evaluate

NEVER, WHEN_ZOOMED, ALWAYS = 0, 1, 2  # when a view uses the frustum form (the FRUSTUM setting)
HIGH_DEGREE = 10  # from here on WHEN_ZOOMED uses the form in every view (wanted)
MIN_SLABS, MAX_SLABS = 6, 64  # depth slabs per view (slab_count)
MAX_TILES = 16  # the screen rectangle is cut into at most MAX_TILES x MAX_TILES
BOX_BUDGET = 200_000  # float64 box coefficients computed per view (1.6 MB): sets the tiles
EVEN_RATIO = 1.5  # far / near below which perspective slabs are cut evenly, not geometrically


@dataclass(frozen=True)
class FrustumForm:
    """rect: (x0, y0, x1, y1) in NDC; depths: the S + 1 slab bounds in view depth; table:
    (S, T, T) int, box (slab, tile row y, tile column x) -> its index in blocks, or -1 / -2
    where its coefficients are all positive / all negative (no root: not stored); blocks:
    (N, d + 1, d + 1, d + 1) float64 b[n, k, i, j] of (1) over the box, each scaled to
    max |b| = 1."""

    perspective: bool
    rect: tuple
    depths: np.ndarray
    table: np.ndarray
    blocks: np.ndarray

    @property
    def tiles(self):
        return self.table.shape[1]


EMPTY_POSITIVE, EMPTY_NEGATIVE = -1, -2


def chebyshev_nodes(d):
    """d + 1 Chebyshev points on [0, 1] (well-conditioned interpolation at high degree)."""
    m = np.arange(d + 1)
    return np.sort((1 - np.cos((2 * m + 1) * math.pi / (2 * d + 2))) / 2)


def _bernstein_matrix(d, s):
    """V[m, i] = B_i^d(s_m)."""
    i = np.arange(d + 1)
    binom = np.array([math.comb(d, k) for k in i], float)
    s = np.asarray(s, float)[:, None]
    return binom * s**i * (1 - s) ** (d - i)


_INVERSE = {}


def _values_to_bernstein(d):
    """Inverse of the Bernstein collocation matrix at the Chebyshev nodes (memoized)."""
    if d not in _INVERSE:
        _INVERSE[d] = np.linalg.inv(_bernstein_matrix(d, chebyshev_nodes(d)))
    return _INVERSE[d]


def is_perspective(projection):
    return abs(projection[3][3]) < 1e-12


def view_points(projection, x, y, t):
    """View-space points (..., 3) of NDC (x, y) at view depth t (arrays broadcast)."""
    p = np.asarray(projection, float)
    x, y, t = np.broadcast_arrays(x, y, t)
    if is_perspective(p):
        return np.stack([t * (x + p[0, 2]) / p[0, 0], t * (y + p[1, 2]) / p[1, 1], -t], axis=-1)
    return np.stack([(x - p[0, 3]) / p[0, 0], (y - p[1, 3]) / p[1, 1], -t], axis=-1)


def clip_depths(projection):
    """View depths of the near and far clip planes."""
    p = np.asarray(projection, float)
    if is_perspective(p):
        near = p[2, 3] / (p[2, 2] - 1)
        far = p[2, 3] / (p[2, 2] + 1) if p[2, 2] != -1 else math.inf
        return near, far
    return (p[2, 3] + 1) / p[2, 2], (p[2, 3] - 1) / p[2, 2]


CUBE_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)  # box ⊇ ball


def screen_rect(view_from_q, projection, near):
    """NDC rectangle covering the volume's bounding cube, clamped to the screen; the whole
    screen when a corner lies behind the near plane (the eye inside or beside the cube)."""
    corners = np.c_[CUBE_CORNERS, np.ones(8)] @ np.asarray(view_from_q, float).T
    if is_perspective(projection) and np.any(-corners[:, 2] <= near):
        return (-1.0, -1.0, 1.0, 1.0)
    ndc = corners @ np.asarray(projection, float).T
    xy = ndc[:, :2] / ndc[:, 3:]
    lo = np.clip(xy.min(axis=0), -1, 1)
    hi = np.clip(xy.max(axis=0), -1, 1)
    return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def depth_range(view_from_q, projection, clip):
    """View depths the volume spans, clamped to the clip planes; None when outside them."""
    m = np.asarray(view_from_q, float)
    w, w0 = -m[2, :3], -m[2, 3]  # view depth t(q) = w . q + w0
    reach = np.linalg.norm(w) if clip == "sphere" else np.sum(np.abs(w))
    near, far = clip_depths(projection)
    lo, hi = max(w0 - reach, near), min(w0 + reach, far)
    return (lo, hi) if hi > lo else None


def slab_count(span, rect, projection, degree):
    """Slabs about as deep as the view is wide across the rectangle, MIN_SLABS to MAX_SLABS:
    geometric slabs of ratio 1 + w (w: the rectangle's width per unit depth) in perspective,
    even slabs of the rectangle's width in orthographic views."""
    p = np.asarray(projection, float)
    width = max((rect[2] - rect[0]) / p[0, 0], (rect[3] - rect[1]) / p[1, 1])
    lo, hi = span
    if is_perspective(p):
        wanted = math.log(hi / lo) / math.log1p(width) if lo > 0 else MAX_SLABS
    else:
        wanted = (hi - lo) / width
    most = max(MIN_SLABS, min(MAX_SLABS, BOX_BUDGET // (4 * (degree + 1) ** 3)))  # >= 2 x 2 tiles
    return int(np.clip(math.ceil(wanted), MIN_SLABS, most))


def slab_depths(lo, hi, perspective, slabs):
    if perspective and lo > 0 and hi / lo > EVEN_RATIO:
        return lo * (hi / lo) ** (np.arange(slabs + 1) / slabs)
    return lo + (hi - lo) * np.arange(slabs + 1) / slabs


def subdivision_matrix(d, a, b):
    """S with S @ c = the Bernstein coefficients on [a, b] of the polynomial with coefficients c
    on [0, 1]: de Casteljau at b (left part), then at a / b (right part); convex combinations
    only."""
    c = np.eye(d + 1)
    if b < 1:
        c = _split(c, b)[0]
    if a > 0:
        c = _split(c, a / b)[1]
    return c


def _split(c, s):
    """de Casteljau on the rows of c at s: (left, right) coefficient rows."""
    d = c.shape[0] - 1
    w = c.copy()
    left, right = [w[0].copy()], [w[d].copy()]
    for _ in range(d):
        w = (1 - s) * w[:-1] + s * w[1:]
        left.append(w[0].copy())
        right.append(w[-1].copy())
    return np.array(left), np.array(right[::-1])


def _slab_blocks(monomials, q_from_view, projection, rect, depths):
    """(S, k, i, j): the form (1) over each slab times the whole rectangle. f is evaluated
    once, at Chebyshev points of the rectangle times the whole depth range (exact interpolation
    of a polynomial of degree d in each variable, in float64); each slab's coefficients in t are
    then the range's, subdivided (convex combinations: no digits lost to the slab's size)."""
    d = monomials.shape[0] - 1
    s = chebyshev_nodes(d)
    x = rect[0] + (rect[2] - rect[0]) * s
    y = rect[1] + (rect[3] - rect[1]) * s
    t = depths[0] + (depths[-1] - depths[0]) * s
    points = view_points(projection, x[None, :, None], y[None, None, :], t[:, None, None])
    q = points @ q_from_view[:3, :3].T + q_from_view[:3, 3]
    values = evaluate(monomials, q.reshape(-1, 3)).reshape(q.shape[:-1])  # (k, i, j)
    inv = _values_to_bernstein(d)
    whole = np.einsum("ak,bi,cj,kij->abc", inv, inv, inv, values, optimize=True)
    span = depths[-1] - depths[0]
    cuts = (depths - depths[0]) / span
    cuts[-1] = 1.0
    sub = np.array([subdivision_matrix(d, a, b) for a, b in zip(cuts[:-1], cuts[1:], strict=True)])
    return np.einsum("sak,kij->saij", sub, whole, optimize=True)


def wanted(mode, q_from_view, projection, degree):
    """Whether a view reads the frustum form: ALWAYS, or WHEN_ZOOMED at degrees from
    HIGH_DEGREE on and where the volume covers the whole screen. There the volume's own form
    runs out of float32's digits — from degree 10 it picks wrong roots among close sheets
    (products of 10-12 random planes: up to 1%, 3% and 4% of the rays 1e-3 R or more off, none
    with this form; concentric spheres, degree 14: 26% of the hits) and a close-up spends them on
    parts out of view — while an overview of a lower degree is drawn faster from the volume's
    form on a CPU rasterizer (bench/closeup.md)."""
    if mode == ALWAYS:
        return True
    if mode != WHEN_ZOOMED:
        return False
    if degree >= HIGH_DEGREE:
        return True
    view_from_q = np.linalg.inv(np.asarray(q_from_view, float))
    rect = screen_rect(view_from_q, projection, clip_depths(projection)[0])
    return rect == (-1.0, -1.0, 1.0, 1.0)


def tile_count(degree, slabs):
    """Tiles across the rectangle: as many as the budget allows, 2 to MAX_TILES."""
    return int(np.clip(math.isqrt(BOX_BUDGET // (slabs * (degree + 1) ** 3)), 2, MAX_TILES))


def _subdivide(per_slab, tiles):
    """Every box, (S, T, T, k, a, b) contiguous: tile column x subdivides u (index i), row y
    subdivides v (index j); two matrix products (one copy into box order: faster to reduce)."""
    slabs, n = per_slab.shape[0], per_slab.shape[1]
    cuts = np.arange(tiles + 1) / tiles
    sub = np.concatenate([subdivision_matrix(n - 1, a, b) for a, b in zip(cuts[:-1], cuts[1:], strict=True)])
    in_u = sub @ per_slab.transpose(0, 2, 1, 3).reshape(slabs, n, n * n)  # s, (x a), (k j)
    in_uv = in_u.reshape(slabs, tiles * n * n, n) @ sub.T  # s, (x a k), (y b)
    boxes = in_uv.reshape(slabs, tiles, n, n, tiles, n).transpose(0, 4, 1, 3, 2, 5)
    return np.ascontiguousarray(boxes)


def frustum_form(monomials, q_from_view, projection, clip, slabs=None, tiles=None):
    """The frustum form of f (monomials in q) for one view, or None when the volume is out of
    view. q_from_view: 4x4 from view space to q."""
    q_from_view = np.asarray(q_from_view, float)
    view_from_q = np.linalg.inv(q_from_view)
    span = depth_range(view_from_q, projection, clip)
    if span is None:
        return None
    rect = screen_rect(view_from_q, projection, clip_depths(projection)[0])
    if not (rect[2] > rect[0] and rect[3] > rect[1]):
        return None
    perspective = is_perspective(projection)
    d = monomials.shape[0] - 1
    slabs = slabs or slab_count(span, rect, projection, d)
    depths = slab_depths(*span, perspective, slabs)
    per_slab = _slab_blocks(monomials, q_from_view, projection, rect, depths)
    tiles = tiles or tile_count(d, slabs)
    flat = _subdivide(per_slab, tiles).reshape(slabs * tiles * tiles, -1)
    lo, hi = flat.min(axis=1), flat.max(axis=1)
    stored = (lo <= 0) & (hi >= 0)
    table = np.where(hi < 0, EMPTY_NEGATIVE, EMPTY_POSITIVE)
    table[stored] = np.arange(np.count_nonzero(stored))
    peak = np.maximum(hi[stored], -lo[stored])
    blocks = flat[stored] / np.where(peak > 0, peak, 1.0)[:, None]
    table = table.reshape(slabs, tiles, tiles)
    return FrustumForm(perspective, rect, depths, table, blocks.reshape(-1, d + 1, d + 1, d + 1))


def box_of(form, slab, x, y):
    """(block index or EMPTY_*, local u, local v) of NDC (x, y) in a slab, as frustum.glsl finds it."""
    x0, y0, x1, y1 = form.rect
    n = form.tiles
    u = np.clip((x - x0) / (x1 - x0), 0, 1) * n
    v = np.clip((y - y0) / (y1 - y0), 0, 1) * n
    tx, ty = min(int(u), n - 1), min(int(v), n - 1)
    return int(form.table[slab, ty, tx]), u - tx, v - ty


def ray_coefficients(form, slab, x, y):
    """The univariate Bernstein coefficients (in the slab's tau) of the ray through NDC (x, y),
    scaled as its box is; None where the box holds no root. What the shader computes, in
    float64 (tests)."""
    index, u, v = box_of(form, slab, x, y)
    if index < 0:
        return None
    d = form.blocks.shape[1] - 1
    bu = _bernstein_matrix(d, [u])[0]
    bv = _bernstein_matrix(d, [v])[0]
    return np.einsum("kij,i,j->k", form.blocks[index], bu, bv)
