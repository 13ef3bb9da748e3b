"""A baked surface in Blender: the core's exact mesh written into a mesh datablock, its material,
its link to the surface it came from."""

import gc
import hashlib
from contextlib import contextmanager

import bpy
import numpy as np

MESH_SUFFIX = " Mesh"


def write_mesh(me, mesh):
    """Replace me's geometry by the core Mesh: triangles, smooth shading, per-corner normals from
    the exact gradient, material 0 on the surface and 1 on the cap. Blender 4.0 and later get
    every array through its attribute in one copy (RNA's per-element paths took 3.1 s of a
    Kummer N = 256 mesh's 3.3, the custom normals alone 2.0: bpy 5.3, a scratch run)."""
    me.clear_geometry()
    n_vertices, n_faces = len(mesh.vertices), len(mesh.triangles)
    me.vertices.add(n_vertices)
    me.loops.add(3 * n_faces)
    me.polygons.add(n_faces)
    positions = mesh.vertices.astype(np.float32).ravel()
    corners = mesh.triangles.astype(np.int32).ravel()
    materials = mesh.cap.astype(np.int32)
    if bpy.app.version >= (4, 0, 0):
        _attribute(me, "position", "FLOAT_VECTOR", "POINT").data.foreach_set("vector", positions)
        _attribute(me, ".corner_vert", "INT", "CORNER").data.foreach_set("value", corners)
        _attribute(me, "material_index", "INT", "FACE").data.foreach_set("value", materials)
    else:
        me.vertices.foreach_set("co", positions)
        me.loops.foreach_set("vertex_index", corners)
        me.polygons.foreach_set("material_index", materials)
    me.polygons.foreach_set("loop_start", np.arange(0, 3 * n_faces, 3, dtype=np.int32))
    if bpy.app.version < (4, 0, 0):
        me.polygons.foreach_set("loop_total", np.full(n_faces, 3, np.int32))
    if "sharp_face" in me.attributes:  # 4.1 and later: faces are smooth where it is absent
        me.attributes.remove(me.attributes["sharp_face"])
    if bpy.app.version < (4, 1, 0):
        me.polygons.foreach_set("use_smooth", np.ones(n_faces, bool))
    me.update(calc_edges=True)
    _set_normals(me, mesh.normals.reshape(-1, 3))


def _attribute(me, name, kind, domain):
    return me.attributes.get(name) or me.attributes.new(name, kind, domain)


def _set_normals(me, normals):
    """Per-corner custom normals (C, 3). Where Blender has free normals (4.5 and later, with the
    Set Mesh Normal node) they are the float3 attribute custom_normal, stored as given; before,
    normals_split_custom_set encodes them in each corner's fan space (and takes nested lists: made
    with the cyclic garbage collector paused, which otherwise walks the young lists again and again
    while millions are made; Kummer N = 256 on 4.2: 1.17 s to 0.34 s, a scratch run)."""
    if hasattr(bpy.types, "GeometryNodeSetMeshNormal"):
        _attribute(me, "custom_normal", "FLOAT_VECTOR", "CORNER").data.foreach_set(
            "vector", normals.astype(np.float32).ravel()
        )
        return
    if hasattr(me, "use_auto_smooth"):  # before 4.1 custom normals need auto smooth
        me.use_auto_smooth = True
    with _collector_paused():
        me.normals_split_custom_set(normals.tolist())


@contextmanager
def _collector_paused():
    """The cyclic garbage collector off for a block that makes many objects and no cycles."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _material(name, base, back=None):
    mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    mat.diffuse_color = base  # Workbench and the Solid viewport
    if getattr(mat, "node_tree", None) is None:
        mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = next(n for n in nodes if n.type == "BSDF_PRINCIPLED")
    for node in [n for n in nodes if n.name.startswith("Algebraic")]:
        nodes.remove(node)
    if back is None:
        bsdf.inputs["Base Color"].default_value = base
        return mat
    geometry = nodes.new("ShaderNodeNewGeometry")
    geometry.name = "Algebraic Backfacing"
    mix = nodes.new("ShaderNodeMix")
    mix.name = "Algebraic Front/Back"
    mix.data_type = "RGBA"
    colour = {s.name: s for s in mix.inputs if s.type == "RGBA"}  # the Mix node has A, B of each type
    colour["A"].default_value, colour["B"].default_value = base, back
    factor = next(s for s in mix.inputs if s.name == "Factor" and s.type == "VALUE")
    links.new(geometry.outputs["Backfacing"], factor)
    links.new(next(s for s in mix.outputs if s.type == "RGBA"), bsdf.inputs["Base Color"])
    geometry.location, mix.location = (
        (bsdf.location.x - 400, bsdf.location.y),
        (bsdf.location.x - 200, bsdf.location.y),
    )
    return mat


def set_materials(obj, source):
    """The surface's front and back colours (the back where the face looks away: Backfacing) and
    its cap colour on the volume's boundary."""
    props = source.algebraic_surface
    front, back = tuple(props.front_color), tuple(props.back_color)
    surface_mat = _material(f"{source.name} Surface", front, back if props.two_sided else None)
    cap_mat = _material(f"{source.name} Cap", tuple(props.cap_color))
    me = obj.data
    me.materials.clear()
    me.materials.append(surface_mat)
    me.materials.append(cap_mat)


def baked_objects(source):
    """The mesh objects baked from this surface."""
    return [o for o in bpy.data.objects if o.type == "MESH" and o.algebraic_bake.source == source]


def bake_key(surface, resolution, solid):
    """What a baked mesh shows, stable across sessions (stored in the .blend as its `baked`)."""
    data = surface.monomials.tobytes() + repr((surface.radius, surface.clip)).encode()
    return f"{hashlib.sha1(data).hexdigest()} {resolution} {int(solid)}"


def store(context, source, surface, mesh, resolution, solid, live, target=None):
    """Write the mesh into target (a mesh object baked from source) or a new object beside the
    surface; returns the object."""
    if target is None:
        me = bpy.data.meshes.new(source.name + MESH_SUFFIX)
        target = bpy.data.objects.new(source.name + MESH_SUFFIX, me)
        for collection in source.users_collection or (context.collection,):
            collection.objects.link(target)
    set_materials(target, source)  # first: clearing the slots resets the faces' indices
    write_mesh(target.data, mesh)
    link = target.algebraic_bake
    link.source, link.resolution, link.solid, link.live = source, resolution, solid, live
    link.baked = bake_key(surface, resolution, solid)
    set_live(target, source, live)
    return target


def set_live(target, source, live):
    """Live: parented to the surface (it follows the surface's transform), hidden and unselectable
    in the viewport, where the ray caster draws the surface; rendered. Otherwise a plain object
    where the surface is."""
    if live:
        target.parent = source
        target.matrix_parent_inverse.identity()
        target.matrix_basis.identity()
    else:
        if target.parent == source:
            target.parent = None
        target.matrix_world = source.matrix_world.copy()
    target.hide_viewport = live
    target.hide_select = live
    target.hide_render = False
