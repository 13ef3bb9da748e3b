"""Judging real-window screenshots against float64 truth cast from the region's own matrices.

For each region pixel the ray runs from the near clip plane to the far one through the pixel
centre (Blender's perspective matrix = window_matrix @ view_matrix, inverted in float64). The
surface's first root in its view volume comes from the float64 reference caster
(addon/core/reference.py); the crossing mesh is a box, intersected exactly. The screenshot's
pixel is told by hue: the surface is drawn green, the mesh blue, the background grey.
"""

from dataclasses import dataclass

import numpy as np

from addon.core import reference
from addon.core.surface import Surface

BORDER = 2  # pixels from a silhouette or from the surface/mesh crossing curve are not judged
HUE_MARGIN = 12  # a channel must lead the others by this much (0-255) to name the pixel's hue


@dataclass
class Truth:
    surface: np.ndarray  # (H, W) distance along the ray from the near plane to the surface, NaN: miss
    mesh: np.ndarray  # the same for the mesh
    ambiguous: np.ndarray  # (H, W) bool: the float64 reference cannot be sure of the surface

    @property
    def surface_nearer(self):
        return np.isfinite(self.surface) & ~(self.mesh <= self.surface)

    @property
    def mesh_nearer(self):
        return np.isfinite(self.mesh) & ~(self.surface <= self.mesh)


def region_rays(region, stride=1):
    """Near-plane starts and unit directions (H', W', 3) for every stride-th pixel centre, row 0 at
    the top, the distance to the far plane along each; with the pixel rows and columns they
    belong to."""
    w, h = region["width"], region["height"]
    rows = np.arange(0, h, stride)
    cols = np.arange(0, w, stride)
    ndc_x = (cols + 0.5) / w * 2 - 1
    ndc_y = 1 - (rows + 0.5) / h * 2
    x, y = np.meshgrid(ndc_x, ndc_y)
    inverse = np.linalg.inv(np.array(region["window"]) @ np.array(region["view"]))

    def unproject(z):
        points = np.stack([x, y, np.full_like(x, z), np.ones_like(x)], axis=-1) @ inverse.T
        return points[..., :3] / points[..., 3:]

    near, far = unproject(-1.0), unproject(1.0)
    dirs = far - near
    length = np.linalg.norm(dirs, axis=-1)
    return near, dirs / length[..., None], length, rows, cols


def _to_local(matrix, starts, dirs):
    """Rays in an object's local frame; the local unit direction's world length per unit t."""
    inverse = np.linalg.inv(np.asarray(matrix, float))
    local_starts = starts @ inverse[:3, :3].T + inverse[:3, 3]
    local_dirs = dirs @ inverse[:3, :3].T
    scale = np.linalg.norm(local_dirs, axis=-1, keepdims=True)
    return local_starts, local_dirs / scale, 1 / scale[..., 0]


def surface_distance(spec, matrix, starts, dirs):
    surface = Surface(spec["equation"], spec["params"], spec["radius"], spec["clip"])
    local_starts, local_dirs, world_per_t = _to_local(matrix, starts, dirs)
    image = reference.cast(surface.monomials, local_starts, local_dirs, surface.radius, surface.clip)
    return image.depth * world_per_t, image.ambiguous


def box_distance(half, matrix, starts, dirs):
    """The first crossing of rays with the faces of the box |p_i| <= half in the mesh's frame
    (slab test): where the near plane cuts the box, its far faces are seen, as Blender draws a
    clipped mesh."""
    local_starts, local_dirs, world_per_t = _to_local(matrix, starts, dirs)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1 / local_dirs
        lo, hi = (-half - local_starts) * inv, (half - local_starts) * inv
        t0 = np.nanmax(np.minimum(lo, hi), axis=-1)
        t1 = np.nanmin(np.maximum(lo, hi), axis=-1)
    hit = (t1 > t0) & (t1 >= 0)
    return np.where(hit, np.where(t0 >= 0, t0, t1), np.nan) * world_per_t


def truth(manifest, shot, region, stride=1):
    starts, dirs, far, rows, cols = region_rays(region, stride)
    surface, ambiguous = surface_distance(manifest["surface"], shot["surface_matrix"], starts, dirs)
    mesh = box_distance(manifest["mesh"]["half"], shot["mesh_matrix"], starts, dirs)
    surface[surface > far] = np.nan  # the far clip plane hides what lies beyond it
    mesh[mesh > far] = np.nan
    return Truth(surface, mesh, ambiguous), rows, cols


def region_pixels(image, window_size, region, rows, cols):
    """The screenshot's RGB at the region's pixels (window y runs up from the bottom)."""
    top = window_size[1] - region["y"] - region["height"]
    rgb = np.asarray(image)[..., :3].astype(int)
    return rgb[np.ix_(top + rows, region["x"] + cols)]


def hue_masks(rgb):
    """(green, blue) masks: pixels whose green (blue) channel leads the other two."""
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    green = (g > r + HUE_MARGIN) & (g > b + HUE_MARGIN)
    blue = (b > r + HUE_MARGIN) & (b > g + HUE_MARGIN)
    return green, blue


def _dilate(mask, steps):
    out = mask.copy()
    for _ in range(steps):
        grown = out.copy()
        grown[1:] |= out[:-1]
        grown[:-1] |= out[1:]
        grown[:, 1:] |= out[:, :-1]
        grown[:, :-1] |= out[:, 1:]
        out = grown
    return out


def judged(t, stride=1):
    """Pixels away from every boundary of the truth's classes, where the reference is sure."""
    cls = np.where(t.surface_nearer, 1, np.where(t.mesh_nearer, 2, 0))
    edge = np.zeros(cls.shape, bool)
    edge[1:] |= cls[1:] != cls[:-1]
    edge[:-1] |= cls[1:] != cls[:-1]
    edge[:, 1:] |= cls[:, 1:] != cls[:, :-1]
    edge[:, :-1] |= cls[:, 1:] != cls[:, :-1]
    return ~_dilate(edge | t.ambiguous, max(1, BORDER // stride))


def opaque_scores(t, rgb, keep, stride=1):
    """Shares of the judged pixels that show what is nearer: (surface, mesh, counts)."""
    green, blue = hue_masks(rgb)
    ok = judged(t, stride) & keep
    s, m = t.surface_nearer & ok, t.mesh_nearer & ok
    return (float(np.mean(green[s])) if s.any() else np.nan,
            float(np.mean(blue[m])) if m.any() else np.nan,
            int(s.sum()), int(m.sum()))  # fmt: skip
