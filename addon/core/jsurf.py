"""SURFER/jsurf surface files (.jsurf): a Java properties file, read the way jsurf reads it.

jsurf (IMAGINARY/jsurf, de.mfo.jsurf.util.FileFormat.load) builds two matrices from a file:
  transform         = transform_matrix · rotation_matrix          (world → "clipping space")
  surface_transform = surface_transform_matrix · scale(10^scale_factor)
and a ray from the camera (camera space: the eye at the origin, looking along -z, y up) reaches
the polynomial's coordinates through
  M = surface_transform · transform · camera_transform⁻¹          (RayCreator)
while the view volume is the unit sphere of clipping space, the sphere of radius 10^scale_factor
in the polynomial's coordinates. The file's lights sit in camera space; materials are SURFER's
(ambient, diffuse and specular intensities, shininess). jsurf's pictures
(../shared/reference/jsurf-examples) are the truth these conventions are tested against.

Keys jsurf reads or writes are all accepted, with both spellings of the specular key found in
real files (`..._specular_intensity`, which jsurf reads, and `..._specular_iIntensity`, which
old SURFER versions wrote and jsurf ignores, so its material default 0.9 applies there). Any
other key is ignored with a warning; what is malformed (bad numbers, no equation, a matrix
that is not a rotation and uniform scale) is refused.
"""

import math
import re
from dataclasses import dataclass, field

import numpy as np

from .parser import EquationError

MAX_LIGHTS = 8
_MATRIX_KEYS = ("rotation_matrix", "transform_matrix", "surface_transform_matrix", "camera_transform")
_KNOWN = re.compile(
    r"(surface_equation|surface_parameter_[A-Za-z_][A-Za-z0-9_]*|scale_factor|background_color"
    r"|rotation_matrix|transform_matrix|surface_transform_matrix"
    r"|camera_(type|height|fov_y|transform)"
    r"|(front|back)_material_(color|ambient_intensity|diffuse_intensity|specular_intensity"
    r"|specular_iIntensity|shininess)"
    r"|light_(position|intensity|color|status)_[0-7])"
)
CAMERA_TYPES = ("ORTHOGRAPHIC_CAMERA", "PERSPECTIVE_CAMERA")


class JsurfError(ValueError):
    pass


@dataclass
class Material:
    """SURFER's material; its defaults are jsurf's (de.mfo.jsurf.rendering.Material)."""

    color: tuple = (0.5, 0.5, 0.5)
    ambient: float = 0.1
    diffuse: float = 0.23232
    specular: float = 0.9
    shininess: float = 1.0

    def intensities(self):
        """(ambient, diffuse, specular, shininess): SURFER lighting's material in the block."""
        return (self.ambient, self.diffuse, self.specular, self.shininess)


@dataclass
class Light:
    """A point light in camera space (jsurf's LightSource); `on` as its status."""

    position: tuple = (0.0, 0.0, 0.0)
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    on: bool = False


@dataclass
class JsurfSurface:
    equation: str
    params: dict = field(default_factory=dict)
    scale_factor: float = 0.0
    transform: np.ndarray = field(default_factory=lambda: np.eye(4))  # transform_matrix · rotation_matrix
    surface_transform: np.ndarray = field(default_factory=lambda: np.eye(4))  # without the scale
    camera_type: str = "ORTHOGRAPHIC_CAMERA"
    camera_height: float = 2.0
    camera_fov: float = 60.0
    camera_transform: np.ndarray = field(default_factory=lambda: _translation((0.0, 0.0, -1.0)))
    front: Material = field(default_factory=Material)
    back: Material = field(default_factory=Material)
    lights: list = field(default_factory=lambda: [Light() for _ in range(MAX_LIGHTS)])
    background: tuple = (1.0, 1.0, 1.0)
    warnings: list = field(default_factory=list)

    @property
    def radius(self):
        """The view volume's radius in the polynomial's coordinates."""
        return 10.0**self.scale_factor * _uniform_scale(self.surface_transform)

    @property
    def rotation(self):
        """The rotation part of `transform` (world → clipping space)."""
        return self.transform[:3, :3] / _uniform_scale(self.transform)

    @property
    def front_color(self):
        return self.front.color

    @property
    def back_color(self):
        return self.back.color

    def camera_to_surface(self):
        """M: camera space → the polynomial's coordinates (jsurf's RayCreator)."""
        scale = np.diag([10.0**self.scale_factor] * 3 + [1.0])
        return self.surface_transform @ scale @ self.transform @ np.linalg.inv(self.camera_transform)

    def lights_on(self):
        return [light for light in self.lights if light.on]


def _translation(t):
    m = np.eye(4)
    m[:3, 3] = t
    return m


def _uniform_scale(m):
    return float(np.cbrt(np.linalg.det(np.asarray(m)[:3, :3])))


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


def _matrix(props, key, default):
    """A row-major 4x4 (javax.vecmath.Matrix4d's string form): affine, its 3x3 part a rotation
    times a uniform positive scale."""
    if key not in props:
        return default
    m = np.array(_floats(props, key, 16)).reshape(4, 4)
    if not np.allclose(m[3], [0.0, 0.0, 0.0, 1.0], atol=1e-9):
        raise JsurfError(f"{key}: a projective matrix (last row {m[3].tolist()}) is not supported")
    a = m[:3, :3]
    det = np.linalg.det(a)
    scale = np.cbrt(det) if det > 0 else 0.0
    if not scale > 0 or not np.allclose(a @ a.T, scale * scale * np.eye(3), atol=1e-4 * scale * scale):
        raise JsurfError(f"{key} is not a rotation (times a uniform scale)")
    return m


def _material(props, side):
    m = Material()
    prefix = f"{side}_material_"
    if prefix + "color" in props:
        m.color = tuple(_floats(props, prefix + "color", 3))
    m.ambient = _float(props, prefix + "ambient_intensity", m.ambient)
    m.diffuse = _float(props, prefix + "diffuse_intensity", m.diffuse)
    m.specular = _float(props, prefix + "specular_intensity", m.specular)  # jsurf reads only this one
    m.shininess = _float(props, prefix + "shininess", m.shininess)
    return m


def _light(props, i):
    light = Light()
    status = props.get(f"light_status_{i}", "OFF")
    if status not in ("ON", "OFF"):
        raise JsurfError(f"light_status_{i}: ON or OFF, not {status!r}")
    light.on = status == "ON"
    if f"light_position_{i}" in props:
        light.position = tuple(_floats(props, f"light_position_{i}", 3))
    if f"light_color_{i}" in props:
        light.color = tuple(_floats(props, f"light_color_{i}", 3))
    light.intensity = _float(props, f"light_intensity_{i}", light.intensity)
    return light


def load(data):
    """Parse .jsurf bytes (or text). Raises JsurfError for malformed files; unknown keys are
    listed in the result's `warnings`."""
    if isinstance(data, bytes):
        try:
            data = data.decode("utf-8")
        except UnicodeDecodeError:
            data = data.decode("latin-1")  # java.util.Properties' own encoding
    props = parse_properties(data)
    warnings = [f"ignored unknown key {k!r}" for k in sorted(props) if not _KNOWN.fullmatch(k)]
    if not props.get("surface_equation", "").strip():
        raise JsurfError("no surface_equation")
    params = {}
    for key in props:
        if key.startswith("surface_parameter_"):
            params[key[len("surface_parameter_") :]] = _float(props, key, 0.0)
    scale = _float(props, "scale_factor", 0.0)
    if abs(scale) > 30:
        raise JsurfError(f"scale_factor {scale} out of range")
    camera_type = props.get("camera_type", "ORTHOGRAPHIC_CAMERA")
    if camera_type not in CAMERA_TYPES:
        raise JsurfError(f"camera_type: one of {', '.join(CAMERA_TYPES)}, not {camera_type!r}")
    height, fov = _float(props, "camera_height", 2.0), _float(props, "camera_fov_y", 60.0)
    if not height > 0 or not 0 < fov < 180:
        raise JsurfError(f"camera_height {height} or camera_fov_y {fov} out of range")
    matrices = {key: _matrix(props, key, None) for key in _MATRIX_KEYS}
    transform = _or_eye(matrices["transform_matrix"]) @ _or_eye(matrices["rotation_matrix"])
    surface = JsurfSurface(
        equation=props["surface_equation"].strip(),
        params=params,
        scale_factor=scale,
        transform=transform,
        surface_transform=_or_eye(matrices["surface_transform_matrix"]),
        camera_type=camera_type,
        camera_height=height,
        camera_fov=fov,
        front=_material(props, "front"),
        back=_material(props, "back"),
        lights=[_light(props, i) for i in range(MAX_LIGHTS)],
        warnings=warnings,
    )
    if matrices["camera_transform"] is not None:
        surface.camera_transform = matrices["camera_transform"]
    if "background_color" in props:
        surface.background = tuple(_floats(props, "background_color", 3))
    return surface


def _or_eye(m):
    return np.eye(4) if m is None else m


def validate(surface):
    """Check the equation and parameters expand; raises EquationError otherwise."""
    from .surface import Surface

    return Surface(surface.equation, surface.params, surface.radius, "sphere")


def _vector(values):
    return " ".join(repr(float(v)) for v in values)


def dump(surface):
    """Text of a .jsurf file, with jsurf's own key spellings (jsurf reads it back)."""
    lines = [
        "#jSurfer surface description",
        "#written by algebraic_surfaces",
        f"surface_equation={surface.equation}",
        f"scale_factor={float(surface.scale_factor)!r}",
        "rotation_matrix=" + _vector(surface.transform.reshape(-1)),
        "surface_transform_matrix=" + _vector(surface.surface_transform.reshape(-1)),
        f"camera_type={surface.camera_type}",
        f"camera_height={float(surface.camera_height)!r}",
        f"camera_fov_y={float(surface.camera_fov)!r}",
        "camera_transform=" + _vector(surface.camera_transform.reshape(-1)),
        "background_color=" + _vector(surface.background),
    ]
    for side in ("front", "back"):
        m = getattr(surface, side)
        lines += [
            f"{side}_material_color=" + _vector(m.color),
            f"{side}_material_ambient_intensity={float(m.ambient)!r}",
            f"{side}_material_diffuse_intensity={float(m.diffuse)!r}",
            f"{side}_material_specular_intensity={float(m.specular)!r}",
            f"{side}_material_shininess={float(m.shininess)!r}",
        ]
    for i, light in enumerate(surface.lights):
        lines += [
            f"light_status_{i}={'ON' if light.on else 'OFF'}",
            f"light_position_{i}=" + _vector(light.position),
            f"light_color_{i}=" + _vector(light.color),
            f"light_intensity_{i}={float(light.intensity)!r}",
        ]
    lines += [f"surface_parameter_{k}={float(v)!r}" for k, v in sorted(surface.params.items())]
    return "\n".join(lines) + "\n"


def view_camera(surface, width, height):
    """jsurf's view of the file as the contract's camera, in the polynomial's coordinates.

    The eye is M·(0, 0, 0), the view direction M·(0, 0, -1), up M·(0, 1, 0). jsurf puts its
    first and last pixel centres on the edges of the view (u = 2x/(W-1) - 1), the contract puts
    the pixel edges there, so the view is widened by H/(H-1) to sample the same points."""
    from .camera import Camera

    m = surface.camera_to_surface()
    eye = (m @ [0.0, 0.0, 0.0, 1.0])[:3]
    forward = (m @ [0.0, 0.0, -1.0, 0.0])[:3]
    up = (m @ [0.0, 1.0, 0.0, 0.0])[:3]
    widen = height / (height - 1.0) if height > 1 else 1.0
    target = tuple(eye + forward / np.linalg.norm(forward))
    if surface.camera_type == "ORTHOGRAPHIC_CAMERA":
        ortho = surface.camera_height * float(np.linalg.norm(up)) * widen
        return Camera(tuple(eye), target, tuple(up), ortho_height=ortho, width=width, height=height)
    fov = math.degrees(2 * math.atan(math.tan(math.radians(surface.camera_fov) / 2) * widen))
    return Camera(tuple(eye), target, tuple(up), fov=fov, width=width, height=height)


def lights_in_world(surface):
    """The lights that are on, their positions taken to the polynomial's coordinates."""
    m = surface.camera_to_surface()
    return [(tuple((m @ [*light.position, 1.0])[:3]), light) for light in surface.lights_on()]


def colours(surface):
    """Front and back colours as scene-linear RGBA: a file's colours are those of jsurf's
    picture (sRGB), so they are decoded; SURFER lighting encodes them again."""
    from .colour import srgb_decode

    return tuple((*srgb_decode(side.color).tolist(), 1.0) for side in (surface.front, surface.back))


def surfer_block(lights, front, back):
    """uniforms.pack's lighting for SURFER's look: lights as (world position, colour,
    intensity), materials as (ambient, diffuse, specular, shininess)."""
    lights = [{"type": "POINT", "position": tuple(p), "color": tuple(c), "energy": i} for p, c, i in lights]
    return {"scene_lights": lights, "surfer": {"front": tuple(front), "back": tuple(back)}}


def lighting(surface, max_lights=4):
    """The file's own lighting: the first `max_lights` lights that are on, in the polynomial's
    coordinates, and both materials."""
    lights = [(p, light.color, light.intensity) for p, light in lights_in_world(surface)[:max_lights]]
    return surfer_block(lights, surface.front.intensities(), surface.back.intensities())


def drawing_warnings(surface, max_lights=4):
    """What a reader is told about a file: unknown keys, and lights beyond what is drawn."""
    count = len(surface.lights_on())
    extra = [f"only the first {max_lights} of its {count} lights are drawn"] if count > max_lights else []
    return surface.warnings + extra


__all__ = ["JsurfError", "JsurfSurface", "Material", "Light", "load", "dump", "validate", "view_camera",
           "lights_in_world", "colours", "lighting", "surfer_block", "drawing_warnings",
           "EquationError"]  # fmt: skip
