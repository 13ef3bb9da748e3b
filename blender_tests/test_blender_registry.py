"""The draw handler's cost when a file has no surface: a count check, no walk over instances."""

import pytest
from blender_helpers import add_surface

pytestmark = pytest.mark.blender


class _View:
    """Enough of a 3D viewport's context for the draw handler to start."""

    region_data = object()


def test_the_registry_follows_surfaces_as_they_come_and_go(clean_scene):
    bpy = clean_scene
    from addon.blender import registry

    for n in range(300):
        bpy.context.scene.collection.objects.link(bpy.data.objects.new(f"empty {n}", None))
    bpy.context.view_layer.update()
    assert not registry.any_surfaces()
    surface = add_surface(bpy, preset="sphere")
    bpy.context.view_layer.update()
    assert registry.any_surfaces()
    bpy.data.objects.remove(surface)
    bpy.context.view_layer.update()
    assert not registry.any_surfaces()
    plain = bpy.data.objects["empty 7"]
    plain.algebraic_surface.is_surface = True  # made a surface in place: no object added
    bpy.context.view_layer.update()
    assert registry.any_surfaces()
    plain.algebraic_surface.is_surface = False
    bpy.context.view_layer.update()
    assert not registry.any_surfaces()


def test_without_surfaces_the_draw_handler_walks_nothing(clean_scene, monkeypatch):
    bpy = clean_scene
    from addon.blender import drawing

    for n in range(100):
        bpy.context.scene.collection.objects.link(bpy.data.objects.new(f"empty {n}", None))
    walked = []
    monkeypatch.setattr(drawing, "surface_instances", lambda *a, **k: walked.append(1) or iter(()))
    assert drawing.draw_view(_View()) == 0
    assert walked == []


def test_with_surfaces_and_no_instancer_only_the_surfaces_are_visited(clean_scene):
    bpy = clean_scene
    from addon.blender import drawing, registry

    for n in range(200):
        bpy.context.scene.collection.objects.link(bpy.data.objects.new(f"empty {n}", None))
    shown = add_surface(bpy, preset="sphere")
    orphan = bpy.data.objects.new("not in the scene", None)  # in the file, in no scene
    orphan.algebraic_surface.is_surface = True
    hidden_collection = bpy.data.collections.new("excluded")
    bpy.context.scene.collection.children.link(hidden_collection)
    hidden = bpy.data.objects.new("in an excluded collection", None)
    hidden_collection.objects.link(hidden)
    hidden.algebraic_surface.is_surface = True
    bpy.context.view_layer.layer_collection.children["excluded"].exclude = True
    bpy.context.view_layer.update()
    assert registry.surface_objects() is not None and len(registry.surface_objects()) == 3
    depsgraph = bpy.context.evaluated_depsgraph_get()
    drawn = [obj.original for _, obj, _, _ in drawing.surface_instances(depsgraph)]
    assert drawn == [shown]
    holder = bpy.data.objects.new("holder", None)  # an instancer: back to walking the instances
    holder.instance_type = "COLLECTION"
    bpy.context.scene.collection.objects.link(holder)
    bpy.context.view_layer.update()
    assert registry.surface_objects() is None
    assert [
        obj.original for _, obj, _, _ in drawing.surface_instances(bpy.context.evaluated_depsgraph_get())
    ] == [shown]
