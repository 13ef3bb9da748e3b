"""File → Import/Export → SURFER surface (.jsurf)."""

import bpy
import numpy as np
from bpy.props import BoolProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper
from mathutils import Matrix

from ..core import jsurf
from ..core.parser import EquationError
from . import operators, properties


def import_jsurf(context, path, add_camera=False):
    """Create a surface object from a .jsurf file; raises JsurfError/EquationError first."""
    with open(path, "rb") as f:
        surface = jsurf.load(f.read())
    jsurf.validate(surface)  # nothing is created for a file whose equation does not expand
    obj = operators.new_surface_object(context, bpy.path.display_name_from_filepath(path))
    props = obj.algebraic_surface
    props.radius = surface.radius
    props.clip = "SPHERE"
    props.front_color = (*surface.front_color, 1.0)
    props.back_color = (*surface.back_color, 1.0)
    params = [(name, value, min(-1.0, value), max(2.0, value)) for name, value in surface.params.items()]
    properties.load_surface(props, surface.equation, params)
    obj.matrix_world = Matrix.Translation(obj.location) @ Matrix(surface.rotation.tolist()).to_4x4()
    if add_camera:
        _add_camera(context, obj, surface)
    return obj


def _add_camera(context, obj, surface):
    data = bpy.data.cameras.new(obj.name + " camera")
    cam = bpy.data.objects.new(obj.name + " camera", data)
    context.collection.objects.link(cam)
    if surface.camera_type == "ORTHOGRAPHIC_CAMERA":
        data.type = "ORTHO"
        data.ortho_scale = surface.camera_height * surface.radius
    distance = 3.0 * surface.radius
    cam.matrix_world = Matrix.Translation(obj.location) @ Matrix.Translation((0.0, 0.0, distance))
    context.scene.camera = cam
    return cam


def export_jsurf(obj, path):
    props = obj.algebraic_surface
    rotation = np.array(obj.matrix_world.to_3x3().normalized(), float)
    surface = jsurf.JsurfSurface(
        equation=props.valid_equation,
        params={p.name: p.value for p in props.params},
        radius=props.radius,
        rotation=rotation,
        front_color=tuple(props.front_color)[:3],
        back_color=tuple(props.back_color)[:3],
    )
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
        try:
            import_jsurf(context, self.filepath, self.add_camera)
        except (OSError, jsurf.JsurfError, EquationError) as exc:
            self.report({"ERROR"}, f"{bpy.path.basename(self.filepath)}: {exc}")
            return {"CANCELLED"}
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
