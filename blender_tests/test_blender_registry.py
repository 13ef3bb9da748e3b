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
