"""Shift+A menu and the 3D viewport sidebar panel."""

import bpy

from ..core import presets
from ..shadergen import generator
from . import drawing


def _groups():
    groups = {}
    for preset in presets.all_presets().values():
        groups.setdefault(preset.group, []).append(preset)
    return groups


def _preset_menu_items(layout, operator, groups):
    for group in ("Basics", "Classics", "Records", "Fantasy"):
        items = groups.get(group, [])
        if not items:
            continue
        layout.label(text=group)
        for preset in sorted(items, key=lambda p: (p.degree, p.title)):
            op = layout.operator(operator, text=f"{preset.title}  (degree {preset.degree})")
            op.preset = preset.name


class VIEW3D_MT_algebraic_surface_add(bpy.types.Menu):
    bl_idname = "VIEW3D_MT_algebraic_surface_add"
    bl_label = "Algebraic Surface"

    def draw(self, context):
        layout = self.layout
        layout.operator("object.algebraic_surface_add", text="From Equation").equation = ""
        layout.separator()
        _preset_menu_items(layout, "object.algebraic_surface_add", _groups())


class VIEW3D_MT_algebraic_surface_presets(bpy.types.Menu):
    bl_idname = "VIEW3D_MT_algebraic_surface_presets"
    bl_label = "Apply Preset"

    def draw(self, context):
        _preset_menu_items(self.layout, "object.algebraic_surface_apply_preset", _groups())


def add_menu(self, context):
    self.layout.menu(VIEW3D_MT_algebraic_surface_add.bl_idname, icon="SURFACE_DATA")


def _surface(context):
    obj = context.active_object
    if obj is not None and obj.algebraic_surface.is_surface:
        return obj
    return None


class _Panel:
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Algebraic"

    @classmethod
    def poll(cls, context):
        return _surface(context) is not None


class VIEW3D_PT_algebraic_surface(_Panel, bpy.types.Panel):
    bl_label = "Algebraic Surface"

    def draw(self, context):
        obj = _surface(context)
        props = obj.algebraic_surface
        layout = self.layout
        layout.prop(props, "equation", text="")
        if props.error:
            box = layout.box()
            box.alert = True
            box.label(text=props.error, icon="ERROR")
            box.label(text="Drawing the last valid equation.")
        failure = drawing.state().errors.get(obj.name) if drawing._state else None
        if failure:
            layout.label(text=f"Draw failed: {failure}", icon="ERROR")
        layout.menu(VIEW3D_MT_algebraic_surface_presets.bl_idname, icon="PRESET")
        if props.params:
            col = layout.column(align=True)
            for item in props.params:
                col.prop(item, "value", text=item.name, slider=False)
        n = generator.coefficient_count(props.degree) if props.degree else 0
        cache = drawing._state.cache if drawing._state else None
        compile_ms = max(cache.compile_ms.values(), default=0.0) if cache else 0.0
        layout.label(text=f"Degree {props.degree}, {n} Bernstein coefficients, compile {compile_ms:.0f} ms")


class VIEW3D_PT_algebraic_surface_volume(_Panel, bpy.types.Panel):
    bl_label = "View Volume"
    bl_parent_id = "VIEW3D_PT_algebraic_surface"

    def draw(self, context):
        props = _surface(context).algebraic_surface
        row = self.layout.row()
        row.prop(props, "clip", expand=True)
        self.layout.prop(props, "radius")


class VIEW3D_PT_algebraic_surface_look(_Panel, bpy.types.Panel):
    bl_label = "Appearance and Quality"
    bl_parent_id = "VIEW3D_PT_algebraic_surface"

    def draw(self, context):
        props = _surface(context).algebraic_surface
        row = self.layout.row()
        row.prop(props, "front_color")
        row.prop(props, "back_color")
        self.layout.prop(props, "root_finder")
        self.layout.prop(props, "quality")


class VIEW3D_PT_algebraic_surface_effects(_Panel, bpy.types.Panel):
    bl_label = "Effects"
    bl_parent_id = "VIEW3D_PT_algebraic_surface"

    def draw(self, context):
        obj = _surface(context)
        props = obj.algebraic_surface
        layout = self.layout
        row = layout.row()
        row.prop(props, "two_sided")
        row.prop(props, "antialias")
        row = layout.row()
        row.prop(props, "show_contours")
        row.prop(props, "contour_axis", text="")
        row.prop(props, "contour_spacing")
        row = layout.row()
        row.prop(props, "show_singular_glow")
        row.prop(props, "glow_scale")
        row = layout.row()
        row.prop(props, "show_curvature")
        row.prop(props, "curvature_kind", text="")
        row.prop(props, "curvature_scale")
        row = layout.row()
        row.prop(props, "show_clip_cap")
        row.prop(props, "cap_color", text="")
        reasons = drawing.state().effect_reasons.get(obj.name, {}) if drawing._state else {}
        box = layout.box()
        box.label(text="Compiled in now:" if reasons else "Not drawn yet")
        for name, why in sorted(reasons.items()):
            box.label(text=f"{name}: {why}")
        if not reasons:
            box.label(text="none beyond flat colour")
        box.label(text="Transparency: X-ray, or a front colour alpha below 1")


class ALGEBRAIC_UL_coefficients(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index=0):
        layout.label(text=f"x^{item.i} y^{item.j} z^{item.k}")
        layout.prop(item, "value", text="")


class VIEW3D_PT_algebraic_surface_coefficients(_Panel, bpy.types.Panel):
    bl_label = "Coefficients"
    bl_parent_id = "VIEW3D_PT_algebraic_surface"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        props = _surface(context).algebraic_surface
        layout = self.layout
        layout.prop(props, "use_coefficients")
        layout.template_list(
            "ALGEBRAIC_UL_coefficients", "", props, "coefficients", props, "coefficient_index", rows=6
        )
        layout.operator("object.algebraic_surface_reset_coefficients")


CLASSES = (
    VIEW3D_MT_algebraic_surface_add,
    VIEW3D_MT_algebraic_surface_presets,
    ALGEBRAIC_UL_coefficients,
    VIEW3D_PT_algebraic_surface,
    VIEW3D_PT_algebraic_surface_volume,
    VIEW3D_PT_algebraic_surface_look,
    VIEW3D_PT_algebraic_surface_effects,
    VIEW3D_PT_algebraic_surface_coefficients,
)
