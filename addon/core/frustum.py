"""The frustum form (Reimers & Seland 2008): f in tensor Bernstein form over the view frustum.

A pixel's ray is a line of the view's pencil: with (x, y) its normalized device coordinates
and t its view depth (-z in view space),

    perspective   q(x, y, t) = Q (t (x + p20) / p00, t (y + p21) / p11, -t, 1)
    orthographic  q(x, y, t) = Q ((x - p30) / p00, (y - p31) / p11, -t, 1)

(Q = q_from_view, p the projection matrix). g(x, y, t) = f(q(x, y, t)) has degree at most d
in each of x, y and t, so over a box of the frustum — the screen rectangle the volume covers
times a slab of depths — it is a tensor Bernstein polynomial of degree (d, d, d):

    g = sum_{k,i,j} b_kij B_k(tau) B_i(u) B_j(v),   u, v, tau in [0, 1] across the box   (1)

Every pixel column of the viewport has one u, so the sum over i is done here, once per view,
for each column (the paper's precomputed matrix products):

    a_kj(column) = sum_i b_kij B_i(u_column),   c_k = sum_j a_kj B_j(v)                   (2)

and a pixel's univariate Bernstein coefficients along its ray cost (d + 1)^2 multiply-adds,
not (d + 1)^3. The slab's rectangle is cut into rows, and a strip — one column, one row, one
slab — keeps its (d + 1)^2 coefficients a_kj in Bernstein form over the row's v, computed in
float64 and scaled to its own largest coefficient, so float32 keeps the digits of the part of
the surface in that strip: a close-up of a node is a strip a close-up wide.

The depth range is cut into slabs — geometric in perspective (even where far / near is below
EVEN_RATIO), even in orthographic views — as many as make a slab about as deep as the view is
wide there (slab_count): a strip's coefficients are then of the size of f across what it
shows, whether the view is a close-up inside the volume or a narrow field of view from outside.
A strip whose coefficients have one sign holds no zero of f (the hull property): it is not
stored, and the shader skips it without reading any. Rays off the pixel centres (the `aa`
effect's) read the volume's form instead.
"""

import math
from dataclasses import dataclass

import numpy as np

from .polynomial import value_and_gradient

NEVER, ALWAYS = 0, 1  # whether view rays read the frustum form (the FRUSTUM setting)
MIN_SLABS, MAX_SLABS = 6, 64  # depth slabs per view (slab_count)
MAX_ROWS = 16  # the screen rectangle is cut into at most MAX_ROWS rows
STRIP_BUDGET = 1_000_000  # float64 strip coefficients computed per view (8 MB): sets the rows
CHUNK_VALUES = 65536  # float64 strip coefficients made, culled and scaled at a time (512 kB)
EVEN_RATIO = 1.5  # far / near below which perspective slabs are cut evenly, not geometrically


@dataclass(frozen=True)
class FrustumForm:
    """rect: (x0, y0, x1, y1) in NDC; depths: the S + 1 slab bounds in view depth; width: the
    viewport's pixel columns, of which columns first .. first + C - 1 have their centres in the
    rectangle; table: (S, C, R) int, strip (slab, column, row) -> its index in strips, or -1 /
    -2 where its coefficients are all positive / all negative (no root: not stored); strips:
    (N, d + 1, d + 1) a[n, j, k] of (2) over the strip (j: v's index, k: tau's), computed in
    float64, each scaled to max |a| = 1 and kept in float32 as the shader reads them."""

    perspective: bool
    rect: tuple
    depths: np.ndarray
    width: int
    first: int
    table: np.ndarray
    strips: np.ndarray

    @property
    def columns(self):
        return self.table.shape[1]

    @property
    def rows(self):
        return self.table.shape[2]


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


def slab_count(span, rect, projection, degree, columns):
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
    most = max(MIN_SLABS, min(MAX_SLABS, STRIP_BUDGET // (columns * (degree + 1) ** 2)))  # >= 1 row
    return int(np.clip(math.ceil(wanted), MIN_SLABS, most))


def slab_depths(lo, hi, perspective, slabs):
    if perspective and lo > 0 and hi / lo > EVEN_RATIO:
        return lo * (hi / lo) ** (np.arange(slabs + 1) / slabs)
    return lo + (hi - lo) * np.arange(slabs + 1) / slabs


def subdivision_matrix(d, a, b):
    """S with S @ c = the Bernstein coefficients on [a, b] of the polynomial with coefficients c
    on [0, 1]: de Casteljau at b (left part), then at a / b (right part); convex combinations
    only."""
    return subdivision_matrices(d, [a], [b])[0]


def subdivision_matrices(d, a, b):
    """subdivision_matrix for each interval [a_n, b_n] at once, (n, d + 1, d + 1). de Casteljau
    at s = 1 (or 0) returns its rows unchanged, so no interval needs a branch."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    c = np.broadcast_to(np.eye(d + 1), (len(a), d + 1, d + 1))
    left = _split(c, b)[0]
    return _split(left, a / b)[1]


def _split(c, s):
    """de Casteljau on the rows of each c[n] (n, d + 1, m) at s[n]: (left, right) coefficient rows."""
    d = c.shape[1] - 1
    s = s[:, None, None]
    w = c
    left, right = [w[:, 0]], [w[:, d]]
    for _ in range(d):
        w = (1 - s) * w[:, :-1] + s * w[:, 1:]
        left.append(w[:, 0])
        right.append(w[:, -1])
    return np.stack(left, axis=1), np.stack(right[::-1], axis=1)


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
    values = value_and_gradient(monomials, q.reshape(-1, 3), False)[0].reshape(q.shape[:-1])  # (k, i, j)
    inv = _values_to_bernstein(d)
    whole = np.einsum("ak,bi,cj,kij->abc", inv, inv, inv, values, optimize=True)
    span = depths[-1] - depths[0]
    cuts = (depths - depths[0]) / span
    cuts[-1] = 1.0
    sub = subdivision_matrices(d, cuts[:-1], cuts[1:])
    return np.einsum("sak,kij->saij", sub, whole, optimize=True)


def pixel_columns(rect, width):
    """(first, count): the viewport's pixel columns whose centres, x = (2 c + 1) / width - 1 in
    NDC, lie in the rectangle."""
    first = math.ceil(((rect[0] + 1) * width - 1) / 2)
    last = math.floor(((rect[2] + 1) * width - 1) / 2)
    first, last = max(first, 0), min(last, width - 1)
    return first, max(last - first + 1, 0)


def column_u(rect, width, first, count):
    """u of (1) at the centres of the columns first .. first + count - 1."""
    x = (2 * (first + np.arange(count)) + 1) / width - 1
    return np.clip((x - rect[0]) / (rect[2] - rect[0]), 0.0, 1.0)


def row_count(degree, slabs, columns):
    """Rows across the rectangle: as many as the budget allows, 1 to MAX_ROWS."""
    return int(np.clip(STRIP_BUDGET // (slabs * columns * (degree + 1) ** 2), 1, MAX_ROWS))


def _by_row(per_slab, rows):
    """(S, i, (r b k)): each row's part of v by subdivision, in the order a column's strips are
    stored (tiny batched products and copies into another order took most of the time)."""
    slabs, n = per_slab.shape[0], per_slab.shape[1]
    cuts = np.arange(rows + 1) / rows
    sub = subdivision_matrices(n - 1, cuts[:-1], cuts[1:]).reshape(rows * n, n)
    by_row = per_slab @ sub.T  # s, k, i, (r b)
    return by_row.reshape(slabs, n, n, rows * n).transpose(0, 2, 3, 1).reshape(slabs, n, -1)


def _stored_strips(per_slab, u, rows):
    """(table (S, C, R), strips (N, (d + 1)^2) float32): (2) at the columns' u for every strip,
    those of one sign left out, the rest scaled to max |a| = 1 and rounded to float32, as the
    shader reads them. Taken CHUNK_VALUES float64 values at a time, so a chunk's products stay
    in the core's cache while they are culled and scaled (one pass over memory, not four)."""
    slabs, n = per_slab.shape[0], per_slab.shape[1]
    by_i, basis = _by_row(per_slab, rows), _bernstein_matrix(n - 1, u)
    per_column = rows * n * n
    step = max(1, CHUNK_VALUES // per_column)
    table = np.empty((slabs, len(u), rows), np.int64)
    strips = np.empty((slabs * len(u) * rows, n * n), np.float32)  # pages past the count stay untouched
    count = 0
    for s in range(slabs):
        for c in range(0, len(u), step):
            a = (basis[c : c + step] @ by_i[s]).reshape(-1, n * n)  # (columns rows, b k)
            lo, hi = a.min(axis=1), a.max(axis=1)
            stored = (lo <= 0) & (hi >= 0)
            index = np.where(hi < 0, EMPTY_NEGATIVE, EMPTY_POSITIVE)
            kept = np.count_nonzero(stored)
            index[stored] = np.arange(count, count + kept)
            table[s, c : c + step] = index.reshape(-1, rows)
            peak = np.maximum(hi[stored], -lo[stored])
            strips[count : count + kept] = a[stored] / np.where(peak > 0, peak, 1.0)[:, None]
            count += kept
    return table, strips[:count]


def frustum_form(monomials, q_from_view, projection, clip, width, slabs=None, rows=None):
    """The frustum form of f (monomials in q) for one view drawn width pixel columns wide, or
    None when the volume is out of view. q_from_view: 4x4 from view space to q."""
    q_from_view = np.asarray(q_from_view, float)
    view_from_q = np.linalg.inv(q_from_view)
    span = depth_range(view_from_q, projection, clip)
    if span is None:
        return None
    rect = screen_rect(view_from_q, projection, clip_depths(projection)[0])
    if not (rect[2] > rect[0] and rect[3] > rect[1]):
        return None
    first, columns = pixel_columns(rect, int(width))
    if columns == 0:
        return None
    perspective = is_perspective(projection)
    d = monomials.shape[0] - 1
    slabs = slabs or slab_count(span, rect, projection, d, columns)
    depths = slab_depths(*span, perspective, slabs)
    per_slab = _slab_blocks(monomials, q_from_view, projection, rect, depths)
    rows = rows or row_count(d, slabs, columns)
    table, strips = _stored_strips(per_slab, column_u(rect, width, first, columns), rows)
    return FrustumForm(perspective, rect, depths, int(width), first, table, strips.reshape(-1, d + 1, d + 1))


def strip_of(form, slab, column, y):
    """(strip index or EMPTY_*, local v) of pixel column `column` at NDC y in a slab, as
    frustum.glsl finds it; None for a column outside the rectangle."""
    x0, y0, x1, y1 = form.rect
    local = column - form.first
    if not 0 <= local < form.columns:
        return None
    v = np.clip((y - y0) / (y1 - y0), 0, 1) * form.rows
    row = min(int(v), form.rows - 1)
    return int(form.table[slab, local, row]), v - row


def ray_coefficients(form, slab, column, y):
    """The univariate Bernstein coefficients (in the slab's tau) of the ray through pixel
    column `column` at NDC y, scaled as its strip is; None where the strip holds no root. What
    the shader computes, in float64 (tests). None too for a column outside the rectangle."""
    found = strip_of(form, slab, column, y)
    if found is None or found[0] < 0:
        return None
    index, v = found
    d = form.strips.shape[1] - 1
    return _bernstein_matrix(d, [v])[0] @ form.strips[index]
