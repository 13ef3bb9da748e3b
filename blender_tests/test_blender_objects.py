"""Surface objects in Blender: presets, properties, edits, errors, save/reload."""

import numpy as np
import pytest
from blender_helpers import add_surface, camera_for, hit_agreement, render

from addon.core import presets, reference
from addon.core.camera import Camera
from addon.core.surface import Surface

pytestmark = pytest.mark.blender


def test_every_preset_adds_an_object_with_its_degree_and_volume(clean_scene):
    bpy = clean_scene
    for preset in presets.all_presets().values():
        obj = add_surface(bpy, preset=preset.name)
        props = obj.algebraic_surface
        assert props.error == "", preset.name
        assert props.degree == preset.degree, preset.name
        assert props.radius == pytest.approx(preset.radius)
        assert props.clip == preset.clip.upper()
        assert {p.name: p.value for p in props.params} == pytest.approx(preset.param_values())
        assert obj.empty_display_size == pytest.approx(preset.radius)


def test_add_from_equation_and_read_only_fields(clean_scene):
    bpy = clean_scene
    obj = add_surface(bpy, equation="x^2+y^2+z^2-a^2")
    props = obj.algebraic_surface
    assert props.degree == 2 and props.error == ""
    assert [p.name for p in props.params] == ["a"]
    with pytest.raises((AttributeError, TypeError)):
        props.degree = 7
    with pytest.raises((AttributeError, TypeError)):
        props.error = "x"


def test_bad_operator_input_is_reported_and_adds_nothing(clean_scene):
    bpy = clean_scene
    before = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="equation"):
        bpy.ops.object.algebraic_surface_add(equation="x^2+")
    with pytest.raises(RuntimeError, match="unknown preset"):
        bpy.ops.object.algebraic_surface_add(preset="no_such_surface")
    assert len(bpy.data.objects) == before


def test_bad_equation_keeps_the_last_surface_drawn_and_fills_error(clean_scene):
    bpy = clean_scene
    obj = add_surface(bpy, preset="torus")
    cam = camera_for(2.0)
    _, before, _ = render(cam, 2.0)
    obj.algebraic_surface.equation = "(x^2+y^2+z^2+R0^2-r^2)^2-4*R0^2*(x^2+"
    assert "column" in obj.algebraic_surface.error
    assert obj.algebraic_surface.degree == 4
    _, after, _ = render(cam, 2.0)
    np.testing.assert_array_equal(np.isfinite(before), np.isfinite(after))
    obj.algebraic_surface.equation = "x^2+y^2+z^2-1"
    assert obj.algebraic_surface.error == "" and obj.algebraic_surface.degree == 2


def test_equation_edit_recompiles_once_and_parameter_edit_only_updates(clean_scene):
    from addon.blender import drawing

    bpy = clean_scene
    obj = add_surface(bpy, preset="kummer")
    cam = camera_for(2.0)
    render(cam, 2.0)
    cache = drawing.state().cache
    count = cache.compile_count
    _, first, _ = render(cam, 2.0)
    assert cache.compile_count == count
    obj.algebraic_surface.params["mu"].value = 1.2
    _, second, _ = render(cam, 2.0)
    assert cache.compile_count == count, "a parameter edit must not recompile"
    assert hit_agreement(first, second) < 0.99, "the picture must change"
    obj.algebraic_surface.coefficients[0].value *= 3.0
    assert obj.algebraic_surface.use_coefficients
    _, third, _ = render(cam, 2.0)
    assert cache.compile_count == count, "a coefficient edit must not recompile"
    assert hit_agreement(second, third) < 0.999
    obj.algebraic_surface.equation = "x^6+y^6+z^6-1"
    render(cam, 2.0)
    assert cache.compile_count == count + 1


def test_edited_coefficients_draw_the_edited_polynomial(clean_scene):
    bpy = clean_scene
    obj = add_surface(bpy, equation="x^2+y^2+z^2-1")
    props = obj.algebraic_surface
    props.radius = 1.5
    for c in props.coefficients:
        if (c.i, c.j, c.k) == (0, 0, 0):
            c.value = -0.25  # sphere of radius 0.5
    cam = camera_for(1.5)
    _, depth, _ = render(cam, 1.5)
    truth = reference.render(Surface("x^2+y^2+z^2-0.25").monomials, cam, 1.5)
    assert hit_agreement(depth, truth.depth) > 0.995


def test_save_and_reload_draws_the_same_pixels(clean_scene, tmp_path):
    bpy = clean_scene
    obj = add_surface(bpy, preset="dervish")
    name = obj.name
    obj.rotation_euler = (0.3, 0.2, 0.1)
    cam = camera_for(3.8)
    color, depth, _ = render(cam, 3.8)
    path = str(tmp_path / "surface.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=path)
    props = bpy.data.objects[name].algebraic_surface
    assert props.is_surface and props.degree == 5
    color2, depth2, _ = render(cam, 3.8)
    np.testing.assert_array_equal(color, color2)
    np.testing.assert_array_equal(np.isfinite(depth), np.isfinite(depth2))


def test_duplicate_is_an_independent_copy(clean_scene):
    bpy = clean_scene
    obj = add_surface(bpy, preset="sphere")
    copy = obj.copy()
    bpy.context.collection.objects.link(copy)
    copy.algebraic_surface.equation = "x^4+y^4+z^4-1"
    assert obj.algebraic_surface.degree == 2 and copy.algebraic_surface.degree == 4


def test_object_transform_moves_and_scales_the_surface(clean_scene):
    bpy = clean_scene
    obj = add_surface(bpy, equation="x^2+y^2+z^2-1")
    obj.algebraic_surface.radius = 1.2
    obj.location = (0.5, 0.0, 0.0)
    obj.scale = (2.0, 2.0, 2.0)
    bpy.context.view_layer.update()
    cam = camera_for(3.0, eye=(8.0, -5.0, 5.0))
    _, depth, _ = render(cam, 3.0)
    truth = reference.render(Surface("(x-0.5)^2+y^2+z^2-4").monomials, cam, 2.4 * 1.0001)
    # the volume moved with the object: compare where the shifted sphere of radius 2.4 is
    both = np.isfinite(depth) & truth.hit
    assert hit_agreement(depth, truth.depth) > 0.99
    assert np.median(np.abs(depth[both] - truth.depth[both])) < 1e-3


def test_several_surfaces_of_different_degrees_all_draw(clean_scene):
    from addon.blender import drawing

    bpy = clean_scene
    a = add_surface(bpy, preset="sphere")
    b = add_surface(bpy, preset="kummer")
    a.location = (-2.5, 0, 0)
    b.location = (2.5, 0, 0)
    bpy.context.view_layer.update()
    cam = camera_for(4.0, size=64)
    _, depth, _ = render(cam, 4.0)
    assert np.isfinite(depth[:, :32]).sum() > 50 and np.isfinite(depth[:, 32:]).sum() > 50
    degrees = {k.degree for k in drawing.state().cache.compile_ms}
    assert {2, 4} <= degrees


def test_collection_instances_draw_every_instance(clean_scene):
    bpy = clean_scene
    obj = add_surface(bpy, preset="sphere")
    coll = bpy.data.collections.new("surfaces")
    bpy.context.scene.collection.children.link(coll)
    bpy.context.scene.collection.objects.unlink(obj)
    coll.objects.link(obj)
    bpy.context.view_layer.layer_collection.children["surfaces"].exclude = True
    for x in (-3.0, 3.0):
        inst = bpy.data.objects.new("instance", None)
        inst.instance_type = "COLLECTION"
        inst.instance_collection = coll
        inst.location = (x, 0, 0)
        bpy.context.scene.collection.objects.link(inst)
    bpy.context.view_layer.update()
    cam = camera_for(4.0, size=64, eye=(0.0, -14.0, 0.0))
    _, depth, _ = render(cam, 4.0)
    left, right = np.isfinite(depth[:, :32]).sum(), np.isfinite(depth[:, 32:]).sum()
    assert left > 30 and right > 30
    assert not np.isfinite(depth[:, 30:34]).any(), "nothing drawn at the excluded original"


def test_a_parameter_drag_compiles_nothing_and_uploads_one_block_and_form_a_step(clean_scene):
    """Ten steps of dragging Kummer's mu, seen from inside the volume (the frustum form is
    drawn): no compile, the uniform buffer updated in place (one object throughout), one new
    frustum texture a step (the form follows the coefficients) and none for a redraw of a still
    view."""
    from addon.blender import drawing

    bpy = clean_scene
    obj = add_surface(bpy, preset="kummer")
    r = obj.algebraic_surface.radius
    cam = Camera((0.3 * r, -0.2 * r, 0.25 * r), target=(r, 0.1, 0.0), fov=80, width=48, height=48)
    render(cam, r)
    st = drawing.state()
    (ident,) = st.ubos
    compiles, ubo = st.cache.compile_count, st.ubos[ident][1]
    textures = [st.frustum_textures[ident][1]]
    for step in range(10):
        obj.algebraic_surface.params["mu"].value = 1.5 + 0.02 * (step + 1)
        render(cam, r)
        textures.append(st.frustum_textures[ident][1])
    assert st.cache.compile_count == compiles
    assert st.ubos[ident][1] is ubo
    assert len({id(t) for t in textures}) == 11
    render(cam, r)
    assert st.frustum_textures[ident][1] is textures[-1]
