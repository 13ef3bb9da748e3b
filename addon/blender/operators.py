"""Operators: add a surface, apply a preset, reset coefficients (all with undo)."""

import bpy
from bpy.props import StringProperty

from ..core import presets
from ..core.parser import EquationError
from ..core.polynomial import expand
from . import properties


def apply_preset(obj, preset):
    props = obj.algebraic_surface
    props.radius = preset.radius
    props.clip = preset.clip.upper()
    if preset.front_color:
        props.front_color = preset.front_color
    if preset.back_color:
        props.back_color = preset.back_color
    params = [(name, spec.value, spec.min, spec.max) for name, spec in preset.params.items()]
    properties.load_surface(props, preset.equation, params)


def new_surface_object(context, name):
    obj = bpy.data.objects.new(name, None)
    obj.empty_display_type = "SPHERE"
    context.collection.objects.link(obj)
    obj.location = context.scene.cursor.location
    obj.algebraic_surface.is_surface = True
    for other in context.view_layer.objects.selected:
        other.select_set(False)
    obj.select_set(True)
    context.view_layer.objects.active = obj
    return obj


class OBJECT_OT_algebraic_surface_add(bpy.types.Operator):
    """Add an algebraic surface from a preset or an equation"""

    bl_idname = "object.algebraic_surface_add"
    bl_label = "Add Algebraic Surface"
    bl_options = {"REGISTER", "UNDO"}

    preset: StringProperty(name="Preset", default="")
    equation: StringProperty(name="Equation", default="")

    def execute(self, context):
        if self.preset:
            try:
                preset = presets.get(self.preset)
            except KeyError as exc:
                self.report({"ERROR"}, exc.args[0])
                return {"CANCELLED"}
            obj = new_surface_object(context, preset.title)
            apply_preset(obj, preset)
            return {"FINISHED"}
        equation = self.equation or "x^2+y^2+z^2-1"
        try:
            expand(equation, {name: 1.0 for name in _names(equation)})
        except EquationError as exc:
            self.report({"ERROR"}, f"equation: {exc}")
            return {"CANCELLED"}
        obj = new_surface_object(context, "Algebraic Surface")
        obj.algebraic_surface.equation = equation
        return {"FINISHED"}


def _names(equation):
    from ..core.polynomial import parameters

    return parameters(equation)


def _active_surface(context):
    obj = context.active_object
    if obj is not None and obj.algebraic_surface.is_surface:
        return obj
    return None


class OBJECT_OT_algebraic_surface_apply_preset(bpy.types.Operator):
    """Replace the active surface's equation, parameters and volume by a preset's"""

    bl_idname = "object.algebraic_surface_apply_preset"
    bl_label = "Apply Surface Preset"
    bl_options = {"REGISTER", "UNDO"}

    preset: StringProperty(name="Preset")

    @classmethod
    def poll(cls, context):
        return _active_surface(context) is not None

    def execute(self, context):
        try:
            preset = presets.get(self.preset)
        except KeyError as exc:
            self.report({"ERROR"}, exc.args[0])
            return {"CANCELLED"}
        apply_preset(_active_surface(context), preset)
        return {"FINISHED"}


class OBJECT_OT_algebraic_surface_reset_coefficients(bpy.types.Operator):
    """Expand the equation again, dropping edits of the coefficients"""

    bl_idname = "object.algebraic_surface_reset_coefficients"
    bl_label = "Reset Coefficients"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return _active_surface(context) is not None

    def execute(self, context):
        props = _active_surface(context).algebraic_surface
        if not properties.apply_equation(props, props.valid_equation or props.equation):
            self.report({"ERROR"}, props.error)
            return {"CANCELLED"}
        return {"FINISHED"}


CLASSES = (
    OBJECT_OT_algebraic_surface_add,
    OBJECT_OT_algebraic_surface_apply_preset,
    OBJECT_OT_algebraic_surface_reset_coefficients,
)
