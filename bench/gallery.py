"""`make gallery`: every preset through the headless Blender engine, as a labelled contact sheet.

python -m bench.gallery docs/gallery.png [--size 200] [--columns 6]
"""

import argparse
import math
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from addon.core import presets
from addon.core.camera import Camera


def render_preset(bpy, preset, size):
    from addon.blender import headless

    bpy.ops.wm.read_homefile(use_empty=True)
    headless.ensure_registered()
    bpy.ops.object.algebraic_surface_add(preset=preset.name)
    direction = np.array(preset.camera, float)
    eye = direction / np.linalg.norm(direction) * math.sqrt(17.0) * preset.radius
    camera = Camera(tuple(eye), width=size, height=size)
    rgba, _, _ = headless.render_scene(camera, 1, preset.radius, preset.clip)
    return rgba


def contact_sheet(tiles, labels, size, columns):
    rows = math.ceil(len(tiles) / columns)
    label_h = 30
    sheet = Image.new("RGB", (columns * size, rows * (size + label_h)), "white")
    draw = ImageDraw.Draw(sheet)
    for n, (tile, label) in enumerate(zip(tiles, labels, strict=True)):
        x, y = (n % columns) * size, (n // columns) * (size + label_h)
        image = Image.fromarray(tile, "RGBA")
        sheet.paste(image, (x, y), image)
        for line, text in enumerate(label):
            draw.text((x + 4, y + size + 2 + 13 * line), text, fill=(30, 30, 30))
    return sheet


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("--size", type=int, default=200)
    parser.add_argument("--columns", type=int, default=6)
    args = parser.parse_args()
    import bpy

    from addon.blender import headless

    headless.ensure_gpu()
    headless.ensure_registered()
    items = sorted(presets.all_presets().values(), key=lambda p: (p.degree, p.name))
    tiles = [render_preset(bpy, p, args.size) for p in items]
    ascii_title = {ord("ß"): "ss"}  # the default bitmap font has no ß
    labels = [(p.title.translate(ascii_title)[:34], f"degree {p.degree}  ({p.name})") for p in items]
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    contact_sheet(tiles, labels, args.size, args.columns).save(args.out)
    print(f"wrote {args.out} ({len(items)} presets)")


if __name__ == "__main__":
    main()
