"""Real singular points of a surface inside its view volume, numerically, in float64.

Newton's method on grad f = 0 (Jacobian: the Hessian) from many random starts in the volume;
converged points where f vanishes too are singular points of the surface; duplicates are
merged. This checks the facts the presets claim (node counts) instead of copying them.
"""

import numpy as np

from .boxes import box_pairs
from .polynomial import dense_derivatives
from .symmetric3 import eigh
from .threads import split_rows
from .volume_map import inside


def _power_tables(points, d):
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    ones = np.ones_like(x)
    tables = []
    for v in (x, y, z):
        t = [ones]
        for _ in range(d):
            t.append(t[-1] * v)
        tables.append(t)
    return tables


ORDER_2 = [(a, b, c) for a in range(3) for b in range(3) for c in range(3) if a + b + c <= 2]


# At most this many points, value_gradient_hessian contracts (_few_points). Measured (a scratch
# run, ms, contractions against terms): Sarti's dodecic (84 terms) at 5 points 0.18 / 1.44, at
# 100 0.34 / 1.49, at 256 0.68 / 1.61, at 512 2.23 / 1.84; Endrass's octic at 256 0.41 / 0.84;
# Kummer's quartic at 256 0.28 / 0.37, at 512 0.41 / 0.41.
FEW_POINTS = 256


def value_gradient_hessian(c, points):
    """f (N,), grad f (N, 3) and the Hessian (N, 3, 3) at points (N, 3) from dense monomials
    c[i, j, k]: few points by dense contractions (_few_points), more term by term (by_terms)."""
    if len(points) <= FEW_POINTS:
        return _few_points(np.asarray(c, float), np.asarray(points, float))
    return by_terms(c, points)


def _few_points(c, points):
    """value_gradient_hessian by dense contractions (polynomial.dense_derivatives): most of
    Newton's steps on grad f = 0 (node_search.find_singular) move a few hundred points or fewer, and
    the search's time was the sums' numpy calls, several per term (Endrass's octic at N = 64:
    0.060 s, so 0.047)."""
    return _assembled(dense_derivatives(c, points, 2), len(points))


def _assembled(derivatives, n):
    """(f, grad f, the Hessian) from the derivatives keyed by their orders (dx, dy, dz)."""
    g = np.stack([derivatives[1, 0, 0], derivatives[0, 1, 0], derivatives[0, 0, 1]], axis=-1)
    h = np.empty((n, 3, 3))
    for p in range(3):
        for q in range(3):
            h[:, p, q] = derivatives[tuple(np.bincount([p, q], minlength=3))]
    return derivatives[0, 0, 0], g, h


def by_terms(c, points):
    """value_gradient_hessian from dense monomials c[i, j, k], nested as
    f = sum_i x^i A_i(y, z), A_i = sum_j y^j B_ij(z), B_ij = sum_k c_ijk z^k: each level carries
    its derivatives up to order 2 in the variables met so far (_raise), so each nonzero
    coefficient costs three products, not ten (polynomial._value_and_gradient, one order up).
    Element by element: a point's bits are its own, whatever points come with it."""
    d = c.shape[0] - 1
    X, Y, Z = _power_tables(points, d)
    n = len(points)

    def zeros(free):  # the derivatives in the variables met so far (axes >= free)
        return {key: np.zeros(n) for key in ORDER_2 if not any(key[:free])}

    f = zeros(0)
    for i in np.unique(np.nonzero(c)[0]):
        a = zeros(1)
        for j in np.unique(np.nonzero(c[i])[0]):
            b = zeros(2)
            for k in np.nonzero(c[i, j])[0]:
                _raise(b, {(0, 0, 0): c[i, j, k]}, Z, k, 2)
            _raise(a, b, Y, j, 1)
        _raise(f, a, X, i, 0)
    return _assembled(f, n)


ROUNDING = 1e-12  # of term_size: a value (f or a derivative) this small is float64's rounding of 0


def term_size(c, points):
    """Per point, the sum of the absolute values of f's terms there: the scale float64's rounding
    of f is relative to."""
    return value_gradient_hessian(np.abs(c), np.abs(points))[0]


def _raise(out, inner, power, e, axis):
    """out += t^e inner with t the coordinate `axis`, derivatives in t included up to order 2:
    d/dt (t^e v) = e t^(e-1) v, d2/dt2 = e (e-1) t^(e-2) v (inner: derivatives in the other
    variables, keyed by their orders (dx, dy, dz), arrays or scalars)."""
    for key, v in inner.items():
        out[key] += power[e] * v
        order = sum(key)
        if e and order < 2:
            out[_plus(key, axis)] += (e * power[e - 1]) * v
        if e > 1 and order == 0:
            out[_plus(_plus(key, axis), axis)] += (e * (e - 1) * power[e - 2]) * v


def _plus(key, axis):
    return key[:axis] + (key[axis] + 1,) + key[axis + 1 :]


def _random_points(count, radius, clip, rng):
    if clip == "box":
        return rng.uniform(-radius, radius, (count, 3))
    p = rng.normal(size=(count, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return p * radius * rng.random((count, 1)) ** (1 / 3)


def singular_points(c, radius, clip="sphere", starts=20000, iterations=60, seed=1):
    """Distinct real singular points (M, 3) of f = 0 with |p| <= radius (or the box)."""
    rng = np.random.default_rng(seed)
    return refine(c, radius, clip, _random_points(starts, radius, clip, rng), iterations)


def refine(
    c, radius, clip, starts, iterations=60, tolerance=1e-9, reach=None, basin=None, first=None, step=None
):
    """Singular points (M, 3) that Newton on grad f = 0 reaches from the starts (N, 3), the
    starts shared among the CPU's cores where there are many (split_rows' default: Newton's loop
    is many small numpy calls, and with fewer starts two threads waiting for Python's lock ran it
    slower than one: the mesher's search for Sarti at N = 128 took 0.38 s, against 0.29); f and
    grad f must vanish to tolerance times the size of their terms there. reach: a start that
    moves farther than this is given up (a caller whose starts lie beside the points it wants).
    basin: starts this near each other and stepping less go on as one (default SAME_BASIN of the
    radius: a caller that cannot tell points apart below a length of its own may merge them
    sooner). first: grad f and the Hessian at the starts, where the caller has them already."""
    starts = np.asarray(starts, float).reshape(-1, 3)
    basin = SAME_BASIN * radius if basin is None else basin
    reached = split_rows(
        lambda s, *gh: _newton(c, radius, clip, s, iterations, tolerance, reach, basin, gh or None, step),
        starts, *(first or ()),
    )  # fmt: skip
    return distinct(reached, 1e-6 * radius)


WELL = 1e-6  # pseudo_solve: |det h| above this share of its largest entry cubed: solved directly


def pseudo_solve(h, g, rcond=1e-12):
    """pinv(h) g for symmetric h (n, 3, 3). Where h is well conditioned (|det h| > WELL m^3, m its
    largest |entry|: its condition number is below about 1 / WELL), h^-1 g = adj(h) g / det h
    (Cramer's rule), a score of operations per matrix; elsewhere by h's eigen-decomposition, so
    that a rank-deficient h (along a line of singular points) steps within its range. The
    eigen-decomposition of every matrix was half of the singular-point search's Newton (its
    Jacobi sweeps: Sarti's dodecic at N = 256, a scratch run)."""
    h, g = np.asarray(h, float), np.asarray(g, float)
    a, b, c = h[:, 0, 0], h[:, 1, 1], h[:, 2, 2]
    d, e, f = h[:, 0, 1], h[:, 0, 2], h[:, 1, 2]
    m = np.abs(h).reshape(len(h), 9).max(axis=1) if len(h) else np.zeros(0)
    with np.errstate(all="ignore"):  # huge entries overflow here: not well, solved below
        adj = (b * c - f * f, e * f - d * c, d * f - b * e, a * c - e * e, d * e - a * f, a * b - d * d)
        det = a * adj[0] + d * adj[1] + e * adj[2]
        well = np.abs(det) > WELL * m**3  # NaN: not well
        g0, g1, g2 = g[:, 0], g[:, 1], g[:, 2]
        out = np.stack(
            [adj[0] * g0 + adj[1] * g1 + adj[2] * g2, adj[1] * g0 + adj[3] * g1 + adj[4] * g2,
             adj[2] * g0 + adj[4] * g1 + adj[5] * g2], axis=1,
        ) / np.where(well, det, 1.0)[:, None]  # fmt: skip
    rest = np.flatnonzero(~well)
    if len(rest):
        w, v = eigh(h[rest])
        big = np.abs(w) > rcond * np.max(np.abs(w), axis=1, keepdims=True)
        with np.errstate(all="ignore"):
            inv = np.where(big, 1.0 / np.where(big, w, 1.0), 0.0)
        out[rest] = np.einsum("nij,nj->ni", v, inv * np.einsum("nkj,nk->nj", v, g[rest]))
    return out


NULL = 1e-3  # crossings: a Hessian eigenvalue under this share of its largest is null
SINGULAR = 1e-8  # crossings: |grad f| under this (in R) times the Hessian's size: grad f = 0 there


def step_across(g, w, v):
    """Newton's step on grad f = 0 in the plane of the Hessian's two largest |eigenvalues| (the
    plane across a curve of singular points; along it, the least, which vanishes on the curve,
    is left out): sum over those of (v . g) / lambda v. w, v: the Hessian's eigenvalues and
    eigenvectors."""
    order = np.argsort(np.abs(w), axis=1)[:, 1:]  # the two largest |eigenvalues|
    rows = np.arange(len(g))[:, None]
    w2, v2 = w[rows, order], np.transpose(v, (0, 2, 1))[rows, order]  # (n, 2), (n, 2, 3)
    with np.errstate(all="ignore"):
        coef = np.einsum("nkj,nj->nk", v2, g) / w2
    step = np.einsum("nk,nkj->nj", coef, v2)
    return np.where(np.isfinite(step), step, 0.0)


def newton_across(c, p, iterations, converged):
    """Newton's steps across (step_across) from the points p (moved in place, and returned), and
    whether each converged (its last step under `converged`)."""
    done = np.zeros(len(p), bool)
    for _ in range(iterations):
        active = np.flatnonzero(~done)
        if not len(active):
            break
        _, g, h = value_gradient_hessian(c, p[active])
        step = step_across(g, *eigh(h))
        p[active] -= step
        done[active] = np.linalg.norm(step, axis=1) < converged
    return p, done


def crossings(c, p):
    """(N,) bool: the points where two sheets cross (crossed, from f, grad f and the Hessian
    there)."""
    f, g, h = value_gradient_hessian(c, p)
    return crossed(f, g, eigh(h)[0])


def crossed(f, g, w):
    """(N,) bool: where f, grad f and the Hessian's eigenvalues w say two sheets cross: f and grad
    f vanish, as far as the Hessian's size tells, and the Hessian has one null direction and two
    eigenvalues of opposite signs (f ~ a quadratic form of two signs across a curve, constant
    along it)."""
    big = np.max(np.abs(w), axis=1)
    null = np.abs(w) <= NULL * big[:, None]
    crossing = (null.sum(axis=1) == 1) & (np.min(w, axis=1) < 0) & (np.max(w, axis=1) > 0)
    # a singular point: grad f and f vanish there (Newton across left out the direction along
    # the curve, so elsewhere grad f is left along it)
    singular = (np.linalg.norm(g, axis=1) <= SINGULAR * big) & (np.abs(f) <= SINGULAR**2 * big)
    return crossing & singular


def reach_crossings(c, p, starts, reach, iterations, converged):
    """Newton across (newton_across) from the points p: (the points reached, whether each is
    where two sheets cross (crossings), converged within `reach` of its start)."""
    p, done = newton_across(c, p, iterations, converged)
    near = np.linalg.norm(p - starts, axis=1) <= reach
    return p, done & near & crossings(c, p)


SAME_BASIN = 1e-6  # of the radius: points this near each other, stepping less than this, meet
GEOMETRIC = (0.3, 0.95)  # _jump: a last step this share of the one before, steadily: linear convergence


def _newton(c, radius, clip, starts, iterations, tolerance, reach, basin, first=None, step_limit=None):
    """The points Newton on grad f = 0 converges to where f vanishes too (with repeats); points
    stop moving once their step is below 1e-15 radius, or below 1e-12 and no smaller than half
    the one before (float64's noise about the point: it converges quadratically until then).
    Starts that have come within `basin` of each other, stepping less than that, go on as one
    (Sarti's dodecic at N = 256: 11000 starts converge to its 440 nodes). first: (grad f,
    Hessian) at the starts, or None."""
    pts = starts.copy()
    active = np.arange(len(pts))
    previous, before = np.full(len(pts), np.inf), np.full(len(pts), np.inf)
    last = np.zeros_like(pts)  # each point's last step
    for n in range(iterations):
        g, h = first if n == 0 and first is not None else value_gradient_hessian(c, pts[active])[1:]
        with np.errstate(all="ignore"):
            step = pseudo_solve(h, g)
        step = np.where(np.isfinite(step), step, 0.0)
        limit = 0.25 * radius if step_limit is None else step_limit
        with np.errstate(over="ignore"):  # a near-singular Hessian's step: inf, then held to 0
            size = np.linalg.norm(step, axis=1)
        scale = np.minimum(1.0, limit / np.maximum(size, 1e-300))
        last[active] = step * scale[:, None]
        pts[active] -= last[active]
        moved = pts[active]
        lost = ~np.all(np.isfinite(moved), axis=1) | (np.linalg.norm(moved, axis=1) >= 4 * radius)
        if reach is not None:
            lost |= np.linalg.norm(moved - starts[active], axis=1) > reach
        pts[active[lost]] = np.nan
        noise = (size < 1e-12 * radius) & (size >= 0.5 * previous[active])
        before[active], previous[active] = previous[active], size
        going = ~lost & (size > 1e-15 * radius) & ~noise
        active = _one_per_basin(pts, active[going], size[going], basin)
        if not len(active):
            break
    else:
        with np.errstate(invalid="ignore", divide="ignore"):  # inf / inf: no steady ratio
            ratio = previous / before
        _jump(pts, active, last, ratio)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    pts = pts[first_per_cell(pts, SAME_BASIN * radius)]
    return pts[vanishes(c, pts, tolerance, radius) & inside(pts, clip, radius)]


def _jump(pts, active, last, ratio):
    """Aitken's jump for the points still moving when Newton's steps run out whose steps shrink
    by a steady ratio r (GEOMETRIC): at a degenerate singular point Newton converges only
    linearly (r = (k - 1) / k at x^2 + y^2 = z^(k+1)), and the steps left would sum to
    r / (1 - r) of the last, taken at once. In place on pts."""
    r = ratio[active]
    steady = (r >= GEOMETRIC[0]) & (r <= GEOMETRIC[1])
    go = active[steady]
    pts[go] -= last[go] * (r[steady] / (1.0 - r[steady]))[:, None]


def vanishes(c, points, tolerance, radius=1.0):
    """(N,) bool: where f and grad f vanish to tolerance times the size of f's terms within
    SAME_BASIN of the point (singular points, as Newton's arrivals are judged). Within, not at:
    at a singular point where every term vanishes (x^2 + y^2 = z^3's cusp at the origin, the
    Steiner surface's axes) Newton, converging linearly there, stops a step short, and f and
    grad f were never small against terms smaller still."""
    f, g, _ = value_gradient_hessian(c, points)
    tol = tolerance * np.maximum(term_size(c, np.abs(points) + SAME_BASIN * radius), 1e-300)
    return (np.abs(f) <= tol) & (np.linalg.norm(g, axis=1) <= tol * (1 + 1 / radius))


def _one_per_basin(pts, active, size, near):
    """Of the active points stepping less than `near`, one per grid cell of that side (the others
    are set aside: NaN); the rest stay as they are."""
    close = size < near
    if close.sum() < 2:
        return active
    settled = active[close]
    keep = np.zeros(len(settled), bool)
    keep[first_per_cell(pts[settled], near)] = True
    pts[settled[~keep]] = np.nan
    return np.sort(np.concatenate([active[~close], settled[keep]]))


def first_per_cell(points, side):
    """Indices, ascending, of the first of the points (N, 3) in each grid cell of that side."""
    _, first = np.unique(np.floor(points / side).astype(np.int64), axis=0, return_index=True)
    return np.sort(first)


def distinct(points, tol):
    """Merge points closer than tol: in order, each point is kept unless a point kept before it
    lies within tol. Newton's many arrivals at one point share a grid cell of side tol: one per
    cell is kept first (points in one cell are within sqrt(3) tol); the pairs within tol are
    then found at once (_close_pairs), and only the points with such a pair before them are
    decided one by one, in order."""
    points = np.asarray(points, float).reshape(-1, 3)
    if not len(points):
        return points
    points = points[first_per_cell(points, tol)]
    earlier, later = _close_pairs(points, tol)
    keep = np.ones(len(points), bool)
    order = np.lexsort((earlier, later))  # by the later point: the earlier is decided already
    for a, b in zip(earlier[order].tolist(), later[order].tolist(), strict=True):
        if keep[a]:
            keep[b] = False
    return points[keep]


def _close_pairs(points, tol):
    """(i, j), i < j, of the points within tol of each other (boxes.box_pairs)."""
    i, j = (np.concatenate(side) for side in zip(*box_pairs(points, points, tol), strict=True))
    near = (i < j) & (np.linalg.norm(points[i] - points[j], axis=1) <= tol)
    return i[near], j[near]


def points_at_infinity(c, starts=4000, iterations=80, seed=2):
    """Distinct singular points (M, 3: unit directions, one of each pair +-u) of the projective
    closure F(x, y, z, w) = sum c_ijk x^i y^j z^k w^(d-i-j-k) on the plane at infinity w = 0:
    there grad F = 0 reads grad f_d(u) = 0 and f_(d-1)(u) = 0 (f_m: the part of degree m; F = 0
    follows by Euler's identity). Gauss-Newton on those four equations and |u|^2 = 1 from random
    directions; a second method beside `singular_points`, for affine + infinite = projective."""
    c = np.asarray(c, float)
    d = c.shape[0] - 1
    degree = np.indices(c.shape).sum(0)
    top, below = np.where(degree == d, c, 0.0), np.where(degree == d - 1, c, 0.0)
    rng = np.random.default_rng(seed)
    u = rng.normal(size=(starts, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    for _ in range(iterations):
        _, g_top, h_top = value_gradient_hessian(top, u)
        f_below, g_below, _ = value_gradient_hessian(below, u)
        residual = np.concatenate([g_top, f_below[:, None], (np.sum(u * u, axis=1) - 1)[:, None]], axis=1)
        jacobian = np.concatenate([h_top, g_below[:, None, :], 2 * u[:, None, :]], axis=1)
        with np.errstate(all="ignore"):
            step = (np.linalg.pinv(jacobian, rcond=1e-12) @ residual[..., None])[..., 0]
        u = u - np.where(np.isfinite(step), step, 0.0)
        u /= np.maximum(np.linalg.norm(u, axis=1, keepdims=True), 1e-300)
    _, g_top, _ = value_gradient_hessian(top, u)
    f_below = value_gradient_hessian(below, u)[0]
    scale_top, scale_below = term_size(top, u), term_size(below, u)
    ok = (np.linalg.norm(g_top, axis=1) <= 1e-9 * d * np.maximum(scale_top, 1e-300)) & (
        np.abs(f_below) <= 1e-9 * np.maximum(scale_below, 1e-300)
    )
    u = u[ok]
    u = np.where((u @ np.array([0.577, 0.513, 0.634]))[:, None] < 0, -u, u)  # one of +-u
    return distinct(u, 1e-6)
