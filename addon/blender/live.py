"""Live meshes: F12 and animation renders (also ``blender -b file.blend -a`` on a farm worker with
the extension installed) show the exact surface. render_pre runs before each rendered frame is
evaluated, so a mesh rewritten there is what that frame renders; the parameters are read from
their F-curves at that frame (the render's own depsgraph has not evaluated them yet)."""

import sys

import bpy
from bpy.app.handlers import persistent

from ..core import mesh as core_mesh
from ..core.parser import EquationError
from . import mesh_bake


def live_objects(scene):
    return [
        o for o in scene.objects if o.type == "MESH" and o.algebraic_bake.live and o.algebraic_bake.source
    ]


def rebuild(obj, frame):
    """Bake obj's surface at frame unless its mesh already shows it; errors keep the last mesh."""
    link = obj.algebraic_bake
    try:
        surface = mesh_bake.surface_at_frame(link.source, frame)
        wanted = mesh_bake.bake_key(surface, link.resolution, link.solid)
        if wanted == link.baked:
            return False
        mesh = core_mesh.bake(surface, link.resolution, link.solid)
    except EquationError as exc:
        print(f"algebraic_surfaces: {obj.name}: frame {frame}: {exc}; the last mesh is kept", file=sys.stderr)
        return False
    mesh_bake.write_mesh(obj.data, mesh)
    link.baked = wanted
    return True


@persistent
def on_render_pre(scene, _depsgraph=None):
    for obj in live_objects(scene):
        rebuild(obj, scene.frame_current)


def register():
    if on_render_pre not in bpy.app.handlers.render_pre:
        bpy.app.handlers.render_pre.append(on_render_pre)


def unregister():
    if on_render_pre in bpy.app.handlers.render_pre:
        bpy.app.handlers.render_pre.remove(on_render_pre)
