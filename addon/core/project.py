"""Moving mesh vertices onto f = 0 in float64: Newton along the gradient, free or held on the
volume's boundary (normalized coordinates q, the volume is the unit ball or cube).

Free:        q <- q - f grad f / |grad f|^2            (Newton on f along grad f)
Held:        the same with grad f projected onto the boundary's tangent plane, then back onto
             the sphere (q / |q|) or the cube's face (the held coordinates kept at +-1),
             so the vertex ends on the curve f = 0 on the boundary.
Steps are limited to ``limit`` (a lattice cell), so a vertex cannot jump to another sheet.
"""

import numpy as np

from .polynomial import value_and_gradient
from .volume_map import inside, to_volume

ITERATIONS = 12
CONVERGED = 1e-15  # a step this small (in units of R) leaves float64's last digits alone


def distance(mono, q):
    """First-order distance |f| / |grad f| to f = 0 (the quantity Newton drives to zero)."""
    f, g = value_and_gradient(mono, q)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.abs(f) / np.linalg.norm(g, axis=1)


def face_normals(corners):
    """The normals (K, 3) of triangles given by their corners (K, 3, 3), scaled by twice their
    areas (counter-clockwise corners: the normal they turn about)."""
    return np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])


def row_norm(v):
    """|v| per row of (n, 3): einsum, several times faster than a reduction over an axis of 3."""
    return np.sqrt(np.einsum("ij,ij->i", v, v))


def _limited(step, limit):
    size = row_norm(step)[:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(size > limit, limit / size, 1.0)
    return np.where(np.isfinite(step), step * scale, 0.0)


def _held_to(step, size, limit):
    """_limited(step, limit) of a finite step whose rows' sizes are `size`, the same bits, in
    place: the rows past the limit scaled to it (a Newton step, _newton_step, is finite; so is
    one limited once already, whose scaled rows may pass the limit again by their rounding)."""
    over = np.flatnonzero(size > limit)
    if len(over):
        step[over] *= (limit / size[over])[:, None]
    return step


def _newton_step(f, g):
    with np.errstate(divide="ignore", invalid="ignore"):
        step = (f / np.einsum("ij,ij->i", g, g))[:, None] * g
    return np.where(np.isfinite(step), step, 0.0)


CHORD_STEP = 1e-6  # a Newton step below this (in R) is followed by a chord step (project_free)
# Two steps running each within this of half the one before: a double root along grad f. Only
# double: taking m steps where they run at 1 - 1/m for m = 3 too sent the Taubin heart's vertices
# beside its curve z = 0, x^2 + 9/4 y^2 = 1, where f ~ (u - k z)(u^2 + k u z + k^2 z^2) has a
# simple root that looks triple from afar, across (folded, 0.007 R off after unfolding), also
# where kept only if it left |f| below one step's; a triple root is bracketed instead (_bracketed).
HALVING = 0.03


def project_free(mono, q, limit):
    """Newton until the step is below CONVERGED, or until the next one is sure to be: while
    Newton converges quadratically, e_(k+1) ~ K e_k^2 with K ~ s_k / s_(k-1)^2 from the last two
    steps, so the step after s_k would be about s_k^3 / s_(k-1)^2 (Sarti's dodecic at N = 128:
    median steps 3e-4, 1e-6, 3e-11, then float64's noise; the rule spares that fourth pass, which
    only confirmed, on three vertices in four). Where it converges linearly (near a node,
    s_k / s_(k-1) ~ 1/2) the rule waits for s_k below 4 CONVERGED.

    A Newton step s below CHORD_STEP is followed by a chord step: f at the new point, grad f
    kept from the last (f alone costs about half of f and grad f). It leaves an error of about
    e s K (the gradient's change over s), so the step after it is predicted as s_c^2 / s, and
    it is one step: the next, if any, is Newton's again. Sarti's 3e-4, 1e-6, 3e-11 becomes two
    Newton steps and a chord step, with the same result to 1e-16.

    Two steps running each about half the one before say f has a double root along grad f,
    f ~ c t^2: beside a double line (the seed paper's quartic's x = y, z = 0, where
    f = (x^2 - y^2)^2 in the plane z = 0) Newton only halves t, and twelve passes left such
    vertices 1e-5 R off. So the next step is taken twice (Schroeder's step for a root of
    multiplicity 2) where that leaves |f| below one step's, and the prediction starts again.

    Those still moving after ITERATIONS passes crawl to a root of odd multiplicity (the step
    shrinking by 1 - 1/m: m = 3 gives 2/3) and are put at f's sign change along grad f
    (_bracketed). Only the vertices still moving are evaluated (kept packed, written back as
    they stop). Returns the points and grad f from the last evaluation of it, at most two steps
    away (the second below CHORD_STEP^2 K), at the bracketed ones themselves, and which are
    unsure: still moving after ITERATIONS (bracketed or not: a line along grad f may miss
    f = 0), or stopped by a step of 0 where f is not (grad f vanishes there)."""
    q = q.copy()
    grad = np.zeros_like(q)
    unsure = np.zeros(len(q), bool)
    active = np.arange(len(q))
    pts = q.copy()
    previous = np.full(len(q), np.inf)
    halved = np.zeros(len(q), bool)  # the last step was about half the one before
    chord = np.zeros(len(q), bool)  # none in the first pass, which sets g
    for _ in range(ITERATIONS):
        if not chord.any():
            f, g = value_and_gradient(mono, pts)
        else:
            f = np.empty(len(pts))
            full = np.flatnonzero(~chord)
            f[full], g[full] = value_and_gradient(mono, np.take(pts, full, axis=0))
            f[chord] = value_and_gradient(mono, np.compress(chord, pts, axis=0), False)[0]
        step = _newton_step(f, g)
        step = _held_to(step, row_norm(step), limit)
        size = row_norm(step)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            ratio = size / previous
            half = ~chord & (np.abs(ratio - 0.5) < HALVING)
            again = half & halved  # a double root: two Newton steps in one reach it
        if again.any():
            again = _double_step_kept(mono, pts, step, again, limit)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            rate = np.where(chord, ratio, ratio**2)
            predicted = np.where(np.isfinite(previous) & ~again, size * rate, np.inf)
        if again.any():
            pts -= _limited(np.where(again, 2.0, 1.0)[:, None] * step, limit)
        else:
            pts -= _held_to(step, size, limit)
        moving = (size > CONVERGED) & ~(predicted < CONVERGED)
        stopped = np.flatnonzero(~moving)  # written back as they stop
        unsure[active[~moving & (size == 0.0) & (f != 0.0)]] = True  # stalled: grad f is 0 there
        q[active[stopped]], grad[active[stopped]] = np.take(pts, stopped, axis=0), np.take(g, stopped, axis=0)
        chord = (~chord & (size < CHORD_STEP) & ~again)[moving]
        halved = (half & ~again)[moving]
        active, previous = active[moving], np.where(again, np.inf, size)[moving]
        pts, g = np.compress(moving, pts, axis=0), np.compress(moving, g, axis=0)
        if not len(active):
            break
    if len(active):  # still moving after ITERATIONS: Newton crawling to a root of odd multiplicity
        pts, g = _bracketed(mono, pts, limit)
        unsure[active] = True
    q[active], grad[active] = pts, g
    return q, grad, unsure


def _bracketed(mono, pts, limit):
    """The points Newton left still moving, each put at f's root on the line along grad f
    through it, where f changes sign within `limit` of it (steps doubling from CONVERGED), by
    false position on that bracket (onto_edges); the others stay. Newton only crawls to a root
    of multiplicity m (its steps shrinking by 1 - 1/m), and a step m times Newton's may cross a
    simple root that looks multiple from afar (project_free): the Taubin heart's vertices on its
    plane z = 0, where f = (x^2 + 9/4 y^2 - 1)^3 along grad f, were left 2e-5 R off at N = 48.
    Returns the points and grad f there."""
    f, g = value_and_gradient(mono, pts)
    with np.errstate(divide="ignore", invalid="ignore"):
        toward = -(np.sign(f) / row_norm(g))[:, None] * g  # along grad f, the way |f| falls
    ok = np.all(np.isfinite(toward), axis=1) & (f != 0)
    reach = np.full(len(pts), CONVERGED)
    found = np.zeros(len(pts), bool)
    while True:
        rows = np.flatnonzero(ok & ~found & (reach <= limit))
        if not len(rows):
            break
        ends = pts[rows] + reach[rows, None] * toward[rows]
        crossed = np.sign(value_and_gradient(mono, ends, False)[0]) != np.sign(f[rows])
        found[rows[crossed]] = True
        reach[rows[~crossed]] *= 2.0
    rows = np.flatnonzero(found)
    out, grad = pts.copy(), g.copy()
    if len(rows):  # the volume's own coordinates: the box's map is the identity
        ends = pts[rows] + reach[rows, None] * toward[rows]
        out[rows], grad[rows] = onto_edges(mono, pts[rows], ends, "box")
    return out, grad


def _double_step_kept(mono, pts, step, again, limit):
    """Of the rows `again`, those where two Newton steps in one leave |f| below one step's: near
    a curve where grad f vanishes, a simple root can look multiple from afar (the Taubin heart's
    sheet through its curve, f ~ (u - k z)(u^2 + k u z + k^2 z^2)), and two would overshoot."""
    rows = np.flatnonzero(again)
    p, s = np.take(pts, rows, axis=0), np.take(step, rows, axis=0)
    one = value_and_gradient(mono, p - s, False)[0]
    two = value_and_gradient(mono, p - _limited(2.0 * s, limit), False)[0]
    out = np.zeros(len(again), bool)
    out[rows[np.abs(two) < np.abs(one)]] = True
    return out


def project_held(mono, q, clip, limit):
    """Onto f = 0 on the boundary: q must lie on it (|q| = 1, or some |q_i| = 1). Each point
    stops once its step is below CONVERGED (only those still moving are evaluated)."""
    q = q.copy()
    active = np.arange(len(q))
    for _ in range(ITERATIONS):
        pts = q[active]
        f, g = value_and_gradient(mono, pts)
        if clip == "box":
            held = np.abs(pts) >= 1.0  # the coordinates the vertex keeps at +-1 (the box's faces)
            g = np.where(held, 0.0, g)
            moved = pts - _limited(_newton_step(f, g), limit)
            moved = np.where(held, np.sign(moved), np.clip(moved, -1.0, 1.0))
        else:
            normal = pts / np.linalg.norm(pts, axis=1, keepdims=True)
            g = g - np.sum(g * normal, axis=1, keepdims=True) * normal
            moved = pts - _limited(_newton_step(f, g), limit)
            moved /= np.linalg.norm(moved, axis=1, keepdims=True)
        q[active] = moved
        active = active[row_norm(moved - pts) > CONVERGED]
        if not len(active):
            break
    return q


def onto_boundary(q, clip):
    """The nearest boundary point of a point outside the volume (radially for the ball, clamped
    for the box)."""
    if clip == "box":
        return np.clip(q, -1.0, 1.0)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def hold(mono, q, on_boundary, clip, limit):
    """The vertices held on the boundary: those on it (on_boundary: q is where they start) and
    the free ones whose Newton left the volume (q is where it ended; held from the boundary point
    nearest it). Returns which are held, their points on f = 0 there, and grad f at those."""
    escaped = ~on_boundary & ~inside(q, clip)
    held = on_boundary | escaped
    begin = q[held]
    begin[escaped[held]] = onto_boundary(q[escaped], clip)
    out = project_held(mono, begin, clip, limit)
    return held, out, value_and_gradient(mono, out)[1]


UNFOLD_ROUNDS = 3
ILLINOIS_STEPS = 40  # false-position steps on a lattice edge at most: most converge in ~9 (order ~1.44), some
# beside a node take 20-30 (16 left Kummer N = 64 vertices 4e-10 R off f = 0, 30 gave 6e-14)


def folded(q_rows, grad_rows, triangles):
    """(T,) bool: triangles whose face normal is against grad f summed over their corners (the
    mesh's triangles turn counter-clockwise seen from f > 0). q_rows, grad_rows: (3, V), the
    points' and gradients' components as rows (q.T copied), so that every gather is of one
    component (1-D takes: several times faster than gathering rows of 3); the triple product by
    components, in place."""
    i, j, k = (np.ascontiguousarray(triangles[:, c]) for c in range(3))
    corner = [np.take(row, i) for row in q_rows]
    e1 = [np.take(row, j) - c for row, c in zip(q_rows, corner, strict=True)]
    e2 = [np.take(row, k) - c for row, c in zip(q_rows, corner, strict=True)]
    product = np.zeros(len(i))
    for c in range(3):
        a, b = (c + 1) % 3, (c + 2) % 3
        g = np.take(grad_rows[c], i)
        g += np.take(grad_rows[c], j)
        g += np.take(grad_rows[c], k)
        cross = e1[a] * e2[b]
        cross -= e1[b] * e2[a]
        cross *= g
        product += cross
    return product < 0


def onto_edges(mono, ua, ub, clip):
    """The root of f on each lattice edge [ua, ub] (cube coordinates, f of opposite signs at the
    ends) in the edge's parameter t, q = phi(ua + t (ub - ua)): false position with the Illinois
    rule (the end kept twice has its value halved), superlinear and bracketed; an edge whose
    iterate moved by less than CONVERGED is left (ILLINOIS_STEPS at most). Returns q and grad f."""

    def f_at(t, rows):
        u = ua[rows] + t[:, None] * (ub[rows] - ua[rows])
        return value_and_gradient(mono, to_volume(u, clip), False)[0]

    every = np.arange(len(ua))
    lo, hi = np.zeros(len(ua)), np.ones(len(ua))
    f_lo, f_hi = f_at(lo, every), f_at(hi, every)
    kept = np.zeros(len(ua))  # +1: lo was kept by the last step, -1: hi
    # An end where f vanishes to rounding (a lattice point on the surface: the cone x^2 + y^2 = z^2
    # at y = z) may have the other sign here than in the lattice's values: no bracket, that end.
    t, active = np.full(len(ua), -1.0), every[np.sign(f_lo) * np.sign(f_hi) < 0]
    for _ in range(ILLINOIS_STEPS):
        a, b, fa, fb = lo[active], hi[active], f_lo[active], f_hi[active]
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (a * fb - b * fa) / (fb - fa)
        s = np.where(np.isfinite(s) & (s >= a) & (s <= b), s, 0.5 * (a + b))
        moving = np.abs(s - t[active]) >= CONVERGED
        active, s, a, b, fa, fb = active[moving], s[moving], a[moving], b[moving], fa[moving], fb[moving]
        if not len(active):
            break
        t[active] = s
        fs = f_at(s, active)
        low_side = np.sign(fs) == np.sign(fa)  # s replaces lo, hi is kept
        k = kept[active]
        fb = np.where(low_side & (k == -1), 0.5 * fb, fb)  # hi kept twice running
        fa = np.where(~low_side & (k == 1), 0.5 * fa, fa)  # lo kept twice running
        lo[active], f_lo[active] = np.where(low_side, s, a), np.where(low_side, fs, fa)
        hi[active], f_hi[active] = np.where(low_side, b, s), np.where(low_side, fb, fs)
        kept[active] = np.where(low_side, -1.0, 1.0)
    t = np.where(np.abs(f_lo) < np.abs(f_hi), lo, hi)
    q = to_volume(ua + t[:, None] * (ub - ua), clip)
    return q, value_and_gradient(mono, q)[1]
