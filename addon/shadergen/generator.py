"""Assembles the fragment shader for a surface from shaders/*.glsl and generated parts.

The source depends only on the key (degree, root finder and its settings, effects, target);
coefficients, matrices and colours live in the SurfaceData uniform block.
"""

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..core.parser import MAX_DEGREE
from . import blossom

TARGETS = ("moderngl", "blender")
EFFECTS = ("two_sided",)

# The seed's literal unrolling grows like d^5 in code size (llvmpipe: ~10 s to compile at 12).
SEED_MAX_DEGREE = 12
BLOSSOMS = ("seed", "shared", "horner", "auto")
UNROLL_MAX_DEGREE = 6


class GenerationError(ValueError):
    pass


@dataclass(frozen=True)
class RootFinder:
    name: str
    source: str
    blossom: str  # one of BLOSSOMS
    domain: str  # "tetrahedron" (one, the seed's) or "cube" (five inside the volume's cube)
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
        "cube",
        {"ISOLATE_MAX_LEVEL": 20, "ISOLATE_ITERATIONS": 40, "ISOLATE_TOLERANCE": 2e-7},
        MAX_DEGREE,
        "subdivide until one sign change, then Illinois regula falsi; five tetrahedra",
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
        "cube",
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


def read_shader(name):
    return (shader_dir() / name).read_text()


def coefficient_count(degree):
    return math.comb(degree + 3, 3)


@dataclass(frozen=True)
class ShaderKey:
    degree: int
    root_finder: str = DEFAULT_ROOT_FINDER
    effects: tuple = ("two_sided",)
    target: str = "moderngl"
    settings: tuple = ()


def parse_effects(text):
    if text is None:
        return ("two_sided",)
    names = [] if text.strip().lower() == "none" else [e.strip() for e in text.split(",") if e.strip()]
    for name in names:
        if name not in EFFECTS:
            raise GenerationError(f"unknown effect {name!r} (known: {', '.join(EFFECTS)}, none)")
    return tuple(sorted(set(names)))


def make_key(degree, root_finder=None, effects=("two_sided",), target="moderngl", **settings):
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
        merged[k] = v
    return ShaderKey(degree, finder.name, tuple(effects), target, tuple(sorted(merged.items())))


def blossom_style(finder, degree):
    """ "auto": unrolled shared blossom while it is small, Horner loops above (see bench)."""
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
    style = blossom_style(finder, d)
    defines = [
        _define("DEGREE", d),
        _define("COEF_COUNT", coefficient_count(d)),
    ]
    defines += [_define(k, v) for k, v in key.settings]
    if finder.source == "root_seed.glsl":
        defines.append(_define("SEED_STACK", d))
    header = [
        "/* Generated by algebraic_surfaces (addon/shadergen/generator.py); do not edit.",
        f" * degree {d}, root finder {finder.name} ({finder.summary}),",
        f" * blossom {style}, effects: {', '.join(key.effects) or 'none'}, target {key.target}. */",
    ]
    parts = ["#version 330 core"] if key.target == "moderngl" else []
    parts += ["\n".join(header), "\n".join(defines)]
    if key.target == "moderngl":
        parts += [surface_data_typedef(d, finder.domain), read_shader("host_moderngl.glsl")]
    parts += [
        read_shader("ray.glsl"),
        read_shader(f"domain_{finder.domain}.glsl"),
        read_shader("bernstein1d.glsl"),
        read_shader("horner_common.glsl"),
        read_shader("blossom_horner.glsl") if style == "horner" else blossom.ray_coefficients(d, style),
        read_shader("gradient_horner.glsl"),
        read_shader(finder.source),
        read_shader("shading.glsl"),
        read_shader("cast.glsl"),
        read_shader(f"main_{key.target}.glsl"),
    ]
    return "\n\n".join(parts) + "\n"


def tetrahedron_count(domain):
    return 5 if domain == "cube" else 1


def surface_data_typedef(degree, domain):
    """The SurfaceData struct and the sizes it needs (Blender declares it separately)."""
    return "\n".join(
        [
            _define("COEF_VEC4S", (coefficient_count(degree) + 3) // 4),
            _define("TETRAHEDRA", tetrahedron_count(domain)),
            read_shader("surface_data.glsl"),
        ]
    )


def domain_of(key):
    return ROOT_FINDERS[key.root_finder].domain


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
