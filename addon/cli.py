"""Command line (docs/interface.md): render, shader, bake, presets.

Exit status 0 on success, 2 on bad input (one ``error:`` line on stderr), 1 on an internal
failure.
"""

import argparse
import json
import math
import statistics
import sys
from fractions import Fraction
from pathlib import Path

from .core import jsurf, presets
from .core.camera import Camera
from .core.parser import EquationError
from .core.polynomial import parameters
from .core.surface import Surface
from .shadergen import effects, generator


class BadInput(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise BadInput(message)


def _vector(text):
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y,Z, got {text!r}") from None
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected three finite numbers X,Y,Z, got {text!r}")
    return values


def _size(text):
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH, got {text!r}") from None
    if not (1 <= w <= 8192 and 1 <= h <= 8192):
        raise argparse.ArgumentTypeError(f"size {text!r} out of range 1..8192")
    return w, h


def _name_value(text):
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    return name.strip(), value


def _param(text):
    name, value = _name_value(text)
    try:
        number = Fraction(value.strip())
    except (ValueError, ZeroDivisionError):
        try:
            number = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError(f"parameter {name}: not a number: {value!r}") from None
    if isinstance(number, float) and not math.isfinite(number):
        raise argparse.ArgumentTypeError(f"parameter {name}: not finite")
    return name, number


def _setting(text):
    """A root finder's knob, e.g. ISOLATE_MAX_LEVEL=14 (names: `shader` prints them)."""
    name, value = _name_value(text)
    try:
        number = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"setting {name}: not a number: {value!r}") from None
    if not math.isfinite(number):
        raise argparse.ArgumentTypeError(f"setting {name}: not finite")
    return name.upper(), number


def _positive(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def _fov(text):
    """A vertical field of view: 0 < fov < 180 degrees (180 has no perspective projection)."""
    value = _positive(text)
    if not value < 180:
        raise argparse.ArgumentTypeError(f"expected degrees between 0 and 180 (exclusive), got {text!r}")
    return value


def _surface_args(p, with_volume=True, shading=True):
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--preset", help="a preset's name (`presets` lists them)")
    src.add_argument("--equation", help="f(x, y, z), e.g. x^2+y^2+z^2-1")
    if with_volume:
        src.add_argument("--jsurf", help="a SURFER/jsurf .jsurf file")
    p.add_argument("--param", action="append", type=_param, default=[], metavar="NAME=VALUE",
                   help="a parameter's value (repeatable)")  # fmt: skip
    if with_volume:
        p.add_argument("--radius", type=_positive, help="the view volume's radius R")
        p.add_argument(
            "--clip", choices=("sphere", "box"), help="the view volume: |p| <= R or max |p_i| <= R"
        )
    if not shading:
        return
    finders = ", ".join(sorted(generator.ROOT_FINDERS))
    p.add_argument("--root-finder", default=generator.DEFAULT_ROOT_FINDER, metavar="NAME",
                   help=f"how each ray's first root is found: {finders} (default "
                   f"{generator.DEFAULT_ROOT_FINDER}; seed is the 2007 paper's baseline)")  # fmt: skip
    p.add_argument("--set", action="append", type=_setting, default=[], metavar="NAME=VALUE",
                   help="a root finder setting, e.g. ISOLATE_MAX_LEVEL=14 (`shader` lists them)")  # fmt: skip
    p.add_argument("--effects", metavar="LIST",
                   help="comma-separated effects to compile in (contours,curvature...) or none")  # fmt: skip


def build_parser():
    parser = _Parser(prog="python -m addon", description="Ray-cast algebraic surfaces.")
    verbs = parser.add_subparsers(dest="verb", required=True, parser_class=_Parser)
    render = verbs.add_parser("render", help="render a surface to PNG (and depth, stats)")
    _surface_args(render)
    render.add_argument("--size", type=_size, default=(512, 512), metavar="WxH", help="default 512x512")
    render.add_argument("--eye", type=_vector, metavar="X,Y,Z", help="camera position (default 3R,-2R,2R)")
    render.add_argument("--target", type=_vector, metavar="X,Y,Z", help="point looked at (default 0,0,0)")
    render.add_argument("--up", type=_vector, metavar="X,Y,Z", help="up direction (default 0,0,1)")
    view = render.add_mutually_exclusive_group()
    view.add_argument(
        "--fov", type=_fov, metavar="DEGREES", help="vertical field of view, 0..180 (default 40)"
    )
    view.add_argument("--ortho", type=_positive, metavar="HEIGHT",
                      help="an orthographic view HEIGHT world units tall")  # fmt: skip
    render.add_argument("--engine", choices=("moderngl", "blender"), default="moderngl",
                        help="moderngl: the reference renderer; blender: the add-on's draw code")  # fmt: skip
    render.add_argument("--frames", type=int, default=1, help="timed frames after one warm-up (default 1)")
    render.add_argument("--out", required=True, metavar="IMAGE.png", help="the picture (sRGB PNG)")
    render.add_argument("--depth", metavar="DEPTH.npy", help="per-pixel distance to the surface (NaN: miss)")
    render.add_argument("--stats", metavar="STATS.json", help="degree, frame time, compile time, ...")
    shader = verbs.add_parser("shader", help="print the generated fragment shader")
    _surface_args(shader, with_volume=False)
    shader.add_argument("--target", choices=generator.TARGETS, default="moderngl",
                        help="the host the shader is generated for")  # fmt: skip
    bake = verbs.add_parser("bake", help="write the exact surface as a mesh (OBJ, STL or PLY)")
    _surface_args(bake, shading=False)
    bake.add_argument("--resolution", type=int, required=True,
                      help="lattice cells along the volume's diameter (e.g. 128)")  # fmt: skip
    bake.add_argument("--solid", action="store_true",
                      help="the closed solid f <= 0 cut by the volume (watertight)")  # fmt: skip
    bake.add_argument("--out", required=True, help="MESH.obj, MESH.stl or MESH.ply (Blender's exporters)")
    bake.add_argument("--stats", help="write vertices, faces, seconds and more as JSON")
    listing = verbs.add_parser("presets", help="list the presets")
    listing.add_argument("--json", action="store_true", help="a JSON list with equations and volumes")
    return parser


def _normalise_argv(argv):
    """`--equation -x^2+...` : argparse would take the value for an option; glue it."""
    out, i = [], 0
    takes_value = {"--equation", "--param", "--eye", "--target", "--up"}
    while i < len(argv):
        if argv[i] in takes_value and i + 1 < len(argv):
            out.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


class Scene:
    """What to render, resolved from the arguments."""

    def __init__(self, args):
        self.preset = None
        self.jsurf = None
        self.lighting = None  # a .jsurf file's own lights and materials (uniforms.pack's options)
        params = dict(args.param)
        if args.preset:
            try:
                self.preset = presets.get(args.preset)
            except KeyError as exc:
                raise BadInput(exc.args[0]) from None
            equation, values = self.preset.equation, self.preset.param_values()
            radius, clip = self.preset.radius, self.preset.clip
        elif getattr(args, "jsurf", None):
            self.jsurf = _load_jsurf(args.jsurf)
            equation, values = self.jsurf.equation, dict(self.jsurf.params)
            radius, clip = self.jsurf.radius, "sphere"
        else:
            equation, values, radius, clip = args.equation, {}, 1.0, "sphere"
        _check_params(params, equation)
        values.update(params)
        radius = getattr(args, "radius", None) or radius
        clip = getattr(args, "clip", None) or clip
        self.surface = Surface(equation, values, radius, clip)
        if args.verb == "bake":
            return
        effect_set = effects.parse(args.effects)
        if self.jsurf is not None:  # lit by the file's own lights: the shader holds SURFER's lighting
            self.lighting = jsurf.lighting(self.jsurf, generator.MAX_SCENE_LIGHTS)
            effect_set, _ = effects.lit_by(effect_set, **self.lighting)
        target = getattr(args, "target", "moderngl") if args.verb == "shader" else "moderngl"
        if args.verb == "render" and args.engine == "blender":
            target = "blender"
        settings = dict(args.set)
        if target == "blender":
            knob = generator.QUALITY_SETTING.get(args.root_finder, ("",))[0]
            others = sorted(set(settings) - {knob})
            if others:
                raise BadInput(
                    f"the blender engine takes only the quality setting {knob}, not {', '.join(others)}"
                )
        self.key = generator.make_key(self.surface.degree, args.root_finder, effect_set, target, **settings)

    def camera(self, args):
        w, h = args.size
        r = self.surface.radius
        if self.jsurf is not None and args.eye is None:
            cam = jsurf.view_camera(self.jsurf, w, h)
        else:
            direction = self.preset.camera if (self.preset and args.eye is None) else (3, -2, 2)
            norm = math.sqrt(sum(c * c for c in direction)) / math.sqrt(17.0)
            eye = args.eye or tuple(c * r / norm for c in direction)
            cam = Camera(eye, width=w, height=h)
        if args.target:
            cam.target = args.target
        if args.up:
            cam.up = args.up
        if args.ortho:
            cam.ortho_height = args.ortho
        elif args.fov:
            cam.fov, cam.ortho_height = args.fov, None
        try:
            cam.basis()
        except ValueError as exc:
            raise BadInput(f"camera: {exc}") from None
        return cam


def _check_params(params, equation):
    """A --param the equation does not use is a typo, not a value to ignore."""
    known = parameters(equation)
    unknown = sorted(set(params) - set(known))
    if unknown:
        used = ", ".join(known) or "none"
        names = ", ".join(unknown)
        raise BadInput(f"--param {names}: not a parameter of the equation (its parameters: {used})")


def _load_jsurf(path):
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise BadInput(f"--jsurf {path}: {exc.strerror}") from None
    try:
        return jsurf.load(data)
    except jsurf.JsurfError as exc:
        raise BadInput(f"--jsurf {path}: {exc}") from None


def cmd_render(args):
    if args.frames < 1:
        raise BadInput("--frames must be at least 1")
    scene = Scene(args)
    cam = scene.camera(args)
    front = scene.preset.front_color if scene.preset else None
    back = scene.preset.back_color if scene.preset else None
    lighting = scene.lighting
    if scene.jsurf:
        for warning in jsurf.drawing_warnings(scene.jsurf, generator.MAX_SCENE_LIGHTS):
            print(f"warning: --jsurf {args.jsurf}: {warning}", file=sys.stderr)
        front, back = jsurf.colours(scene.jsurf)
    if args.engine == "blender":
        from .blender import headless

        try:
            color, dist, times, compile_ms = headless.render(
                scene.surface, cam, scene.key, args.frames, front, back, lighting
            )
        finally:
            headless.shutdown()
    else:
        from .render_moderngl import ModernglRenderer

        renderer = ModernglRenderer()
        color, dist, times = renderer.render(
            scene.surface, cam, scene.key, args.frames, front, back, **(lighting or {})
        )
        compile_ms = renderer.cache.compile_ms[scene.key]
    if scene.jsurf:
        color = _over_background(color, scene.jsurf.background)
    _write_png(args.out, color)
    if args.depth:
        import numpy as np

        Path(args.depth).parent.mkdir(parents=True, exist_ok=True)
        np.save(args.depth, dist.astype(np.float32))
    median = statistics.median(times)
    stats = {
        "degree": scene.surface.degree,
        "frame_ms_median": median,
        "frames": len(times),
        "compile_ms": compile_ms,
        "root_finder": scene.key.root_finder,
        "effects": list(scene.key.effects),
        "engine": args.engine,
        "size": list(args.size),
        "frame_ms": times,
    }
    if args.stats:
        Path(args.stats).parent.mkdir(parents=True, exist_ok=True)
        Path(args.stats).write_text(json.dumps(stats, indent=2) + "\n")
    print(
        f"wrote {args.out} ({args.size[0]}x{args.size[1]}, degree {scene.surface.degree}, "
        f"{args.engine}); frame {median:.1f} ms median of {len(times)}, compile {compile_ms:.0f} ms"
    )
    return 0


def _over_background(rgba, background):
    """The picture over a .jsurf file's background colour (sRGB, as jsurf paints it), opaque."""
    import numpy as np

    alpha = rgba[..., 3:] / 255.0
    out = np.empty_like(rgba)
    out[..., :3] = (rgba[..., :3] * alpha + np.array(background) * 255 * (1 - alpha) + 0.5).astype(np.uint8)
    out[..., 3] = 255
    return out


def _write_png(path, rgba):
    from .core.png import write_png

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    write_png(path, rgba)


def cmd_shader(args):
    scene = Scene(args)
    sys.stdout.write(generator.fragment_source(scene.key))
    return 0


def cmd_bake(args):
    from .core import mesh as core_mesh

    suffix = Path(args.out).suffix.lower()
    if suffix not in (".obj", ".stl", ".ply"):
        raise BadInput(f"--out {args.out}: the mesh format follows the suffix: .obj, .stl or .ply")
    try:
        resolution = core_mesh.check_resolution(args.resolution)
    except ValueError as exc:
        raise BadInput(f"--resolution: {exc}") from None
    surface = Scene(args).surface
    mesh = core_mesh.bake(surface, resolution, args.solid)
    from .blender import export

    try:
        export.write(mesh, args.out)
    except OSError as exc:
        raise BadInput(f"--out {args.out}: {exc}") from None
    if args.stats:
        stats = mesh.stats | {"max_distance": core_mesh.max_distance(surface, mesh)}
        Path(args.stats).write_text(json.dumps(stats, indent=2) + "\n")
    s = mesh.stats
    print(
        f"wrote {args.out} ({s['vertices']} vertices, {s['faces']} triangles, "
        f"{'solid' if s['solid'] else 'open'}, N = {s['resolution']}; {core_mesh.nodes_made_vertices(s)}); "
        f"baked in {s['seconds']:.2f} s"
    )
    return 0


def cmd_presets(args):
    items = presets.all_presets().values()
    if args.json:
        print(json.dumps([p.as_json() for p in items], indent=2))
    else:
        for p in items:
            print(f"{p.name}\t{p.degree}\t{p.title}")
    return 0


def main(argv=None):
    argv = _normalise_argv(list(sys.argv[1:] if argv is None else argv))
    try:
        args = build_parser().parse_args(argv)
        verbs = {"render": cmd_render, "shader": cmd_shader, "bake": cmd_bake, "presets": cmd_presets}
        return verbs[args.verb](args)
    except (BadInput, EquationError, generator.GenerationError) as exc:
        where = "equation: " if isinstance(exc, EquationError) else ""
        print(f"error: {where}{exc}", file=sys.stderr)
        return 2
    except SystemExit as exc:  # --help
        return exc.code or 0
