"""jsurf's own gallery against jsurf's own pictures (../shared/reference/jsurf-examples: the 40
example files of jsurf 0.4.1 and the 256x256 picture jsurf renders of each, one sample a pixel).

The truth is jsurf, not our export: the same file rendered here must cover the same pixels
(surface mask: pixel != the file's background colour) and, lit by the file's own lights and
materials (SURFER lighting), show the same colours. The files are jsurf's and stay out of this
repository; where ../shared is not beside the checkout these tests are skipped, saying so.
"""

from pathlib import Path

import numpy as np
import pytest

from addon.core import jsurf
from addon.core.surface import Surface
from addon.shadergen import generator

EXAMPLES = Path(__file__).resolve().parent.parent.parent / "shared" / "reference" / "jsurf-examples"
FILES = sorted(EXAMPLES.glob("*.jsurf")) if EXAMPLES.is_dir() else []
SIZE = 256
MIN_IOU = 0.97  # the issue's bound, on every file (measured: 0.984-1.000, Labs' septic lowest)
MAX_MEDIAN_COLOUR = 1  # median over pixels both hit of the largest channel difference, 0-255 (measured: 0)
MAX_P90_COLOUR = 2  # and its 90th percentile (measured: at most 1)


def _files():
    if not FILES:
        reason = f"jsurf's examples (../shared/reference/jsurf-examples) are not at {EXAMPLES}"
        return [pytest.param(None, marks=pytest.mark.skip(reason=reason))]
    return [pytest.param(path, id=path.stem) for path in FILES]


def render_like_jsurf(renderer, path, size=SIZE, text=None):
    """(rgb, mask, file) of a .jsurf file (or its text) the way `render --jsurf` draws it."""
    js = jsurf.load(path.read_bytes() if text is None else text)
    surface = Surface(js.equation, js.params, js.radius, "sphere")
    front, back = jsurf.colours(js)
    color, depth, _ = renderer.render(surface, jsurf.view_camera(js, size, size),
                                      generator.make_key(surface.degree), front=front, back=back,
                                      **jsurf.lighting(js))  # fmt: skip
    return color[..., :3].astype(int), np.isfinite(depth), js


def jsurf_picture(path, js):
    from PIL import Image

    rgb = np.asarray(Image.open(path.with_suffix(".png")).convert("RGB")).astype(int)
    background = np.round(np.array(js.background) * 255).astype(int)
    return rgb, np.abs(rgb - background).max(axis=-1) > 0


@pytest.mark.parametrize("path", _files())
def test_every_gallery_file_covers_jsurfs_pixels_in_jsurfs_colours(gl_renderer, path):
    rgb, mask, js = render_like_jsurf(gl_renderer, path)
    ref_rgb, ref_mask = jsurf_picture(path, js)
    iou = (mask & ref_mask).sum() / (mask | ref_mask).sum()
    assert iou >= MIN_IOU, f"{path.stem}: IoU {iou:.4f}"
    both = mask & ref_mask
    diff = np.abs(rgb - ref_rgb).max(axis=-1)[both]
    assert np.median(diff) <= MAX_MEDIAN_COLOUR, f"{path.stem}: median colour difference {np.median(diff)}"
    assert np.percentile(diff, 90) <= MAX_P90_COLOUR, f"{path.stem}: p90 {np.percentile(diff, 90)}"


@pytest.mark.parametrize("path", _files())
def test_every_gallery_file_exported_again_renders_the_same_picture(gl_renderer, path):
    rgb, mask, js = render_like_jsurf(gl_renderer, path)
    again, again_mask, _ = render_like_jsurf(gl_renderer, path, text=jsurf.dump(js).encode())
    assert np.array_equal(mask, again_mask)
    assert np.abs(rgb - again)[mask].max() <= 1
