"""Writing a core Mesh to OBJ, STL or PLY through Blender's own exporters (the `bake` command).
Coordinates are written as they are (Blender's Z up: forward Y, up Z), in the surface's units."""

import ctypes
import os
import sys
from contextlib import contextmanager
from pathlib import Path

AXES = {"forward_axis": "Y", "up_axis": "Z"}


@contextmanager
def _quiet_stdout():
    """Blender prints its log (colour management), its exporters' timers and "Info: File
    exported successfully" to the process's standard output: the command prints its own one
    line instead. Errors still reach Python as exceptions, and standard error is left alone."""
    sys.stdout.flush()
    kept = os.dup(1)
    try:
        with open(os.devnull, "w") as sink:
            os.dup2(sink.fileno(), 1)
        yield
    finally:
        _flush_c_stdio()  # what Blender's C code buffered goes to the sink, not after it
        os.dup2(kept, 1)
        os.close(kept)


def _flush_c_stdio():
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass


def write(mesh, path, name="Algebraic Surface"):
    path = Path(path)
    if not path.parent.is_dir():
        raise OSError(f"no such folder: {path.parent}")
    with _quiet_stdout():
        _into_scene(mesh, name)
        _export(path.suffix.lower(), str(path))
    if not path.is_file():
        raise OSError(f"Blender's exporter wrote nothing to {path}")


def _into_scene(mesh, name):
    """An empty scene holding the mesh as its one object, selected and active."""
    import bpy

    from .mesh_bake import write_mesh

    bpy.ops.wm.read_homefile(use_empty=True)
    me = bpy.data.meshes.new(name)
    write_mesh(me, mesh)
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def _export(suffix, target):
    import bpy

    if suffix == ".obj":
        bpy.ops.wm.obj_export(filepath=target, export_selected_objects=True, export_normals=True,
                              export_uv=False, export_materials=False, **AXES)  # fmt: skip
    elif suffix == ".stl":
        bpy.ops.wm.stl_export(filepath=target, export_selected_objects=True, ascii_format=False, **AXES)
    elif suffix == ".ply":
        bpy.ops.wm.ply_export(filepath=target, export_selected_objects=True, export_normals=True,
                              export_uv=False, export_colors="NONE", ascii_format=False, **AXES)  # fmt: skip
    else:
        raise ValueError(f"unknown mesh format {suffix}")
