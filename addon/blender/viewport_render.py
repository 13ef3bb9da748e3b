"""View ▸ Viewport Render Image with the algebraic surfaces in it.

Blender draws Viewport Render Image (render.opengl) offscreen without Python's draw handlers, so
the ray caster is not in that image, and a live mesh is hidden in the viewport. This operator
runs the same render with each visible surface drawn from a mesh: its live mesh, rebuilt for the
frame and shown for the render, or, where it has none, a mesh baked for this image and removed
after. A surface whose baked (not live) mesh is visible is drawn by that mesh already.
"""

import bpy
from bpy.props import IntProperty

from ..core import mesh as core_mesh
from ..core.parser import EquationError
from . import live, mesh_bake
from .surface_cache import build


def _surfaces(context):
    return [o for o in context.view_layer.objects if o.algebraic_surface.is_surface and o.visible_get()]


def _meshes(source):
    """(its live mesh or None, whether a baked mesh that is not live is visible)."""
    baked = mesh_bake.baked_objects(source)
    live_mesh = next((o for o in baked if o.algebraic_bake.live), None)
    return live_mesh, any(o.visible_get() for o in baked if not o.algebraic_bake.live)


def _render_result_shown(context):
    """Whether an image editor in some window shows the render result (render.view_show would
    close it: it toggles)."""
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            image = getattr(area.spaces.active, "image", None) if area.type == "IMAGE_EDITOR" else None
            if image is not None and image.type == "RENDER_RESULT":
                return True
    return False


class RENDER_OT_algebraic_viewport_render(bpy.types.Operator):
    """Viewport Render Image with the algebraic surfaces in it: each drawn from its live mesh, or
    from a mesh baked for this image and removed after (Viewport Render Image itself cannot draw
    the ray-cast surface)"""

    bl_idname = "render.algebraic_viewport_render"
    bl_label = "Viewport Render Image with Surfaces"
    bl_options = {"REGISTER"}

    resolution: IntProperty(
        name="Resolution", default=128, soft_max=512,
        min=core_mesh.MIN_RESOLUTION, max=core_mesh.MAX_RESOLUTION,
        description="Lattice cells along the view volume's diameter, for a surface without a live mesh",
    )  # fmt: skip

    @classmethod
    def poll(cls, context):
        return context.area is not None and context.area.type == "VIEW_3D"

    def execute(self, context):
        return self._render(context)

    def invoke(self, context, event):
        """As the menu's own: the image is shown when it is done. (render.opengl invoked renders
        from a timer, after this operator would have put the meshes back: it is run here, then its
        image shown in Blender's render view unless one shows it already.)"""
        result = self._render(context)
        if "FINISHED" in result and not _render_result_shown(context):
            bpy.ops.render.view_show("INVOKE_DEFAULT")
        return result

    def _render(self, context):
        depsgraph = context.evaluated_depsgraph_get()
        shown, made, materials = [], [], set(bpy.data.materials)
        try:
            for source in _surfaces(context):
                obj = self._mesh_for(context, source, depsgraph, made)
                if obj is not None:
                    shown.append((obj, obj.hide_viewport))
                    obj.hide_viewport = False
            return bpy.ops.render.opengl("EXEC_DEFAULT")
        finally:
            for obj, hidden in shown:
                if obj.name in bpy.data.objects:
                    obj.hide_viewport = hidden
            for obj in made:
                me = obj.data
                bpy.data.objects.remove(obj)
                bpy.data.meshes.remove(me)
            for mat in set(bpy.data.materials) - materials:
                if not mat.users:
                    bpy.data.materials.remove(mat)

    def _mesh_for(self, context, source, depsgraph, made):
        """The mesh that draws this surface in the image, or None (drawn already, or no mesh)."""
        live_mesh, drawn = _meshes(source)
        evaluated = source.evaluated_get(depsgraph)
        if live_mesh is not None:
            live.rebuild(live_mesh, evaluated, f"frame {context.scene.frame_current}")
            return live_mesh
        if drawn:
            return None
        try:
            surface = build(evaluated.algebraic_surface)
            mesh = core_mesh.bake(surface, self.resolution)
        except (EquationError, ValueError) as exc:
            self.report({"WARNING"}, f"{source.name} is left out: {exc}")
            return None
        obj = mesh_bake.store(context, source, surface, mesh, self.resolution, False, True)
        made.append(obj)
        return obj


def menu_view(self, context):
    self.layout.separator()
    self.layout.operator(RENDER_OT_algebraic_viewport_render.bl_idname, icon="RENDER_STILL")


CLASSES = (RENDER_OT_algebraic_viewport_render,)
