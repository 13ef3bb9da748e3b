"""Shared helpers of the Blender tests."""

import numpy as np

from addon.core.camera import Camera


def camera_for(radius, size=96, **kw):
    eye = kw.pop("eye", (3 * radius, -2 * radius, 2 * radius))
    return Camera(eye, width=size, height=size, **kw)


def render(camera, radius=1.0, clip="sphere", frames=1):
    from addon.blender import headless

    return headless.render_scene(camera, frames, radius, clip)


def hit_agreement(a, b):
    return float(np.mean(np.isfinite(a) == np.isfinite(b)))


def add_surface(bpy, preset=None, equation=None):
    if preset:
        bpy.ops.object.algebraic_surface_add(preset=preset)
    else:
        bpy.ops.object.algebraic_surface_add(equation=equation)
    return bpy.context.active_object
