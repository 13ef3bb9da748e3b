"""Which objects are surfaces, kept up to date as the file changes, so that a redraw costs a
set lookup where the file has no surface, and visits only the surfaces where nothing instances
objects (else the depsgraph's instances are walked: collection instances draw their surfaces).

Adding or removing objects updates a collection in the depsgraph: then the objects are scanned
once (moving an object names only the object: nothing is scanned). An object made or unmade a
surface in place reports itself (is_surface's update callback). A file load, undo and redo start
over with one scan at the next redraw.
"""

import bpy
from bpy.app.handlers import persistent

from .surface_cache import object_key

_known = {"stale": True, "surfaces": {}, "instancers": False}


def _is_surface(obj):
    return obj.type == "EMPTY" and obj.algebraic_surface.is_surface


def _may_instance(obj):
    """Whether obj can put copies of other objects in the scene (collection instances, particles,
    geometry nodes): then surfaces may be drawn where no surface object is."""
    return (
        obj.instance_type != "NONE"
        or len(obj.particle_systems)
        or any(m.type == "NODES" for m in obj.modifiers)
    )


def rescan():
    surfaces, instancers = {}, False
    for obj in bpy.data.objects:
        if _is_surface(obj):
            surfaces[object_key(obj)] = obj
        elif not instancers and _may_instance(obj):
            instancers = True
    _known.update(surfaces=surfaces, instancers=instancers, stale=False)


def any_surfaces():
    """Whether the file has a surface object: a set's truth, after one scan when stale."""
    if _known["stale"]:
        rescan()
    return bool(_known["surfaces"])


def surface_objects():
    """The surface objects, when they are all there is to draw (no object instances anything);
    None when the depsgraph's instances must be walked."""
    objects = every_surface()
    return None if _known["instancers"] else objects


def every_surface():
    """Every surface object of the file (instanced or not)."""
    if _known["stale"]:
        rescan()
    try:
        return [obj for obj in _known["surfaces"].values() if obj.name is not None]
    except ReferenceError:  # an object freed without an update we saw
        rescan()
        return list(_known["surfaces"].values())


def note(obj):
    """An object changed in place: made or unmade a surface (is_surface's update callback), or
    given something that instances."""
    if not isinstance(obj, bpy.types.Object):
        return
    if _is_surface(obj):
        _known["surfaces"][object_key(obj)] = obj
    else:
        _known["surfaces"].pop(object_key(obj), None)
        if _may_instance(obj):
            _known["instancers"] = True


@persistent
def on_depsgraph_update(_scene, depsgraph):
    for update in depsgraph.updates:
        if isinstance(update.id, bpy.types.Collection):
            _known["stale"] = True  # objects added or removed
        elif isinstance(update.id, bpy.types.Object):
            note(update.id.original)


@persistent
def on_file_change(*_):
    _known["stale"] = True


HANDLERS = (
    ("depsgraph_update_post", on_depsgraph_update),
    ("load_post", on_file_change),
    ("undo_post", on_file_change),
    ("redo_post", on_file_change),
)


def register():
    _known["stale"] = True
    for name, func in HANDLERS:
        handlers = getattr(bpy.app.handlers, name)
        if func not in handlers:
            handlers.append(func)


def unregister():
    for name, func in HANDLERS:
        handlers = getattr(bpy.app.handlers, name)
        if func in handlers:
            handlers.remove(func)
