"""The exact surface as a triangle mesh (float64): what F12, exporters and 3D printers see.

Steps (``bake_steps`` yields its progress, so a host can show it and cancel between steps):
1. marching cubes on an N-cell lattice over the cube, mapped into the volume, with the hull
   test skipping blocks where f has one sign (polygonize.py, marching_cubes.py), and where maps
   of the lattice keep f (flips of coordinates, a swap with a flip) only the part from N/2 up
   marched, the rest its images (mirror.py); with ``solid`` the cap on the volume's boundary
   where f < 0, sharing the surface's crossings (watertight);
2. every crossing moved onto f = 0 by Newton along the gradient, those on the boundary held on
   it (project.py), so every vertex is on f = 0 or on the boundary (those Newton leaves off it,
   where grad f nearly vanishes or the root is multiple, put at f's root on their own lattice
   edge); where that folded triangles over (close sheets), their crossings put at f's root on
   their own lattice edge instead, and where a fold is left, its diagonal with a neighbour
   swapped if that unfolds both (flips.py);
3. each isolated singular point made a vertex where its sheets meet (nodes.py); round the points
   left, where the lattice is too coarse for their cones, the mesh made again finer and zipped in
   (patches.py); where two sheets cross along a curve the vertices beside it moved onto it
   (curves.py); and a triangle's two corners at one point (to float32: 3e-7 R) made one vertex where
   the mesh stays a manifold (weld.py);
4. normals from the exact gradient (surface) and the boundary's normal (cap), per corner; where
   grad f gives none (nodes, singular curves) from the faces of the corner's own sheet (normals.py).
"""

import time
from dataclasses import dataclass, field

import numpy as np

from .curves import snap
from .flips import unfold_by_flips
from .heap import raise_mmap_threshold
from .incidence import any_corner
from .marching_cubes import CORNERS
from .node_kinds import kinds
from .node_search import find_singular
from .nodes import join
from .normals import corner_normals, no_tangent_plane
from .parser import EquationError
from .patches import patch_steps
from .polygonize import polygonize_steps, run
from .polynomial import value_and_gradient
from .project import UNFOLD_ROUNDS, folded, hold, onto_edges, project_free, row_norm
from .singular import ROUNDING, term_size
from .threads import split_rows
from .volume_map import BORDER, kappa, on_border, to_volume
from .weld import survivors

MIN_RESOLUTION, MAX_RESOLUTION = 4, 1024
PROJECT_CHUNK = 200_000
OFF_SURFACE = 1e-7  # in R: a crossing this far from f = 0 after Newton goes back to its edge's root


class NothingToMesh(EquationError):
    """f has one sign at every lattice point: the surface misses the volume, or is thinner than a
    cell there. An error for a bake asked for; for a live mesh, a frame with no surface."""


@dataclass
class Mesh:
    """Vertices (V, 3) in world coordinates, triangles (T, 3) counter-clockwise seen from f > 0
    (outward for the solid f <= 0), unit normals per corner (T, 3, 3), cap flags (T,) for the
    triangles on the volume's boundary, and the singular points' vertex indices."""

    vertices: np.ndarray
    triangles: np.ndarray
    normals: np.ndarray
    cap: np.ndarray
    nodes: np.ndarray
    stats: dict = field(default_factory=dict)


def check_resolution(resolution):
    if not (isinstance(resolution, (int, np.integer)) and MIN_RESOLUTION <= resolution <= MAX_RESOLUTION):
        raise ValueError(
            f"resolution must be a whole number from {MIN_RESOLUTION} to {MAX_RESOLUTION}, not {resolution!r}"
        )
    return int(resolution)


def _scaled(steps, lo, hi):
    while True:
        try:
            p = next(steps)
        except StopIteration as done:
            return done.value
        yield lo + (hi - lo) * p


def bake_steps(surface, resolution, solid=False, hull=True):
    """Generator: yields progress in [0, 1], returns the Mesh of the surface in its volume."""
    n = check_resolution(resolution)
    mono, clip = surface.normalized_monomials(), surface.clip
    raise_mmap_threshold()
    clock = _Clock()
    try:
        q, grad, triangles, cap, nodes, stats = yield from surface_steps(mono, n, clip, solid, hull, clock)
    except NothingToMesh:
        raise NothingToMesh(
            "the surface does not meet the view volume, or is thinner there than the lattice's cells "
            f"(2R/N = {2 * surface.radius / n:.3g}: a curve, a point, or sheets closer than that): f has "
            "one sign at every lattice point, and there is nothing to mesh"
        ) from None
    normals = corner_normals(q, grad, triangles, cap, nodes, clip)
    clock("normals")
    stats.update(seconds=clock.total(), seconds_by_step=clock.seconds)
    yield 1.0
    return Mesh(q * surface.radius, triangles.astype(np.int32), normals, cap, nodes, stats)


def surface_steps(mono, n, clip, solid=False, hull=True, clock=None, patched=True):
    """Generator: yields progress in [0, 0.97], returns (q, grad f at q, triangles, cap flags, the
    singular points' vertices, stats) of f = 0 (monomials in q) in the unit volume on an n-cell
    lattice, before the corner normals; patched: regions the lattice is too coarse for meshed
    again finer (patches.py; not within a patch itself)."""
    clock = clock or _Clock()
    cell = 2.0 / n
    raw, lattice, stats = yield from _scaled(polygonize_steps(mono, n, clip, solid, hull), 0.0, 0.6)
    clock("polygonize")
    if raw.cap.all():  # no triangles, or the solid's cap alone: f < 0 all over the volume
        raise NothingToMesh("f has one sign at every lattice point")
    q, grad, moving, unsure = yield from _scaled(_project_crossings(mono, raw, clip, cell), 0.6, 0.85)
    stats["crossings_put_back_on_edges"] = _left_off_onto_edges(mono, raw, lattice, q, grad, unsure)
    still_folded, q_rows, grad_rows = _unfold(mono, raw, lattice, q, grad)
    triangles, flips = unfold_by_flips(q_rows, grad_rows, raw.triangles, raw.cap, still_folded)
    del q_rows, grad_rows
    cap, sources = raw.cap, _sources(raw, moving)
    del raw  # its cube coordinates, keys and first triangles: 0.7 GB at N = 1024 (Sarti), unread from here
    clock("project")
    yield 0.87  # each yield a point where a host may cancel: the steps between run a second or two at N = 512
    points = find_singular(mono, q[moving], grad[moving], clip, cell, *sources)
    clock("singular points")
    yield 0.9
    # points of a curve of singular points are no nodes: the joins take the isolated ones
    cusps, on_curve = kinds(mono, points, cell)
    isolated = points[~on_curve]
    q, triangles, cap, nodes, left = join(mono, q, triangles, cap, isolated, cusps[~on_curve], cell, clip)
    curves = len(points) - len(isolated)
    grad = np.concatenate([grad, np.zeros((len(q) - len(grad), 3))])
    clock("join")
    yield 0.93
    found, patches = len(points), 0
    if patched and len(left):
        steps = patch_steps(mono, (q, grad, triangles, cap, nodes), isolated[left], cell, clip, _patch_bake)
        mesh, left, more, patches = yield from _scaled(steps, 0.93, 0.95)
        q, grad, triangles, cap, nodes = mesh
        found += more
    clock("patches")
    yield 0.95
    fixed = np.zeros(len(q), bool)
    fixed[nodes] = True
    border = on_border(q, clip)  # snap moves none of these
    fixed |= border
    q, grad, triangles, on_double_curves, bridges = snap(
        mono, q, grad, triangles, cap, fixed, isolated, cell, clip
    )
    label = survivors(q, triangles, nodes, border)
    triangles, nodes, on_double_curves = label[triangles], label[nodes], np.unique(label[on_double_curves])
    clock("double curves")
    triangles, cap = _drop_degenerate(triangles, cap)
    if cap.all():  # the surface only touched the volume, at a point its crossings all went to
        raise NothingToMesh("no surface triangle has any area")
    q, triangles, nodes, grad = _compact(q, triangles, nodes, grad)
    stats.update(
        resolution=n, solid=bool(solid), hull=bool(hull), vertices=int(len(q)), faces=int(len(triangles)),
        singular_points_found=int(found), singular_points_joined=int(len(nodes)),
        singular_points_left=int(len(left) + curves), singular_points_on_curves=curves, flips=int(flips),
        double_curve_vertices=len(on_double_curves), bridges_flipped=int(bridges), patches=patches,
    )  # fmt: skip
    return q, grad, triangles, cap, nodes, stats


def _sources(raw, rows):
    """(each row's source among the rows: the marched part's vertex it is an image of, the
    Mirrors), or (None, None) where the lattice was marched whole (mirror.py)."""
    if raw.sources is None:
        return None, None
    at = np.empty(len(raw.sources), np.int64)
    at[rows] = np.arange(len(rows))  # rows hold their sources (a map takes a crossing to one)
    return at[raw.sources[rows]], raw.mirrors


def _patch_bake(mono, n):
    """A patch's own mesh (patches.patch): the open surface in the unit ball, not patched again."""
    return run(surface_steps(mono, n, "sphere", patched=False))[:5]


def _project_crossings(mono, raw, clip, cell):
    """Generator: every crossing onto f = 0, in chunks shared among the cores, then those held on
    the boundary (project.hold: a few thousand, in one batch, as each pass over them costs the
    same few hundred numpy calls however many they are); returns (q, grad f at q, the crossings'
    indices, and those to check: the free ones project_free is unsure of, and every held one).
    The cap's lattice points are on the boundary already and stay. Where the lattice was marched
    in part and mirrored (mirror.py), the marched part's crossings are projected (and held) and
    the others put at their sources' images under their maps (raw.sources, raw.maps_by): the
    maps are linear and keep f and the volume, so they take Newton's iterates, held or free, and
    grad f, to the image's."""
    q = to_volume(raw.u, clip)
    moving = np.flatnonzero(~raw.lattice_point)
    u = np.abs(np.take(raw.u, moving, axis=0))
    on_boundary = (u[:, 0] == 1.0) | (u[:, 1] == 1.0) | (u[:, 2] == 1.0)
    sources = raw.sources
    own = np.ones(len(moving), bool) if sources is None else sources[moving] == moving
    free = moving[own & ~on_boundary]
    grad = np.zeros_like(q)
    unsure = np.zeros(len(q), bool)
    for s in range(0, len(free), PROJECT_CHUNK):
        part = free[s : s + PROJECT_CHUNK]
        q[part], grad[part], unsure[part] = split_rows(
            lambda p: project_free(mono, p, cell), np.take(q, part, axis=0)
        )
        yield min(1.0, (s + PROJECT_CHUNK) / len(moving))
    rows = moving[own]
    held, q_held, grad_held = hold(mono, q[rows], on_boundary[own], clip, cell)
    held = rows[held]
    q[held], grad[held] = q_held, grad_held
    unsure[held] = True  # held Newton has no double step or bracket, and stalls on a box's edge
    if sources is not None:  # each its source's image under its map (linear: grad f maps alike)
        images = moving[~own]
        _put_images(raw, images, q, grad)
        unsure[images] = unsure[sources[images]]
    yield 1.0
    return q, grad, moving, np.flatnonzero(unsure)


def _put_images(raw, rows, q, grad):
    """q and grad f at the rows (vertices of the copies) put at their sources' under their maps
    (raw.sources, raw.maps_by), in place."""
    for m in range(1, len(raw.mirrors.perms)):
        at = rows[raw.maps_by[rows] == m]
        source = raw.sources[at]
        q[at] = raw.mirrors.apply(np.take(q, source, axis=0), m)
        grad[at] = raw.mirrors.apply(np.take(grad, source, axis=0), m)


def _left_off_onto_edges(mono, raw, lattice, q, grad, unsure):
    """Of the crossings to check (unsure: the free ones Newton left moving or stalled, and those
    held on the boundary), those more than OFF_SURFACE from f = 0 (first order, grad f from its
    last evaluation) where f is more than ROUNDING of its terms (at a node grad f vanishes and
    the first order says nothing) put at f's root on their own lattice edge, where f changes
    sign (the marching put them there), in place on q and grad; returns how many. Newton
    crawls where grad f nearly vanishes off the surface or the root is multiple, the bracket
    along grad f (project._bracketed) may miss f = 0, and held Newton has neither double step
    nor bracket: a fuzz of the presets at random parameters found a vertex of the Labs septic
    (alpha = -0.168, box, N = 16) left 0.058 R off beside a critical point of f, one on the
    box's edge (1, 0, 1) 0.019 R off where grad f along the edge vanishes, and held ones 1e-5 to
    5e-5 R off where the seed quartic's double lines and the heart's triple curve meet the
    boundary, and on Steiner's surface a cell's own vertex (marching_cubes.CENTRE, at the mean
    of its loop's crossings) held 7e-5 R off where its double line meets the boundary. Such a
    vertex has no edge: it goes to f's root on the segment from it to the nearest corner of its
    cell where f has the other sign, on the cube's faces it is held on (_centre_ends)."""
    at = np.take(q, unsure, axis=0)
    f = value_and_gradient(mono, at, False)[0]
    off = np.abs(f) > OFF_SURFACE * row_norm(np.take(grad, unsure, axis=0))
    off &= np.abs(f) > ROUNDING * term_size(mono, at)
    rows, f = unsure[off], f[off]
    centre = lattice.is_centre(raw.keys[rows])
    ua, ub = lattice.edge_ends(raw.keys[rows[~centre]])
    ca, cb, found = _centre_ends(mono, lattice, raw.keys[rows[centre]], q[rows[centre]], f[centre])
    rows = np.concatenate([rows[~centre], rows[centre][found]])
    if len(rows):
        ua, ub = np.concatenate([ua, ca[found]]), np.concatenate([ub, cb[found]])
        q[rows], grad[rows] = onto_edges(mono, ua, ub, lattice.clip)
    return int(len(rows))


def _centre_ends(mono, lattice, keys, q, f):
    """For cells' own vertices (keys: Lattice.centre_keys, at q with f there): the segment in
    cube coordinates from each to the nearest corner of its cell where f has the other sign, of
    the corners on every face of the cube the vertex lies on (so a held vertex stays on the
    boundary), and whether there is one. u = q / kappa(q) inverts the ball's map (kappa is the
    same at u and q, being homogeneous of degree 0)."""
    u = q if lattice.clip == "box" else q / np.maximum(kappa(q[:, 0], q[:, 1], q[:, 2]), 1e-300)[:, None]
    corners = lattice.u(lattice.ijk(keys - lattice.points**2)[:, None, :] + CORNERS[None])  # (K, 8, 3)
    at = value_and_gradient(mono, to_volume(corners.reshape(-1, 3), lattice.clip), False)[0]
    ok = np.sign(at.reshape(-1, 8)) == -np.sign(f)[:, None]
    on_face = np.abs(u) >= 1.0 - BORDER
    ok &= np.all(~on_face[:, None, :] | (corners == np.sign(u)[:, None, :]), axis=2)
    gap = np.where(ok, np.linalg.norm(corners - u[:, None, :], axis=2), np.inf)
    nearest = np.argmin(gap, axis=1) if len(keys) else np.zeros(0, int)
    return u, corners[np.arange(len(keys)), nearest], np.isfinite(gap.min(axis=1, initial=np.inf))


def _unfold(mono, raw, lattice, q, grad):
    """Where moving crossings along the gradient folded triangles over (face against grad f:
    between close sheets, or where a crossing crossed its neighbour), their crossings are put
    instead at f's root on their own lattice edge, the edge the marching put them on (its triangles
    are oriented by the lattice's signs); repeated while a fold with a crossing not yet so
    placed is left, UNFOLD_ROUNDS times at most. Folds the lattice itself makes (sheets closer
    than a cell) stay. In place on q and grad; returns the surface triangles still folded (their
    indices among the triangles that are not the cap's), and q and grad f as rows (3, V), the
    layout flips.unfold_by_flips reads too. Where the lattice was marched in part (mirror.py)
    the part's triangles alone are judged and their crossings placed, and the copies follow:
    each copy's triangle is its part triangle's image, folded where that is, and each moved
    crossing's images are put at its image (_put_images)."""
    # lattice points stay where they are; a cell's own vertex (marching_cubes.CENTRE) has no edge
    placed = raw.lattice_point | lattice.is_centre(raw.keys)
    surface = raw.triangles[~raw.cap] if raw.cap.any() else raw.triangles
    judged = surface if raw.mirrors is None else raw.triangles[: raw.part_triangles]
    q_rows, grad_rows = q.T.copy(), grad.T.copy()  # folded's layout, kept up to date below
    bad = _folded(q_rows, grad_rows, judged)  # every triangle, without a copy of them all
    check = np.flatnonzero(bad)  # the triangles whose verdict each round reads
    for done in range(UNFOLD_ROUNDS + 1):
        if done:
            bad[check] = _folded(q_rows, grad_rows, judged[check])
        corners = np.unique(judged[check[bad[check]]])
        corners = corners[~placed[corners]]
        if not len(corners) or done == UNFOLD_ROUNDS:
            break
        ua, ub = lattice.edge_ends(raw.keys[corners])
        q[corners], grad[corners] = split_rows(lambda a, b: onto_edges(mono, a, b, lattice.clip), ua, ub)
        placed[corners] = True
        moved = np.zeros(len(q), bool)
        moved[corners] = True
        rows = corners
        if raw.mirrors is not None:
            images = np.flatnonzero(moved[raw.sources] & (raw.maps_by > 0))
            _put_images(raw, images, q, grad)
            rows = np.concatenate([corners, images])
        q_rows[:, rows], grad_rows[:, rows] = q[rows].T, grad[rows].T
        check = np.flatnonzero(any_corner(moved, judged))  # only these can have folded or unfolded
    if raw.mirrors is not None:
        bad = np.tile(bad, len(raw.mirrors.perms))
    return np.nonzero(bad)[0], q_rows, grad_rows


def _folded(q_rows, grad_rows, triangles):
    """project.folded in chunks of PROJECT_CHUNK triangles, each shared among the cores: its
    temporaries, a dozen arrays of its triangles' length, stay a chunk's size (over all 4.1
    million of Sarti's at N = 512 at once they were 0.5 GB, the bake's peak)."""
    out = np.empty(len(triangles), bool)
    for s in range(0, len(triangles), PROJECT_CHUNK):
        part = triangles[s : s + PROJECT_CHUNK]
        out[s : s + len(part)] = split_rows(lambda t: folded(q_rows, grad_rows, t), part)
    return out


def nodes_made_vertices(stats):
    """The bake's count of singular points made vertices, and of vertices put on double curves,
    as the command line and Blender's report both say it: of the points left, how many lie on
    curves of singular points (node_kinds.kinds: not isolated, so no single vertex is theirs)
    and how many are isolated points whose cones are finer than the lattice, which a higher
    resolution may join."""
    joined, found = stats["singular_points_joined"], stats["singular_points_found"]
    line = f"{joined} of {found} singular points made vertices"
    curves = stats.get("singular_points_on_curves", 0)
    finer = found - joined - curves
    parts = []
    if finer:
        parts.append(f"{finer} are finer than the lattice: a higher resolution may join them")
    if curves:
        parts.append(f"{curves} lie on curves of singular points, not made single vertices")
    if parts:
        line += " (the other " + "; ".join(parts) + ")"
    if stats.get("double_curve_vertices"):  # curves.snap
        line += f", {stats['double_curve_vertices']} vertices put on curves where two sheets cross"
    return line


def max_distance(surface, mesh):
    """Largest |f| / |grad f| (world units) over the vertices of the surface's triangles, nodes
    and points where grad f vanishes (normals.no_tangent_plane: on a singular curve, as the
    Whitney umbrella's axis, where float64's |f| ~ 1e-16 over |grad f| ~ 1e-13 would read as
    0.5 R) aside. Not part of the bake (it evaluates f and grad f at every vertex again): the
    command line's --stats asks for it."""
    mono, r = surface.normalized_monomials(), surface.radius
    on_surface = np.zeros(len(mesh.vertices), bool)
    on_surface[mesh.triangles[~mesh.cap].ravel()] = True
    rows = np.nonzero(on_surface)[0]
    value, grad = split_rows(lambda p: value_and_gradient(mono, p), mesh.vertices[rows] / r)
    nodes = np.searchsorted(rows, mesh.nodes[np.isin(mesh.nodes, rows)])
    keep = ~no_tangent_plane(grad, nodes)
    return float(np.max(np.abs(value[keep]) / np.linalg.norm(grad[keep], axis=1), initial=0.0)) * r


class _Clock:
    """Seconds per step of the bake (its stats)."""

    def __init__(self):
        self.seconds, self.start = {}, time.perf_counter()
        self.last = self.start

    def __call__(self, step):
        now = time.perf_counter()
        self.seconds[step] = round(now - self.last, 3)
        self.last = now

    def total(self):
        return time.perf_counter() - self.start


def bake(surface, resolution, solid=False, hull=True):
    return run(bake_steps(surface, resolution, solid, hull))


def _drop_degenerate(triangles, cap):
    """Triangles with a repeated vertex (a crossing exactly at a lattice point, or a short edge
    welded) carry no area."""
    ok = (
        (triangles[:, 0] != triangles[:, 1])
        & (triangles[:, 1] != triangles[:, 2])
        & (triangles[:, 0] != triangles[:, 2])
    )
    return triangles[ok], cap[ok]


def _compact(q, triangles, nodes, grad):
    used = np.zeros(len(q), bool)
    used[triangles.ravel()] = True
    index = np.cumsum(used) - 1
    q_kept, grad_kept = (np.compress(used, a, axis=0) for a in (q, grad))
    return q_kept, np.take(index, triangles), index[nodes], grad_kept
