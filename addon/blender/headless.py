"""Headless Blender engine: the add-on's own draw code into a GPUOffScreen (CLI --engine blender)."""

import time

import numpy as np

from ..core import colour


def ensure_gpu():
    """Background Blender has no GPU context until one is made (see the project brief)."""
    import bpy
    import gpu

    if hasattr(gpu, "init"):
        gpu.init()
        return
    if getattr(ensure_gpu, "done", False):
        return
    # Older versions: one tiny Workbench render creates the context, in a scratch scene.
    scene = bpy.data.scenes.new("algebraic_surfaces_gpu_init")
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(camera)
    scene.camera = camera
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.render.resolution_x = scene.render.resolution_y = 4
    window_scene = bpy.context.window.scene if bpy.context.window else None
    try:
        bpy.ops.render.render(scene=scene.name)
    finally:
        data = camera.data
        bpy.data.objects.remove(camera)
        bpy.data.cameras.remove(data)
        bpy.data.scenes.remove(scene)
        if window_scene is not None:
            bpy.context.window.scene = window_scene
    ensure_gpu.done = True


_registered_here = False


def ensure_registered():
    global _registered_here
    import bpy

    from .. import register

    if not hasattr(bpy.types.Object, "algebraic_surface"):
        register()
        _registered_here = True


def shutdown():
    """Unregister what ensure_registered registered (bpy 4.2 crashes at exit otherwise)."""
    global _registered_here
    from .. import unregister

    if _registered_here:
        unregister()
        _registered_here = False


def surface_object(surface, front=None, back=None):
    """A scene object carrying the surface, set through the same properties a user edits."""
    import bpy

    from . import properties

    obj = bpy.data.objects.new("Algebraic Surface", None)
    bpy.context.scene.collection.objects.link(obj)
    props = obj.algebraic_surface
    props.is_surface = True
    props.radius = surface.radius
    props.clip = surface.clip.upper()
    if front:
        props.front_color = front
    if back:
        props.back_color = back
    params = [(name, float(value), -10.0, 10.0) for name, value in surface.params.items()]
    if not properties.load_surface(props, surface.equation, params):
        raise ValueError(props.error)
    return obj


def _read(fb, width, height):
    buf = fb.read_color(0, 0, width, height, 4, 0, "FLOAT")
    buf.dimensions = width * height * 4
    return np.array(buf.to_list(), np.float32).reshape(height, width, 4)[::-1]


def render_scene(camera, frames=1, radius=1.0, clip="sphere", effect_set=None, lighting=None, matcap=None,
                 selection=None):  # fmt: skip
    """Colour (H, W, 4) uint8 (sRGB, as the viewport displays it), distance (H, W) float32 (NaN
    on a miss), frame times (ms).
    Without an explicit effect set, the view is treated as Solid shading, Studio lighting;
    matcap: the MatCap image's path for the `matcap` effect; selection: how selected objects
    look (drawing.selection_look; F12 and the CLI draw none)."""
    if effect_set is None:
        from ..shadergen import effects

        effect_set = effects.DEFAULT
    import bpy
    import gpu

    from . import drawing

    w, h = camera.width, camera.height
    near, far = camera.clip_range(radius, clip)
    view, proj = camera.view_matrix(), camera.projection_matrix(near, far)
    offscreen = gpu.types.GPUOffScreen(w, h, format="RGBA32F")
    depsgraph = bpy.context.evaluated_depsgraph_get()
    times = []
    try:
        with offscreen.bind():
            fb = gpu.state.active_framebuffer_get()
            for frame in range(frames + 1):
                start = time.perf_counter()
                fb.clear(color=(1.0, 1.0, 1.0, 0.0), depth=1.0)
                drawing.draw_scene(
                    depsgraph, view, proj, effect_set=effect_set, lighting=lighting, matcap=matcap,
                    selection=selection,
                )  # fmt: skip
                fb.read_color(0, 0, 1, 1, 4, 0, "FLOAT")  # waits for the GPU
                if frame:
                    times.append((time.perf_counter() - start) * 1000)
            color = _read(fb, w, h)
            fb.clear(color=(0.0, 0.0, 0.0, 0.0), depth=1.0)
            drawing.draw_scene(
                depsgraph,
                view,
                proj,
                output_distance=True,
                effect_set=effect_set,
                lighting=lighting,
                matcap=matcap,
            )
            data = _read(fb, w, h)
    finally:
        offscreen.free()
    rgba = colour.display_rgba8(color)
    distance = np.where(data[..., 3] > 0, data[..., 0], np.nan).astype(np.float32)
    return rgba, distance, times


def render(surface, camera, key, frames=1, front=None, back=None, lighting=None):
    """CLI entry: returns colour, distance, frame times and the compile time in ms."""
    ensure_gpu()
    ensure_registered()
    from ..shadergen import generator
    from . import drawing

    obj = surface_object(surface, front, back)
    props = obj.algebraic_surface
    props.root_finder = key.root_finder
    name, scale = generator.QUALITY_SETTING[key.root_finder]
    props.quality = dict(key.settings)[name] // scale
    rgba, distance, times = render_scene(camera, frames, surface.radius, surface.clip, key.effects, lighting)
    compile_ms = sum(drawing.state().cache.compile_ms.values())
    return rgba, distance, times, compile_ms
