"""Which objects are surfaces, kept up to date as the file changes, so that a redraw of a file
without surfaces costs a set lookup instead of a walk over every object instance.

Adding or removing objects updates a collection in the depsgraph: then the objects are scanned
once (moving an object names only the object: nothing is scanned). An object made or unmade a
surface in place reports itself (is_surface's update callback). A file load, undo and redo start
over with one scan at the next redraw.
"""

import bpy
from bpy.app.handlers import persistent

from .surface_cache import object_key

_known = {"stale": True, "surfaces": set()}


def _is_surface(obj):
    return obj.type == "EMPTY" and obj.algebraic_surface.is_surface


def rescan():
    _known["surfaces"] = {object_key(o) for o in bpy.data.objects if _is_surface(o)}
    _known["stale"] = False


def any_surfaces():
    """Whether the file has a surface object: a set's truth, after one scan when stale."""
    if _known["stale"]:
        rescan()
    return bool(_known["surfaces"])


def note(obj):
    """An object made or unmade a surface in place (is_surface's update callback)."""
    if isinstance(obj, bpy.types.Object):
        (_known["surfaces"].add if _is_surface(obj) else _known["surfaces"].discard)(object_key(obj))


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
