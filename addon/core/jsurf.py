"""SURFER/jsurf surface files (.jsurf): a Java properties file.

What we take: ``surface_equation``, ``surface_parameter_*`` (parameters), the view radius
10^``scale_factor`` (the clipping sphere), ``rotation_matrix`` (the surface's rotation), the
front/back material colours, and the camera type and height.
"""

import math
import re
from dataclasses import dataclass, field

import numpy as np

from .parser import EquationError

_KNOWN = re.compile(
    r"(surface_equation|surface_parameter_[A-Za-z_][A-Za-z0-9_]*|scale_factor|rotation_matrix"
    r"|camera_(type|height|fov_y|transform)|background_color"
    r"|(front|back)_material_(color|specular_iIntensity|ambient_intensity|diffuse_intensity|shininess)"
    r"|light_(position|intensity|color|status)_[0-7])"
)


class JsurfError(ValueError):
    pass


@dataclass
class JsurfSurface:
    equation: str
    params: dict = field(default_factory=dict)
    radius: float = 1.0
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    front_color: tuple = (1.0, 0.8, 0.3)
    back_color: tuple = (0.3, 0.5, 0.9)
    camera_type: str = "ORTHOGRAPHIC_CAMERA"
    camera_height: float = 2.0
    extra: dict = field(default_factory=dict)


def parse_properties(text):
    """Java .properties: key=value or key:value, comments # and !, backslash continuation."""
    props, pending, number = {}, "", 0
    for number, raw in enumerate(text.splitlines(), 1):
        line = pending + raw.lstrip() if pending else raw.strip()
        if not pending and (not line or line[0] in "#!"):
            continue
        if line.endswith("\\") and not line.endswith("\\\\"):
            pending = line[:-1]
            continue
        pending = ""
        m = re.match(r"((?:\\.|[^=:\s\\])+)\s*[=:\s]\s*(.*)$", line)
        if not m:
            raise JsurfError(f"line {number}: not a key=value line: {raw.strip()[:60]!r}")
        props[_unescape(m.group(1))] = _unescape(m.group(2)).strip()
    return props


def _unescape(s):
    def repl(m):
        c = m.group(1)
        if c.startswith("u"):
            return chr(int(c[1:], 16))
        return {"t": "\t", "n": "\n", "r": "\r", "f": "\f"}.get(c, c)

    return re.sub(r"\\(u[0-9a-fA-F]{4}|.)", repl, s)


def _floats(props, key, count):
    try:
        values = [float(v) for v in props[key].split()]
    except ValueError:
        raise JsurfError(f"{key}: not a list of numbers: {props[key]!r}") from None
    if len(values) != count or not all(math.isfinite(v) for v in values):
        raise JsurfError(f"{key}: expected {count} finite numbers, got {props[key]!r}")
    return values


def _float(props, key, default):
    if key not in props:
        return default
    return _floats(props, key, 1)[0]


def load(data):
    """Parse .jsurf bytes (or text). Raises JsurfError for malformed files."""
    if isinstance(data, bytes):
        try:
            data = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise JsurfError(f"not UTF-8 text (byte {exc.start})") from None
    props = parse_properties(data)
    unknown = sorted(k for k in props if not _KNOWN.fullmatch(k))
    if unknown:
        raise JsurfError(f"unknown key {unknown[0]!r}")
    if not props.get("surface_equation", "").strip():
        raise JsurfError("no surface_equation")
    params = {}
    for key in props:
        if key.startswith("surface_parameter_"):
            params[key[len("surface_parameter_") :]] = _float(props, key, 0.0)
    scale = _float(props, "scale_factor", 0.0)
    if abs(scale) > 30:
        raise JsurfError(f"scale_factor {scale} out of range")
    rotation = np.eye(3)
    if "rotation_matrix" in props:
        rotation = np.array(_floats(props, "rotation_matrix", 16)).reshape(4, 4)[:3, :3]
        if not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-4):
            raise JsurfError("rotation_matrix is not a rotation")
    surface = JsurfSurface(
        equation=props["surface_equation"].strip(),
        params=params,
        radius=10.0**scale,
        rotation=rotation,
        camera_type=props.get("camera_type", "ORTHOGRAPHIC_CAMERA"),
        camera_height=_float(props, "camera_height", 2.0),
    )
    for side in ("front", "back"):
        key = f"{side}_material_color"
        if key in props:
            setattr(surface, f"{side}_color", tuple(_floats(props, key, 3)))
    surface.extra = {k: v for k, v in props.items() if k.startswith("light_") or "intensity" in k}
    return surface


def validate(surface):
    """Check the equation and parameters expand; raises EquationError otherwise."""
    from .surface import Surface

    return Surface(surface.equation, surface.params, surface.radius, "sphere")


def dump(surface):
    """Text of a .jsurf file for the surface (round-trips through load)."""
    rot = np.eye(4)
    rot[:3, :3] = surface.rotation
    lines = [
        "#jSurfer surface description",
        "#written by algebraic_surfaces",
        f"surface_equation={surface.equation}",
        f"scale_factor={math.log10(surface.radius)!r}",
        "rotation_matrix=" + " ".join(repr(float(v)) for v in rot.reshape(-1)),
        "front_material_color=" + " ".join(repr(float(c)) for c in surface.front_color[:3]),
        "back_material_color=" + " ".join(repr(float(c)) for c in surface.back_color[:3]),
        f"camera_type={surface.camera_type}",
        f"camera_height={float(surface.camera_height)!r}",
    ]
    lines += [f"surface_parameter_{k}={float(v)!r}" for k, v in sorted(surface.params.items())]
    return "\n".join(lines) + "\n"


def view_camera(surface, width, height):
    """The jsurf view in world coordinates: the surface stays put, the camera turns by R^-1."""
    from .camera import Camera

    inv = surface.rotation.T
    eye = inv @ np.array([0.0, 0.0, 3.0 * surface.radius])
    up = inv @ np.array([0.0, 1.0, 0.0])
    if surface.camera_type == "ORTHOGRAPHIC_CAMERA":
        return Camera(
            tuple(eye),
            up=tuple(up),
            ortho_height=surface.camera_height * surface.radius,
            width=width,
            height=height,
        )
    return Camera(tuple(eye), up=tuple(up), width=width, height=height)


__all__ = ["JsurfError", "JsurfSurface", "load", "dump", "validate", "view_camera", "EquationError"]
