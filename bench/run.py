"""`make bench`: what accuracy costs in time, and what each degree costs to compile.

Everything runs on llvmpipe through the moderngl renderer, in one process, so the ratios
(to the `seed` finder, measured in the same run) are what to read; absolute milliseconds are
llvmpipe figures. Writes bench/compile_time.md, bench/accuracy_time.{md,json,png}.

    python -m bench.run [--quick]
"""

import argparse
import json
import os
import statistics
import time
from pathlib import Path

os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")  # measure compiles, not cache hits

import numpy as np  # noqa: E402

from addon.core import jsurf, presets, reference  # noqa: E402
from addon.core.camera import Camera  # noqa: E402
from addon.core.compare import isolated_wrong, wrong_pixels  # noqa: E402
from addon.core.surface import Surface  # noqa: E402
from addon.render_moderngl import ModernglRenderer  # noqa: E402
from addon.shadergen import effects, generator  # noqa: E402

OUT = Path(__file__).resolve().parent
SIZE = 128
FRAMES = 3
ROUNDS = 7  # paired timings: candidate and baseline frame by frame, median of the ratios

SURFACES = ["sphere", "cayley_cubic", "kummer", "dervish", "barth_sextic", "labs_septic",
            "endrass_octic", "barth_decic", "sarti_dodecic", "chmutov_14", "chmutov_16"]  # fmt: skip

SETTINGS = {
    "seed": [{"SEED_MAX_LEVEL": n} for n in (12, 16, 18, 22)],
    "subdiv": [{"SEED_MAX_LEVEL": n} for n in (12, 16, 18, 22)],
    "isolate": [{"ISOLATE_MAX_LEVEL": n} for n in (10, 14, 20)]
    + [
        {"ISOLATE_MAX_LEVEL": 20, "ISOLATE_TOLERANCE": 1e-4},
        {"ISOLATE_MAX_LEVEL": 20, "ISOLATE_CUBE": 1},
        {"ISOLATE_MAX_LEVEL": 20, "ISOLATE_INNER": 0},
    ],
    "march": [{"MARCH_STEPS": n} for n in (16, 64, 256)],
}
DEFAULTS = {name: dict(f.settings) for name, f in generator.ROOT_FINDERS.items()}


def camera_for(surface):
    r = surface.radius
    return Camera((3 * r, -2 * r, 2 * r), width=SIZE, height=SIZE)


def timed_render(renderer, surface, camera, key, **lights):
    _, depth, times = renderer.render(surface, camera, key, frames=FRAMES, **lights)
    return depth, statistics.median(times)


def paired_ratio(renderer, surface, camera, key, baseline_key, rounds=ROUNDS):
    """Frame time of key over baseline_key's: ROUNDS rounds of one candidate and one baseline
    measurement (each the best of two frames) back to back, median of the per-round ratios,
    so that drift and other load on a shared machine cancel. Also the candidate's median ms."""
    ratios, ms = [], []
    for _ in range(rounds):
        candidate = min(renderer.render(surface, camera, key, frames=2)[2])
        baseline = min(renderer.render(surface, camera, baseline_key, frames=2)[2])
        ratios.append(candidate / baseline)
        ms.append(candidate)
    return statistics.median(ratios), statistics.median(ms)


def accuracy(depth, ref, radius):
    ok = ~ref.ambiguous
    wrong = wrong_pixels(depth, ref)
    both = ok & np.isfinite(depth) & ref.hit
    err = np.abs(depth[both] - ref.depth[both]) / radius
    if err.size == 0:
        err = np.array([0.0])
    return {
        "agreement": float(1 - wrong[ok].mean()),
        "depth_err_median": float(np.median(err)),
        "depth_err_p99": float(np.percentile(err, 99)),
        "depth_err_max": float(err.max()),
        "isolated_wrong": isolated_wrong(wrong),
    }


def accuracy_time(renderer, names):
    rows = []
    for name in names:
        surface = presets.get(name).surface()
        camera = camera_for(surface)
        ref = reference.render(surface.monomials, camera, surface.radius, surface.clip)
        baseline_name = "seed" if surface.degree <= generator.SEED_MAX_DEGREE else "isolate"
        baseline_key = generator.make_key(surface.degree, baseline_name)
        timed_render(renderer, surface, camera, baseline_key)  # compile and warm up
        for finder, settings_list in SETTINGS.items():
            if surface.degree > generator.ROOT_FINDERS[finder].max_degree:
                continue
            for settings in settings_list:
                key = generator.make_key(surface.degree, finder, **settings)
                depth, _ = timed_render(renderer, surface, camera, key)
                ratio, ms = paired_ratio(renderer, surface, camera, key, baseline_key)
                row = {
                    "surface": name,
                    "degree": surface.degree,
                    "finder": finder,
                    "settings": settings,
                    "default": all(DEFAULTS[finder][k] == v for k, v in settings.items()),
                    "frame_ms": ms,
                    "baseline": baseline_name,
                    "time_ratio": ratio,
                    **accuracy(depth, ref, surface.radius),
                }
                rows.append(row)
                print(
                    f"{name:14s} {finder:8s} {_settings_text(settings):32s} x{row['time_ratio']:.2f} "
                    f"agree {row['agreement']:.4f} med {row['depth_err_median']:.1e}",
                    flush=True,
                )
        renderer.cache.clear()  # llvmpipe misdrew silently after some hundred large programs
    return rows


def _settings_text(settings):
    return ", ".join(f"{k.split('_', 1)[1].lower()}={v}" for k, v in settings.items())


def compile_times(renderer, degrees):
    rows = []
    for d in degrees:
        surface = Surface("x+y+z-0.2" if d == 1 else f"x^{d}+y^2+z^2-0.5")
        camera = camera_for(surface)
        row = {"degree": d}
        for finder in ("seed", "subdiv", "isolate"):
            if d > generator.ROOT_FINDERS[finder].max_degree:
                continue
            key = generator.make_key(d, finder)
            start = time.perf_counter()
            source = generator.fragment_source(key)
            row[f"{finder}_generate_ms"] = (time.perf_counter() - start) * 1000
            row[f"{finder}_lines"] = source.count("\n")
            renderer.render(surface, camera, key)
            row[f"{finder}_compile_ms"] = renderer.cache.compile_ms[key]
        rows.append(row)
        print(
            f"degree {d:2d}: " + ", ".join(f"{k} {v:.0f}" for k, v in row.items() if k != "degree"),
            flush=True,
        )
    return rows


def write_compile_md(rows):
    lines = [
        "# Generation and compile time per degree (llvmpipe)",
        "",
        "`make bench` writes this file. Compile = program creation plus the first draw (drivers",
        "finish compiling there), Mesa's shader cache disabled (frame times: accuracy_time.md).",
        "`seed`: literal unrolled blossom; `subdiv`: shared-prefix unrolled",
        "blossom; `isolate` (default): shared unrolled blossom to degree 6, Horner loops above; one",
        "tetrahedron a ray (the fan through the eye) where the single tetrahedron would lose digits.",
        "",
        "| degree | seed lines | seed compile ms | subdiv compile ms | isolate lines | isolate generate ms "
        "| isolate compile ms | isolate/seed compile |",
        "|---|---|---|---|---|---|---|---|",
    ]
    columns = [
        ("seed_lines", "{:.0f}"),
        ("seed_compile_ms", "{:.0f}"),
        ("subdiv_compile_ms", "{:.0f}"),
        ("isolate_lines", "{:.0f}"),
        ("isolate_generate_ms", "{:.1f}"),
        ("isolate_compile_ms", "{:.0f}"),
    ]
    for r in rows:
        cells = [str(r["degree"])] + [fmt.format(r[k]) if k in r else "—" for k, fmt in columns]
        cells += [get_ratio(r, "compile")]
        lines.append("| " + " | ".join(cells) + " |")
    (OUT / "compile_time.md").write_text("\n".join(lines) + "\n")


def get_ratio(row, what):
    a, b = row.get(f"isolate_{what}_ms"), row.get(f"seed_{what}_ms")
    return f"{a / b:.2f}" if a is not None and b else "—"


def write_accuracy(rows):
    (OUT / "accuracy_time.json").write_text(json.dumps(rows, indent=1) + "\n")
    lines = [
        "# What accuracy costs: root finders against the float64 reference (llvmpipe)",
        "",
        f"`make bench` writes this file. {SIZE}x{SIZE} pixels, default view; time = frame time as a "
        f"ratio to `seed` (default settings), median of {ROUNDS} back-to-back pairs (above degree 12, "
        "where `seed` refuses, to `isolate`). Agreement: share of non-ambiguous pixels where hit/miss "
        "matches the reference; depth errors relative to the radius; isolated = wrong pixels with 8 "
        "right neighbours (white dots). **bold** = default setting.",
        "",
        "| surface | d | finder | settings | time ratio | agreement | depth median | p99 | max | isolated |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        name = f"**{r['finder']}**" if r["default"] else r["finder"]
        lines.append(
            f"| {r['surface']} | {r['degree']} | {name} | {_settings_text(r['settings'])} "
            f"| {r['time_ratio']:.2f} ({r['baseline']}) | {r['agreement']:.4f} | {r['depth_err_median']:.1e} "
            f"| {r['depth_err_p99']:.1e} | {r['depth_err_max']:.1e} | {r['isolated_wrong']} |"
        )
    lines += ["", _summary(rows)]
    (OUT / "accuracy_time.md").write_text("\n".join(lines) + "\n")
    _plot(rows)


def _summary(rows):
    """Means over the surfaces up to degree 12, where every finder runs: geometric for time
    and depth error, arithmetic for the share of wrong pixels (often exactly 0)."""
    title = "## Summary (degrees 2-12: geometric mean of time and depth error, mean share of wrong pixels)"
    out = [title, "",
           "| finder | settings | time ratio to seed | disagreeing pixels | depth median | isolated |",
           "|---|---|---|---|---|---|"]  # fmt: skip
    groups = {}
    for r in rows:
        if r["degree"] <= generator.SEED_MAX_DEGREE:
            groups.setdefault((r["finder"], _settings_text(r["settings"])), []).append(r)
    for (finder, text), items in groups.items():
        time_ratio = _geomean([r["time_ratio"] for r in items])
        wrong = float(np.mean([1 - r["agreement"] for r in items]))
        depth = _geomean([r["depth_err_median"] for r in items])
        isolated = sum(r["isolated_wrong"] for r in items)
        out.append(f"| {finder} | {text} | {time_ratio:.2f} | {wrong:.1e} | {depth:.1e} | {isolated} |")
    return "\n".join(out)


def _geomean(values):
    return float(np.exp(np.mean(np.log(np.maximum(values, 1e-12)))))


PLOT_ZERO = 1e-6  # a share of 0 wrong pixels is drawn here, on the log axis, and labelled 0


def _plot(rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5))
    low = [r for r in rows if r["degree"] <= generator.SEED_MAX_DEGREE]
    for finder in SETTINGS:
        points = {}
        for r in low:
            if r["finder"] == finder:
                points.setdefault(_settings_text(r["settings"]), []).append(r)
        xs, ys = [], []
        for items in points.values():
            xs.append(np.exp(np.mean(np.log([r["time_ratio"] for r in items]))))
            ys.append(max(float(np.mean([1 - r["agreement"] for r in items])), PLOT_ZERO))
        order = np.argsort(xs)
        (line,) = ax.plot(np.array(xs)[order], np.array(ys)[order], "o-", label=finder)
        default = [i for i, items in enumerate(points.values()) if items[0]["default"]]
        if default:
            i = default[0]
            ax.plot(xs[i], ys[i], "*", color=line.get_color(), markersize=16, markeredgecolor="black")
    ax.plot([], [], "*", color="grey", markersize=12, markeredgecolor="black", label="default setting")
    ax.set_xscale("log")
    ax.set_yscale("log")
    decades = range(int(np.log10(PLOT_ZERO)) + 1, 0)
    ax.set_yticks([PLOT_ZERO, *(10.0**k for k in decades)], ["0", *(f"$10^{{{k}}}$" for k in decades)])
    ax.set_xlabel("frame time / seed frame time (geometric mean, degrees 2-12)")
    ax.set_ylabel("mean share of pixels disagreeing with the float64 reference")
    ax.set_title("What accuracy costs (llvmpipe, one run)")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(OUT / "accuracy_time.png", dpi=110)


EFFECT_SURFACES = ["kummer", "endrass_octic", "sarti_dodecic"]  # degrees 4, 8, 12
# The lights the lighting effects are drawn with (a program holds the lighting its lights call
# for: effects.lit_by): two scene lights, and a .jsurf file's two lights and materials.
EFFECT_LIGHTS = {
    "scene_lighting": {
        "scene_lights": [
            {"type": "SUN", "direction": (1.0, -0.5, 0.8), "energy": 3.0},
            {"type": "POINT", "position": (2.0, -3.0, 2.0), "energy": 400.0},
        ],
    },
    "surfer_lighting": jsurf.surfer_block(
        [((3.0, -3.0, 3.0), (1.0, 1.0, 1.0), 0.8), ((-3.0, -2.0, 1.0), (1.0, 0.9, 0.8), 0.5)],
        (0.4, 0.8, 0.5, 30.0),
        (0.4, 0.8, 0.5, 30.0),
    ),
}


def effect_costs(renderer):
    """Frame time of each effect, and of all of them, as a ratio to the minimal shader."""
    variants = [(name,) for name in effects.EFFECTS] + [tuple(effects.EFFECTS)]
    rows = []
    for name in EFFECT_SURFACES:
        surface = presets.get(name).surface()
        camera = camera_for(surface)
        minimal = generator.make_key(surface.degree, None, ())
        timed_render(renderer, surface, camera, minimal)
        for variant in variants:
            key = generator.make_key(surface.degree, None, variant)
            lights = EFFECT_LIGHTS.get(variant[0], {}) if len(variant) == 1 else {}
            timed_render(renderer, surface, camera, key, **lights)  # compile and warm up
            ratios = []
            for _ in range(5):  # alternate, against drift on a shared machine
                _, ms = timed_render(renderer, surface, camera, key, **lights)
                _, base = timed_render(renderer, surface, camera, minimal)
                ratios.append(ms / base)
            ratio = statistics.median(ratios)
            label = "all" if len(variant) > 1 else variant[0]
            rows.append({"surface": name, "degree": surface.degree, "effects": label, "ratio": ratio})
            print(f"{name:14s} {label:14s} x{ratio:.2f}", flush=True)
        renderer.cache.clear()
    lines = [
        "# What each effect costs (llvmpipe)",
        "",
        f"`make bench` writes this file. Frame time at {SIZE}x{SIZE} (median of {FRAMES}) as a ratio to "
        "the minimal shader (flat colour, correct depth) measured right after it, median of 5 such "
        "pairs, default view; `shadows` includes the `lighting` it needs, and so do `scene_lighting` "
        "and `surfer_lighting`, drawn with two lights each; in `all` (the camera's rig: no lights "
        "given), shadows run per "
        "transparent layer and aa multiplies silhouette pixels by five. "
        "llvmpipe times of a few ms are noisy: read differences under about 10% as none.",
        "",
        "| effect | " + " | ".join(f"{n} (d={presets.get(n).degree})" for n in EFFECT_SURFACES) + " |",
        "|---|" + "---|" * len(EFFECT_SURFACES),
    ]
    for variant in variants:
        label = "all" if len(variant) > 1 else variant[0]
        cells = [f"{r['ratio']:.2f}" for r in rows if r["effects"] == label]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    (OUT / "effects.md").write_text("\n".join(lines) + "\n")
    return rows


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="fewer surfaces and degrees")
    parser.add_argument("--report-only", action="store_true", help="rewrite reports from the last JSON")
    parser.add_argument("--effects-only", action="store_true", help="only bench/effects.md")
    args = parser.parse_args()
    if args.report_only:
        write_accuracy(json.loads((OUT / "accuracy_time.json").read_text()))
        return
    renderer = ModernglRenderer()
    effect_costs(renderer)
    if args.effects_only:
        return
    degrees = [1, 2, 4, 8, 12, 16, 24] if args.quick else list(range(1, 25))
    write_compile_md(compile_times(renderer, degrees))
    names = SURFACES[:5] if args.quick else SURFACES
    write_accuracy(accuracy_time(renderer, names))


if __name__ == "__main__":
    main()
