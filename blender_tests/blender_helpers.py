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


def linear8(color):
    """A rendered picture (sRGB, as Blender displays it) back in linear 0-255 values, alpha kept:
    for tests that read quantities (curvature, light) out of the colour."""
    from addon.core.colour import srgb_decode

    out = np.array(color, copy=True)
    out[..., :3] = (srgb_decode(out[..., :3] / 255.0) * 255 + 0.5).astype(np.uint8)
    return out


def camera_of(obj, size):
    """The contract's camera for a Blender camera object, by Blender's documented conventions:
    it looks along its local -Z with +Y up; with sensor fit VERTICAL, ortho_scale (or angle_y) is
    the view's height."""
    m = np.array(obj.matrix_world)
    eye, forward, up = m[:3, 3], -m[:3, 2], m[:3, 1]
    target = tuple(eye + forward)
    if obj.data.type == "ORTHO":
        return Camera(
            tuple(eye), target, tuple(up), ortho_height=obj.data.ortho_scale, width=size, height=size
        )
    return Camera(tuple(eye), target, tuple(up), fov=np.degrees(obj.data.angle_y), width=size, height=size)
