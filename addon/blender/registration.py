"""One registration list; handlers and the draw callback are installed and removed here."""

import bpy
from bpy.app.handlers import persistent

from . import (
    drawing,
    jsurf_io,
    live,
    operators,
    picking,
    properties,
    registry,
    surface_cache,
    ui,
    viewport_render,
)

CLASSES = (
    properties.CLASSES
    + operators.CLASSES
    + picking.CLASSES
    + jsurf_io.CLASSES
    + ui.CLASSES
    + viewport_render.CLASSES
)
MENUS = (
    ("VIEW3D_MT_add", ui.add_menu),
    ("TOPBAR_MT_file_import", jsurf_io.menu_import),
    ("TOPBAR_MT_file_export", jsurf_io.menu_export),
    ("VIEW3D_MT_object_convert", operators.menu_convert),
    ("VIEW3D_MT_view", viewport_render.menu_view),
)

_draw_handle = None


@persistent
def _on_load(_):
    surface_cache.clear()
    drawing.reset()
    _tag_all()


def _tag_all():
    properties._tag_redraw()


def register():
    global _draw_handle
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    properties.register_properties()
    for menu, func in MENUS:
        getattr(bpy.types, menu).append(func)
    if _on_load not in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.append(_on_load)
    live.register()
    registry.register()
    if _draw_handle is None:
        _draw_handle = bpy.types.SpaceView3D.draw_handler_add(drawing.draw_handler, (), "WINDOW", "POST_VIEW")


def unregister():
    global _draw_handle
    if _draw_handle is not None:
        bpy.types.SpaceView3D.draw_handler_remove(_draw_handle, "WINDOW")
        _draw_handle = None
    if _on_load in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(_on_load)
    live.unregister()
    registry.unregister()
    for menu, func in MENUS:
        getattr(bpy.types, menu).remove(func)
    properties.unregister_properties()
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
    surface_cache.clear()
    drawing.reset()
