"""Drawing through the add-on's draw code into an offscreen buffer, against independent truth."""

import os

import numpy as np
import pytest
from blender_helpers import add_surface, camera_for, hit_agreement, linear8, render

from addon.blender.surface_cache import object_key
from addon.core import presets, reference
from addon.core.compare import judge

pytestmark = pytest.mark.blender

# A skip conftest.ALLOWED_SKIPS lets through under `make test`: moderngl's EGL context and OpenGL
# Blender's (4.2) in one process clash (GL errors, then an abort when Blender frees its textures).
ONE_GL_PROCESS = "moderngl beside OpenGL Blender in one process: their GL contexts clash (runs on bpy 5.3)"

DEGREE_4_TO_12 = ["kummer", "dervish", "barth_sextic", "labs_septic", "endrass_octic", "barth_decic",
                  "sarti_dodecic"]  # fmt: skip


@pytest.mark.parametrize("name", DEGREE_4_TO_12)
def test_offscreen_draw_matches_moderngl_renderer(clean_scene, request, name):
    """Same generated core, two hosts: hit maps agree on >= 99.9% of pixels, and depths
    agree within 1e-3 relative on >= 99.9% of the pixels both hit (a few pixels at nodes and
    tangencies may pick another root: the compilers round differently). Measured at 128x128,
    llvmpipe GL against lavapipe Vulkan: hits >= 99.98%, depths >= 99.92% (Barth's decic)."""
    from addon.shadergen import generator

    bpy = clean_scene
    if bpy.app.version < (5, 0, 0):
        pytest.skip(ONE_GL_PROCESS)
    preset = presets.get(name)
    add_surface(bpy, preset=name)
    cam = camera_for(preset.radius, size=128)
    _, depth, _ = render(cam, preset.radius, preset.clip)
    surface = preset.surface()
    gl_renderer = request.getfixturevalue("gl_renderer")  # the session's: one GL context a process
    _, gl_depth, _ = gl_renderer.render(surface, cam, generator.make_key(surface.degree))
    assert hit_agreement(depth, gl_depth) >= 0.999
    both = np.isfinite(depth) & np.isfinite(gl_depth)
    close = np.abs(depth[both] - gl_depth[both]) / gl_depth[both] < 1e-3
    assert np.mean(close) >= 0.999


@pytest.mark.parametrize("name, ortho", [("torus", None), ("kummer", 3.0), ("dervish", None)])
def test_offscreen_draw_matches_float64_reference(clean_scene, name, ortho):
    bpy = clean_scene
    preset = presets.get(name)
    add_surface(bpy, preset=name)
    r = preset.radius
    cam = camera_for(r, size=128, ortho_height=ortho * r if ortho else None)
    _, depth, _ = render(cam, r, preset.clip)
    ref = reference.render(preset.surface().monomials, cam, r, preset.clip)
    verdict = judge(depth, ref, r)
    assert verdict.passes(), str(verdict)
    both = ~ref.ambiguous & np.isfinite(depth) & ref.hit
    assert np.median(np.abs(depth[both] - ref.depth[both])) / r <= 1e-4


def test_camera_inside_the_volume_sees_the_surface(clean_scene):
    bpy = clean_scene
    add_surface(bpy, preset="sphere")
    cam = camera_for(1.5, size=64, eye=(0.1, 0.05, -0.2), target=(1.0, 0.0, 0.0), fov=90)
    _, depth, _ = render(cam, 1.5)
    assert np.isfinite(depth).all(), "every ray from inside the unit sphere meets it"
    ref = reference.render(presets.get("sphere").surface().monomials, cam, 1.5)
    assert np.max(np.abs(depth - ref.depth)) < 1e-4


def _draw_mesh_plane(view, projection, z, color, size):
    """A horizontal square at height z through Blender's own shader, in the same pass."""
    import gpu
    from gpu_extras.batch import batch_for_shader
    from mathutils import Matrix

    shader = gpu.shader.from_builtin("UNIFORM_COLOR")
    coords = [(-size, -size, z), (size, -size, z), (size, size, z), (-size, size, z)]
    batch = batch_for_shader(shader, "TRIS", {"pos": coords}, indices=[(0, 1, 2), (0, 2, 3)])
    gpu.matrix.load_matrix(Matrix(view.tolist()))
    gpu.matrix.load_projection_matrix(Matrix(projection.tolist()))
    gpu.state.depth_test_set("LESS_EQUAL")
    gpu.state.depth_mask_set(True)
    shader.uniform_float("color", color)
    batch.draw(shader)
    gpu.state.depth_test_set("NONE")


def test_mesh_crossing_the_surface_hides_and_is_hidden_correctly(clean_scene):
    """A plane z = 0.3 through a sphere: each pixel shows whichever is nearer to the eye."""
    import gpu

    from addon.blender import drawing

    bpy = clean_scene
    obj = add_surface(bpy, preset="sphere")
    obj.algebraic_surface.front_color = (1.0, 0.0, 0.0, 1.0)
    obj.algebraic_surface.back_color = (1.0, 0.0, 0.0, 1.0)
    cam = camera_for(1.5, size=96, eye=(3.0, -2.5, 1.2))
    near, far = cam.clip_range(1.5)
    view, proj = cam.view_matrix(), cam.projection_matrix(near, far)
    offscreen = gpu.types.GPUOffScreen(96, 96, format="RGBA32F")
    depsgraph = bpy.context.evaluated_depsgraph_get()
    with offscreen.bind():
        fb = gpu.state.active_framebuffer_get()
        fb.clear(color=(1.0, 1.0, 1.0, 0.0), depth=1.0)
        _draw_mesh_plane(view, proj, 0.3, (0.0, 0.0, 1.0, 1.0), 1.2)
        drawing.draw_scene(depsgraph, view, proj)
        buf = fb.read_color(0, 0, 96, 96, 4, 0, "FLOAT")
    offscreen.free()
    buf.dimensions = 96 * 96 * 4
    color = np.array(buf.to_list()).reshape(96, 96, 4)[::-1]
    starts, dirs = cam.rays()
    sphere = reference.render(presets.get("sphere").surface().monomials, cam, 1.5).depth
    t_plane = (0.3 - starts[..., 2]) / dirs[..., 2]
    p = starts + t_plane[..., None] * dirs
    on_plane = (np.abs(p[..., 0]) <= 1.2) & (np.abs(p[..., 1]) <= 1.2) & (t_plane > 0)
    plane_depth = np.where(on_plane, t_plane, np.nan)
    margin = 0.02
    sphere_wins = np.isfinite(sphere) & ~(plane_depth < sphere + margin)
    plane_wins = np.isfinite(plane_depth) & ~(sphere < plane_depth + margin)
    red, blue = color[..., 0] > 0.3, (color[..., 2] > 0.5) & (color[..., 0] < 0.1)
    assert sphere_wins.sum() > 300 and plane_wins.sum() > 300
    assert np.mean(red[sphere_wins] & ~blue[sphere_wins]) > 0.995
    assert np.mean(blue[plane_wins]) > 0.995


ALL_PRESETS = sorted(presets.all_presets())


@pytest.mark.parametrize("name", ALL_PRESETS)
def test_every_preset_draws_like_the_reference_in_blender_from_three_directions(clean_scene, name):
    """The preset test's views (test_presets.preset_views) and measure, on the Blender engine."""
    from test_presets import judged, preset_views

    bpy = clean_scene
    preset = presets.get(name)
    add_surface(bpy, preset=name)
    for cam in preset_views(preset):
        _, depth, _ = render(cam, preset.radius, preset.clip)
        verdict, ok = judged(name, depth, cam)
        assert ok, (cam.eye, str(verdict))


@pytest.mark.parametrize("name", ["cayley_cubic", "kummer", "dervish", "barth_sextic", "labs_septic",
                                  "endrass_octic", "barth_decic", "sarti_dodecic"])  # fmt: skip
def test_nodes_leave_no_holes_or_speckles_in_blender_either(clean_scene, name):
    """The hard-case suite's node test (test_hard_cases.py, same limits) on the Blender engine."""
    from test_hard_cases import NODE_LIMITS, SIZE

    from addon.core.compare import isolated_wrong, wrong_pixels

    bpy = clean_scene
    preset = presets.get(name)
    add_surface(bpy, preset=name)
    cam = camera_for(preset.radius, size=SIZE)
    _, depth, _ = render(cam, preset.radius, preset.clip)
    ref = reference.render(preset.surface().monomials, cam, preset.radius, preset.clip)
    wrong = wrong_pixels(depth, ref, preset.radius)
    min_agree, max_isolated = NODE_LIMITS
    verdict = judge(depth, ref, preset.radius)
    assert verdict.passes(share=1 - min_agree), str(verdict)
    assert isolated_wrong(wrong) <= max_isolated


EFFECT_VARIANTS = [None, "lighting", "matcap", "two_sided", "shadows", "contours", "curvature",
                   "singular_glow", "clip_cap", "transparency", "aa"]  # fmt: skip


@pytest.mark.parametrize("name", EFFECT_VARIANTS)
def test_each_effect_variant_compiles_and_draws_in_blender(clean_scene, name):
    from addon.shadergen import effects

    bpy = clean_scene
    add_surface(bpy, preset="kummer")
    cam = camera_for(2.0, size=32)
    chosen = effects.normalise([name] if name else [])
    from addon.blender import headless

    _, depth, _ = headless.render_scene(cam, 1, 2.0, "sphere", chosen)
    assert np.isfinite(depth).sum() > 50


def test_matcap_effect_shows_the_selected_blender_matcap_image(clean_scene, tmp_path):
    """A user MatCap, red on its left half and green on its right, loaded as a studio light:
    the sphere's left side (view-space normals towards -x) shows the front colour times red,
    its right side times green."""
    from addon.blender import drawing, headless
    from addon.core.png import write_png

    bpy = clean_scene
    image = np.zeros((32, 32, 4), np.uint8)
    image[..., 3] = 255
    image[:, :16, 0] = 255
    image[:, 16:, 1] = 255
    write_png(str(tmp_path / "halves.png"), image)
    light = bpy.context.preferences.studio_lights.load(str(tmp_path / "halves.png"), "MATCAP")
    try:
        path = drawing.matcap_path(light.name)
        assert path is not None
        obj = add_surface(bpy, preset="sphere")
        obj.algebraic_surface.front_color = (0.9, 0.8, 0.7, 1.0)
        radius = presets.get("sphere").radius
        cam = camera_for(radius, size=33)
        color, depth, _ = headless.render_scene(cam, 1, radius, "sphere", ("matcap",), matcap=path)
    finally:
        bpy.context.preferences.studio_lights.remove(light)
    color = linear8(color)  # the picture is sRGB; the MatCap lookup is linear
    left, right = color[16, 16 - 6, :3] / 255, color[16, 16 + 6, :3] / 255
    assert np.isfinite(depth[16, 10]) and np.isfinite(depth[16, 22])
    assert np.all(np.abs(left - [0.9, 0.0, 0.0]) < 0.03), left
    assert np.all(np.abs(right - [0.0, 0.8, 0.0]) < 0.03), right


def test_viewport_handler_draws_with_the_regions_matrices_and_the_views_shading(clean_scene):
    """draw_view is what the POST_VIEW handler runs. A real viewport needs a window, so the
    region and the space are stand-ins here: the view and window matrices of the contract
    camera, Solid shading with a MatCap. Same hits as the headless engine; MatCap chosen."""
    from types import SimpleNamespace

    import gpu
    from mathutils import Matrix

    from addon.blender import drawing, headless

    bpy = clean_scene
    obj = add_surface(bpy, preset="kummer")
    cam = camera_for(2.0, size=48)
    near, far = cam.clip_range(2.0)
    _, want, _ = headless.render_scene(cam, 1, 2.0, "sphere")
    matcap = os.path.basename(drawing.any_matcap_path())
    shading = SimpleNamespace(type="SOLID", light="MATCAP", studio_light=matcap, show_shadows=False,
                              show_xray=False, xray_alpha=0.5)  # fmt: skip
    region = SimpleNamespace(view_matrix=Matrix(cam.view_matrix().tolist()),
                             window_matrix=Matrix(cam.projection_matrix(near, far).tolist()))  # fmt: skip
    context = SimpleNamespace(region_data=region, space_data=SimpleNamespace(shading=shading),
                              scene=bpy.context.scene,
                              evaluated_depsgraph_get=bpy.context.evaluated_depsgraph_get)  # fmt: skip
    offscreen = gpu.types.GPUOffScreen(48, 48, format="RGBA32F")
    try:
        with offscreen.bind():
            fb = gpu.state.active_framebuffer_get()
            fb.clear(color=(0.0, 0.0, 0.0, 0.0), depth=1.0)
            assert drawing.draw_view(context) == 1
            data = headless._read(fb, 48, 48)
    finally:
        offscreen.free()
    assert set(drawing.state().effect_reasons[object_key(obj)]) == {"matcap", "two_sided"}
    assert np.mean((data[..., 3] > 0) == np.isfinite(want)) > 0.999


def test_viewport_state_selects_effects_and_records_why(clean_scene):
    from addon.blender import drawing

    bpy = clean_scene
    obj = add_surface(bpy, preset="kummer")
    obj.algebraic_surface.show_contours = True
    cam = camera_for(2.0, size=16)
    near, far = cam.clip_range(2.0)
    import gpu

    offscreen = gpu.types.GPUOffScreen(16, 16, format="RGBA32F")
    with offscreen.bind():
        state = {"shading": "SOLID", "light": "FLAT", "show_shadows": False, "scene_lights": 0}
        drawing.draw_scene(bpy.context.evaluated_depsgraph_get(), cam.view_matrix(),
                           cam.projection_matrix(near, far), state_of_view=state)  # fmt: skip
    offscreen.free()
    reasons = drawing.state().effect_reasons[object_key(obj)]
    assert set(reasons) == {"contours", "two_sided"} and "Contours" in reasons["contours"]


def test_scene_lights_of_the_blend_file_light_the_surface(clean_scene):
    """Material Preview / Rendered: a sun from +x lights the +x side; the far side gets only
    the world colour (black here)."""
    from addon.blender import drawing, headless

    bpy = clean_scene
    add_surface(bpy, preset="sphere")
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.rotation_euler = (0.0, 1.5707963, 0.0)  # local +Z turned to world +X
    bpy.context.collection.objects.link(sun)
    bpy.context.view_layer.update()
    lighting = drawing.scene_lighting(bpy.context.evaluated_depsgraph_get(), bpy.context.scene)
    lighting["ambient"] = (0.0, 0.0, 0.0)
    assert lighting["scene_lights"][0]["type"] == "SUN"
    assert np.allclose(lighting["scene_lights"][0]["direction"], (1, 0, 0), atol=1e-6)
    cam = camera_for(1.5, size=48, eye=(0.0, -4.0, 0.0))
    color, depth, _ = headless.render_scene(cam, 1, 1.5, "sphere", ("lighting",), lighting)
    row = color[24, :, 0].astype(int)
    hits = np.nonzero(np.isfinite(depth[24]))[0]
    left, right = row[hits[: len(hits) // 4]], row[hits[-len(hits) // 4 :]]
    assert right.mean() > 40 and left.max() < 10  # red albedo 0.35: at most 0.35 * 3 / pi = 85/255


@pytest.mark.blender
@pytest.mark.parametrize("view", ["outside", "inside"])
def test_close_sheets_at_degree_24_on_the_blender_engine(clean_scene, view):
    """The add-on's own draw code: its uniform block and the residuals' texture coef_low in
    Blender's GPU module (Vulkan on bpy 5.3, OpenGL on 4.2); shaded from the side where f > 0
    (the front colour, red above blue) as test_high_degree's moderngl test."""
    from test_high_degree import camera, judged, spheres

    from addon.blender.surface_cache import surface_for

    obj = add_surface(clean_scene, equation=spheres(12).equation)
    surface = surface_for(obj.algebraic_surface)
    assert surface.degree == 24
    cam = camera(view)
    color, depth, _ = render(cam, surface.radius, surface.clip)
    verdict = judged(depth, surface, cam)
    assert verdict.common > 64 * 64 / 8
    assert verdict.passes(tail=1e-3), str(verdict)
    hits = np.isfinite(depth)
    back = color[..., 2].astype(float) > color[..., 0].astype(float)
    assert np.mean(back[hits]) < 0.01, np.mean(back[hits])


def test_a_gpu_without_double_in_shaders_draws_degree_19_and_up_in_single_precision(clean_scene):
    """Metal has no double: where the double path fails to compile, the session falls back to
    single precision (the frustum form), says so once, and the surface is still drawn."""
    from test_high_degree import camera, spheres

    from addon.blender import drawing
    from addon.shadergen import generator

    obj = add_surface(clean_scene, equation=spheres(10).equation)
    st = drawing.state()
    real = st.cache._compile

    def no_double(key):
        if generator.double_precision(key):
            raise RuntimeError("shader compile failed: double")
        return real(key)

    st.cache._compile = no_double
    try:
        _, depth, _ = render(camera("outside"), obj.algebraic_surface.radius)
        single_only, errors = st.single_only, dict(st.errors)
        programs = list(st.cache._programs)
    finally:
        st.cache._compile = real
        st.single_only = False  # the rest of the session has double again
    assert single_only and not errors and np.isfinite(depth).sum() > 64 * 64 / 8
    assert programs and all(not generator.double_precision(k) for k in programs)
