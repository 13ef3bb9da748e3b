"""`make bench`: close-ups with and without the frustum form, and what the form costs.

On llvmpipe through the moderngl renderer, one process. Writes bench/closeup.{md,json}:

- close-ups: a camera 1e-1 .. 1e-4 R from a node (Cayley's (1, 1, -1), Barth's (1, 1, 1),
  one of Kummer's), fov 40, judged by the float64 reference: hit/miss agreement over all
  pixels, share of common hits within 1e-4 of the reference distance (relative), median;
  the default (FRUSTUM = 1: view rays read the frustum form) against FRUSTUM = 0;
- cost: frame time of the default over the volume's form (FRUSTUM = 0) in one run, in an
  overview (perspective, orthographic) and a zoomed view (the volume fills the screen), and the
  CPU time of one view change (core/frustum.py).

    python -m bench.closeup                     (the tables)
    python -m bench.closeup --picture FILE.png  (docs/closeup.png: Cayley's node from 1e-1,
                                                 1e-3 and 1e-4 R, the volume's form above)
"""

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np

from addon.core import frustum, presets, reference
from addon.core.camera import Camera
from addon.core.singular import singular_points
from addon.render_moderngl import ModernglRenderer
from addon.shadergen import generator, uniforms

from .run import paired_ratio

OUT = Path(__file__).resolve().parent
SIZE = 128
DIRECTION = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
DISTANCES = (1e-1, 1e-2, 1e-3, 1e-4)
COST_SURFACES = ["cayley_cubic", "kummer", "dervish", "barth_sextic", "labs_septic", "endrass_octic",
                 "barth_decic", "sarti_dodecic"]  # fmt: skip


def node_of(name, surface):
    closed = {"cayley_cubic": (1.0, 1.0, -1.0), "barth_sextic": (1.0, 1.0, 1.0)}
    if name in closed:
        return np.array(closed[name])
    points = singular_points(surface.monomials, surface.radius, surface.clip)
    return points[np.argmax(points @ [0.3, 0.2, 0.1])]


def measure(depth, ref):
    both = np.isfinite(depth) & ref.hit
    rel = np.abs(depth[both] - ref.depth[both]) / ref.depth[both]
    return {
        "agreement": float(np.mean(np.isfinite(depth) == ref.hit)),
        "within_1e-4": float(np.mean(rel <= 1e-4)) if rel.size else 1.0,
        "median": float(np.median(rel)) if rel.size else 0.0,
    }


def closeups(renderer):
    rows = []
    for name in ("cayley_cubic", "kummer", "barth_sextic"):
        surface = presets.get(name).surface()
        node = node_of(name, surface)
        for distance in DISTANCES:
            cam = Camera(
                tuple(node + distance * surface.radius * DIRECTION), tuple(node), width=SIZE, height=SIZE
            )
            ref = reference.render(surface.monomials, cam, surface.radius, surface.clip)
            row = {"surface": name, "distance": distance}
            for label, mode in (("volume", frustum.NEVER), ("default", frustum.ALWAYS)):
                key = generator.make_key(surface.degree, FRUSTUM=mode)
                row[label] = measure(renderer.render(surface, cam, key)[1], ref)
            rows.append(row)
            print(name, distance, row["volume"], row["default"], flush=True)
    return rows


def views(surface):
    r = surface.radius
    return {
        "perspective": Camera((3 * r, -2 * r, 2 * r), width=SIZE, height=SIZE),
        "orthographic": Camera((3 * r, -2 * r, 2 * r), width=SIZE, height=SIZE, ortho_height=2.2 * r),
        "zoomed": Camera((1.6 * r, -1.1 * r, 1.1 * r), width=SIZE, height=SIZE),
    }


def view_change_ms(surface, cam, repeats=3):
    near, far = cam.clip_range(surface.radius, surface.clip)
    world_from_q = np.diag([surface.radius] * 3 + [1.0])
    q_from_view = np.linalg.inv(cam.view_matrix() @ world_from_q)
    projection = cam.projection_matrix(near, far)
    mono = surface.normalized_monomials()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        form = frustum.frustum_form(mono, q_from_view, projection, surface.clip, cam.width)
        uniforms.frustum_texels(form, surface.degree)
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times), len(form.strips), form.table.size


def costs(renderer):
    rows = []
    for name in COST_SURFACES:
        surface = presets.get(name).surface()
        row = {"surface": name, "degree": surface.degree}
        always = generator.make_key(surface.degree, FRUSTUM=frustum.ALWAYS)
        never = generator.make_key(surface.degree, FRUSTUM=frustum.NEVER)
        for label, cam in views(surface).items():
            row[label] = paired_ratio(renderer, surface, cam, always, never)[0]
        row["view_change_ms"], row["strips"], row["of"] = view_change_ms(
            surface, views(surface)["perspective"]
        )
        rows.append(row)
        print(row, flush=True)
    return rows


def write(close, cost):
    lines = [
        "# Close-ups and the frustum form (llvmpipe)",
        "",
        "`make bench` writes this file (`python -m bench.closeup`). Close-ups: a camera the given "
        f"distance (in R) from a node, fov 40, {SIZE}x{SIZE}, against the float64 reference; hit/miss "
        "agreement over all pixels, the share of common hits within 1e-4 of the reference distance "
        "(relative) and their median relative error. *volume*: `FRUSTUM=0`, the volume's Bernstein "
        "form; *default*: `FRUSTUM=1`, view rays read the frustum form.",
        "",
        "| surface | distance | volume: agree | within 1e-4 | median "
        "| default: agree | within 1e-4 | median |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in close:
        v, d = r["volume"], r["default"]
        lines.append(
            f"| {r['surface']} | {r['distance']:.0e} | {v['agreement']:.4f} | {v['within_1e-4']:.4f} | "
            f"{v['median']:.1e} | {d['agreement']:.4f} | {d['within_1e-4']:.4f} | {d['median']:.1e} |"
        )
    lines += [
        "",
        "What the form costs: frame time of the default (`FRUSTUM=1`: the form, and no volume's "
        "path in the program) over the volume's form (`FRUSTUM=0`), median of paired rounds in one "
        "run; *zoomed*: a camera 2.2 R from the centre, the volume filling the screen. CPU: "
        "one view change (the form in float64 and its texture), ms; strips stored of all "
        "(slabs x pixel columns x rows: the others have one sign and are skipped unread).",
        "",
        "| surface | d | perspective | orthographic | zoomed | view change (ms) | strips |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in cost:
        lines.append(
            f"| {r['surface']} | {r['degree']} | {r['perspective']:.2f} | {r['orthographic']:.2f} | "
            f"{r['zoomed']:.2f} | {r['view_change_ms']:.0f} | {r['strips']} of {r['of']} |"
        )
    (OUT / "closeup.md").write_text("\n".join(lines) + "\n")
    (OUT / "closeup.json").write_text(json.dumps({"closeups": close, "costs": cost}, indent=1) + "\n")


def picture(path, size=192):
    from PIL import Image

    renderer = ModernglRenderer()
    surface = presets.get("cayley_cubic").surface()
    node = node_of("cayley_cubic", surface)
    rows = []
    for mode in (frustum.NEVER, frustum.ALWAYS):
        key = generator.make_key(surface.degree, FRUSTUM=mode)
        tiles = []
        for distance in (1e-1, 1e-3, 1e-4):
            cam = Camera(
                tuple(node + distance * surface.radius * DIRECTION), tuple(node), width=size, height=size
            )
            tiles.append(renderer.render(surface, cam, key)[0][..., :3])
        rows.append(np.concatenate(tiles, axis=1))
    Image.fromarray(np.concatenate(rows, axis=0)).save(path)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--picture", help="write the close-up picture here instead of the tables")
    args = parser.parse_args()
    if args.picture:
        picture(args.picture)
        return
    renderer = ModernglRenderer()
    write(closeups(renderer), costs(renderer))


if __name__ == "__main__":
    main()
