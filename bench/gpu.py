"""On a machine with a GPU → bench/gpu.md (and gpu.json): frame times at 1920x1080, the default
pipeline against the 2007 seed, in bench.performance's perspective, orthographic and close-up
views of its presets (degree 4-12), and the default alone up to degree 24 (the product of d
planes; double precision from degree 19). The GPU's name heads the table.

Not part of `make bench`: the machines this project is built and tested on have no GPU (their
llvmpipe figures are bench/performance.md's). Each figure is the median of ROUNDS rounds, a
round timing the seed and then the default back to back, FRAMES frames each, every frame ended
with a GPU finish; the speed-up is the median of the rounds' ratios, as on llvmpipe.

    python -m bench.gpu [--size 1920x1080] [--rounds 5] [--frames 20] [--out DIR]

It needs Python 3.11 or later, numpy and moderngl with glcontext (requirements.txt's versions),
and an EGL driver for the GPU. On a headless NVIDIA machine with no system libEGL, unpack
Debian's libegl1, libglvnd0, libopengl0, libgl1, libglx0 and libgles2 into / first (dpkg -x)
and, if EGL finds no device, point __EGL_VENDOR_LIBRARY_FILENAMES at the driver's
10_nvidia.json. About a minute of GPU time, most of it compiling.
"""

import argparse
import dataclasses
import json
import statistics
from pathlib import Path

from addon.core import presets
from addon.render_moderngl import ModernglRenderer
from addon.shadergen import generator

from . import performance
from .performance import geomean

OUT = Path(__file__).resolve().parent
GROWTH_DEGREES = [4, 8, 12, 16, 20, 24]


def _camera(surface, view, width, height):
    square = performance.view_camera(surface, view, height)
    return dataclasses.replace(square, width=width, height=height)


def _frames(renderer, surface, camera, key, frames):
    return renderer.render(surface, camera, key, frames=frames)[2]


def speed_rows(renderer, width, height, rounds, frames):
    rows = []
    for name in performance.PRESETS:
        surface = presets.get(name).surface()
        keys = [generator.make_key(surface.degree, "seed"), generator.make_key(surface.degree)]
        for view in performance.VIEWS:
            camera = _camera(surface, view, width, height)
            for key in keys:
                renderer.render(surface, camera, key, frames=1)  # compile, warm up
            timed = [[statistics.median(_frames(renderer, surface, camera, k, frames)) for k in keys]
                     for _ in range(rounds)]  # fmt: skip
            row = {"surface": name, "degree": surface.degree, "view": view,
                   "seed_ms": statistics.median(t[0] for t in timed),
                   "default_ms": statistics.median(t[1] for t in timed),
                   "speed_up": statistics.median(t[0] / t[1] for t in timed)}  # fmt: skip
            rows.append(row)
            print(f"{name:14s} {view:12s} seed {row['seed_ms']:.2f} ms, default {row['default_ms']:.2f} ms",
                  flush=True)  # fmt: skip
        renderer.cache.clear()
    return rows


def growth_rows(renderer, width, height, rounds, frames):
    rows = []
    for d in GROWTH_DEGREES:
        surface = presets.product_of_planes(d)
        camera = _camera(surface, "perspective", width, height)
        key = generator.make_key(d)
        renderer.render(surface, camera, key, frames=1)
        ms = statistics.median(statistics.median(_frames(renderer, surface, camera, key, frames))
                               for _ in range(rounds))  # fmt: skip
        rows.append({"degree": d, "default_ms": ms, "double": generator.double_precision(key)})
        print(f"degree {d:2d}: {ms:.2f} ms", flush=True)
        renderer.cache.clear()
    return rows


def _speed_line(r):
    cells = [r["surface"], r["degree"], r["view"], f"{r['seed_ms']:.2f}", f"{r['default_ms']:.2f}",
             f"{r['speed_up']:.2f}x", f"{1000 / r['default_ms']:.0f}"]  # fmt: skip
    return "| " + " | ".join(str(c) for c in cells) + " |"


def _growth_line(r):
    precision = "double" if r["double"] else "single"
    cells = [r["degree"], f"{r['default_ms']:.2f}", f"{1000 / r['default_ms']:.0f}", precision]
    return "| " + " | ".join(str(c) for c in cells) + " |"


def write(result, out):
    width, height = result["size"]
    lines = [
        f"# Frame times on a GPU: {result['gpu']}",
        "",
        "`python -m bench.gpu` wrote this file: moderngl (EGL), OpenGL " + result["gl_version"] + ",",
        f"{width}x{height}. Each figure is the median of {result['rounds']} rounds of "
        f"{result['frames']} frames,",
        "each frame ended with a GPU finish; speed-up = the seed's frame time / the default's, the",
        "median of the rounds' ratios. Views as in bench/performance.md (llvmpipe).",
        "",
        "| surface | d | view | seed ms | default ms | speed-up vs seed | default frames/s |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += [_speed_line(r) for r in result["speed"]]
    lines += ["", "| view | geometric-mean speed-up, degrees 4-12 | at degree 12 |", "|---|---|---|"]
    for view in performance.VIEWS:
        rows = [r for r in result["speed"] if r["view"] == view]
        top = max(r["degree"] for r in rows)
        at_top = geomean(r["speed_up"] for r in rows if r["degree"] == top)
        lines.append(f"| {view} | {geomean(r['speed_up'] for r in rows):.2f}x | {at_top:.2f}x |")
    lines += [
        "",
        "## The default by degree (perspective, the product of d planes)",
        "",
        "| d | default ms | frames/s | precision |",
        "|---|---|---|---|",
    ]
    lines += [_growth_line(r) for r in result["growth"]]
    (out / "gpu.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (out / "gpu.json").write_text(json.dumps(result, indent=1), encoding="utf-8")


def _size(text):
    width, height = (int(v) for v in text.lower().split("x"))
    return width, height


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=_size, default=(1920, 1080), help="WxH, default 1920x1080")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--out", type=Path, default=OUT, help="folder for gpu.md and gpu.json")
    args = parser.parse_args()
    renderer = ModernglRenderer()
    info = renderer.ctx.info
    (width, height), rounds, frames = args.size, args.rounds, args.frames
    print(f"{info['GL_RENDERER']} ({info['GL_VERSION']})", flush=True)
    result = {
        "gpu": info["GL_RENDERER"],
        "gl_version": info["GL_VERSION"],
        "size": [width, height],
        "rounds": rounds,
        "frames": frames,
        "speed": speed_rows(renderer, width, height, rounds, frames),
        "growth": growth_rows(renderer, width, height, rounds, frames),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    write(result, args.out)
    print(f"wrote {args.out / 'gpu.md'}")


if __name__ == "__main__":
    main()
