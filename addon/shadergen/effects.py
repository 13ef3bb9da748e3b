"""Effects compiled only when the scene calls for them.

Each effect is its own GLSL source in shaders/effects/; :func:`shade_source` writes the
``shade_hit`` function for one effect set and the generator includes only those sources, so a
shader holds no code of an effect it does not use. :func:`select` is the one place that
derives the set from the viewport's state and the object's settings, with the reason for each.
"""

import os
from dataclasses import dataclass

from ..core.parser import EquationError


@dataclass(frozen=True)
class Effect:
    name: str
    summary: str
    requires: tuple = ()
    after_shading: bool = False  # its source calls shade_hit()
    after_cast: bool = False  # its source calls cast_surface()
    volume_rays: bool = False  # it casts rays that are not view rays through pixel centres


EFFECTS = {
    e.name: e
    for e in (  # in source order: shadows defines what lighting calls
        Effect(
            "shadows",
            "self-shadowing: a second root search towards the key light",
            ("lighting",),
            volume_rays=True,
        ),
        Effect("lighting", "Blinn-Phong with a headlight and a key and fill light on the camera"),
        Effect(
            "scene_lighting",
            "the scene's lights instead of the camera's (Material Preview, Rendered): with lights given",
            ("lighting",),
        ),
        Effect(
            "surfer_lighting",
            "a .jsurf file's own lights and materials (SURFER's lighting): with them given",
            ("lighting",),
        ),
        Effect("matcap", "Solid shading's MatCap image, looked up by the view-space normal"),
        Effect("two_sided", "front and back colours by the side the ray meets"),
        Effect("contours", "iso-lines of world height"),
        Effect("curvature", "Gaussian or mean curvature as colour (second derivatives: the costliest)"),
        Effect("singular_glow", "glow where |grad f| is small: the nodes"),
        Effect("clip_cap", "the cut where the volume boundary meets the solid f < 0"),
        Effect("transparency", "every root up to a limit, blended back to front", after_shading=True),
        Effect(
            "aa",
            "supersampling where neighbouring rays disagree (silhouettes)",
            after_cast=True,
            volume_rays=True,
        ),
    )
}
DEFAULT = ("lighting", "two_sided")


def parse(text):
    """--effects LIST: comma-separated names, or "none"; None gives the default set."""
    if text is None:
        return DEFAULT
    names = [] if text.strip().lower() == "none" else [e.strip() for e in text.split(",") if e.strip()]
    for name in names:
        if name not in EFFECTS:
            raise EquationError(f"unknown effect {name!r} (known: {', '.join(EFFECTS)}, none)")
    return normalise(names)


def normalise(names):
    """Sorted, unique, with what each one requires."""
    out = set(names)
    for name in list(out):
        out.update(EFFECTS[name].requires)
    return tuple(sorted(out))


def select(shading="SOLID", light="STUDIO", show_shadows=False, scene_lights=0, two_sided=True,
           contours=False, singular_glow=False, clip_cap=False, curvature=False, xray=False,
           alpha=1.0, antialias=False, matcap=None, surfer=False):  # fmt: skip
    """(effects, reasons) from the viewport's shading and the object's settings; matcap: the
    selected MatCap image's path, where Blender has one on disk; surfer: the object is lit by
    its .jsurf file's lights and materials."""
    reasons = {}
    if surfer:
        reasons["lighting"] = "the object's SURFER lighting (its .jsurf file's lights and materials)"
    elif shading == "SOLID" and light == "MATCAP" and matcap:
        reasons["matcap"] = f"Solid shading, MatCap lighting ({os.path.basename(matcap)})"
    elif shading == "SOLID" and light == "MATCAP":
        reasons["lighting"] = "Solid shading, MatCap lighting: its image is not reachable, a studio-like rig"
    elif shading == "SOLID" and light == "STUDIO":
        reasons["lighting"] = "Solid shading, Studio lighting (a studio-like rig)"
    elif shading in ("MATERIAL", "RENDERED"):
        reasons["lighting"] = f"{shading.title()} shading (the scene's lights, or the rig without any)"
    elif shading == "WIREFRAME":
        reasons["lighting"] = "Wireframe shading (the studio-like rig, so that see-through layers differ)"
    if surfer:
        pass  # SURFER casts no shadows
    elif show_shadows and shading == "SOLID" and "lighting" in reasons:
        reasons["shadows"] = "the viewport's Shadow option"
    elif shading == "RENDERED" and scene_lights:
        reasons["shadows"] = "Rendered shading with lights in the scene"
    object_settings = [
        ("two_sided", two_sided, "Two-Sided"),
        ("contours", contours, "Contours"),
        ("curvature", curvature, "Curvature"),
        ("singular_glow", singular_glow, "Singular Glow"),
        ("clip_cap", clip_cap, "Clip Cap"),
        ("aa", antialias, "Anti-Aliasing"),
    ]
    for effect, chosen, label in object_settings:
        if chosen:
            reasons[effect] = f"the object's {label} setting"
    if xray:
        reasons["transparency"] = "the viewport's X-ray"
    elif alpha < 1.0:
        reasons["transparency"] = "the object's front colour alpha < 1"
    return normalise(reasons), reasons


LIGHTS = {"scene_lighting": "the scene's lights", "surfer_lighting": "the .jsurf file's lights and materials"}


def lit_by(effects, scene_lights=(), surfer=None, **_other_block_options):
    """The effect set with the lighting source that the lights given to the uniform block call
    for: `surfer_lighting` with SURFER's lights and materials, `scene_lighting` with the scene's
    lights, neither with none (the camera's rig). A shader holds only the lighting it draws:
    llvmpipe runs every line of a shader on every pixel, branches taken or not
    (bench/branches.md), so the other two modes' loops would cost on every pixel. Derived here,
    where the host chooses its program, so that the program always matches the block; returns
    (effects, {added effect: why})."""
    kept = tuple(e for e in effects if e not in LIGHTS)
    if "lighting" not in kept:
        return kept, {}
    name = "surfer_lighting" if surfer else "scene_lighting" if len(scene_lights) else None
    if name is None:
        return kept, {}
    return normalise(kept + (name,)), {name: LIGHTS[name]}


def _stage(effect):
    return "cast" if effect.after_cast else "shading" if effect.after_shading else "early"


def volume_rays(effects):
    """Whether some of the effects cast rays other than view rays through pixel centres (the
    frustum form holds only those): `aa`'s supersamples, `shadows`' rays towards the light."""
    return any(EFFECTS[name].volume_rays for name in effects)


def sources(effects, stage="early"):
    """Effect sources of a stage, in order: "early" (before shade_hit), "shading" (after it,
    calling it), "cast" (after cast_surface, calling it)."""
    return [f"effects/{e.name}.glsl" for e in EFFECTS.values() if e.name in effects and _stage(e) == stage]


def macros(effects):
    """The hooks the core and the lighting call, bound to an effect or to its neutral value."""
    shadow = "effect_shadows(hit)" if "shadows" in effects else "1.0"
    cap = "effect_clip_cap(f, t, ray)" if "clip_cap" in effects else "false"
    layers = "effect_transparency(ray, color, t)" if "transparency" in effects else "false"
    aa = "effect_aa(clip, hit, color, distance, depth)" if "aa" in effects else "hit"
    return "\n".join(
        [
            f"#define KEY_VISIBILITY(hit) {shadow}",
            f"#define CLIP_CAP(f, t, ray) {cap}",
            f"#define CAST_LAYERS(ray, color, t) {layers}",
            f"#define ANTIALIAS(clip, hit, color, distance, depth) {aa}",
            "#define TRANSPARENCY_LAYERS 6",
            "#define TRANSPARENCY_GAP 1e-4",
        ]
    )


def shade_source(effects):
    """shade_hit() for this effect set only."""
    lines = [
        f"/* Shading with effects: {', '.join(effects) or 'none (flat colour, correct depth)'}. */",
        "vec4 shade_hit(Hit hit)",
        "{",
    ]
    base = "effect_two_sided(hit)" if "two_sided" in effects else "surf.front_color.rgb"
    lines.append(f"  vec3 color = {base};")
    if "curvature" in effects:
        lines.append("  color = effect_curvature(hit, color);")
    if "clip_cap" in effects:
        lines.append("  color = hit.cap ? surf.cap_color.rgb : color;")
    if "surfer_lighting" in effects:
        lines.append("  color = effect_surfer_lighting(hit, color);")
    elif "scene_lighting" in effects:
        lines.append("  color = effect_scene_lighting(hit, color);")
    elif "lighting" in effects:
        lines.append("  color = effect_lighting(hit, color);")
    if "matcap" in effects:
        lines.append("  color = effect_matcap(hit, color);")
    if "contours" in effects:
        lines.append("  color = effect_contours(hit, color);")
    if "singular_glow" in effects:
        lines.append("  color = hit.cap ? color : effect_singular_glow(hit, color);")
    lines.append("  color = hit.cap ? color : selection_rim(hit, color);")
    lines += ["  return vec4(color, surf.front_color.a);", "}"]
    return "\n".join(lines)
