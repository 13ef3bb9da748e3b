"""Assembles the fragment shader for a surface from shaders/*.glsl and generated parts.

The source depends only on the key (degree, root finder and its settings, effects, target);
coefficients, matrices and colours live in the SurfaceData uniform block.
"""

import math
import re
import string
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

from ..core import fan, frustum
from ..core.parser import MAX_DEGREE
from ..core.surface import FAN_MAX_DEGREE
from . import blossom, effects

TARGETS = ("moderngl", "blender")

# The seed's literal unrolling grows like d^5 in code size (llvmpipe: ~10 s to compile at 12).
SEED_MAX_DEGREE = 12
MAX_SCENE_LIGHTS = 4
BLOSSOMS = ("seed", "shared", "horner", "auto")
UNROLL_MAX_DEGREE = 6
# From this degree `isolate` computes the ray's coefficients and finds their root in double
# precision (ISOLATE_DOUBLE = -1, "auto"): measured on products of d planes and on 10-12 close
# concentric spheres, float32 puts 2-44% of the rays on a wrong sheet from degree 19 whatever the
# domain, double none (blender_tests/test_high_degree.py; cost in bench/performance.md).
DOUBLE_FROM_DEGREE = 19
# Texels a row of the frustum form's texture (uniforms.frustum_texels), read as one line.
FRUSTUM_TEXTURE_WIDTH = 1024


class GenerationError(ValueError):
    pass


@dataclass(frozen=True)
class RootFinder:
    name: str
    source: str
    blossom: str  # one of BLOSSOMS
    domain: str  # "tetrahedron" (one, the seed's) or "adaptive" (one, the cube's five or the fan)
    settings: dict = field(default_factory=dict)
    max_degree: int = MAX_DEGREE
    summary: str = ""


ROOT_FINDERS = {
    "seed": RootFinder(
        "seed",
        "root_seed.glsl",
        "seed",
        "tetrahedron",
        {"SEED_MAX_LEVEL": 18},
        SEED_MAX_DEGREE,
        "the paper's midpoint subdivision to a fixed level, literal unrolled blossom",
    ),
    "isolate": RootFinder(
        "isolate",
        "root_isolate.glsl",
        "auto",
        "adaptive",
        {
            "ISOLATE_MAX_LEVEL": 20,
            "ISOLATE_ITERATIONS": 40,
            "ISOLATE_TOLERANCE": 2e-7,
            "ISOLATE_CUBE": 0,
            "ISOLATE_INNER": 1,
            "FRUSTUM": 1,
            "ISOLATE_DOUBLE": -1,
            "ISOLATE_FLOOR": 0,  # 1: the bench's floor pass, coefficients only (bench/performance.py)
            "ISOLATE_NO_SEARCH": 0,  # 1: the bench's shared part, shaded at the volume's entry, no search
        },
        MAX_DEGREE,
        "subdivide until one sign change, then safeguarded Newton; view rays read the frustum form "
        "(depth slabs of the view frustum), other rays one tetrahedron (the fan through the eye) "
        "or the cube's five, and monomials near the centre (the inner ball); in double "
        "precision from degree 19 (ISOLATE_DOUBLE)",
    ),
    "subdiv": RootFinder(
        "subdiv",
        "root_seed.glsl",
        "shared",
        "tetrahedron",
        {"SEED_MAX_LEVEL": 18},
        SEED_MAX_DEGREE,
        "the seed's subdivision on a shared-prefix unrolled blossom",
    ),
    "march": RootFinder(
        "march",
        "root_march.glsl",
        "horner",
        "adaptive",
        {"MARCH_STEPS": 64, "MARCH_BISECTIONS": 20},
        MAX_DEGREE,
        "fixed steps, then bisection (the usual shader demo); Horner blossom",
    ),
}
DEFAULT_ROOT_FINDER = "isolate"
# The knob the panel's quality slider drives, per root finder, and how.
QUALITY_SETTING = {
    "seed": ("SEED_MAX_LEVEL", 1),
    "subdiv": ("SEED_MAX_LEVEL", 1),
    "isolate": ("ISOLATE_MAX_LEVEL", 1),
    "march": ("MARCH_STEPS", 4),
}


def shader_dir():
    here = Path(__file__).resolve().parent.parent
    for candidate in (here / "shaders", here.parent / "shaders"):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError("shaders/ not found beside the add-on")


TEMPLATE_LINE = re.compile(r"^/\* @template (\S+)((?: \w+=\w+)+) \*/$", re.MULTILINE)


def read_shader(name):
    """A source from shaders/, with its template lines instantiated: `/* @template FILE
    KEY=NAME ... */` becomes FILE with each $KEY replaced by NAME (one loop, several number
    types: GLSL has no generics)."""
    return TEMPLATE_LINE.sub(_instantiate, (shader_dir() / name).read_text())


def _instantiate(match):
    names = dict(pair.split("=") for pair in match.group(2).split())
    body = string.Template((shader_dir() / match.group(1)).read_text()).substitute(names)
    listed = ", ".join(f"{k} = {v}" for k, v in names.items())
    return f"/* {match.group(1)} with {listed} */\n{body.rstrip()}"


def coefficient_count(degree):
    return math.comb(degree + 3, 3)


@dataclass(frozen=True)
class ShaderKey:
    degree: int
    root_finder: str = DEFAULT_ROOT_FINDER
    effects: tuple = effects.DEFAULT
    target: str = "moderngl"
    settings: tuple = ()


def make_key(degree, root_finder=None, effect_set=effects.DEFAULT, target="moderngl", **settings):
    finder = ROOT_FINDERS.get(root_finder or DEFAULT_ROOT_FINDER)
    if finder is None:
        raise GenerationError(f"unknown root finder {root_finder!r} (known: {', '.join(ROOT_FINDERS)})")
    if not 1 <= degree <= finder.max_degree:
        raise GenerationError(
            f"root finder {finder.name!r} supports degrees 1 to {finder.max_degree}, not {degree}"
        )
    if target not in TARGETS:
        raise GenerationError(f"unknown target {target!r}")
    merged = dict(finder.settings)
    for k, v in settings.items():
        if k not in merged:
            raise GenerationError(f"root finder {finder.name!r} has no setting {k!r}")
        if isinstance(merged[k], int) and float(v) != int(v):
            raise GenerationError(f"setting {k!r} takes a whole number, not {v!r}")
        merged[k] = type(merged[k])(v)  # ints stay ints, floats floats: the GLSL defines need it
    if merged.get("FRUSTUM", frustum.NEVER) not in (frustum.NEVER, frustum.ALWAYS):
        asked = merged["FRUSTUM"]
        raise GenerationError(f"FRUSTUM is 0 (never) or 1 (view rays read the frustum form), not {asked!r}")
    if "ISOLATE_DOUBLE" in merged:
        _resolve_precision(merged, degree, settings)
    effect_set = effects.normalise(effect_set)
    return ShaderKey(degree, finder.name, effect_set, target, tuple(sorted(merged.items())))


def lit_key(key, **block_options):
    """The key with the lighting source that the block's lights call for (effects.lit_by)."""
    return replace(key, effects=effects.lit_by(key.effects, **block_options)[0])


def _resolve_precision(merged, degree, asked):
    """ISOLATE_DOUBLE: -1 (auto) is 1 from DOUBLE_FROM_DEGREE on. The frustum form's texture is
    float32, so the double path reads the volume's form (FRUSTUM = 0), whose float64 digits are
    enough there: a frustum form asked for beside double precision is an error."""
    if merged["ISOLATE_DOUBLE"] not in (-1, 0, 1):
        raise GenerationError(f"ISOLATE_DOUBLE is -1 (auto), 0 or 1, not {merged['ISOLATE_DOUBLE']!r}")
    frustum_asked = int(asked.get("FRUSTUM", frustum.NEVER)) != frustum.NEVER
    if merged["ISOLATE_DOUBLE"] == -1:
        merged["ISOLATE_DOUBLE"] = int(degree >= DOUBLE_FROM_DEGREE and not frustum_asked)
    if merged["ISOLATE_DOUBLE"]:
        if frustum_asked:
            raise GenerationError("the frustum form is single precision: ISOLATE_DOUBLE=1 needs FRUSTUM=0")
        merged["FRUSTUM"] = frustum.NEVER


def double_precision(key):
    """Whether the shader's ray coefficients and root search are in double precision (they
    then read coef_low beside the uniform block: uniforms.low_texels)."""
    return bool(dict(key.settings).get("ISOLATE_DOUBLE", 0))


def blossom_style(finder, degree, double=False):
    """ "auto": unrolled shared blossom while it is small, Horner loops above (see bench); the
    double path has only the Horner loops."""
    if double:
        return "horner"
    if finder.blossom == "auto":
        return "shared" if degree <= UNROLL_MAX_DEGREE else "horner"
    return finder.blossom


def _define(name, value):
    if isinstance(value, float):
        return f"#define {name} {value!r}"
    return f"#define {name} {int(value)}"


def fragment_source(key):
    finder = ROOT_FINDERS[key.root_finder]
    d = key.degree
    double = double_precision(key)
    style = blossom_style(finder, d, double)
    defines = [
        f"#define REAL {'double' if double else 'float'}",
        _define("DEGREE", d),
        _define("COEF_COUNT", coefficient_count(d)),
        _define("WEIGHTED_COEFFICIENTS", weighted_coefficients(key)),
    ]
    defines += [_define(k, v) for k, v in key.settings]
    if "FRUSTUM" not in dict(key.settings):  # finders without the knob: trace.glsl tests it
        defines.append(_define("FRUSTUM", 0))
    defines.append(_define("VOLUME_RAYS", volume_rays(key)))
    for knob in ("ISOLATE_DOUBLE", "ISOLATE_FLOOR", "ISOLATE_NO_SEARCH"):  # isolate's knobs
        if knob not in dict(key.settings):
            defines.append(_define(knob, 0))
    if finder.source == "root_seed.glsl":
        defines.append(_define("SEED_STACK", d))
    header = [
        "/* Generated by algebraic_surfaces (addon/shadergen/generator.py); do not edit.",
        f" * degree {d}, root finder {finder.name} ({finder.summary}),",
        f" * blossom {style}, {'double' if double else 'single'} precision,",
        f" * effects: {', '.join(key.effects) or 'none'}, target {key.target}. */",
    ]
    # GLSL 4.00 has double; Blender's backends (OpenGL 4.3, Vulkan) compile it as it is.
    parts = [f"#version {400 if double else 330} core"] if key.target == "moderngl" else []
    parts += ["\n".join(header), "\n".join(defines)]
    if key.target == "moderngl":
        parts += [surface_data_typedef(d, finder.domain), read_shader("host_moderngl.glsl")]
        if "matcap" in key.effects:  # Blender declares them through the create info
            parts.append("uniform sampler2D matcap_image;")
        if uses_frustum(key):
            parts.append("uniform sampler2D frustum_coef;")
        if double:
            parts.append("uniform sampler2D coef_low;")
    parts += [
        read_shader("ray.glsl"),
        read_shader(f"domain_{finder.domain}.glsl"),
        read_shader("bernstein1d.glsl"),
        read_shader("horner_common.glsl"),
        read_shader("blossom_horner.glsl") if style == "horner" else blossom.ray_coefficients(d, style),
        read_shader("gradient_horner.glsl"),
        read_shader(finder.source),
        read_shader("frustum.glsl") if uses_frustum(key) else "",
        read_shader("hit.glsl"),
        read_shader("trace.glsl"),
        effects.macros(key.effects),
        *[read_shader(name) for name in effects.sources(key.effects, "early")],
        read_shader("selection.glsl"),
        effects.shade_source(key.effects),
        *[read_shader(name) for name in effects.sources(key.effects, "shading")],
        read_shader("cast.glsl"),
        *[read_shader(name) for name in effects.sources(key.effects, "cast")],
        read_shader("pixel.glsl"),
        read_shader(f"main_{key.target}.glsl"),
    ]
    return "\n\n".join(parts) + "\n"


UNIFORM_BLOCK_LIMIT = 65536  # bytes: what OpenGL drivers, Vulkan and Metal GPUs commonly allow
# SurfaceData before its per-tetrahedron arrays (surface_data.glsl): 47 vec4 and the frustum's
BLOCK_FIXED_BYTES = 16 * (47 + 3 + (frustum.MAX_SLABS + 4) // 4)


def block_bytes(degree, slots):
    """std140 size of SurfaceData with this many blocks: a mat4, a vec4 and the coefficients
    each."""
    return BLOCK_FIXED_BYTES + slots * (64 + 16 + 16 * ((coefficient_count(degree) + 3) // 4))


def _outer_slots(degree):
    """Room for the fan's wedges where the fan may be used (domain_adaptive.glsl), else for
    the cube's five."""
    return max(fan.WEDGES, 5) if degree <= FAN_MAX_DEGREE else 5


def has_inner_slot(domain, degree):
    """Whether the inner ball's block (core/inner.py) fits after the others: not at degrees
    23-24, where the cube's five alone take 59 KB."""
    return domain != "tetrahedron" and block_bytes(degree, _outer_slots(degree) + 1) <= UNIFORM_BLOCK_LIMIT


def tetrahedron_count(domain, degree):
    """Block slots the uniform block holds; the inner ball's, where there is one, is the last."""
    if domain == "tetrahedron":
        return 1
    return _outer_slots(degree) + int(has_inner_slot(domain, degree))


def surface_data_typedef(degree, domain):
    """The SurfaceData struct and the sizes it needs (Blender declares it separately)."""
    return "\n".join(
        [
            _define("COEF_VEC4S", (coefficient_count(degree) + 3) // 4),
            _define("TETRAHEDRA", tetrahedron_count(domain, degree)),
            _define("MAX_SCENE_LIGHTS", MAX_SCENE_LIGHTS),
            _define("FRUSTUM_SLABS", frustum.MAX_SLABS),
            _define("FRUSTUM_TEXTURE_WIDTH", FRUSTUM_TEXTURE_WIDTH),
            read_shader("surface_data.glsl"),
        ]
    )


def domain_of(key):
    """The domain uniforms.pack fills: ISOLATE_CUBE = 1 asks for the cube's five tetrahedra
    (2-3 blossoms a ray; the previous default, kept for comparison) instead of the adaptive
    choice."""
    if dict(key.settings).get("ISOLATE_CUBE"):
        return "cube"
    return ROOT_FINDERS[key.root_finder].domain


def frustum_mode(key):
    """Whether view rays read the frustum form: frustum.NEVER or ALWAYS."""
    return int(dict(key.settings).get("FRUSTUM", frustum.NEVER))


def uses_frustum(key):
    """Whether the shader has the frustum form's path (frustum.glsl; the texture frustum_coef)."""
    return frustum_mode(key) != frustum.NEVER


def volume_rays(key):
    """Whether the shader traces rays through the volume's form (trace.glsl's VOLUME_RAYS):
    without the frustum form (FRUSTUM=0), or where an effect casts rays the form does not hold
    (effects.volume_rays). Else the volume's path is left out: llvmpipe runs every line of a
    shader on every pixel, branch taken or not (bench/branches.md), and leaving it out raised the
    default's speed over the seed from 0.99-1.09x to 1.16-1.21x there (bench/performance.md)."""
    return not uses_frustum(key) or effects.volume_rays(key.effects)


def weighted_coefficients(key):
    """Whether the shader reads b_a d!/a! (packed premultiplied for the Horner loops, which
    then need no multinomials of their own) rather than b_a (the unrolled blossoms)."""
    return blossom_style(ROOT_FINDERS[key.root_finder], key.degree, double_precision(key)) == "horner"


class ProgramCache:
    """Compiled programs by key; ``compile`` is host-specific, timings are kept per key."""

    def __init__(self, compile_fn, release_fn=None):
        self._compile = compile_fn
        self._release = release_fn
        self._programs = {}
        self.compile_ms = {}
        self.compile_count = 0

    def get(self, key):
        program = self._programs.get(key)
        if program is None:
            start = time.perf_counter()
            program = self._compile(key)
            self.compile_ms[key] = (time.perf_counter() - start) * 1000
            self.compile_count += 1
            self._programs[key] = program
        return program

    def clear(self):
        """Forget (and release, where the host can) every compiled program."""
        if self._release:
            for program in self._programs.values():
                self._release(program)
        self._programs.clear()
