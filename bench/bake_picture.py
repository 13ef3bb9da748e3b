"""`make gallery` → docs/bake.png: a surface baked to a mesh and rendered with Cycles (left)
beside the viewport's ray-cast picture from the same camera (right).

python -m bench.bake_picture docs/bake.png [--preset barth_sextic] [--size 360] [--resolution 192]
"""

import argparse
import math

import numpy as np
from PIL import Image, ImageDraw


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("--preset", default="barth_sextic")
    parser.add_argument("--size", type=int, default=360)
    parser.add_argument("--resolution", type=int, default=192)
    parser.add_argument("--samples", type=int, default=48)
    args = parser.parse_args()

    import bpy
    from mathutils import Vector

    from addon.blender import headless
    from addon.core import presets
    from addon.core.camera import Camera

    headless.ensure_gpu()
    bpy.ops.wm.read_homefile(use_empty=True)
    headless.ensure_registered()
    preset = presets.get(args.preset)
    bpy.ops.object.algebraic_surface_add(preset=preset.name)
    surface_obj = bpy.context.active_object
    bpy.ops.object.algebraic_surface_to_mesh(resolution=args.resolution, live=True)
    scene = bpy.context.scene
    direction = np.array(preset.camera, float)
    eye = direction / np.linalg.norm(direction) * math.sqrt(17.0) * preset.radius
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    scene.collection.objects.link(cam)
    cam.data.sensor_fit, cam.data.angle_y = "VERTICAL", math.radians(40.0)
    cam.location = tuple(eye)
    cam.rotation_euler = (-Vector(cam.location)).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    sun = bpy.data.objects.new("Sun", bpy.data.lights.new("Sun", "SUN"))
    scene.collection.objects.link(sun)
    sun.rotation_euler = (math.radians(40), math.radians(10), math.radians(-30))
    sun.data.energy = 3.0
    scene.world = bpy.data.worlds.new("World")
    scene.world.color = (0.35, 0.35, 0.38)
    scene.render.engine = "CYCLES"
    scene.cycles.device, scene.cycles.samples = "CPU", args.samples
    scene.render.resolution_x = scene.render.resolution_y = args.size
    scene.render.film_transparent = False
    bpy.ops.render.render()
    result = bpy.data.images["Render Result"]
    path = bpy.app.tempdir + "cycles.png"
    result.save_render(path)
    cycles = np.array(Image.open(path).convert("RGB"))
    camera = Camera(tuple(eye), width=args.size, height=args.size)
    viewport, _, _ = headless.render_scene(camera, 1, preset.radius, preset.clip)
    viewport = Image.alpha_composite(
        Image.new("RGBA", (args.size, args.size), "white"), Image.fromarray(viewport)
    )
    sheet = Image.new("RGB", (2 * args.size, args.size + 24), "white")
    sheet.paste(Image.fromarray(cycles), (0, 0))
    sheet.paste(viewport.convert("RGB"), (args.size, 0))
    draw = ImageDraw.Draw(sheet)
    stats = surface_obj.name, args.resolution
    draw.text((6, args.size + 5), f"Cycles: the baked mesh ({stats[1]} cells across)", fill=(30, 30, 30))
    draw.text((args.size + 6, args.size + 5), "Viewport: the ray-cast surface", fill=(30, 30, 30))
    sheet.save(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
