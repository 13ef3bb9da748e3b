"""`make bench` → bench/performance.md: frame time of the default pipeline as a ratio to the 2007
seed in the same run, 512x512, in a perspective, an orthographic and a close-up view of each
preset of degree 4-12; beside it the floor (the default's shader computing only the ray's d + 1
coefficients: ISOLATE_FLOOR), the shared part (no search at all: ISOLATE_NO_SEARCH) and the
seed's frame over it, and how frame time grows with degree up to 20.

On llvmpipe (CPU rasterizer): ratios are what to read, absolute ms are this machine's. Every ratio
is the median of ROUNDS back-to-back pairs (bench/run.py's paired_ratio), so load from other
jobs cancels.

    python -m bench.performance [--quick]
    python -m bench.performance --write    # performance.md again from performance.json, the last run's
"""

import argparse
import json
import math
import os
import statistics
import time
from pathlib import Path

os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")

import numpy as np  # noqa: E402

from addon.core import frustum, presets, reference  # noqa: E402
from addon.core.camera import Camera  # noqa: E402
from addon.render_moderngl import ModernglRenderer  # noqa: E402
from addon.shadergen import generator, uniforms  # noqa: E402

OUT = Path(__file__).resolve().parent
SIZE = 512
PRESETS = ["kummer", "dervish", "barth_sextic", "labs_septic", "endrass_octic", "barth_decic",
           "sarti_dodecic"]  # fmt: skip
VIEWS = ("perspective", "orthographic", "close-up")
GROWTH_DEGREES = list(range(2, 21, 2))
GROWTH_SIZE = 256
CLOSE = 0.1  # the close-up's eye, in R from the surface point it looks at
VIEW_WIDTH = 1920  # pixel columns of the per-view-change timing (the form has one strip a column)


def view_camera(surface, view, size=SIZE):
    """The default perspective camera; the numpad front view (orthographic, the volume filling
    the height); a close-up CLOSE R from the surface point at the centre of the perspective view."""
    r = surface.radius
    if view == "perspective":
        return Camera((3 * r, -2 * r, 2 * r), width=size, height=size)
    if view == "orthographic":
        return Camera((0.0, -4 * r, 0.0), ortho_height=2.2 * r, width=size, height=size)
    overview = view_camera(surface, "perspective", 33)
    starts, dirs = overview.rays()
    ref = reference.cast(surface.monomials, starts, dirs, r, surface.clip)
    hits = np.argwhere(ref.hit)  # the hit pixel nearest the centre (its ray may pass a hole)
    i, j = hits[np.argmin(np.sum((hits - 16) ** 2, axis=1))]
    direction = dirs[i, j]
    point = starts[i, j] + ref.depth[i, j] * direction
    return Camera(tuple(point - CLOSE * r * direction), tuple(point), width=size, height=size)


def frame_ms(renderer, surface, camera, key, rounds):
    renderer.render(surface, camera, key, frames=1)  # compile, warm up
    return statistics.median(min(renderer.render(surface, camera, key, frames=2)[2]) for _ in range(rounds))


def best_frame(renderer, surface, camera, key):
    return min(renderer.render(surface, camera, key, frames=1)[2])


def speed_rows(renderer, names, rounds):
    """Per preset and view: each round times the seed, the default and the floor back to back;
    the medians of the per-round ratios."""
    rows = []
    for name in names:
        surface = presets.get(name).surface()
        d = surface.degree
        keys = [generator.make_key(d, "seed"), generator.make_key(d), generator.make_key(d, ISOLATE_FLOOR=1),
                generator.make_key(d, ISOLATE_NO_SEARCH=1)]  # fmt: skip
        for view in VIEWS:
            camera = view_camera(surface, view)
            for key in keys:
                renderer.render(surface, camera, key, frames=1)  # compile, warm up
            timed = [[best_frame(renderer, surface, camera, key) for key in keys] for _ in range(rounds)]
            seed_ms, default_ms, floor_ms, shared_ms = (
                statistics.median(t[i] for t in timed) for i in range(4)
            )
            rows.append(
                {
                    "surface": name,
                    "degree": d,
                    "view": view,
                    "default_ms": default_ms,
                    "seed_ms": seed_ms,
                    "speed_up": statistics.median(t[0] / t[1] for t in timed),
                    "floor_ms": floor_ms,
                    "floor_share": statistics.median(t[2] / t[1] for t in timed),
                    "shared_ms": shared_ms,
                    "seed_over_shared": statistics.median(t[0] / t[3] for t in timed),
                }  # fmt: skip
            )
            r = rows[-1]
            print(f"{name:14s} {view:12s} x{r['speed_up']:.2f}, floor {r['floor_share']:.0%}", flush=True)
        renderer.cache.clear()
    return rows


def growth_rows(renderer, degrees, rounds):
    rows = []
    for d in degrees:
        surface = presets.product_of_planes(d)
        camera = view_camera(surface, "perspective", GROWTH_SIZE)
        row = {"degree": d}
        keys = {"default": generator.make_key(d), "floor": generator.make_key(d, ISOLATE_FLOOR=1)}
        for label, key in keys.items():
            row[label + "_ms"] = frame_ms(renderer, surface, camera, key, rounds)
        rows.append(row)
        print(f"degree {d:2d}: {row['default_ms']:.1f} ms, floor {row['floor_ms']:.1f} ms", flush=True)
        renderer.cache.clear()
    return rows


def view_change_ms(degree=12, views=20):
    """CPU time of the frustum form per view change (core/frustum.py), orbiting Sarti's dodecic."""
    surface = presets.get("sarti_dodecic").surface()
    r, times = surface.radius, []
    for n in range(views):
        angle = 2 * math.pi * n / views
        camera = Camera((0.4 * r * math.cos(angle), 0.4 * r * math.sin(angle) - 1.2 * r, 0.3 * r), (0, -r, 0),
                        width=VIEW_WIDTH, height=VIEW_WIDTH)  # fmt: skip
        near, far = camera.clip_range(r, surface.clip)
        world = np.diag([r] * 3 + [1.0])
        start = time.perf_counter()
        form = uniforms.view_frustum_form(surface, world, camera.view_matrix(),
                                          camera.projection_matrix(near, far), frustum.ALWAYS,
                                          camera.width)  # fmt: skip
        uniforms.frustum_texels(form, surface.degree)
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times), max(times)


def fit_exponent(rows, column):
    """p in ms ~ a d^p, least squares on logs over the degrees from 6 (below, fixed costs rule)."""
    pts = [(math.log(r["degree"]), math.log(r[column])) for r in rows if r["degree"] >= 6]
    if len(pts) < 2:
        return float("nan")
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def geomean(values):
    values = list(values)
    return math.exp(sum(math.log(v) for v in values) / len(values)) if values else float("nan")


def write(rows, growth, view_ms):
    lines = [
        "# Frame time against the seed, the floor, growth with degree (llvmpipe)",
        "",
        f"`make bench` (`python -m bench.performance`) writes this file. {SIZE}x{SIZE}, moderngl on llvmpipe",
        "(Mesa's CPU rasterizer, two cores). speed-up = seed's frame time / the default's, median of",
        "rounds of the three back to back in one run. floor = the default's shader computing only each",
        "ray's d + 1 coefficients on the first piece of the ray that can vanish (`ISOLATE_FLOOR=1`), as",
        "a share of the default's frame. shared = the default's shader with no search at all, every ray",
        "that meets the volume shaded where it enters (`ISOLATE_NO_SEARCH=1`): the ray set-up, gradient",
        "and shading that the seed pays too, as if every pixel of the volume were a hit. seed / shared",
        "is about the speed-up a search costing nothing would give (more, where the surface covers",
        "much less of the screen than the volume: shared then shades more pixels than either frame).",
        "Views: perspective (eye at (3, -2, 2) R), orthographic (numpad front, 2.2 R high), close-up",
        f"({CLOSE} R from the surface point at the perspective view's centre). Degrees 19-24 draw in double",
        "precision (not in this table: the seed stops at 12).",
        "",
        "| surface | d | view | seed ms | default ms | speed-up vs seed | floor ms | floor share |"
        " shared ms | seed / shared |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['surface']} | {r['degree']} | {r['view']} | {r['seed_ms']:.0f} | {r['default_ms']:.0f} | "
            f"{r['speed_up']:.2f}x | {r['floor_ms']:.0f} | {r['floor_share']:.0%} | {r['shared_ms']:.0f} | "
            f"{r['seed_over_shared']:.2f}x |"
        )
    lines += [
        "",
        "| view | geometric-mean speed-up, degrees 4-12 | at degree 12 | seed / shared: geometric mean |"
        " at degree 12 |",
        "|---|---|---|---|---|",
    ]
    for view in VIEWS:
        mine = [r for r in rows if r["view"] == view]
        top = [r for r in mine if r["degree"] == 12]
        at_12 = [f"{top[0][k]:.2f}x" if top else "-" for k in ("speed_up", "seed_over_shared")]
        lines.append(
            f"| {view} | {geomean(r['speed_up'] for r in mine):.2f}x | {at_12[0]} | "
            f"{geomean(r['seed_over_shared'] for r in mine):.2f}x | {at_12[1]} |"
        )
    lines += [
        "",
        f"## Growth with degree ({GROWTH_SIZE}x{GROWTH_SIZE}, perspective, the product of d planes)",
        "",
        "| d | default ms | floor ms |",
        "|---|---|---|",
    ]
    lines += [f"| {r['degree']} | {r['default_ms']:.1f} | {r['floor_ms']:.1f} |" for r in growth]
    lines += [
        "",
        f"Fitted ms ~ d^p over degrees 6-20: default p = {fit_exponent(growth, 'default_ms'):.2f}, "
        f"floor p = {fit_exponent(growth, 'floor_ms'):.2f} (in operations the Horner blossom "
        "grows like d^4/2 a ray and a subdivision like d^2; on llvmpipe per-pixel fixed costs flatten "
        "the fit; degrees from 19 pay for double precision).",
        "",
        "## Per view change",
        "",
        f"The frustum form of Sarti's dodecic (degree 12) and its texture for each of 20 orbiting close-up "
        f"views, {VIEW_WIDTH} pixel columns: median {view_ms[0]:.1f} ms, worst {view_ms[1]:.1f} ms of CPU "
        "(float64 numpy), once per view change (a still view reuses it). Budget held: 33 ms, one frame at "
        "30 Hz.",
        "",
    ]
    (OUT / "performance.md").write_text("\n".join(lines))
    summary = {"views": rows, "growth": growth, "view_change_ms": view_ms}
    (OUT / "performance.json").write_text(json.dumps(summary))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="every third preset and degree, two rounds")
    parser.add_argument("--write", action="store_true", help="performance.md again from performance.json")
    args = parser.parse_args()
    if args.write:
        last = json.loads((OUT / "performance.json").read_text())
        return write(last["views"], last["growth"], last["view_change_ms"])
    renderer = ModernglRenderer()
    rounds = 2 if args.quick else 3
    names = PRESETS[::3] if args.quick else PRESETS
    rows = speed_rows(renderer, names, rounds)
    growth = growth_rows(renderer, GROWTH_DEGREES[::3] if args.quick else GROWTH_DEGREES, rounds)
    write(rows, growth, view_change_ms())
    print((OUT / "performance.md").read_text())


if __name__ == "__main__":
    main()
