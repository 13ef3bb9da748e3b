"""Shift+A menu and the 3D viewport sidebar panel."""

import bpy

from ..core import presets
from ..shadergen import generator
from . import drawing, mesh_bake
from .surface_cache import object_key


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


# Text width in a box of the sidebar at its default width, UI scale 1: 229 px less the tabs and
# margins (49), the box's (22) and a label's padding (6); measured in Blender 3.4's window.
SIDEBAR_TEXT_PX = 152


def text_width(text):
    """Width of text in the UI font at UI scale 1 (blf, as Blender draws labels)."""
    import blf

    if bpy.app.version >= (4, 0, 0):
        blf.size(0, 11)
    else:
        blf.size(0, 11, 72)  # Blender 3.x takes a dpi
    return blf.dimensions(0, text)[0]


def wrap(text, context, icon=False):
    """Lines of text that fit the sidebar's width, inside a box and after an icon too (Blender
    cuts a long label short)."""
    scale = context.preferences.view.ui_scale if context else 1.0
    region = getattr(context, "region", None)
    width = max(100, region.width / scale - 77) if region else SIDEBAR_TEXT_PX
    width -= 20 if icon else 0
    lines = []
    for word in text.split():
        if lines and text_width(lines[-1] + " " + word) <= width:
            lines[-1] += " " + word
        else:
            lines.append(word)
    return lines or [""]


def wrapped_label(layout, text, context, icon="NONE"):
    col = layout.column(align=True)
    for n, line in enumerate(wrap(text, context, icon != "NONE")):
        col.label(text=line, icon=icon if n == 0 else "BLANK1" if icon != "NONE" else "NONE")


def info_row(layout, label, value):
    """A read-only row laid out like a split property: the label right-aligned on the left."""
    split = layout.split(factor=0.4)
    left = split.row()
    left.alignment = "RIGHT"
    left.label(text=label)
    split.label(text=value)


def _split(layout):
    layout.use_property_split = True
    layout.use_property_decorate = False
    return layout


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
            wrapped_label(box, props.error, context, icon="ERROR")
            wrapped_label(box, "Drawing the last valid equation.", context)
        failure = drawing.state().errors.get(object_key(obj)) if drawing._state else None
        if failure:
            wrapped_label(layout, f"Draw failed: {failure}", context, icon="ERROR")
        if drawing._state and drawing._state.single_only and props.degree >= generator.DOUBLE_FROM_DEGREE:
            wrapped_label(layout, drawing.SINGLE_ONLY.capitalize() + ".", context, icon="INFO")
        layout.menu(VIEW3D_MT_algebraic_surface_presets.bl_idname, icon="PRESET")
        if props.params:
            col = _split(layout.column(align=True))
            col.use_property_decorate = True  # parameters animate: their keyframe dots
            for item in props.params:
                col.prop(item, "value", text=item.name, slider=False)
        n = generator.coefficient_count(props.degree) if props.degree else 0
        cache = drawing._state.cache if drawing._state else None
        compile_ms = max(cache.compile_ms.values(), default=0.0) if cache else 0.0
        col = layout.column(align=True)
        info_row(col, "Degree", str(props.degree))
        info_row(col, "Coefficients", f"{n} (Bernstein)")
        info_row(col, "Compile", f"{compile_ms:.0f} ms")


class VIEW3D_PT_algebraic_surface_volume(_Panel, bpy.types.Panel):
    bl_label = "View Volume"
    bl_parent_id = "VIEW3D_PT_algebraic_surface"

    def draw(self, context):
        props = _surface(context).algebraic_surface
        layout = _split(self.layout)
        layout.row().prop(props, "clip", expand=True)
        layout.prop(props, "radius")


class VIEW3D_PT_algebraic_surface_look(_Panel, bpy.types.Panel):
    bl_label = "Appearance and Quality"
    bl_parent_id = "VIEW3D_PT_algebraic_surface"

    def draw(self, context):
        props = _surface(context).algebraic_surface
        layout = _split(self.layout)
        col = layout.column()
        col.prop(props, "front_color")
        col.prop(props, "back_color")
        layout.prop(props, "lighting_style")
        col = layout.column()
        col.prop(props, "root_finder")
        col.prop(props, "quality")


class VIEW3D_PT_algebraic_surface_effects(_Panel, bpy.types.Panel):
    bl_label = "Effects"
    bl_parent_id = "VIEW3D_PT_algebraic_surface"

    def draw(self, context):
        obj = _surface(context)
        props = obj.algebraic_surface
        layout = _split(self.layout)
        col = layout.column(heading="Shading")
        col.prop(props, "two_sided")
        col.prop(props, "antialias")
        for toggle, options in (
            ("show_contours", ("contour_axis", "contour_spacing")),
            ("show_singular_glow", ("glow_scale",)),
            ("show_curvature", ("curvature_kind", "curvature_scale")),
            ("show_clip_cap", ("cap_color",)),
        ):
            col = layout.column()
            col.prop(props, toggle)
            sub = col.column()
            sub.active = getattr(props, toggle)
            for name in options:
                sub.prop(props, name)
        reasons = drawing.state().effect_reasons.get(object_key(obj), {}) if drawing._state else {}
        box = self.layout.box()
        box.label(text="Compiled in now:" if reasons else "Not drawn yet")
        for name, why in sorted(reasons.items()):
            wrapped_label(box, f"{name}: {why}", context)
        if not reasons:
            box.label(text="none beyond flat colour")
        wrapped_label(box, "Transparency: X-ray, or a front colour alpha below 1", context)


class VIEW3D_PT_algebraic_surface_mesh(_Panel, bpy.types.Panel):
    bl_label = "Mesh"
    bl_parent_id = "VIEW3D_PT_algebraic_surface"
    bl_options = {"DEFAULT_CLOSED"}

    def draw(self, context):
        obj = _surface(context)
        layout = self.layout
        baked = mesh_bake.baked_objects(obj)
        col = layout.column(align=True)
        for mesh_obj in baked:
            link = mesh_obj.algebraic_bake
            kind = ("live, " if link.live else "") + ("solid" if link.solid else "open")
            info_row(col, mesh_obj.name, f"{kind}, {link.resolution}")
        text = "Bake Again" if baked else "Bake to Mesh"
        layout.operator("object.algebraic_surface_to_mesh", text=text, icon="MESH_DATA")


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
    VIEW3D_PT_algebraic_surface_mesh,
)
