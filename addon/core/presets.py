"""Classic surfaces as data: presets/*.toml, one file each."""

import tomllib
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from pathlib import Path

from .surface import Surface


@dataclass(frozen=True)
class ParamSpec:
    value: float
    min: float
    max: float


@dataclass(frozen=True)
class Preset:
    name: str
    title: str
    group: str
    description: str
    source: str
    equation: str
    radius: float
    clip: str
    camera: tuple
    params: dict = field(default_factory=dict)
    front_color: tuple = None
    back_color: tuple = None
    facts: dict = field(default_factory=dict)  # checked claims: singular_points, singular_starts

    def param_values(self):
        return {k: p.value for k, p in self.params.items()}

    def surface(self, params=None):
        values = self.param_values()
        values.update(params or {})
        return Surface(self.equation, values, self.radius, self.clip)

    @cached_property
    def degree(self):
        """Expanded once: the Shift+A menu shows every preset's degree on each redraw."""
        return self.surface().degree

    def as_json(self):
        return {
            "name": self.name,
            "title": self.title,
            "degree": self.degree,
            "equation": self.equation,
            "params": self.param_values(),
            "radius": self.radius,
            "clip": self.clip,
        }


def presets_dir():
    here = Path(__file__).resolve().parent.parent
    for candidate in (here / "presets", here.parent / "presets"):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError("presets/ not found beside the add-on")


def _load(path):
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    params = {
        name: ParamSpec(float(p["value"]), float(p["min"]), float(p["max"]))
        for name, p in data.get("params", {}).items()
    }
    return Preset(
        name=data["name"],
        title=data["title"],
        group=data.get("group", "Classics"),
        description=data.get("description", ""),
        source=data.get("source", ""),
        equation=data["equation"],
        radius=float(data["radius"]),
        clip=data.get("clip", "sphere"),
        camera=tuple(float(c) for c in data.get("camera", (3.0, -2.0, 2.0))),
        params=params,
        front_color=tuple(data["front_color"]) if "front_color" in data else None,
        back_color=tuple(data["back_color"]) if "back_color" in data else None,
        facts=dict(data.get("facts", {})),
    )


@lru_cache(maxsize=1)
def all_presets():
    """Presets by name, in file-name order."""
    return {p.name: p for p in (_load(f) for f in sorted(presets_dir().glob("*.toml")))}


def get(name):
    presets = all_presets()
    if name not in presets:
        raise KeyError(f"unknown preset {name!r} (see `presets`)")
    return presets[name]


def product_of_planes(d):
    """A surface of degree d in which every monomial of every degree up to d is present: the
    product of d planes with seeded random unit normals, 0.7 or less from the centre (radius 1).
    No factor repeats, and each plane is a sheet a ray meets in order. The tests' and the
    bench's surface of a given degree."""
    import numpy as np

    rng = np.random.default_rng(d)
    factors = []
    for _ in range(d):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        factors.append(f"({n[0]:.4f}*x+{n[1]:.4f}*y+{n[2]:.4f}*z-({rng.uniform(-0.7, 0.7):.4f}))")
    return Surface("*".join(factors), radius=1.0)
