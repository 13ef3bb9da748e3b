"""Live meshes: F12 and animation renders (also ``blender -b file.blend -a`` on a farm worker with
the extension installed) show the exact surface. A render evaluates its own dependency graph for
each frame it renders, still or animation, and then calls frame_change_post with it; the
surface's parameters are read there from the surface object as that graph evaluated it — with
everything Blender's animation system applies: keyframes, drivers, NLA strips — and the mesh is
rebuilt and the graph updated before the frame is drawn. The viewport's own graph is left alone:
there the ray caster draws the surface and the live mesh is hidden."""

import sys

import bpy
from bpy.app.handlers import persistent

from ..core import mesh as core_mesh
from ..core.parser import EquationError
from . import mesh_bake
from .surface_cache import build


def live_objects(scene):
    return [
        o for o in scene.objects if o.type == "MESH" and o.algebraic_bake.live and o.algebraic_bake.source
    ]


def rebuild(obj, source, label):
    """Bake obj's surface as the object source (evaluated) describes it unless its mesh already
    shows it. A frame where the surface leaves the volume (core NothingToMesh) renders no mesh,
    as the ray caster draws none; other errors keep the last mesh. label names the frame in the
    message."""
    link = obj.algebraic_bake
    try:
        surface = build(source.algebraic_surface)
        wanted = mesh_bake.bake_key(surface, link.resolution, link.solid)
        if wanted == link.baked:
            return False
        mesh = core_mesh.bake(surface, link.resolution, link.solid)
    except core_mesh.NothingToMesh:
        obj.data.clear_geometry()
        link.baked = wanted
        return True
    except EquationError as exc:
        print(f"algebraic_surfaces: {obj.name}: {label}: {exc}; the last mesh is kept", file=sys.stderr)
        return False
    mesh_bake.write_mesh(obj.data, mesh)
    link.baked = wanted
    return True


@persistent
def on_frame_change_post(scene, depsgraph=None):
    if depsgraph is None or depsgraph.mode != "RENDER":
        return
    rebuilt = False
    for obj in live_objects(scene):
        source = obj.algebraic_bake.source
        rebuilt |= rebuild(obj, source.evaluated_get(depsgraph), f"frame {scene.frame_current}")
    if rebuilt:
        depsgraph.update()  # the frame renders the meshes just written


def register():
    if on_frame_change_post not in bpy.app.handlers.frame_change_post:
        bpy.app.handlers.frame_change_post.append(on_frame_change_post)


def unregister():
    if on_frame_change_post in bpy.app.handlers.frame_change_post:
        bpy.app.handlers.frame_change_post.remove(on_frame_change_post)
