"""The first ten minutes in Blender (#15): squared factors refused everywhere with one message,
the add operator starting afresh on every call, each preset's own tooltip."""

import pytest
from blender_helpers import add_surface

from addon.core import presets

pytestmark = pytest.mark.blender

REPEATED = "repeated factor"


def test_a_squared_factor_typed_in_the_panel_is_an_error_and_the_last_surface_stays(clean_scene):
    bpy = clean_scene
    props = add_surface(bpy, equation="x^2+y^2+z^2-1").algebraic_surface
    props.equation = "(x^2+y^2-0.2)^2"
    assert REPEATED in props.error
    assert props.degree == 2 and props.valid_equation == "x^2+y^2+z^2-1"


def test_a_parameter_that_squares_the_polynomial_is_an_error(clean_scene):
    bpy = clean_scene
    props = add_surface(bpy, equation="(x^2+y^2-0.2)^2+b*z").algebraic_surface
    assert props.error == "" and props.degree == 4
    props.params["b"].value = 0.0
    assert REPEATED in props.error
    props.params["b"].value = 0.5
    assert props.error == ""


def test_the_add_operator_refuses_a_squared_factor_and_adds_nothing(clean_scene):
    bpy = clean_scene
    before = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match=REPEATED):
        bpy.ops.object.algebraic_surface_add(equation="(x^2+y^2+z^2-1)^2")
    assert len(bpy.data.objects) == before


def test_the_add_operator_does_not_remember_the_last_preset(clean_scene):
    """Blender fills an operator's unset properties from its last call when it runs from the UI,
    except those marked SKIP_SAVE (Blender's documented rule; a background call never stores
    them, so the flag is what can be checked here). The preset field suggests presets."""
    bpy = clean_scene
    rna = bpy.ops.object.algebraic_surface_add.get_rna_type()
    assert rna.properties["preset"].is_skip_save and rna.properties["equation"].is_skip_save
    add = bpy.ops.object.algebraic_surface_add
    add(preset="dervish")
    add(equation="x^2+y^2-0.3")
    assert bpy.context.active_object.algebraic_surface.equation == "x^2+y^2-0.3"
    from addon.blender.operators import _preset_search

    assert "dervish" in _preset_search(None, bpy.context, "derv")
    assert set(_preset_search(None, bpy.context, "")) == set(presets.all_presets())


def test_every_preset_menu_item_has_its_own_tooltip(clean_scene):
    bpy = clean_scene
    from addon.blender.operators import OBJECT_OT_algebraic_surface_add as Add

    class Props:
        preset = ""

    tips = set()
    for name, preset in presets.all_presets().items():
        Props.preset = name
        tip = Add.description(bpy.context, Props)
        assert preset.title in tip and preset.description in tip
        tips.add(tip)
    assert len(tips) == len(presets.all_presets())
    Props.preset = ""
    assert Add.description(bpy.context, Props) == Add.__doc__


def test_every_property_a_user_can_hover_has_a_tooltip(clean_scene):
    bpy = clean_scene
    from addon.blender import registration

    missing = []
    for cls in registration.CLASSES:
        if issubclass(cls, bpy.types.Operator):
            module, name = cls.bl_idname.split(".")
            rna = getattr(getattr(bpy.ops, module), name).get_rna_type()
        elif issubclass(cls, bpy.types.PropertyGroup):
            rna = cls.bl_rna
        else:
            continue
        for prop in rna.properties:
            if prop.identifier != "rna_type" and not prop.is_hidden and not prop.description:
                missing.append(f"{cls.__name__}.{prop.identifier}")
    assert not missing, missing


def test_a_linked_and_a_local_surface_of_the_same_name_keep_their_own_surfaces(clean_scene, tmp_path):
    """Caches are keyed by what identifies an object, not by its name: a surface linked from a
    library and a local one called the same each fall back to their own last valid surface."""
    bpy = clean_scene
    library = tmp_path / "library.blend"
    twin = add_surface(bpy, equation="x^2+y^2+z^2-0.25")
    twin.name = "Twin"
    bpy.ops.wm.save_as_mainfile(filepath=str(library))
    bpy.ops.wm.read_homefile(use_empty=True)
    local = add_surface(bpy, equation="(x^2+y^2-0.2)^2+b*z")
    local.name = "Twin"
    with bpy.data.libraries.load(str(library), link=True) as (_, data_to):
        data_to.objects = ["Twin"]
    linked = data_to.objects[0]
    bpy.context.scene.collection.objects.link(linked)
    assert linked.name == local.name and linked.library is not None
    own = local.algebraic_surface.surface()
    assert linked.algebraic_surface.surface().degree == 2 and own.degree == 4
    local.algebraic_surface.params["b"].value = 0.0  # squared: refused, the last valid one stays
    assert REPEATED in local.algebraic_surface.error
    assert local.algebraic_surface.surface() is own


def test_keyframes_follow_the_parameter_s_name_across_equation_edits(clean_scene):
    bpy = clean_scene
    obj = add_surface(bpy, equation="r*x^2+y^2+z^2-1")
    props = obj.algebraic_surface
    for frame, value in ((1, 0.5), (24, 2.0)):
        props.params["r"].value = value
        props.params["r"].keyframe_insert("value", frame=frame)
    props.equation = "a*x^2+r*y^2+z^2-1"  # "a" now comes first
    assert [p.name for p in props.params] == ["a", "r"]
    bpy.context.scene.frame_set(24)
    assert props.params["r"].value == pytest.approx(2.0) and props.params["a"].value == pytest.approx(1.0)
    props.equation = "x^2+y^2+z^2-1"  # "r" is gone: its curve stays, harmless
    bpy.context.scene.frame_set(1)
    assert props.error == "" and len(props.params) == 0
    props.equation = "r*x^2+y^2+z^2-1"  # back: animated again
    bpy.context.scene.frame_set(24)
    assert props.params["r"].value == pytest.approx(2.0)
    bpy.context.scene.frame_set(1)
    assert props.params["r"].value == pytest.approx(0.5)


def test_a_library_override_s_edits_work_and_survive_a_reload(clean_scene, tmp_path):
    bpy = clean_scene
    add_surface(bpy, equation="x^2+y^2+z^2-r")
    library, main = tmp_path / "library.blend", tmp_path / "main.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(library))
    bpy.ops.wm.read_homefile(use_empty=True)
    with bpy.data.libraries.load(str(library), link=True) as (_, data_to):
        data_to.objects = ["Algebraic Surface"]
    bpy.context.scene.collection.objects.link(data_to.objects[0])
    props = data_to.objects[0].override_create(remap_local_usages=True).algebraic_surface
    props.params["r"].value = 0.3
    props.front_color = (1.0, 0.0, 0.0, 1.0)
    props.quality, props.show_contours = 12, True
    props.equation = "x^2+y^2+z^2-r+0.1*z"  # the same parameters: allowed
    assert props.error == "" and [p.name for p in props.params] == ["r"]
    props.equation = "x^2+y^2+z^2-r+s*z"  # another parameter: the library's to change
    assert "library" in props.error and props.valid_equation == "x^2+y^2+z^2-r+0.1*z"
    bpy.ops.wm.save_as_mainfile(filepath=str(main))
    bpy.ops.wm.open_mainfile(filepath=str(main))
    from addon.blender import headless

    headless.ensure_registered()
    props = next(o for o in bpy.data.objects if o.override_library).algebraic_surface
    assert props.params["r"].value == pytest.approx(0.3)
    assert tuple(props.front_color) == pytest.approx((1.0, 0.0, 0.0, 1.0))
    assert props.quality == 12 and props.show_contours and props.valid_equation == "x^2+y^2+z^2-r+0.1*z"
