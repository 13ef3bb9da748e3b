"""Display encoding of rendered colours.

The shaders work in scene-linear colour, as Blender's colour properties are. Blender's viewport
shows them through the display transform, sRGB (checked in a real window: a flat colour of 0.05
linear appears as 63 of 255, not 13 — blender_tests/test_window.py), so the headless renderers
encode their pictures the same way: the sRGB transfer function (IEC 61966-2-1) on red, green
and blue; alpha stays linear coverage.
"""

import numpy as np


def srgb_encode(linear):
    """sRGB-encoded values in [0, 1] of linear ones (clipped to [0, 1] first)."""
    c = np.clip(np.asarray(linear, float), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def display_rgba8(rgba):
    """(H, W, 4) float linear RGBA -> uint8 with sRGB-encoded colour and linear alpha."""
    rgba = np.asarray(rgba, float)
    out = np.empty(rgba.shape, np.uint8)
    out[..., :3] = (srgb_encode(rgba[..., :3]) * 255 + 0.5).astype(np.uint8)
    out[..., 3] = (np.clip(rgba[..., 3], 0.0, 1.0) * 255 + 0.5).astype(np.uint8)
    return out


def srgb_decode(encoded):
    """Linear values of sRGB-encoded ones in [0, 1] (the inverse of srgb_encode)."""
    c = np.clip(np.asarray(encoded, float), 0.0, 1.0)
    return np.where(c <= 0.04045, c / 12.92, np.power((c + 0.055) / 1.055, 2.4))
