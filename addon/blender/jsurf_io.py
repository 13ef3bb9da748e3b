"""File → Import/Export → SURFER surface (.jsurf)."""

import math

import bpy
import numpy as np
from bpy.props import BoolProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper
from mathutils import Matrix

from ..core import jsurf
from ..core.parser import EquationError
from ..shadergen import generator
from . import operators, properties


def import_jsurf(context, path, add_camera=False):
    """Create a surface object from a .jsurf file as SURFER shows it; raises JsurfError or
    EquationError before creating anything. Returns (object, warnings).

    jsurf turns the world by its `transform` (rotation_matrix) before its fixed camera looks at
    it (core/jsurf.py); here the object is turned by the inverse instead, and the camera is
    jsurf's: on the object's +Z axis, looking down -Z with +Y up — so Blender's top view
    (numpad 7) and the added camera show the file as SURFER does."""
    with open(path, "rb") as f:
        surface = jsurf.load(f.read())
    jsurf.validate(surface)  # nothing is created for a file whose equation does not expand
    obj = operators.new_surface_object(context, bpy.path.display_name_from_filepath(path))
    props = obj.algebraic_surface
    props.radius = surface.radius
    props.clip = "SPHERE"
    props.front_color, props.back_color = jsurf.colours(surface)
    params = [(name, value, min(-1.0, value), max(2.0, value)) for name, value in surface.params.items()]
    properties.load_surface(props, surface.equation, params)
    _set_surfer_lighting(props, surface)
    turn = (surface.surface_transform @ surface.transform)[:3, :3]
    turn = turn / np.cbrt(np.linalg.det(turn))
    obj.matrix_world = Matrix.Translation(obj.location) @ Matrix(turn.T.tolist()).to_4x4()
    if add_camera:
        _add_camera(context, obj, surface)
    return obj, jsurf.drawing_warnings(surface, generator.MAX_SCENE_LIGHTS)


def _set_surfer_lighting(props, surface):
    props.lighting_style = "SURFER"
    props.surfer_lights.clear()
    for light in surface.lights_on()[: generator.MAX_SCENE_LIGHTS]:
        item = props.surfer_lights.add()
        item.position, item.color, item.intensity = light.position, light.color, light.intensity
    props.surfer_front, props.surfer_back = surface.front.intensities(), surface.back.intensities()


def _add_camera(context, obj, surface):
    """jsurf's camera: C^-1 of camera_transform, at the object, scaled by the radius."""
    data = bpy.data.cameras.new(obj.name + " camera")
    cam = bpy.data.objects.new(obj.name + " camera", data)
    context.collection.objects.link(cam)
    data.sensor_fit = "VERTICAL"
    resolution = context.scene.render.resolution_y
    widen = resolution / (resolution - 1.0) if resolution > 1 else 1.0  # jsurf's pixel centres
    if surface.camera_type == "ORTHOGRAPHIC_CAMERA":
        data.type = "ORTHO"
        data.ortho_scale = surface.camera_height * surface.radius * widen
    else:
        data.angle_y = 2 * math.atan(math.tan(math.radians(surface.camera_fov) / 2) * widen)
    # jsurf's clipping space is the world here, scaled by the radius and moved to the object:
    # the object is turned by the inverse of jsurf's transform, so the camera is not turned.
    camera_frame = np.linalg.inv(surface.camera_transform)
    camera_frame[:3, 3] = camera_frame[:3, 3] * surface.radius + np.array(obj.matrix_world.translation)
    cam.matrix_world = Matrix(camera_frame.tolist())
    data.clip_end = max(data.clip_end, 10 * surface.radius)
    context.scene.camera = cam
    return cam


def export_jsurf(obj, path):
    """The surface as a .jsurf file: jsurf's rotation_matrix is the inverse of the object's
    rotation, and its lights and materials are kept where it came from a .jsurf file."""
    props = obj.algebraic_surface
    rotation = np.eye(4)
    rotation[:3, :3] = np.array(obj.matrix_world.to_3x3().normalized(), float).T
    from ..core.colour import srgb_encode

    surface = jsurf.JsurfSurface(
        equation=props.valid_equation,
        params={p.name: p.value for p in props.params},
        scale_factor=math.log10(props.radius),
        transform=rotation,
    )
    surface.front.color = tuple(srgb_encode(tuple(props.front_color)[:3]).tolist())
    surface.back.color = tuple(srgb_encode(tuple(props.back_color)[:3]).tolist())
    if props.lighting_style == "SURFER":
        for side in ("front", "back"):
            a, d, sp, n = getattr(props, f"surfer_{side}")
            m = getattr(surface, side)
            m.ambient, m.diffuse, m.specular, m.shininess = a, d, sp, n
        for light, item in zip(
            surface.lights, props.surfer_lights, strict=False
        ):  # 8 slots, at most 4 lights
            light.on, light.position, light.color = True, tuple(item.position), tuple(item.color)
            light.intensity = item.intensity
    with open(path, "w", encoding="utf-8") as f:
        f.write(jsurf.dump(surface))


class IMPORT_OT_algebraic_surface_jsurf(bpy.types.Operator, ImportHelper):
    """Import a SURFER surface description (.jsurf)"""

    bl_idname = "import_scene.algebraic_surface_jsurf"
    bl_label = "Import SURFER Surface"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".jsurf"
    filter_glob: StringProperty(default="*.jsurf", options={"HIDDEN"})
    add_camera: BoolProperty(name="Add Camera", description="Add the file's camera as the scene camera")

    def execute(self, context):
        name = bpy.path.basename(self.filepath)
        try:
            _, warnings = import_jsurf(context, self.filepath, self.add_camera)
        except (OSError, jsurf.JsurfError, EquationError) as exc:
            self.report({"ERROR"}, f"{name}: {exc}")
            return {"CANCELLED"}
        for warning in warnings:
            self.report({"WARNING"}, f"{name}: {warning}")
        return {"FINISHED"}


class EXPORT_OT_algebraic_surface_jsurf(bpy.types.Operator, ExportHelper):
    """Export the active algebraic surface as a SURFER surface description (.jsurf)"""

    bl_idname = "export_scene.algebraic_surface_jsurf"
    bl_label = "Export SURFER Surface"

    filename_ext = ".jsurf"
    filter_glob: StringProperty(default="*.jsurf", options={"HIDDEN"})

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.algebraic_surface.is_surface and obj.algebraic_surface.valid_equation

    def execute(self, context):
        try:
            export_jsurf(context.active_object, self.filepath)
        except OSError as exc:
            self.report({"ERROR"}, str(exc))
            return {"CANCELLED"}
        return {"FINISHED"}


def menu_import(self, context):
    self.layout.operator(IMPORT_OT_algebraic_surface_jsurf.bl_idname, text="SURFER Surface (.jsurf)")


def menu_export(self, context):
    self.layout.operator(EXPORT_OT_algebraic_surface_jsurf.bl_idname, text="SURFER Surface (.jsurf)")


CLASSES = (IMPORT_OT_algebraic_surface_jsurf, EXPORT_OT_algebraic_surface_jsurf)
