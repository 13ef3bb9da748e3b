"""Float64 reference ray caster: the truth for accuracy tests and benchmarks.

Independent of the Bernstein path: along each ray segment f is evaluated straight from its
monomials (Horner) at d+1 Chebyshev points, interpolated as a Chebyshev series, and the
roots are the eigenvalues of its colleague matrix (backward stable), polished by Newton.
Pixels whose answer float32 cannot be sure of (near-double roots, tangencies, roots at the
volume boundary) are flagged ambiguous.
"""

from dataclasses import dataclass

import numpy as np

from .camera import intersect_volume
from .polynomial import evaluate

AMBIGUOUS_ROOT_GAP = 1e-3  # in segment parameter: root pairs closer than this are ambiguous
AMBIGUOUS_EDGE = 1e-5  # first root this close to the segment ends: at the volume boundary


@dataclass
class ReferenceImage:
    depth: np.ndarray  # (H, W) float64 distance from ray start, NaN on a miss
    ambiguous: np.ndarray  # (H, W) bool
    entering: np.ndarray  # (H, W) bool: the ray enters the volume (only there can it hit)

    @property
    def hit(self):
        return np.isfinite(self.depth)


def _cheb_nodes(n):
    """n+1 Chebyshev points of the second kind on [0, 1], and the interpolation matrix."""
    x = np.cos(np.pi * np.arange(n + 1) / n) if n > 0 else np.zeros(1)
    vander = np.polynomial.chebyshev.chebvander(x, n)
    return (1 - x) / 2, np.linalg.inv(vander)


def _colleague_roots(c):
    """Roots in x of Chebyshev series c (N, n+1), c[:, n] != 0: eigenvalues, batched."""
    n = c.shape[1] - 1
    if n == 1:
        return (-c[:, 0] / c[:, 1])[:, None].astype(complex)
    mat = np.zeros((n, n))
    scl = np.array([1.0] + [np.sqrt(0.5)] * (n - 1))
    idx = np.arange(n - 1)
    mat[idx, idx + 1] = 0.5
    mat[idx + 1, idx] = 0.5
    mat[0, 1] = mat[1, 0] = np.sqrt(0.5)
    mats = np.broadcast_to(mat, (len(c), n, n)).copy()
    mats[:, :, -1] -= (c[:, :-1] / c[:, -1:]) * (scl / scl[-1]) * 0.5
    return np.linalg.eigvals(mats)


def first_roots(cheb, ambiguous_gap=AMBIGUOUS_ROOT_GAP):
    """Smallest root s in [0, 1] of each series (x = 1 - 2 s), NaN if none, and the flags."""
    count = len(cheb)
    first = np.full(count, np.nan)
    flags = np.zeros(count, bool)
    scale = np.max(np.abs(cheb), axis=1)
    zero = scale == 0
    first[zero], flags[zero] = 0.0, True
    tol = 1e-13 * scale
    degree = np.where(zero, 0, cheb.shape[1] - 1)
    for k in range(cheb.shape[1] - 1, 0, -1):
        drop = (degree == k) & (np.abs(cheb[:, k]) <= tol)
        degree[drop] = k - 1
    for k in np.unique(degree):
        rows = np.nonzero((degree == k) & ~zero)[0]
        if k == 0 or len(rows) == 0:
            continue
        roots = (1 - _colleague_roots(cheb[rows, : k + 1])) / 2
        first[rows], flags[rows] = _pick_first(roots, ambiguous_gap)
    return first, flags


def _pick_first(roots, gap):
    real = roots.real
    is_real = roots.imag == 0
    inside = is_real & (real >= -AMBIGUOUS_EDGE) & (real <= 1 + AMBIGUOUS_EDGE)
    cand = np.where(inside, real, np.inf)
    first = np.min(cand, axis=1)
    hit = np.isfinite(first)
    # Ambiguous: another root (real or complex) within `gap` of the first root, or, before it
    # (or anywhere on a miss), a near-real pair that float32 may see as a tangency.
    limit = np.where(hit, first, 1.0)[:, None]
    near_pair = (np.abs(roots.imag) < gap) & ~is_real & (real > -gap) & (real < limit + gap)
    close = np.abs(roots - np.where(hit, first, np.nan)[:, None]) < gap
    close_count = np.sum(close, axis=1)
    edge = hit & ((first < AMBIGUOUS_EDGE) | (first > 1 - AMBIGUOUS_EDGE))
    flags = np.any(near_pair, axis=1) | (close_count > 1) | edge
    return np.where(hit, np.clip(first, 0, 1), np.nan), flags


def _newton(poly_array, starts, dirs, t, t_lo, t_hi):
    """Two Newton steps on f along the ray, kept inside [t_lo, t_hi] (central differences)."""
    for _ in range(2):
        h = 1e-7 * np.maximum(t_hi - t_lo, 1e-30)
        f0 = evaluate(poly_array, starts + t[:, None] * dirs)
        fp = evaluate(poly_array, starts + (t + h)[:, None] * dirs)
        fm = evaluate(poly_array, starts + (t - h)[:, None] * dirs)
        slope = (fp - fm) / (2 * h)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(slope != 0, f0 / slope, 0.0)
        ok = np.isfinite(step) & (np.abs(step) < 1e-3 * (t_hi - t_lo))
        t = np.where(ok, np.clip(t - step, t_lo, t_hi), t)
    return t


def cast(poly_array, starts, dirs, radius, clip="sphere", ambiguous_gap=AMBIGUOUS_ROOT_GAP):
    """Depths along rays (any shape (..., 3)) of the first root of f inside the volume."""
    shape = starts.shape[:-1]
    starts = starts.reshape(-1, 3).astype(float)
    dirs = dirs.reshape(-1, 3).astype(float)
    t0, t1 = intersect_volume(starts, dirs, radius, clip)
    depth = np.full(len(starts), np.nan)
    flags = np.zeros(len(starts), bool)
    rows = np.nonzero(t1 > t0)[0]
    d = poly_array.shape[0] - 1
    s_nodes, inv_vander = _cheb_nodes(d)
    for chunk in np.array_split(rows, max(1, len(rows) // 8192)):
        if len(chunk) == 0:
            continue
        a, b = t0[chunk], t1[chunk]
        ts = a[:, None] + (b - a)[:, None] * s_nodes[None, :]
        pts = starts[chunk, None, :] + ts[..., None] * dirs[chunk, None, :]
        values = evaluate(poly_array, pts)
        cheb = values @ inv_vander.T
        s, amb = first_roots(cheb, ambiguous_gap)
        hit = np.isfinite(s)
        t = a + (b - a) * np.where(hit, s, 0)
        t = _newton(poly_array, starts[chunk], dirs[chunk], t, a, b)
        depth[chunk] = np.where(hit, t, np.nan)
        flags[chunk] = amb
    return ReferenceImage(depth.reshape(shape), flags.reshape(shape), (t1 > t0).reshape(shape))


def render(poly_array, camera, radius, clip="sphere", ambiguous_gap=AMBIGUOUS_ROOT_GAP):
    """Reference depth map for the contract camera."""
    starts, dirs = camera.rays()
    return cast(poly_array, starts, dirs, radius, clip, ambiguous_gap)
