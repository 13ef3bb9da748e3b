"""Object → Convert → Algebraic Surface to Mesh, live meshes in F12 and animation renders, and
the exported files: judged against the core's exact mesh, the ray caster's pixels from the same
camera, and Blender's own importers."""

import gc

import numpy as np
import pytest
from blender_helpers import add_surface, camera_of

from addon.core import mesh as core_mesh

pytestmark = pytest.mark.blender

SIZE = 128


def _bake(bpy, **options):
    assert bpy.ops.object.algebraic_surface_to_mesh(**options) == {"FINISHED"}
    return next(o for o in bpy.data.objects if o.type == "MESH")


def test_to_mesh_makes_a_smooth_mesh_on_the_surface_linked_to_it(clean_scene):
    bpy = clean_scene
    surface_obj = add_surface(bpy, preset="kummer")
    surface_obj.location = (1.0, 2.0, 0.5)
    obj = _bake(bpy, resolution=48, solid=True)
    core = core_mesh.bake(surface_obj.algebraic_surface.surface(), 48, True)
    me = obj.data
    assert (len(me.vertices), len(me.polygons)) == (len(core.vertices), len(core.triangles))
    assert obj.algebraic_bake.source == surface_obj and obj.algebraic_bake.solid
    assert np.allclose(np.array(obj.matrix_world), np.array(surface_obj.matrix_world))
    co = np.array([v.co for v in me.vertices])
    assert np.max(np.abs(co - core.vertices)) <= 2.5e-7 * 2.0  # float32 of the float64 mesh (R = 2)
    assert np.array_equal(np.array([tuple(p.vertices) for p in me.polygons]), core.triangles)
    assert all(p.use_smooth for p in me.polygons)
    normals = np.array([n.vector for n in me.corner_normals]) if hasattr(me, "corner_normals") else None
    if normals is not None:  # custom normals: the exact gradient, not the faces'
        cosine = np.einsum("ij,ij->i", normals, core.normals.reshape(-1, 3))
        assert cosine.min() > 0.9999  # within 0.8 degrees (Blender packs custom normals; measured 0.12)
        if hasattr(bpy.types, "GeometryNodeSetMeshNormal"):  # 4.5's free normals: stored as given
            assert np.max(np.abs(normals - core.normals.reshape(-1, 3))) == 0.0
    surface_mat, cap_mat = me.materials
    mix = surface_mat.node_tree.nodes["Algebraic Front/Back"]
    assert tuple(mix.inputs["A"].default_value) == pytest.approx(
        tuple(surface_obj.algebraic_surface.front_color)
    )
    assert tuple(mix.inputs["B"].default_value) == pytest.approx(
        tuple(surface_obj.algebraic_surface.back_color)
    )
    assert mix.inputs["Factor"].links[0].from_socket.name == "Backfacing"
    caps = np.array([p.material_index for p in me.polygons])
    assert np.array_equal(caps, core.cap.astype(int))
    assert gc.isenabled()  # paused while the normals' lists were made (before 4.5), not left off


def test_baking_again_replaces_the_mesh_of_the_same_object(clean_scene):
    bpy = clean_scene
    surface_obj = add_surface(bpy, preset="cayley_cubic")
    first = _bake(bpy, resolution=24)
    faces = len(first.data.polygons)
    bpy.context.view_layer.objects.active = first  # from the mesh: its surface is baked again
    assert bpy.ops.object.algebraic_surface_to_mesh(resolution=48) == {"FINISHED"}
    meshes = [o for o in bpy.data.objects if o.type == "MESH"]
    assert meshes == [first] and len(first.data.polygons) > 2 * faces
    assert first.algebraic_bake.source == surface_obj


def test_a_bad_surface_is_refused_and_nothing_is_made(clean_scene):
    bpy = clean_scene
    add_surface(bpy, equation="x^2+y^2+z^2-100")
    with pytest.raises(RuntimeError, match="does not meet the view volume"):
        bpy.ops.object.algebraic_surface_to_mesh(resolution=16)
    assert not [o for o in bpy.data.objects if o.type == "MESH"]


def _scene_camera(bpy):
    from mathutils import Vector

    scene = bpy.context.scene
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(cam)
    cam.data.sensor_fit = "VERTICAL"
    cam.data.clip_start, cam.data.clip_end = 0.1, 100.0
    cam.location = (5.0, -4.0, 3.5)
    cam.rotation_euler = (-Vector(cam.location)).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x = scene.render.resolution_y = SIZE
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = True
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGBA"
    return cam


def _coverage(bpy, path):
    image = bpy.data.images.load(str(path))
    alpha = np.array(image.pixels[:]).reshape(SIZE, SIZE, 4)[::-1, :, 3]
    bpy.data.images.remove(image)
    return alpha > 0.5


def _ray_cast_coverage(bpy, cam, surface_obj):
    from addon.blender import headless

    bpy.context.view_layer.update()
    props = surface_obj.algebraic_surface
    _, distance, _ = headless.render_scene(camera_of(cam, SIZE), 1, props.radius, props.clip.lower())
    return np.isfinite(distance)


def iou(a, b):
    return np.sum(a & b) / np.sum(a | b)


def test_f12_renders_a_live_surface_where_the_ray_caster_draws_it(clean_scene, tmp_path):
    bpy = clean_scene
    surface_obj = add_surface(bpy, preset="kummer")
    cam = _scene_camera(bpy)
    obj = _bake(bpy, resolution=96, live=True)
    assert obj.hide_viewport and not obj.hide_render and obj.parent == surface_obj
    bpy.context.scene.render.filepath = str(tmp_path / "f12.png")
    bpy.ops.render.render(write_still=True)
    rendered = _coverage(bpy, tmp_path / "f12.png")
    ray_cast = _ray_cast_coverage(bpy, cam, surface_obj)
    assert ray_cast.mean() > 0.1
    assert iou(rendered, ray_cast) >= 0.98


def _render_frames(bpy, tmp_path, first=1, last=24):
    """An animation render of frames first and last; their coverage, rendered."""
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end, scene.frame_step = first, last, max(last - first, 1)
    scene.render.filepath = str(tmp_path / "frame_")
    bpy.ops.render.render(animation=True)
    return {frame: _coverage(bpy, tmp_path / f"frame_{frame:04d}.png") for frame in (first, last)}


def _assert_frames_as_ray_cast(bpy, cam, surface_obj, rendered):
    """Each rendered frame covers the ray caster's pixels at that frame, and the frames differ as
    the ray caster's do."""
    scene, ray_cast = bpy.context.scene, {}
    for frame in rendered:
        scene.frame_set(frame)
        ray_cast[frame] = _ray_cast_coverage(bpy, cam, surface_obj)
        covered = (frame, rendered[frame].sum(), ray_cast[frame].sum())
        assert iou(rendered[frame], ray_cast[frame]) >= 0.98, covered
    first, last = sorted(rendered)
    assert iou(ray_cast[first], ray_cast[last]) < 0.9  # the frames differ ...
    changed, expected = rendered[first] != rendered[last], ray_cast[first] != ray_cast[last]
    assert iou(changed, expected) >= 0.9  # ... as the ray caster's do (measured 0.97 on 4.2, 0.99 on 5.3)


def _key(param, frames_values):
    for frame, value in frames_values:
        param.value = value
        param.keyframe_insert("value", frame=frame)


def test_an_animation_render_rebuilds_the_live_mesh_for_each_frame(clean_scene, tmp_path):
    bpy = clean_scene
    surface_obj = add_surface(bpy, preset="kummer")
    cam = _scene_camera(bpy)
    _key(surface_obj.algebraic_surface.params[0], ((1, 1.1), (24, 1.65)))
    bpy.context.scene.frame_set(12)  # the mesh is baked at frame 12's value: neither rendered frame
    _bake(bpy, resolution=96, live=True)
    _assert_frames_as_ray_cast(bpy, cam, surface_obj, _render_frames(bpy, tmp_path))


def test_an_animation_render_shows_no_mesh_while_the_surface_is_out_of_the_volume(clean_scene, tmp_path):
    """A sphere keyed to grow out of the unit ball and back: the frame between has no surface,
    in the ray caster's picture and in the render (not the last frame's mesh)."""
    bpy = clean_scene
    surface_obj = add_surface(bpy, equation="x^2+y^2+z^2-a^2")
    cam = _scene_camera(bpy)
    _key(surface_obj.algebraic_surface.params[0], ((1, 0.7), (12, 3.0), (23, 0.9)))
    bpy.context.scene.frame_set(1)
    _bake(bpy, resolution=32, live=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end, scene.frame_step = 1, 23, 11
    scene.render.filepath = str(tmp_path / "frame_")
    bpy.ops.render.render(animation=True)
    for frame in (1, 12, 23):
        rendered = _coverage(bpy, tmp_path / f"frame_{frame:04d}.png")
        scene.frame_set(frame)
        ray_cast = _ray_cast_coverage(bpy, cam, surface_obj)
        if frame == 12:
            assert not rendered.any() and not ray_cast.any()
        else:
            assert ray_cast.mean() > 0.02 and iou(rendered, ray_cast) >= 0.95, frame


@pytest.mark.parametrize("engine", ["BLENDER_WORKBENCH", "CYCLES"])
def test_an_animation_render_follows_a_driven_parameter(clean_scene, tmp_path, engine):
    """A driver (here on the frame) is evaluated by Blender for the frame being rendered."""
    bpy = clean_scene
    surface_obj = add_surface(bpy, preset="kummer")
    cam = _scene_camera(bpy)
    scene = bpy.context.scene
    scene.render.engine = engine
    if engine == "CYCLES":
        scene.cycles.device, scene.cycles.samples = "CPU", 4
    curve = surface_obj.driver_add(surface_obj.algebraic_surface.params[0].path_from_id("value"))
    curve.driver.type = "SCRIPTED"
    curve.driver.expression = "1.1 + 0.55 * (frame - 1) / 23"
    bpy.context.scene.frame_set(12)
    _bake(bpy, resolution=96, live=True)
    _assert_frames_as_ray_cast(bpy, cam, surface_obj, _render_frames(bpy, tmp_path))


def test_an_animation_render_follows_a_parameter_keyed_in_an_nla_strip(clean_scene, tmp_path):
    """Keys pushed down into an NLA strip (the object has no active action left)."""
    bpy = clean_scene
    surface_obj = add_surface(bpy, preset="kummer")
    cam = _scene_camera(bpy)
    _key(surface_obj.algebraic_surface.params[0], ((1, 1.1), (24, 1.65)))
    _push_down(surface_obj)
    bpy.context.scene.frame_set(12)
    _bake(bpy, resolution=96, live=True)
    _assert_frames_as_ray_cast(bpy, cam, surface_obj, _render_frames(bpy, tmp_path))


@pytest.mark.parametrize("suffix", [".obj", ".stl", ".ply"])
def test_exported_meshes_import_back_with_the_same_triangles(clean_scene, tmp_path, suffix):
    bpy = clean_scene
    from addon.blender import export
    from addon.core import presets
    from addon.core.surface import Surface

    p = presets.get("barth_sextic")
    mesh = core_mesh.bake(Surface(p.equation, p.param_values(), p.radius, p.clip), 32, solid=True)
    path = tmp_path / f"barth{suffix}"
    export.write(mesh, path)
    importer = {".obj": bpy.ops.wm.obj_import, ".stl": bpy.ops.wm.stl_import, ".ply": bpy.ops.wm.ply_import}[
        suffix
    ]
    importer(filepath=str(path), forward_axis="Y", up_axis="Z")
    imported = next(o for o in bpy.context.selected_objects if o.type == "MESH")
    me = imported.data
    co = np.array([v.co for v in me.vertices])
    faces = np.array([tuple(p.vertices) for p in me.polygons])
    assert len(faces) == len(mesh.triangles)
    ours = np.sort(np.sort(mesh.vertices[mesh.triangles].reshape(len(faces), -1), axis=1), axis=0)
    theirs = np.sort(np.sort(co[faces].reshape(len(faces), -1), axis=1), axis=0)
    assert np.max(np.abs(ours - theirs)) <= 2e-6 * p.radius * (10 if suffix == ".obj" else 1)


def test_the_operator_is_in_object_convert_with_a_tooltip(clean_scene):
    bpy = clean_scene
    from addon.blender import operators

    draw_funcs = getattr(bpy.types.VIEW3D_MT_object_convert.draw, "_draw_funcs", [])
    assert operators.menu_convert in draw_funcs
    rna = bpy.ops.object.algebraic_surface_to_mesh.get_rna_type()
    assert "mesh" in rna.description.lower()
    for name in ("resolution", "solid", "live"):
        assert rna.properties[name].description, name


def test_a_saved_file_reopened_renders_its_live_surface_frame_by_frame(clean_scene, tmp_path):
    """What a farm worker does (`blender -b file.blend -a` with the extension installed): open
    the file, render the animation; the live mesh follows the keyed parameter."""
    bpy = clean_scene
    surface_obj = add_surface(bpy, preset="kummer")
    _scene_camera(bpy)
    param = surface_obj.algebraic_surface.params[0]
    for frame, value in ((1, 1.1), (24, 1.65)):
        param.value = value
        param.keyframe_insert("value", frame=frame)
    bpy.context.scene.frame_set(1)
    _bake(bpy, resolution=64, live=True)
    path = tmp_path / "farm.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=str(path))
    scene = bpy.context.scene
    scene.frame_start = scene.frame_end = 24
    scene.render.filepath = str(tmp_path / "farm_")
    bpy.ops.render.render(animation=True)
    rendered = _coverage(bpy, tmp_path / "farm_0024.png")
    scene.frame_set(24)
    surface_obj = next(o for o in bpy.data.objects if o.algebraic_surface.is_surface)  # the file's
    assert iou(rendered, _ray_cast_coverage(bpy, scene.camera, surface_obj)) >= 0.98


def _push_down(obj):
    """The object's keys moved into an NLA strip; no active action is left."""
    anim = obj.animation_data
    action = anim.action
    anim.nla_tracks.new().strips.new("keys", 1, action)
    anim.action = None


@pytest.mark.parametrize("keys_in", ["action", "nla_strip"])
def test_a_live_render_follows_a_parameter_s_keys_after_an_equation_edit_moved_it(
    clean_scene, tmp_path, keys_in
):
    """After the edit "r" has another index; its curve (in the active action or an NLA strip)
    follows it by name (animation.py)."""
    bpy = clean_scene
    surface_obj = add_surface(bpy, equation="r*x^2+y^2+z^2-1")
    cam = _scene_camera(bpy)
    props = surface_obj.algebraic_surface
    _key(props.params["r"], ((1, 1.5), (24, 6.0)))
    if keys_in == "nla_strip":
        _push_down(surface_obj)
    props.equation = "a*x^2+r*y^2+z^2-1"
    assert [p.name for p in props.params] == ["a", "r"]
    scene = bpy.context.scene
    for frame, r in ((1, 1.5), (24, 6.0)):  # the keyed values, where the user put them
        scene.frame_set(frame)
        assert (props.params["a"].value, props.params["r"].value) == pytest.approx((1.0, r))
    scene.frame_set(12)
    _bake(bpy, resolution=64, live=True)
    _assert_frames_as_ray_cast(bpy, cam, surface_obj, _render_frames(bpy, tmp_path))


@pytest.mark.parametrize("resolution", [32, 48])
def test_every_corner_of_a_baked_mesh_shades_with_the_gradient_in_blender(clean_scene, resolution):
    """Endraß's octic has sheets close together: moved along the gradient, crossings folded
    triangles over, and where a vertex's triangles cancelled Blender gave its corners a zero
    normal (28 and 56 corners at N = 32 and 48) — dark specks in every render."""
    bpy = clean_scene
    surface_obj = add_surface(bpy, preset="endrass_octic")
    me = _bake(bpy, resolution=resolution).data
    if not hasattr(me, "corner_normals"):
        pytest.skip("corner_normals is Blender 4.1's")
    core = core_mesh.bake(surface_obj.algebraic_surface.surface(), resolution)
    normals = np.array([n.vector for n in me.corner_normals])
    assert np.all(np.linalg.norm(normals, axis=1) > 0.99)
    assert np.einsum("ij,ij->i", normals, core.normals.reshape(-1, 3)).min() > 0.999
