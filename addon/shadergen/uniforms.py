"""Packs the SurfaceData uniform block (shaders/surface_data.glsl, std140) with numpy."""

import numpy as np

from ..core import fan, frustum, inner
from ..core.bernstein import barycentric_matrix, multinomials
from ..core.surface import packed_coefficients
from .generator import FRUSTUM_TEXTURE_WIDTH, coefficient_count, domain_of, has_inner_slot, tetrahedron_count

DEFAULT_FRONT = (0.95, 0.62, 0.18, 1.0)
DEFAULT_BACK = (0.25, 0.45, 0.85, 1.0)
DEFAULT_CAP = (0.85, 0.85, 0.8, 1.0)


def camera_lights(view_matrix):
    """World directions towards a key and a fill light fixed to the camera."""
    inv = np.linalg.inv(view_matrix)
    right, up, back = inv[:3, 0], inv[:3, 1], inv[:3, 2]
    key = -0.5 * right + 0.75 * up + 0.45 * back
    fill = 0.8 * right - 0.25 * up + 0.3 * back
    return key / np.linalg.norm(key), fill / np.linalg.norm(fill)


LIGHT_TYPES = {"SUN": 0.0, "POINT": 1.0, "SPOT": 2.0}
CURVATURES = {"GAUSSIAN": 0.0, "MEAN": 1.0}  # options.w of the block (effects/curvature.glsl)
CONTOUR_AXES = {
    "X": np.array([1.0, 0.0, 0.0, 0.0]),
    "Y": np.array([0.0, 1.0, 0.0, 0.0]),
    "Z": np.array([0.0, 0.0, 1.0, 0.0]),
    "DISTANCE": np.array([0.0, 0.0, 0.0, 1.0]),
}


def _scene_light_arrays(lights):
    """Up to MAX_SCENE_LIGHTS dicts: type, position (or direction towards a sun), colour,
    energy, spot direction and half angle; three vec4 arrays, padded."""
    from .generator import MAX_SCENE_LIGHTS

    lights = list(lights)[:MAX_SCENE_LIGHTS]
    where, colour, direction = [], [], []
    for light in lights:
        kind = light.get("type", "SUN")
        vec = np.asarray(light["direction" if kind == "SUN" else "position"], float)
        if kind == "SUN":
            vec = vec / np.linalg.norm(vec)
        where.append([*vec, LIGHT_TYPES[kind]])
        cutoff = np.cos(light.get("spot_size", np.pi) / 2)
        colour.append([*(np.asarray(light.get("color", (1, 1, 1)), float) * light["energy"]), cutoff])
        spot = np.asarray(light.get("spot_direction", (0, 0, -1)), float)
        direction.append([*(spot / np.linalg.norm(spot)), 0.0])
    pad = [[0.0] * 4] * (MAX_SCENE_LIGHTS - len(lights))
    return [
        np.array(where + pad).reshape(-1),
        np.array(colour + pad).reshape(-1),
        np.array(direction + pad).reshape(-1),
    ]


def _surfer_materials(surfer):
    """Two vec4 (ambient, diffuse, specular, shininess) of SURFER's front and back materials.
    jsurf scales the back's ambient colour by the front's ambient intensity (its
    CPUAlgebraicSurfaceRenderer does), and so do we, to light a file as jsurf does."""
    if not surfer:
        return [np.zeros(4), np.zeros(4)]
    front, back = (np.array(surfer[side], float) for side in ("front", "back"))
    back[0] = front[0]
    return [front, back]


def pack(
    surface,
    domain,
    world_from_q,
    view_matrix,
    projection_matrix,
    front=DEFAULT_FRONT,
    back=DEFAULT_BACK,
    output_distance=False,
    contour_spacing=None,
    glow_scale=0.1,
    cap_color=DEFAULT_CAP,
    key_light=None,
    curvature_scale=None,
    layer_alpha=None,
    xray=False,
    scene_lights=(),
    ambient=(0.05, 0.05, 0.05),
    surfer=None,
    contour_axis="Z",
    weighted=False,
    curvature_kind="GAUSSIAN",
    frustum_form=None,
    selection=None,
    exact=False,
):
    """float32 array of the block for one surface seen by one camera; frustum_form (from
    view_frustum_form) fills the frustum's part, else it is left empty; selection: (rgb, a
    pixel's width in NDC) of a selected object, whose silhouettes shaders/selection.glsl draws
    in that colour. exact: the block in float64 (low_texels takes the coefficients' residuals
    from it), else float32 as uploaded."""
    world_from_q = np.asarray(world_from_q, float)
    if contour_spacing is None:
        contour_spacing = surface.radius / 8
    if curvature_kind not in CURVATURES:
        raise ValueError(f"curvature_kind must be one of {', '.join(CURVATURES)}, not {curvature_kind!r}")
    if curvature_scale is None:
        curvature_scale = 4.0 / surface.radius**2 if curvature_kind == "GAUSSIAN" else 2.0 / surface.radius
    if front[3] < 1.0:  # a see-through front colour sets each layer's opacity
        layer_alpha = front[3]
    elif layer_alpha is None:
        layer_alpha = 0.5
    degree = surface.degree
    clip = surface.clip
    clip_from_q = projection_matrix @ view_matrix @ world_from_q
    q_from_view = np.linalg.inv(view_matrix @ world_from_q)
    eye_world = np.linalg.inv(view_matrix)[:, 3]
    eye_q = np.linalg.solve(world_from_q, eye_world)
    key, fill = camera_lights(view_matrix)
    if key_light is not None:
        key = np.asarray(key_light, float) / np.linalg.norm(key_light)
    active = surface.best_domain() if domain == "adaptive" else domain
    slots = tetrahedron_count(domain, degree)
    fan_planes = np.zeros((4, 4))
    if active == "fan":
        view_dir_q = (q_from_view @ np.array([0.0, 0.0, -1.0, 0.0]))[:3]
        orthographic = abs(projection_matrix[3][3] - 1.0) < 1e-9
        axis = fan.view_axis(eye_q[:3] / eye_q[3], view_dir_q, orthographic)
        domain_part, frame, inner_radius = _fan_part(surface, axis, slots, weighted)
        fan_planes[: fan.WEDGES // 2, :3] = fan.plane_normals(*frame)
        domain_info = [float(fan.WEDGES), 1.0, 0.0, inner_radius]
    else:
        memo_key = ("packed domain", active, slots, weighted)
        domain_part, inner_radius = surface.memo(
            memo_key, lambda: _domain_part(surface, active, slots, weighted)
        )
        domain_info = [float(len(surface.domain_tetrahedra(active))), 0.0, 0.0, inner_radius]
    glow_unit = surface.typical_gradient("cube" if active == "fan" else active)  # fan: cube's scale
    mats = [clip_from_q, q_from_view, np.asarray(projection_matrix, float), world_from_q]
    parts = [m.T.reshape(-1) for m in mats]  # std140 mat4: column-major
    parts += [
        np.array([*eye_q[:3] / eye_q[3], 1.0]),
        np.asarray(front, float),
        np.asarray(back, float),
        np.array([*key, 0.55]),
        np.array([*fill, 0.3]),
        np.array(
            [
                1.0 if clip == "box" else 0.0,
                1.0 if output_distance else 0.0,
                degree,
                CURVATURES[curvature_kind],
            ]
        ),
        np.array(domain_info),
        fan_planes.reshape(-1),
        np.array([contour_spacing, glow_scale * glow_unit, curvature_scale, layer_alpha]),
        np.asarray(cap_color, float),
        CONTOUR_AXES[contour_axis],
        np.array([float(len(scene_lights)), 1.0 if xray else 0.0, 1.0 if surfer else 0.0, 0.0]),
        np.array([*ambient[:3], 1.0]),
        *_surfer_materials(surfer),
        np.array([*selection[0][:3], selection[1]]) if selection else np.zeros(4),
        *_scene_light_arrays(scene_lights),
        _frustum_part(frustum_form),
    ]
    parts.append(domain_part)
    block = np.concatenate(parts)
    return block if exact else block.astype(np.float32)


def low_texels(exact_block, key):
    """The texture coef_low of the double path (shaders/horner_common.glsl), (slots, COEF_VEC4S,
    4) float32: each coefficient's rounding residual b - float32(b), from the float64 block (pack
    with exact=True) of the key's domain, whose last slots * COEF_VEC4S vec4 are the
    coefficients. float32(b) plus the residual holds b to 48 bits (float32's exponent range is
    the limit, as for b)."""
    slots = tetrahedron_count(domain_of(key), key.degree)
    vec4s = (coefficient_count(key.degree) + 3) // 4
    tail = np.asarray(exact_block, float)[-slots * vec4s * 4 :]
    low = (tail - tail.astype(np.float32).astype(float)).astype(np.float32)
    return np.ascontiguousarray(low.reshape(slots, vec4s, 4))


FRUSTUM_CACHE = 4  # views whose frustum forms a surface keeps


def view_frustum_form(surface, world_from_q, view_matrix, projection_matrix, mode, width):
    """The frustum form (core/frustum.py) of the surface for this view, drawn width pixels wide,
    or None where the shader reads none (mode NEVER) or the volume is out of view; the last
    FRUSTUM_CACHE views' are kept (a still view redraws without work)."""
    if mode == frustum.NEVER:
        return None
    q_from_view = np.linalg.inv(np.asarray(view_matrix, float) @ np.asarray(world_from_q, float))
    projection = np.asarray(projection_matrix, float)
    key = (q_from_view.tobytes(), projection.tobytes(), int(width))
    cache = surface.memo("frustum forms", dict)
    if key not in cache:
        if len(cache) >= FRUSTUM_CACHE:
            cache.pop(next(iter(cache)))
        cache[key] = frustum.frustum_form(
            surface.normalized_monomials(), q_from_view, projection, surface.clip, int(width)
        )
    return cache[key]


def _frustum_part(form):
    """frustum_rect, frustum_info, frustum_grid, frustum_depth[] (surface_data.glsl); zeros
    without a form."""
    depths = np.zeros(4 * ((frustum.MAX_SLABS + 4) // 4))
    if form is None:
        return np.zeros(12 + len(depths))
    slabs = len(form.depths) - 1
    depths[: slabs + 1] = form.depths
    info = [slabs, form.rows, form.columns, form.first]
    grid = [form.width, _table_texels(form), 0.0, 0.0]
    return np.concatenate([np.array(form.rect), info, grid, depths])


def _table_texels(form):
    return -(-form.table.size // 4)


def frustum_texels(form, degree):
    """The texture frustum.glsl reads, (rows, FRUSTUM_TEXTURE_WIDTH, 4) float32, as one line of
    texels. First the table: entry n = (slab C + column) R + row at texel n / 4, channel n % 4:
    a strip's index, or -1 / -2 for a strip of one sign. Then the strips: texel table texels +
    (strip (d + 1) + j) K4 + m holds a[strip, j, 4m .. 4m + 3]. One row of zeros without a form."""
    if form is None:
        return np.zeros((1, FRUSTUM_TEXTURE_WIDTH, 4), np.float32)
    d1, k4 = degree + 1, (degree + 4) // 4
    start = _table_texels(form) * 4
    count = form.strips.shape[0]
    end = start + count * d1 * k4 * 4
    line = np.zeros(-(-end // (4 * FRUSTUM_TEXTURE_WIDTH)) * 4 * FRUSTUM_TEXTURE_WIDTH, np.float32)
    line[: form.table.size] = form.table.reshape(-1)
    line[start:end].reshape(count, d1, 4 * k4)[..., :d1] = form.strips  # k padded to 4 K4
    return line.reshape(-1, FRUSTUM_TEXTURE_WIDTH, 4)


def _domain_part(surface, active, slots, weighted):
    """Barycentric matrices, block signs and packed coefficients: they change only with the
    surface, so the draw loop packs them once."""
    blocks = surface.bernstein_blocks(active)
    radius, ball = _inner_ball(surface, blocks) if has_inner_slot(active, surface.degree) else (0.0, None)
    return _pack_blocks(surface.barycentric_matrices(active), blocks, slots, weighted, ball), radius


def _inner_ball(surface, blocks):
    """(radius, homogeneous block) of the inner ball beside these blocks (core/inner.py), in
    their scale; radius 0 (and no block) where it would not gain."""
    scaled = surface.normalized_monomials() / surface.cube_peak()

    def typical(c, rho):
        return surface.memo(("inner typical", rho), lambda: inner.typical_value(c, rho))

    radius = inner.inner_radius(scaled, max(float(np.max(np.abs(b))) for b in blocks), typical)
    return radius, (inner.homogeneous_block(scaled) if radius > 0 else None)


def _fan_part(surface, axis, slots, weighted):
    """The fan's domain part for one view axis, its equator frame and the inner ball's radius;
    packed once per axis (Surface.fan_memo)."""
    tets, blocks, frame = surface.fan_blocks(axis)

    def compute():
        matrices = [barycentric_matrix(t) for t in tets]
        radius, ball = _inner_ball(surface, blocks)  # the fan's degrees always have the slot
        return _pack_blocks(matrices, blocks, slots, weighted, ball), radius

    part, radius = surface.fan_memo(axis, ("packed", slots, weighted), compute)
    return part, frame, radius


def _pack_blocks(matrices, blocks, slots, weighted, ball=None):
    """weighted: each b_a times d!/a! (generator.weighted_coefficients). The last slot holds
    the inner ball's block where there is one; its matrix, beta = (q, 1), is the identity."""
    matrices = list(matrices)
    blocks = list(blocks)  # the caller's (memoized) list stays as it is
    matrices += [np.eye(4)] * (slots - len(matrices))  # unused slots keep the block's size
    blocks += [np.zeros_like(blocks[0])] * (slots - len(blocks))
    if ball is not None:
        blocks[-1] = ball
    if weighted:
        weights = multinomials(blocks[0].shape[0] - 1)
        blocks = [b * weights for b in blocks]
    parts = [m.T.reshape(-1) for m in matrices]
    for n, block in enumerate(blocks):
        # A monomial form of one sign may still vanish: the ball is always searched.
        may_vanish = np.min(block) <= 0 <= np.max(block) or (ball is not None and n == slots - 1)
        parts.append(np.array([1.0 if may_vanish else 0.0, np.sign(np.max(block)), 0.0, 0.0]))
    for block in blocks:
        coef = packed_coefficients(block)
        parts.append(np.concatenate([coef, np.zeros((-len(coef)) % 4)]))
    return np.concatenate(parts)
