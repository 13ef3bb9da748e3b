"""How a selected surface looks (shaders/selection.glsl, drawing.selection_look): its silhouettes
and its cut by the volume in the theme's selection colours, all the way round, in every shading
mode's shader. The silhouette is judged against the float64 reference's hit mask, the colours
against Blender's theme as it displays them."""

import numpy as np
import pytest
from blender_helpers import add_surface, camera_for

from addon.core import reference

pytestmark = pytest.mark.blender

SIZE = 128


def _outline_of(ref, jump=0.05):
    """The outline as the reference sees it: hit pixels beside a missed one, and the nearer of two
    neighbours whose depths differ by more than `jump` R and four times the step on the other side
    (a fold or a cut edge in front of the surface behind it, not a steep slope). The picture's
    border is no outline: the surface goes on beyond it."""
    hit = ref.hit
    depth = np.where(hit, ref.depth, np.inf)
    p = np.pad(depth, 2, mode="edge")
    c = p[2:-2, 2:-2]
    out = np.zeros_like(hit)
    for ahead, behind in (
        (p[3:-1, 2:-2], p[1:-3, 2:-2]),
        (p[1:-3, 2:-2], p[3:-1, 2:-2]),
        (p[2:-2, 3:-1], p[2:-2, 1:-3]),
        (p[2:-2, 1:-3], p[2:-2, 3:-1]),
    ):
        with np.errstate(invalid="ignore"):
            step = ahead - c
            out |= hit & (step > jump) & (step > 4 * np.abs(c - behind))
    return out


def _near(mask, pixels):
    """Pixels within `pixels` (Chebyshev distance) of the mask."""
    out = mask.copy()
    for _ in range(pixels):
        padded = np.pad(out, 1, constant_values=False)
        out = out | padded[:-2, 1:-1] | padded[2:, 1:-1] | padded[1:-1, :-2] | padded[1:-1, 2:]
    return out


def _look(bpy):
    from addon.blender import drawing

    return drawing.selection_look(bpy.context, SIZE)


def _selected_and_not(bpy, obj, eye=None):
    from addon.blender.surface_cache import surface_for

    surface = surface_for(obj.algebraic_surface)
    kw = {"eye": eye} if eye else {}
    cam = camera_for(surface.radius, SIZE, **kw)
    from addon.blender import headless

    plain, _, _ = headless.render_scene(cam, 1, surface.radius, surface.clip)
    marked, _, _ = headless.render_scene(cam, 1, surface.radius, surface.clip, selection=_look(bpy))
    ref = reference.render(surface.monomials, cam, surface.radius, surface.clip)
    return plain, marked, ref


def _theme(bpy, which):
    """The theme's colour as Blender displays it, 0-255."""
    return np.array(getattr(bpy.context.preferences.themes[0].view_3d, which)[:3]) * 255


def _linear(rgb):
    from addon.core.colour import srgb_decode

    return srgb_decode(np.asarray(rgb, float)[..., :3] / 255)


def _darker(rgb):
    """Half the light of a displayed colour, displayed."""
    from addon.core.colour import srgb_encode

    return srgb_encode(0.5 * _linear(rgb)) * 255


@pytest.mark.parametrize(
    "equation, eye",
    [
        ("x^2+y^2+z^2-0.5", None),  # a silhouette where the normal turns across the view
        ("z", (2.0, -1.5, 1.2)),  # no silhouette: the plane's cut by the ball (an ellipse)
        ("x^2+y^2-z^2", None),  # a cone: silhouette lines and the cut, meeting at the apex
    ],
)
def test_a_selected_surface_is_outlined_all_round_in_the_themes_active_colour(clean_scene, equation, eye):
    """Every pixel of the reference's outline is marked (within 1 px: the rim lies inside the
    silhouette, not dashed), marked pixels lie within 4 px of it, and they take the colour Blender
    displays for its theme's Active Object."""
    obj = add_surface(clean_scene, equation=equation)
    plain, marked, ref = _selected_and_not(clean_scene, obj, eye)
    changed = np.any(np.abs(plain[..., :3].astype(int) - marked[..., :3]) > 8, axis=-1)
    outline = _outline_of(ref)
    covered = np.mean(_near(changed, 1)[outline])
    assert covered >= 0.97, covered
    assert not np.any(changed & ~_near(outline, 4)), "marks away from the outline"
    outer = changed & outline
    theme = _theme(clean_scene, "object_active")
    if np.median(np.linalg.norm(_linear(plain[outer]) - _linear(theme), axis=-1)) < 0.3:
        theme = _darker(theme)  # the theme's colour on a surface of about that colour: its darker shade
    before = np.linalg.norm(plain[outer][:, :3] - theme, axis=-1)
    after = np.linalg.norm(marked[outer][:, :3].astype(float) - theme, axis=-1)
    assert np.median(after) < 0.35 * np.median(before) and np.median(after) < 40, (
        np.median(before),
        np.median(after),
    )


def test_selected_objects_take_the_selected_colour_the_active_one_the_active_colour(clean_scene):
    """Two selected surfaces: the active one in the theme's Active Object colour, the other in
    Object Selected; a deselected one is not marked at all."""
    bpy = clean_scene
    first = add_surface(bpy, equation="x^2+y^2+z^2-0.5")
    second = add_surface(bpy, equation="x^2+y^2+z^2-0.3")
    third = add_surface(bpy, equation="x^2+y^2+z^2-0.2")
    for obj in (first, second):
        obj.select_set(True)
    third.select_set(False)
    bpy.context.view_layer.objects.active = second
    from addon.blender import drawing
    from addon.blender.surface_cache import object_key
    from addon.core.colour import srgb_encode

    look = drawing.selection_look(bpy.context, SIZE)
    assert set(look["colors"]) == {object_key(first), object_key(second)}
    shown = {k: srgb_encode(np.array(v)) * 255 for k, v in look["colors"].items()}
    assert np.allclose(shown[object_key(second)], _theme(bpy, "object_active"), atol=1)
    assert np.allclose(shown[object_key(first)], _theme(bpy, "object_selected"), atol=1)


def test_an_unselected_surface_looks_as_it_did(clean_scene):
    """Deselected: the look marks nothing, pixel for pixel."""
    obj = add_surface(clean_scene, equation="x^2+y^2+z^2-0.5")
    obj.select_set(False)
    plain, marked, _ = _selected_and_not(clean_scene, obj)
    assert np.array_equal(plain, marked)


@pytest.mark.parametrize(
    "effects", [("lighting", "two_sided", "transparency"), ("contours", "singular_glow", "two_sided"), ()]
)
def test_the_outline_shows_in_x_ray_with_other_effects_and_flat_shading(clean_scene, effects):
    """Every shading's shader ends in the selection's look: X-ray's layers, other effects, and
    the flat colour of no effect at all."""
    from addon.blender import headless
    from addon.blender.surface_cache import surface_for

    obj = add_surface(clean_scene, equation="x^2+y^2+z^2-0.5")
    surface = surface_for(obj.algebraic_surface)
    cam = camera_for(surface.radius, SIZE)
    plain, _, _ = headless.render_scene(cam, 1, surface.radius, surface.clip, effect_set=effects)
    marked, _, _ = headless.render_scene(
        cam, 1, surface.radius, surface.clip, effect_set=effects, selection=_look(clean_scene)
    )
    outline = _outline_of(reference.render(surface.monomials, cam, surface.radius, surface.clip))
    changed = np.any(np.abs(plain[..., :3].astype(int) - marked[..., :3]) > 8, axis=-1)
    assert np.mean(_near(changed, 1)[outline]) >= 0.97
