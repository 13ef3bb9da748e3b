"""`make bench` → bench/bake.md: the exact mesh (core/mesh.py) against Geometry Nodes' Volume Cube
→ Volume to Mesh on the same f and lattice size N, in the same run.

Each bake runs in a fresh process (time and peak memory of that process alone). Distances to the
surface are float64 first-order distances |f| / |grad f| in units of the volume's radius R, at
the vertices (where each method puts its points) and at the triangles' centroids (the chord
error between them). Geometry Nodes gets density min(-f, R^2 - |p|^2), so both cut the surface
by the same sphere; its vertices on that cap are left out of its distances.

    python -m bench.bake [--quick]
    python -m bench.bake --write    # bake.md again from bake.json, the last run's measurements
"""

import argparse
import functools
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parent
SURFACES = ["kummer", "barth_sextic", "endrass_octic", "sarti_dodecic"]
RESOLUTIONS = [64, 128, 256, 512]
REPEATS = {64: 3, 128: 3, 256: 5, 512: 1}  # alternating ours / GN, the median kept: the machine is shared
FLOOR_N, FLOOR_REPEATS = 16, 3  # _floor_table: our bake where the lattice is next to nothing
CURVES, CURVE_RESOLUTIONS, CURVE_REPEATS = ["steiner_roman", "seed_quartic"], [128, 256], 3  # _curves_table


def _surface(name):
    from addon.core import presets

    return presets.get(name).surface()


def _distances(surface, points):
    from addon.core.polynomial import value_and_gradient

    q = np.asarray(points, float) / surface.radius
    f, g = value_and_gradient(surface.normalized_monomials(), q)
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.abs(f) / np.linalg.norm(g, axis=1)
    return d[np.isfinite(d)]


def _folded(surface, corners):
    """Share of the triangles whose face normal is against grad f at their centroid, relative to
    the mesh's own orientation (the majority): triangles folded over."""
    from addon.core.polynomial import value_and_gradient

    face = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    grad = value_and_gradient(surface.normalized_monomials(), corners.mean(axis=1) / surface.radius)[1]
    along = np.einsum("ij,ij->i", face, grad) > 0
    return float(min(along.mean(), 1 - along.mean()))


def _summary(surface, vertices, triangles, keep):
    at_vertices = _distances(surface, vertices[keep])
    corners = vertices[triangles]
    inner = keep[triangles].all(axis=1)
    at_centroids = _distances(surface, corners[inner].mean(axis=1))
    folded = _folded(surface, corners[inner])
    return {
        "vertices": int(len(vertices)),
        "faces": int(len(triangles)),
        "median_vertex": float(np.median(at_vertices)),
        "max_vertex": float(np.max(at_vertices)),
        "median_centroid": float(np.median(at_centroids)),
        "max_centroid": float(np.max(at_centroids)),
        "folded": folded,
    }


def measure_ours(name, n, hull=True):
    from addon.core.mesh import bake

    surface = _surface(name)
    start = time.perf_counter()
    mesh = bake(surface, n, hull=hull)
    seconds = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # the bake's, before measuring it
    keep = np.ones(len(mesh.vertices), bool)
    keep[mesh.nodes] = False
    row = _summary(surface, mesh.vertices, mesh.triangles, keep)
    stats = mesh.stats
    written = _into_blender(mesh)
    row.update(seconds=seconds + written, bake_seconds=seconds, write_seconds=written, peak_mb=peak,
               nodes=len(mesh.nodes), found=stats["singular_points_found"],
               curve_vertices=stats["double_curve_vertices"], bridges=stats["bridges_flipped"],
               visited=stats["cells_visited"] / stats["cells_total"],
               steps=stats["seconds_by_step"])  # fmt: skip
    return row


def _into_blender(mesh):
    """Seconds to write the mesh into a Blender mesh datablock as the add-on does (its vertices,
    triangles, materials' indices and custom normals): Geometry Nodes' time ends with its mesh
    made, so ours does too."""
    import bpy

    from addon.blender.mesh_bake import write_mesh

    me = bpy.data.meshes.new("bench")
    start = time.perf_counter()
    write_mesh(me, mesh)
    return time.perf_counter() - start


def _math(tree, op, a, b):
    """A Math node's output: op of two sockets or numbers."""
    node = tree.nodes.new("ShaderNodeMath")
    node.operation = op
    for socket, value in zip(node.inputs[:2], (a, b), strict=True):
        if isinstance(value, float):
            socket.default_value = value
        else:
            tree.links.new(value, socket)
    return node.outputs[0]


def _field(tree, surface):
    """f at the position as math nodes: sum of c x^i y^j z^k."""
    xyz = tree.nodes.new("ShaderNodeSeparateXYZ")
    tree.links.new(tree.nodes.new("GeometryNodeInputPosition").outputs[0], xyz.inputs[0])

    math = functools.partial(_math, tree)

    powers = {}

    def power(axis, e):
        if (axis, e) not in powers:
            powers[axis, e] = xyz.outputs[axis] if e == 1 else math("POWER", xyz.outputs[axis], float(e))
        return powers[axis, e]

    total = None
    c = surface.monomials
    for i, j, k in zip(*np.nonzero(c), strict=True):
        term = float(c[i, j, k])
        for axis, e in ((0, i), (1, j), (2, k)):
            if e:
                term = math("MULTIPLY", power(axis, int(e)), term)
        if isinstance(term, float):
            term = math("ADD", term, 0.0)
        total = term if total is None else math("ADD", total, term)
    return total, xyz


def measure_geometry_nodes(name, n):
    import bpy

    surface = _surface(name)
    r = surface.radius
    bpy.ops.wm.read_homefile(use_empty=True)
    tree = bpy.data.node_groups.new("volume", "GeometryNodeTree")
    tree.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    f, xyz = _field(tree, surface)
    nodes, links = tree.nodes, tree.links

    math = functools.partial(_math, tree)

    squares = [math("MULTIPLY", xyz.outputs[a], xyz.outputs[a]) for a in range(3)]
    ball = math("SUBTRACT", r * r, math("ADD", math("ADD", squares[0], squares[1]), squares[2]))
    density = math("MINIMUM", math("MULTIPLY", f, -1.0), ball)
    cube = nodes.new("GeometryNodeVolumeCube")
    links.new(density, cube.inputs["Density"])
    cube.inputs["Background"].default_value = -1.0
    cube.inputs["Min"].default_value, cube.inputs["Max"].default_value = (-r,) * 3, (r,) * 3
    for axis in "XYZ":
        cube.inputs[f"Resolution {axis}"].default_value = n
    to_mesh = nodes.new("GeometryNodeVolumeToMesh")
    to_mesh.inputs["Threshold"].default_value = 0.0
    links.new(cube.outputs[0], to_mesh.inputs["Volume"])
    output = nodes.new("NodeGroupOutput")
    links.new(to_mesh.outputs[0], output.inputs[0])
    obj = bpy.data.objects.new("gn", bpy.data.meshes.new("gn"))
    bpy.context.scene.collection.objects.link(obj)
    modifier = obj.modifiers.new("volume", "NODES")
    start = time.perf_counter()
    modifier.node_group = tree
    depsgraph = bpy.context.evaluated_depsgraph_get()
    evaluated = obj.evaluated_get(depsgraph)
    me = evaluated.to_mesh()
    seconds = time.perf_counter() - start
    co = np.empty(len(me.vertices) * 3)
    me.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    me.calc_loop_triangles()
    tris = np.empty(len(me.loop_triangles) * 3, np.int64)
    me.loop_triangles.foreach_get("vertices", tris)
    keep = np.linalg.norm(co, axis=1) < r * (1 - 2.0 / n)  # off the sphere cap
    row = _summary(surface, co, tris.reshape(-1, 3), keep)
    row.update(seconds=seconds, cap_share=float(1 - keep.mean()))
    return row


def _child(method, name, n, hull):
    """One measurement in a fresh process: its time and its own peak memory."""
    code = (
        "import json, resource, sys; from bench import bake; "
        f"row = bake.measure_{method}({name!r}, {n}{'' if method != 'ours' else f', hull={hull}'}); "
        "row.setdefault('peak_mb', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024); "
        "print('ROW' + json.dumps(row))"
    )
    run = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=OUT.parent, timeout=3600
    )
    line = next((x for x in run.stdout.splitlines() if x.startswith("ROW")), None)
    if line is None:
        raise RuntimeError(f"{method} {name} {n}: {run.stderr[-2000:]}")
    return json.loads(line[3:])


def _median(rows):
    """The run of median time among repeated runs (an odd count)."""
    return sorted(rows, key=lambda r: r["seconds"])[len(rows) // 2]


def _fmt(x):
    return f"{x:.1e}"


def _nodes(name, row):
    from addon.core import presets

    inside = presets.get(name).facts["singular_points"]
    return f"{row['nodes']} of {inside} ({row['found']} found)"


STEPS = ["polygonize", "project", "singular points", "join", "patches", "double curves", "normals"]


def _steps_table(rows):
    """Where the median run's time went: the bake's own steps (mesh.bake_steps' clock), the write
    into Blender, and Geometry Nodes' whole time beside them."""
    lines = [
        "",
        "## Where our time goes",
        "",
        "The median run's steps (core/mesh.py's clock, seconds): marching is f at the lattice points",
        "and the triangles (polygonize.py), projection the crossings moved onto f = 0 and unfolded,",
        "then the singular-point search, the joins, the patches (patches.py: regions meshed again",
        "finer where the joins left points), the double curves' vertices (curves.py) with the weld",
        "of a triangle's corners at one point (weld.py), the corner normals, and the write into",
        "Blender.",
        "",
        "| surface | N | marching | projection | singular points | joins | patches | double curves |"
        " normals | into Blender | GN s |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        o = r["ours"]
        steps = [f"{o['steps'].get(k, 0.0):.3f}" for k in STEPS]
        steps += [f"{o['write_seconds']:.3f}", f"{r['gn']['seconds']:.3f}"]
        lines.append(f"| {r['name']} | {r['n']} | " + " | ".join(steps) + " |")
    return lines


def _equal_accuracy_table(rows):
    """Time at equal accuracy, from the rows above (no new measurement): for each of our bakes,
    the least N at which Geometry Nodes' largest centroid distance (its chord error) is no larger
    than ours, and the two times; at the vertices no N of Geometry Nodes' comes near ours."""
    ours_max, gn_max = ([r[k]["max_vertex"] for r in rows] for k in ("ours", "gn"))
    lines = [
        "",
        "## At equal accuracy",
        "",
        "From the table above: for each of our bakes, the least N of those measured at which",
        "Geometry Nodes' largest distance of a triangle's centroid from f = 0 (its chord error) is no",
        "larger than ours, and the two times (ours into Blender). At the vertices no N comes near:",
        f"Geometry Nodes' largest distances are {_fmt(min(gn_max))} to {_fmt(max(gn_max))} R, ours",
        f"{_fmt(min(ours_max))} to {_fmt(max(ours_max))}.",
        "",
        "| surface | our N | our max at centroids | our s | GN's N as close | GN's max there | GN s |"
        " GN s / ours |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        o = r["ours"]
        gn = [g for g in rows if g["name"] == r["name"] and g["gn"]["max_centroid"] <= o["max_centroid"]]
        cells = [r["name"], r["n"], _fmt(o["max_centroid"]), f"{o['seconds']:.2f}"]
        if gn:
            g = min(gn, key=lambda x: x["n"])
            seconds = g["gn"]["seconds"]
            cells += [
                g["n"],
                _fmt(g["gn"]["max_centroid"]),
                f"{seconds:.2f}",
                f"{seconds / o['seconds']:.1f}",
            ]
        else:
            cells += ["none measured", "", "", ""]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    return lines


def _floor_table(rows, floor_rows):
    """Our bake at N = FLOOR_N (a fresh process each, the median of FLOOR_REPEATS): what the steps
    cost in numpy calls and their fixed work (the node search from its seeds, the joins of every
    node) with next to no lattice, against Geometry Nodes' whole mesh at N = 64 from the rows."""
    if not floor_rows:
        return []
    lines = [
        "",
        "## The steps' own cost",
        "",
        f"Our bake at N = {FLOOR_N} ({FLOOR_N + 1}^3 lattice points, a fresh process each, the median of",
        f"{FLOOR_REPEATS}), the core's bake and the write into Blender, against Geometry Nodes' whole mesh",
        "at N = 64 from the first table: with next to no lattice our steps (the projection, the",
        "node search from its seeds, the joins, each a few hundred numpy calls whatever N) cost more",
        "than Geometry Nodes' whole mesh at N = 64. At this N the lattice shows fewer of the nodes.",
        "",
        f"| surface | ours at N = {FLOOR_N}: bake s | into Blender s | nodes | GN s at N = 64 |",
        "|---|---|---|---|---|",
    ]
    for f in floor_rows:
        gn = next((r["gn"]["seconds"] for r in rows if r["name"] == f["name"] and r["n"] == 64), None)
        o = f["ours"]
        cells = [f["name"], f"{o['bake_seconds']:.3f}", f"{o['write_seconds']:.3f}", _nodes(f["name"], o)]
        cells.append("" if gn is None else f"{gn:.3f}")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _curves_table(curve_rows):
    """Our bakes of two surfaces that cross themselves along curves (no Geometry Nodes: the
    step is ours alone)."""
    if not curve_rows:
        return []
    lines = [
        "",
        "## Double curves",
        "",
        "Two surfaces that cross themselves along curves, Steiner's Roman surface (its three axes)",
        "and the seed paper's quartic (x = +-y, z = 0): our bake (a fresh process each, the median",
        f"of {CURVE_REPEATS}, into Blender as above), the double-curve step's own time (curves.py:",
        "the fold's vertices moved onto the curves; bridges.py: diagonals across the wedge beside",
        "them swapped for those along the curve; weld.py), how many vertices it moved and diagonals",
        "it swapped, and the share of triangles folded over.",
        "",
        "| surface | N | ours s (into Blender) | double curves s | vertices put on curves | bridges flipped |"
        " folded | max at centroids |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in curve_rows:
        o = r["ours"]
        cells = [r["name"], r["n"], f"{o['seconds']:.2f} ({o['write_seconds']:.2f})"]
        cells += [f"{o['steps'].get('double curves', 0.0):.3f}", o["curve_vertices"], o["bridges"]]
        cells += [f"{o['folded']:.2%}", _fmt(o["max_centroid"])]
        lines.append("| " + " | ".join(str(c) for c in cells) + " |")
    return lines


def write(rows, hull_rows, floor_rows=(), curve_rows=()):
    lines = [
        "# Exact mesh vs Geometry Nodes (Volume Cube → Volume to Mesh)",
        "",
        "`make bench` (`python -m bench.bake`): same f, same lattice N, same run, each bake in its own",
        "process on this two-core machine; times are the median of three runs alternating ours and",
        "Geometry Nodes' (five at N = 256, where the two are closest; one at N = 512), as this machine",
        "is shared and noisy. Distances are |f| / |grad f| in units of R, at the vertices and at the",
        "triangles' centroids (the chord error between vertices). Nodes: singular points made single",
        "mesh vertices, of the singular points inside the volume (the preset's checked count,",
        "presets/*.toml `singular_points`: Newton on grad f = 0 from 20000-60000 starts), and how many",
        "the mesher's own search found (seeded from the mesh's vertices of least |grad f|). Geometry",
        "Nodes' vertices on its sphere cap are left out of its distances; its nodes are never vertices",
        "(a gap or a thin tube at every N). Folded: the",
        "share of triangles whose face normal is against grad f (folded over), ours / GN. Ours s: the",
        "core's bake and then its writing into a Blender mesh (mesh_bake.write_mesh: vertices,",
        "triangles, material indices, custom normals), the second part also on its own; GN s: until its",
        "evaluated mesh is made.",
        "",
        "| surface | N | ours s (into Blender) | GN s | ours vertices | GN vertices |"
        " ours median / max at vertices | GN median / max at vertices | ours / GN max at centroids |"
        " folded | nodes | ours peak MB |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        o, g = r["ours"], r["gn"]
        cells = [
            r["name"],
            r["n"],
            f"{o['seconds']:.2f} ({o['write_seconds']:.2f})",
            f"{g['seconds']:.2f}",
            o["vertices"],
            g["vertices"],
        ]
        cells += [f"{_fmt(m['median_vertex'])} / {_fmt(m['max_vertex'])}" for m in (o, g)]
        cells += [f"{_fmt(o['max_centroid'])} / {_fmt(g['max_centroid'])}"]
        cells += [f"{o['folded']:.2%} / {g['folded']:.2%}", _nodes(r["name"], o)]
        lines.append("| " + " | ".join(str(c) for c in cells + [f"{o['peak_mb']:.0f}"]) + " |")
    lines += _steps_table(rows)
    lines += _floor_table(rows, floor_rows)
    lines += _equal_accuracy_table(rows)
    lines += _curves_table(curve_rows)
    lines += [
        "",
        "## The hull test",
        "",
        "Blocks of the lattice whose Bernstein coefficients (tensor form over the block's box) have one",
        "sign hold no surface and are skipped whole; the rest are split down to blocks of 8 cells a",
        "side (16 from degree 8: polygonize.leaf_cells). Cells visited: the share of those marched",
        "without the test: the part of the lattice from N/2 up along x, y and z (mirror.py: the four",
        "are even in x and y, and in z or, Kummer's, kept by (x, y, z) -> (y, x, -z)), the rest its images.",
        "",
        "| surface | N | cells visited with / without | bake seconds with / without |",
        "|---|---|---|---|",
    ]
    for r in hull_rows:
        seconds = f"{r['on']['bake_seconds']:.2f} / {r['off']['bake_seconds']:.2f}"
        share = r["on"]["visited"] / r["off"]["visited"]
        lines.append(f"| {r['name']} | {r['n']} | {share:.1%} / 100% | {seconds} |")
    (OUT / "bake.md").write_text("\n".join(lines) + "\n")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="N up to 128")
    parser.add_argument("--write", action="store_true", help="rewrite bake.md from bake.json, the last run's")
    args = parser.parse_args()
    if args.write:
        last = json.loads((OUT / "bake.json").read_text())
        return write(last["rows"], last["hull"], last.get("floor", []), last.get("curves", []))
    resolutions = RESOLUTIONS[:2] if args.quick else RESOLUTIONS
    rows, hull_rows, floor_rows = [], [], []
    for name in SURFACES:
        for n in resolutions:
            runs = {"ours": [], "gn": []}
            for _ in range(REPEATS[n]):
                runs["ours"].append(_child("ours", name, n, True))
                runs["gn"].append(_child("geometry_nodes", name, n, True))
            row = {"name": name, "n": n} | {key: _median(rows_) for key, rows_ in runs.items()}
            row["seconds_each"] = {key: [r["seconds"] for r in rows_] for key, rows_ in runs.items()}
            print(name, n, row["seconds_each"], flush=True)
            rows.append(row)
        n = 256 if not args.quick else 64
        hull_rows.append(
            {"name": name, "n": n, "on": _child("ours", name, n, True), "off": _child("ours", name, n, False)}
        )
        floor = [_child("ours", name, FLOOR_N, True) for _ in range(FLOOR_REPEATS)]
        floor_rows.append({"name": name, "ours": _median(floor)})
    curve_rows = [
        {"name": name, "n": n, "ours": _median([_child("ours", name, n, True) for _ in range(CURVE_REPEATS)])}
        for name in CURVES
        for n in (CURVE_RESOLUTIONS[:1] if args.quick else CURVE_RESOLUTIONS)
    ]
    data = {"rows": rows, "hull": hull_rows, "floor": floor_rows, "curves": curve_rows}
    (OUT / "bake.json").write_text(json.dumps(data, indent=1))
    write(rows, hull_rows, floor_rows, curve_rows)


if __name__ == "__main__":
    main()
