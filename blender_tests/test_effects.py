"""Effects compiled only when asked for, each checked against geometry or the reference."""

import numpy as np
import pytest
from blender_helpers import linear8

from addon.core import presets, reference
from addon.core.camera import Camera, intersect_volume
from addon.core.parser import EquationError
from addon.core.polynomial import evaluate
from addon.core.singular import singular_points
from addon.core.surface import Surface
from addon.shadergen import effects, generator

NAMES = list(effects.EFFECTS)


@pytest.mark.parametrize("name", [None, *NAMES])
def test_single_effect_variant_holds_no_code_of_the_others_and_compiles(gl_renderer, name):
    chosen = effects.normalise([name] if name else [])
    key = generator.make_key(4, None, chosen)
    source = generator.fragment_source(key)
    for other in NAMES:
        assert (f"effect_{other}(" in source) == (other in chosen), other
    s = presets.get("kummer").surface()
    _, depth, _ = gl_renderer.render(s, Camera((6.0, -4.0, 4.0), width=16, height=16), key)
    assert np.isfinite(depth).sum() > 20


def test_minimal_shader_is_flat_colour_with_correct_depth(gl_renderer):
    s = presets.get("torus").surface()
    cam = Camera((6.0, -4.0, 4.0), width=48, height=48)
    color, depth, _ = gl_renderer.render(s, cam, generator.make_key(4, None, ()), front=(0.2, 0.4, 0.6, 1.0))
    hit = np.isfinite(depth)
    # (0.2, 0.4, 0.6) linear as Blender displays it, through the sRGB transfer function
    assert np.all(np.abs(color[hit][:, :3].astype(int) - [124, 170, 203]) <= 1)
    ref = reference.render(s.monomials, cam, s.radius)
    both = hit & ref.hit & ~ref.ambiguous
    assert np.median(np.abs(depth[both] - ref.depth[both])) < 1e-5 * s.radius


@pytest.mark.parametrize("eye, side", [((2.4, -1.6, 1.6), "front"), ((0.1, -0.05, 0.1), "back")])
def test_two_sided_shows_the_front_colour_outside_a_sphere_and_the_back_colour_inside(gl_renderer, eye, side):
    """SURFER's front is the side grad f points away from along the ray: for x^2+y^2+z^2-0.5,
    whose gradient points outwards, a camera outside sees the front, one inside the back."""
    s = Surface("x^2+y^2+z^2-0.5", radius=1.0)
    cam = Camera(eye, target=(0.0, 0.0, -1.0) if side == "back" else (0.0, 0.0, 0.0), width=24, height=24)
    colors = {"front": (1.0, 0.0, 0.0, 1.0), "back": (0.0, 0.0, 1.0, 1.0)}
    color, depth, _ = gl_renderer.render(s, cam, generator.make_key(2, None, ("two_sided",)),
                                         front=colors["front"], back=colors["back"])  # fmt: skip
    hit = np.isfinite(depth)
    assert hit.sum() > 100
    want = np.array(colors[side][:3]) * 255
    assert np.all(np.abs(color[hit][:, :3].astype(int) - want) <= 1)


def test_switching_between_variants_compiles_each_once(gl_renderer):
    """From an empty program cache (the session's may hold these programs already; a second
    context would unsettle the first): two variants drawn three times each, two compiles."""
    renderer = gl_renderer
    renderer.cache.clear()
    before = renderer.cache.compile_count
    s = presets.get("kummer").surface()
    cam = Camera((6.0, -4.0, 4.0), width=8, height=8)
    keys = [generator.make_key(4, None, e) for e in [("contours",), ("lighting", "two_sided"), ("contours",)]]
    for key in keys * 2:
        renderer.render(s, cam, key)
    assert renderer.cache.compile_count - before == 2


LIGHTS_GIVEN = {
    "lighting": {},
    "scene_lighting": {"scene_lights": [{"type": "SUN", "direction": (1.0, 0.0, 0.0), "energy": 2.0}]},
    "surfer_lighting": {
        "scene_lights": [],
        "surfer": {"front": (0.4, 0.8, 0.5, 30.0), "back": (0.4, 0.8, 0.5, 30.0)},
    },
}


@pytest.mark.parametrize("drawn", list(LIGHTS_GIVEN))
def test_a_program_holds_only_the_lighting_that_the_lights_given_call_for(gl_renderer, drawn):
    """The camera's rig without lights, the scene's with scene lights, SURFER's with a .jsurf
    file's; whatever lighting the key was made with, the lights decide (a block that says
    SURFER drawn by the rig's program would be silently wrong)."""
    for asked in LIGHTS_GIVEN:
        key = generator.lit_key(
            generator.make_key(4, None, effects.normalise([asked])), **LIGHTS_GIVEN[drawn]
        )
        source = generator.fragment_source(key)
        shading = source[source.index("vec4 shade_hit(Hit hit)") :]
        for mode in LIGHTS_GIVEN:
            assert (f"effect_{mode}(hit" in shading) == (mode == drawn), (asked, mode)
            if mode not in ("lighting", drawn):
                assert f"vec3 effect_{mode}(" not in source, (asked, mode)  # not even compiled
    unlit = generator.make_key(4, None, ())  # no lighting asked for: none added
    assert generator.lit_key(unlit, **LIGHTS_GIVEN[drawn]) == unlit
    s = presets.get("kummer").surface()
    cam = Camera((6.0, -4.0, 4.0), width=8, height=8)
    gl_renderer.render(s, cam, generator.make_key(4), **LIGHTS_GIVEN[drawn])
    assert generator.lit_key(generator.make_key(4), **LIGHTS_GIVEN[drawn]) in gl_renderer.cache.compile_ms


def test_selection_follows_the_viewport_and_the_object():
    assert effects.select("SOLID", "FLAT", two_sided=False)[0] == ()
    chosen, why = effects.select("SOLID", "STUDIO")
    assert chosen == ("lighting", "two_sided") and "Studio" in why["lighting"]
    assert effects.select("SOLID", "STUDIO", show_shadows=True)[0] == ("lighting", "shadows", "two_sided")
    assert "shadows" in effects.select("RENDERED", "STUDIO", scene_lights=2)[0]
    assert "shadows" not in effects.select("RENDERED", "STUDIO", scene_lights=0)[0]
    assert "transparency" in effects.select("SOLID", "STUDIO", xray=True)[0]
    assert "transparency" in effects.select("SOLID", "STUDIO", alpha=0.4)[0]
    chosen, why = effects.select("SOLID", "FLAT", two_sided=False, contours=True, clip_cap=True)
    assert chosen == ("clip_cap", "contours") and "Contours" in why["contours"]
    chosen, why = effects.select("SOLID", "MATCAP", two_sided=False, show_shadows=True, matcap="/m/clay.exr")
    assert chosen == ("matcap",) and "clay.exr" in why["matcap"]
    chosen, why = effects.select("SOLID", "MATCAP", two_sided=False, matcap=None)
    assert chosen == ("lighting",) and "not reachable" in why["lighting"]


def test_effects_are_parsed_and_unknown_ones_refused():
    assert effects.parse("none") == () and effects.parse(None) == effects.DEFAULT
    assert effects.parse("shadows") == ("lighting", "shadows")
    with pytest.raises(EquationError, match="unknown effect"):
        effects.parse("glitter")


def test_shadowed_point_is_darker_than_the_lit_one(gl_renderer):
    """Two spheres on the z axis, the key light straight above: the top of the lower one is in
    the upper one's shadow, the top of the upper one is not."""
    s = Surface("(x^2+y^2+(z-0.55)^2-0.16)*(x^2+y^2+(z+0.55)^2-0.16)", radius=1.2)
    cam = Camera((3.0, -0.0001, 0.9), width=96, height=96)
    lit = generator.make_key(4, None, ("lighting",))
    shadowed = generator.make_key(4, None, ("lighting", "shadows"))
    a, depth, _ = gl_renderer.render(s, cam, lit, key_light=(0, 0, 1))
    b, _, _ = gl_renderer.render(s, cam, shadowed, key_light=(0, 0, 1))
    starts, dirs = cam.rays()
    p = starts + np.nan_to_num(depth)[..., None] * dirs
    hit = np.isfinite(depth)
    upper_top = hit & (p[..., 2] > 0.85)
    lower_top = hit & (p[..., 2] > -0.35) & (p[..., 2] < -0.2)
    assert upper_top.sum() > 20 and lower_top.sum() > 20
    brightness_a, brightness_b = a[..., :3].sum(-1).astype(float), b[..., :3].sum(-1).astype(float)
    assert np.mean(brightness_b[lower_top]) < 0.85 * np.mean(brightness_a[lower_top])
    assert np.allclose(np.mean(brightness_b[upper_top]), np.mean(brightness_a[upper_top]), rtol=0.02)


def test_contours_fall_at_the_right_heights(gl_renderer):
    s = presets.get("sphere").surface()
    cam = Camera((4.0, -3.0, 1.0), width=128, height=128)
    spacing = 0.2
    color, _, _ = gl_renderer.render(s, cam, generator.make_key(2, None, ("contours",)),
                                     contour_spacing=spacing)  # fmt: skip
    color = linear8(color)  # the picture is sRGB; the quantities are linear
    ref = reference.render(s.monomials, cam, s.radius)
    starts, dirs = cam.rays()
    z = (starts + np.nan_to_num(ref.depth)[..., None] * dirs)[..., 2]
    phase = np.abs((z / spacing + 0.5) % 1.0 - 0.5)
    dark = color[..., :3].sum(-1) < 0.6 * color[ref.hit][:, :3].sum(-1).max()
    on_line, off_line = ref.hit & (phase < 0.03), ref.hit & (phase > 0.08)
    assert on_line.sum() > 30 and off_line.sum() > 1000
    assert np.mean(dark[on_line]) > 0.95 and np.mean(dark[off_line]) < 0.01


def test_singular_glow_peaks_at_the_kummer_nodes(gl_renderer):
    s = presets.get("kummer").surface()
    cam = Camera((6.0, -4.0, 4.0), width=128, height=128)
    color, depth, _ = gl_renderer.render(s, cam, generator.make_key(4, None, ("singular_glow",)),
                                         front=(0.2, 0.2, 0.9, 1.0))  # fmt: skip
    color = linear8(color)  # the picture is sRGB; the quantities are linear
    starts, dirs = cam.rays()
    hit = np.isfinite(depth)
    p = (starts + np.nan_to_num(depth)[..., None] * dirs)[hit]
    nodes = singular_points(s.monomials, s.radius, s.clip, starts=5000)
    near = np.min(np.linalg.norm(p[:, None, :] - nodes[None], axis=-1), axis=1) < 0.03 * s.radius
    glow = color[hit][:, 0].astype(float)  # red: 0.2 on the surface, 1.0 in the glow
    assert near.sum() >= 5
    assert np.mean(glow[near]) > 200 and np.median(glow[~near]) < 80


def test_clip_cap_lies_on_the_volume_boundary(gl_renderer):
    """A sphere of radius 1.2 in the box |q_i| <= 1: where a ray enters the box inside the
    sphere (f < 0) the cap is drawn there, at the box's entry distance."""
    s = Surface("x^2+y^2+z^2-1.44", radius=1.0, clip="box")
    cam = Camera((3.0, -2.0, 2.0), width=96, height=96)
    key = generator.make_key(2, None, ("clip_cap",))
    colours = {"cap_color": (1.0, 0.0, 0.0, 1.0), "front": (0.0, 1.0, 0.0, 1.0)}
    color, depth, _ = gl_renderer.render(s, cam, key, **colours)
    starts, dirs = cam.rays()
    t0, t1 = intersect_volume(starts, dirs, 1.0, "box")
    entry = starts + t0[..., None] * dirs
    capped = (t1 > t0) & (evaluate(s.monomials, entry) < -1e-3)
    assert capped.sum() > 500
    red = (color[..., 0] > 200) & (color[..., 1] < 50)
    assert np.mean(red[capped]) > 0.99 and np.mean(red[~capped & np.isfinite(depth)]) < 0.01
    assert np.max(np.abs(depth[capped] - t0[capped])) < 1e-4


def _decoded_curvature(color, scale):
    """The curvature colour is (0.5 + k/2, 0.5, 0.5 - k/2) with k = K / scale."""
    rgb = color[..., :3].astype(float) / 255
    return (rgb[..., 0] - rgb[..., 2]) * scale


@pytest.mark.parametrize(
    "kind, scale, power, tolerance", [("GAUSSIAN", 4.0, 2, 0.05), ("MEAN", 2.0, 1, 0.03)]
)
def test_curvature_of_a_sphere_is_one_over_r_squared_gaussian_one_over_r_mean(gl_renderer, kind, scale,
                                                                               power, tolerance):  # fmt: skip
    r = 0.8
    s = Surface(f"x^2+y^2+z^2-{r * r}", radius=1.2)
    cam = Camera((3.0, -2.0, 2.0), width=64, height=64)
    color, depth, _ = gl_renderer.render(s, cam, generator.make_key(2, None, ("curvature",)),
                                         curvature_scale=scale, curvature_kind=kind)  # fmt: skip
    color = linear8(color)  # the picture is sRGB; the quantities are linear
    k = _decoded_curvature(color, scale)[np.isfinite(depth)]
    assert np.isfinite(depth).sum() > 500
    assert np.max(np.abs(k - 1 / r**power)) < tolerance


@pytest.mark.parametrize("kind, scale, power", [("GAUSSIAN", 40.0, 2), ("MEAN", 8.0, 1)])
def test_curvature_inside_the_inner_ball_comes_out_exact(gl_renderer, kind, scale, power):
    """A sphere of radius 0.3 times a steep positive factor (degree 10): its curvature is read
    from the inner ball's monomial block (core/inner.py) and is 1/r^2 (Gaussian), 1/r (mean)
    to the colour's 8 bits (without the ball the Gaussian is off by up to 0.29)."""
    r = 0.3
    s = Surface(f"(x^2+y^2+z^2-{r * r})*(1+100*(x^2+y^2+z^2)^4)", radius=1.0)
    cam = Camera((3.0, -2.0, 2.0), width=64, height=64, fov=12)
    color, depth, _ = gl_renderer.render(s, cam, generator.make_key(10, None, ("curvature",)),
                                         curvature_scale=scale, curvature_kind=kind)  # fmt: skip
    color = linear8(color)  # the picture is sRGB; the quantities are linear
    k = _decoded_curvature(color, scale)[np.isfinite(depth)]
    assert np.isfinite(depth).sum() > 1000
    assert np.max(np.abs(k - 1 / r**power)) < 0.05


def test_matcap_image_is_looked_up_by_the_view_space_normal(gl_renderer):
    """An image red on its left half and green on its right: the sphere's left side (normals
    towards -x in view space) takes red, its right side green, times the front colour."""
    image = np.zeros((64, 64, 3))
    image[:, :32, 0] = 1.0
    image[:, 32:, 1] = 1.0
    s = Surface("x^2+y^2+z^2-0.64", radius=1.0)
    cam = Camera((3.0, -2.0, 2.0), width=64, height=64)
    front = (0.9, 0.8, 0.7, 1.0)
    color, depth, _ = gl_renderer.render(s, cam, generator.make_key(2, None, ("matcap",)), front=front,
                                         matcap=image)  # fmt: skip
    color = linear8(color)  # the picture is sRGB; the quantities are linear
    hit = np.isfinite(depth)
    columns = np.nonzero(hit.any(axis=0))[0]
    middle = 0.5 * (columns.min() + columns.max())
    x = np.arange(64)[None, :].repeat(64, axis=0)
    left = hit & (x < middle - 4)
    right = hit & (x > middle + 4)
    assert left.sum() > 100 and right.sum() > 100
    rgb = color[..., :3].astype(float) / 255
    assert np.all(np.abs(rgb[left] - [0.9, 0.0, 0.0]) < 0.02)
    assert np.all(np.abs(rgb[right] - [0.0, 0.8, 0.0]) < 0.02)


@pytest.mark.parametrize(
    "kind, scale, outer_value, inner_value, tolerance",
    [("GAUSSIAN", 8.0, 4 / 3, -4.0, (0.1, 0.3)), ("MEAN", 4.0, 4 / 3, 0.0, (0.06, 0.1))],
)
def test_torus_curvature_on_the_outer_and_inner_equator(gl_renderer, kind, scale, outer_value, inner_value,
                                                         tolerance):  # fmt: skip
    """R0 = 1, r = 1/2. Gaussian K = cos v / (r (R0 + r cos v)): 4/3 outside, -4 inside; mean
    H = (R0 + 2 r cos v) / (2 r (R0 + r cos v)): 4/3 outside, 0 inside."""
    s = presets.get("torus").surface()
    cam = Camera((0.0, -6.0, 2.5), width=128, height=128)
    color, depth, _ = gl_renderer.render(s, cam, generator.make_key(4, None, ("curvature",)),
                                         curvature_scale=scale, curvature_kind=kind)  # fmt: skip
    color = linear8(color)  # the picture is sRGB; the quantities are linear
    starts, dirs = cam.rays()
    hit = np.isfinite(depth)
    p = starts + np.nan_to_num(depth)[..., None] * dirs
    rho = np.hypot(p[..., 0], p[..., 1])
    k = _decoded_curvature(color, scale)
    outer = hit & (np.abs(p[..., 2]) < 0.05) & (rho > 1.45)
    inner = hit & (np.abs(p[..., 2]) < 0.05) & (rho < 0.55)
    assert outer.sum() > 10 and inner.sum() > 3
    assert np.median(np.abs(k[outer] - outer_value)) < tolerance[0]
    assert np.median(np.abs(k[inner] - inner_value)) < tolerance[1]


def test_transparency_reveals_the_sphere_inside_the_sphere(gl_renderer):
    """Opacity 1/2 per layer: rays through the inner sphere cross 4 sheets (coverage
    1 - 1/2^4), rays past it only the outer sphere's 2 (coverage 1 - 1/2^2)."""
    s = Surface("(x^2+y^2+z^2-1)*(x^2+y^2+z^2-0.25)", radius=1.2)
    cam = Camera((3.0, -2.0, 2.0), width=96, height=96)
    key = generator.make_key(4, None, ("transparency",))
    color, depth, _ = gl_renderer.render(s, cam, key, layer_alpha=0.5)
    starts, dirs = cam.rays()
    b = np.sum(starts * dirs, -1)
    c2 = np.sum(starts * starts, -1)
    margin = 0.02
    through_inner = b * b - (c2 - 0.25) > margin
    only_outer = (b * b - (c2 - 1.0) > margin) & (b * b - (c2 - 0.25) < -margin)
    coverage = color[..., 3].astype(float) / 255
    assert through_inner.sum() > 100 and only_outer.sum() > 100
    assert np.all(np.abs(coverage[through_inner] - (1 - 0.5**4)) < 0.01)
    assert np.all(np.abs(coverage[only_outer] - (1 - 0.5**2)) < 0.01)
    ref = reference.render(s.monomials, cam, s.radius)
    both = np.isfinite(depth) & ref.hit & ~ref.ambiguous
    assert np.median(np.abs(depth[both] - ref.depth[both])) < 1e-5 * s.radius, "depth of the front layer"


OFFSETS = [(0.125, 0.375), (-0.375, 0.125), (-0.125, -0.375), (0.375, -0.125)]  # shaders/effects/aa.glsl


def _sub_ray_hits(surface, cam):
    """How many of each pixel's four sub-pixel rays hit, by the float64 reference."""
    forward, right, up = cam.basis()
    h, w = cam.height, cam.width
    j = (np.arange(w) + 0.5) / w * 2 - 1
    i = 1 - (np.arange(h) + 0.5) / h * 2
    x, y = np.meshgrid(j, i)
    half = np.tan(np.radians(cam.fov) / 2)
    hits = np.zeros((h, w), int)
    for ox, oy in OFFSETS:
        u = (x + ox * 2 / w) * half * w / h
        v = (y + oy * 2 / h) * half
        dirs = forward + u[..., None] * right + v[..., None] * up
        dirs /= np.linalg.norm(dirs, axis=-1, keepdims=True)
        starts = np.broadcast_to(np.asarray(cam.eye, float), dirs.shape)
        hits += reference.cast(surface.monomials, starts, dirs, surface.radius).hit
    return hits


def test_aa_supersamples_silhouettes_only_with_the_right_coverage(gl_renderer):
    s = presets.get("torus").surface()
    cam = Camera((6.0, -4.0, 4.0), width=96, height=96)
    plain, _, _ = gl_renderer.render(s, cam, generator.make_key(4, None, ("two_sided",)))
    smooth, _, _ = gl_renderer.render(s, cam, generator.make_key(4, None, ("aa", "two_sided")))
    hits = _sub_ray_hits(s, cam)
    partial = (smooth[..., 3] > 0) & (smooth[..., 3] < 255)
    assert partial.sum() > 50
    assert np.all(np.abs(smooth[..., 3][partial] / 255 - hits[partial] / 4) < 0.01)
    inside = np.ones_like(partial)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            inside &= np.roll(np.roll(plain[..., 3] > 0, di, 0), dj, 1) == (plain[..., 3] > 0)
    assert np.array_equal(smooth[inside], plain[inside]), "away from silhouettes nothing changes"


@pytest.mark.parametrize(
    "light",
    [
        {"type": "SUN", "direction": (1.0, 0.2, 0.4), "energy": 3.0},
        {"type": "POINT", "position": (2.5, -1.0, 1.5), "energy": 150.0},
    ],
)
def test_scene_lights_give_lambert_shading(gl_renderer, light):
    """Albedo / pi times irradiance times cos: a sun's strength, a point's W / (4 pi d^2)."""
    s = Surface("x^2+y^2+z^2-1", radius=1.5)
    cam = Camera((4.0, -3.0, 2.0), width=64, height=64)
    albedo = 0.6
    key = generator.make_key(2, None, ("lighting",))
    color, depth, _ = gl_renderer.render(s, cam, key, front=(albedo, albedo, albedo, 1.0),
                                         scene_lights=[light], ambient=(0.0, 0.0, 0.0))  # fmt: skip
    color = linear8(color)  # the picture is sRGB; the quantities are linear
    starts, dirs = cam.rays()
    hit = np.isfinite(depth)
    p = starts + np.nan_to_num(depth)[..., None] * dirs
    n = p / np.linalg.norm(p, axis=-1, keepdims=True)
    if light["type"] == "SUN":
        to_light = np.broadcast_to(np.array(light["direction"]) / np.linalg.norm(light["direction"]), p.shape)
        irradiance = light["energy"]
    else:
        offset = np.array(light["position"]) - p
        to_light = offset / np.linalg.norm(offset, axis=-1, keepdims=True)
        irradiance = light["energy"] / (4 * np.pi * np.sum(offset * offset, -1))
    cos = np.maximum(np.sum(n * to_light, -1), 0)
    halfway = to_light - dirs
    halfway /= np.linalg.norm(halfway, axis=-1, keepdims=True)
    away_from_highlight = np.sum(n * halfway, -1) < 0.9
    expected = np.minimum(albedo * irradiance * cos / np.pi, 1.0)
    mask = hit & away_from_highlight
    assert mask.sum() > 500 and np.ptp(expected[mask]) > 0.3
    assert np.max(np.abs(color[..., 0][mask] / 255 - expected[mask])) < 0.02


def test_contours_of_distance_are_circles_around_the_origin(gl_renderer):
    s = Surface("x+y+z-0.3", radius=1.0, clip="box")
    cam = Camera((3.0, -2.0, 2.0), width=96, height=96)
    spacing = 0.25
    key = generator.make_key(1, None, ("contours",))
    color, depth, _ = gl_renderer.render(s, cam, key, contour_spacing=spacing, contour_axis="DISTANCE")
    color = linear8(color)  # the picture is sRGB; the quantities are linear
    starts, dirs = cam.rays()
    hit = np.isfinite(depth)
    r = np.linalg.norm(starts + np.nan_to_num(depth)[..., None] * dirs, axis=-1)
    phase = np.abs((r / spacing + 0.5) % 1.0 - 0.5)
    dark = color[..., :3].sum(-1) < 0.6 * color[hit][:, :3].sum(-1).max()
    assert np.mean(dark[hit & (phase < 0.03)]) > 0.95 and np.mean(dark[hit & (phase > 0.08)]) < 0.01
