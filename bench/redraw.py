"""`make bench` → bench/redraw.md: what a viewport redraw costs the add-on in a big file.

In headless bpy: N objects that are not surfaces; per redraw, the draw handler used to walk every
depsgraph instance in Python to find the surfaces (surface_instances); now it asks the registry
(registry.any_surfaces) and returns. With a surface among them it visits that surface only,
unless some object instances others (then the walk finds the instanced surfaces). Medians of
repeated calls, in the same run.

    python -m bench.redraw
"""

import statistics
import time
from pathlib import Path

OUT = Path(__file__).resolve().parent


def _median_ms(func, repeats=15):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times)


def measure(count):
    import bpy

    from addon.blender import drawing, headless, registry

    bpy.ops.wm.read_homefile(use_empty=True)
    headless.ensure_registered()
    collection = bpy.context.scene.collection
    for n in range(count):
        collection.objects.link(bpy.data.objects.new(f"object {n}", None))
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    walk = _median_ms(lambda: list(drawing.walk_instances(depsgraph)))
    check = _median_ms(registry.any_surfaces)
    bpy.ops.object.algebraic_surface_add(preset="sphere")
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    with_surface = _median_ms(lambda: list(drawing.surface_instances(depsgraph)))
    holder = bpy.data.objects.new("holder", None)  # a collection instancer: the walk is needed
    holder.instance_type = "COLLECTION"
    collection.objects.link(holder)
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    with_instancer = _median_ms(lambda: list(drawing.surface_instances(depsgraph)))
    return {"objects": count, "walk_ms": walk, "check_ms": check, "with_surface_ms": with_surface,
            "with_instancer_ms": with_instancer}  # fmt: skip


def main():
    rows = [measure(n) for n in (2_000, 20_000, 100_000)]
    lines = [
        "# Redraw cost of the add-on in a big file",
        "",
        "`make bench` (`python -m bench.redraw`), headless bpy 5.3, this two-core machine; medians of 15.",
        "",
        "| objects | no surface: walk every instance (before) | no surface: registry check (now) "
        "| one surface: visit it (now) | one surface and a collection instancer: walk |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        cells = [str(r["objects"]), f"{r['walk_ms']:.2f} ms", f"{r['check_ms'] * 1000:.1f} µs"]
        cells += [f"{r['with_surface_ms']:.3f} ms", f"{r['with_instancer_ms']:.2f} ms"]
        lines.append("| " + " | ".join(cells) + " |")
    (OUT / "redraw.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
