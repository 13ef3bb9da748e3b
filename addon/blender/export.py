"""Writing a core Mesh to OBJ, STL or PLY through Blender's own exporters (the `bake` command).
Coordinates are written as they are (Blender's Z up: forward Y, up Z), in the surface's units."""

from pathlib import Path

AXES = {"forward_axis": "Y", "up_axis": "Z"}


def write(mesh, path, name="Algebraic Surface"):
    import bpy

    from .mesh_bake import write_mesh

    path = Path(path)
    if not path.parent.is_dir():
        raise OSError(f"no such folder: {path.parent}")
    bpy.ops.wm.read_homefile(use_empty=True)
    me = bpy.data.meshes.new(name)
    write_mesh(me, mesh)
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    suffix, target = path.suffix.lower(), str(path)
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
    if not path.is_file():
        raise OSError(f"Blender's exporter wrote nothing to {path}")
