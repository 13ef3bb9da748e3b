"""The add-on in a real Blender window, as users see it.

Debian's `blender` runs under Xvfb (Mesa llvmpipe) with the add-on loaded — as an extension from
the zip on Blender 4.2 and newer, through a test-only loader (import the package, call its
register()) on Debian 12's 3.4.1, which has no extension system — and blender_tests/window/
driver.py shows a surface (the Dervish) and a mesh crossing it in every kind of view. Each
screenshot is judged against float64 truth cast from the region's own view and window matrices
(blender_tests/window/judge.py): where the truth says the surface is nearer, the window must show
the surface, where the mesh is nearer, the mesh. The screenshots and the sidebar panel's are
kept in out/window/.

`make window-deps` (part of `make test`) installs blender, xvfb and python3-numpy as root; where
they are missing the module is skipped with that message, but never under CI (CI=true), where
it fails instead.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "blender_tests" / "window"))
import judge  # noqa: E402

from addon.core.colour import srgb_encode  # noqa: E402

ARTIFACTS = ROOT / "out" / "window"
SCREEN = (960, 720)
MIN_PIXELS = 500  # every judged class must be this large: an empty class proves nothing
SHARE = 0.99  # the bound: of the pixels where one thing is nearer, this share shows it
TINT = 3  # levels (0-255) by which a see-through layer must shift its colour channel
KEPT = 0.08  # share of its contrast a mesh keeps through the surface (0.25 linear: 0.1-0.2 in sRGB levels)
OPAQUE = ["persp_solid", "top_ortho", "front_ortho", "oblique_ortho", "camera_view", "persp_near_clip",
          "ortho_clip_end", "persp_material", "quad_view"]  # fmt: skip


def _environment():
    """This process's environment without what importing the PyPI bpy adds (its MaterialX and
    USD search paths crash another Blender at start)."""
    env = dict(os.environ)
    for name in ("MATERIALX_SEARCH_PATH", "PXR_MTLX_STDLIB_SEARCH_PATHS"):
        env.pop(name, None)
    return env


def _missing():
    needs = {"blender": "Debian's blender", "xvfb-run": "xvfb"}
    absent = [what for tool, what in needs.items() if shutil.which(tool) is None]
    probe = "import numpy" if shutil.which("python3") else None
    if probe and subprocess.run(["python3", "-c", probe], capture_output=True).returncode:
        absent.append("python3-numpy (Blender's own Python needs it)")
    return absent


@pytest.fixture(scope="module")
def window():
    absent = _missing()
    if absent:
        message = f"real-window test needs {', '.join(absent)}: run `make window-deps` as root"
        if os.environ.get("CI") or os.environ.get("ALGEBRAIC_SURFACES_STRICT") == "1":
            pytest.fail(message + " (CI and `make test` must not skip it)")
        pytest.skip(message)
    if ARTIFACTS.exists():
        shutil.rmtree(ARTIFACTS)
    ARTIFACTS.mkdir(parents=True)
    start = ARTIFACTS / "start.blend"  # opening a file keeps the splash screen away
    save = f"import bpy; bpy.ops.wm.save_as_mainfile(filepath={str(start)!r})"
    subprocess.run(["blender", "-b", "--factory-startup", "--python-expr", save], check=True,
                   capture_output=True, timeout=120, env=_environment())  # fmt: skip
    zips = sorted((ROOT / "dist").glob("algebraic_surfaces-*.zip"))
    command = [
        "xvfb-run", "-a", "-s", f"-screen 0 {SCREEN[0]}x{SCREEN[1]}x24",
        "blender", str(start), "-p", "0", "0", str(SCREEN[0]), str(SCREEN[1]), "--enable-event-simulate",
        "--python", str(ROOT / "blender_tests" / "window" / "driver.py"), "--",
        str(ROOT), str(ARTIFACTS), str(zips[-1]) if zips else "",
    ]  # fmt: skip
    run = subprocess.run(command, capture_output=True, text=True, timeout=600, env=_environment())
    (ARTIFACTS / "blender.log").write_text(run.stdout + run.stderr)
    manifest_path = ARTIFACTS / "manifest.json"
    assert manifest_path.exists(), f"no manifest; Blender said:\n{run.stdout[-3000:]}{run.stderr[-3000:]}"
    manifest = json.loads(manifest_path.read_text())
    assert "error" not in manifest, manifest.get("error")
    start.unlink()
    return manifest


def _shot(manifest, name):
    return next(s for s in manifest["shots"] if s["name"] == name)


def _image(shot):
    from PIL import Image

    return np.asarray(Image.open(ARTIFACTS / shot["file"]).convert("RGB"))


def _pixels(manifest, name, region):
    shot = _shot(manifest, name)
    t, rows, cols = judge.truth(manifest, shot, region)
    return t, judge.region_pixels(_image(shot), shot["window"], region, rows, cols)


def test_the_window_loads_the_addon_and_draws_every_shot(window):
    assert window["loaded"]
    names = {s["name"] for s in window["shots"]}
    assert set(OPAQUE) <= names and {"panel_top", "panel_bottom", "panel_error"} <= names
    assert any(s["regions"][0]["perspective"] == "CAMERA" for s in window["shots"])
    assert len(_shot(window, "quad_view")["regions"]) == 4


@pytest.mark.parametrize("name", OPAQUE)
def test_the_window_shows_whichever_of_surface_and_mesh_is_nearer(window, name):
    """Perspective, the numpad's top and front views, an oblique orthographic view (its eye is
    the view centre: the near plane lies clip_end/2 towards the viewer), the camera view with
    lens shift and vertical sensor fit, clip planes cutting the surface, Material Preview, and
    the four regions of quad view."""
    shot = _shot(window, name)
    for region in shot["regions"]:
        t, rgb = _pixels(window, name, region)
        surface, mesh, n_surface, n_mesh = judge.opaque_scores(t, rgb, np.ones(rgb.shape[:2], bool))
        assert n_surface >= MIN_PIXELS and n_mesh >= MIN_PIXELS, (n_surface, n_mesh)
        assert surface >= SHARE, f"{name} ({region['perspective']}): surface shown on {surface:.2%}"
        assert mesh >= SHARE, f"{name} ({region['perspective']}): mesh shown on {mesh:.2%}"


def test_a_selected_surface_draws_the_same_under_the_overlays(window):
    """The surface selected and active, overlays on: judged away from the overlay's lines and
    the selection's outline (the pixels where the same view without overlays differs)."""
    region = _shot(window, "persp_selected")["regions"][0]
    t, rgb = _pixels(window, "persp_selected", region)
    _, bare = _pixels(window, "persp_selected_no_overlay", region)
    no_overlay = np.abs(rgb - bare).max(axis=-1) <= 2
    assert np.mean(no_overlay) > 0.9, "the overlays cover most of the view"
    surface, mesh, n_surface, n_mesh = judge.opaque_scores(t, rgb, no_overlay)
    assert n_surface >= MIN_PIXELS and n_mesh >= MIN_PIXELS
    assert surface >= SHARE and mesh >= SHARE, (surface, mesh)


def _orange(rgb):
    """Blender's default theme's Active Object colour, (255, 160, 40), within a margin."""
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return (r > 200) & (g > 100) & (g < 210) & (b < 120) & (r - b > 120)


def test_a_selected_surface_is_outlined_in_the_themes_colour_only_with_the_overlays(window):
    """Along the surface's silhouette against the background (the float64 truth's edge, the
    surface's side of it, 2 px deep) most pixels take the theme's orange with the overlays on,
    almost none without them (Blender hides selection outlines with the overlays)."""
    region = _shot(window, "persp_selected")["regions"][0]
    t, rgb = _pixels(window, "persp_selected", region)
    _, bare = _pixels(window, "persp_selected_no_overlay", region)
    background = ~np.isfinite(t.surface) & ~np.isfinite(t.mesh)
    rim = t.surface_nearer & ~t.ambiguous & judge._dilate(background, 2)
    assert rim.sum() >= 100, rim.sum()
    with_overlays, without = np.mean(_orange(rgb[rim])), np.mean(_orange(bare[rim]))
    assert with_overlays >= 0.6 and without <= 0.05, (with_overlays, without)


def _tint(a, b, channel):
    """How much more `channel` leads the other two channels in a than in b."""
    lead = lambda x: x[..., channel] - (x.sum(axis=-1) - x[..., channel]) / 2  # noqa: E731
    return lead(a) - lead(b)


@pytest.mark.parametrize("mode", ["xray", "wire"])
def test_see_through_views_hide_neither_surface_nor_mesh(window, mode):
    """X-ray (Solid) and Wireframe (its X-ray on, Blender's default). Blender composites X-ray
    objects order-independently: a nearer translucent object never hides a farther one. So
    wherever the surface is hit the window is greener than with the surface hidden, wherever
    the mesh is hit in X-ray it keeps a share of its own contrast — in front of the surface and
    behind it alike — and in Wireframe the mesh's wires stay visible over the surface."""
    shots = {v: f"persp_{mode}_{v}" for v in ("both", "surface", "mesh", "none")}
    region = _shot(window, shots["both"])["regions"][0]
    t, both = _pixels(window, shots["both"], region)
    other = {v: _pixels(window, name, region)[1] for v, name in shots.items() if v != "both"}
    ok = judge.judged(t)
    surface_hit = np.isfinite(t.surface) & ok
    assert surface_hit.sum() >= MIN_PIXELS
    assert np.mean(_tint(both, other["mesh"], 1)[surface_hit] >= TINT) >= SHARE
    if mode == "xray":
        # The mesh's own tint (alone against nothing); where the surface covers it, a share of it.
        alone = _tint(other["mesh"], other["none"], 2)
        kept = _tint(both, other["surface"], 2) / np.maximum(alone, 1)
        for where, mask in (("in front", t.mesh_nearer), ("behind", np.isfinite(t.mesh) & t.surface_nearer)):
            mesh_hit = mask & ok & (alone >= 10)
            assert mesh_hit.sum() >= MIN_PIXELS, where
            share = np.mean(kept[mesh_hit] >= KEPT)
            assert share >= SHARE, f"the mesh {where} of the surface keeps its colour on {share:.2%}"
    else:
        wires = np.abs(other["mesh"] - other["none"]).max(axis=-1)
        over = (wires > 8) & surface_hit
        assert over.sum() >= 100
        kept = np.abs(both - other["surface"]).max(axis=-1) / np.maximum(wires, 1)
        assert np.mean(kept[over] >= KEPT) >= SHARE
    nothing = ~np.isfinite(t.surface) & ~np.isfinite(t.mesh) & ok
    assert np.mean(np.abs(both - other["none"]).max(axis=-1)[nothing] <= 2) >= SHARE


def test_flat_colours_reach_the_window_through_the_srgb_display_transform(window):
    """Solid, Flat lighting: Blender shows a mesh's object colour (scene linear) through the
    sRGB display transform; the surface's front colour must reach the screen the same way."""
    shot = _shot(window, "persp_flat")
    region = shot["regions"][0]
    t, rgb = _pixels(window, "persp_flat", region)
    ok = judge.judged(t)
    color = window["surface"]["color"][:3]
    shown = np.median(rgb[t.surface_nearer & ok], axis=0)
    assert np.abs(shown - 255 * srgb_encode(color)).max() <= 3, (shown, 255 * srgb_encode(color))
    mesh_shown = np.median(rgb[t.mesh_nearer & ok], axis=0)
    assert np.abs(mesh_shown - 255 * srgb_encode(window["mesh"]["color"][:3])).max() <= 3, (
        "the mesh as reference"
    )


def test_the_sidebar_panel_screenshots_are_kept(window):
    for name in ("panel_top", "panel_bottom", "panel_error"):
        shot = _shot(window, name)
        assert shot.get("panel_drawn"), f"{name}: the Algebraic tab never drew"
        x, y, w, h = shot["sidebar"]
        image = _image(shot)
        top = shot["window"][1] - y - h
        from PIL import Image

        Image.fromarray(image[top : top + h, x : x + w]).save(ARTIFACTS / f"{name}_sidebar.png")


def test_converting_to_a_mesh_runs_modal_cancels_with_esc_and_undoes(window):
    """Invoked from the viewport the bake runs modal (it had not finished when Esc came), Esc
    leaves no mesh, a finished bake makes one, and Ctrl+Z takes it away again."""
    bake = window["bake"]
    assert bake["invoked"][0] == ["RUNNING_MODAL"]
    assert bake["meshes_while_running"] == 0 and bake["meshes_after_esc"] == 0
    assert bake["faces_after_finish"] > 1000
    assert bake["meshes_after_undo"] == 0


def _green_share(path):
    """The share of an image's pixels in the surface's hue (SURFACE_COLOR is green, the mesh blue,
    the background grey; the overlays, with the green y axis, are off)."""
    from PIL import Image

    rgb = np.asarray(Image.open(path).convert("RGB")).astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return float(np.mean((g > r + 40) & (g > b + 40)))


def test_viewport_render_with_surfaces_draws_the_surface_that_blenders_own_leaves_out(window):
    """Blender's Viewport Render Image draws no Python draw handler, so the ray-cast surface is
    not in its image; View ▸ Viewport Render Image with Surfaces draws it from a mesh baked for
    the image (the surface has no live mesh here) and removes that mesh after."""
    log = window["viewport_render"]
    assert log["ours"] == ["FINISHED"] and log["blender"] == ["FINISHED"]
    ours, blenders = (_green_share(ARTIFACTS / log[k + "_file"]) for k in ("ours", "blender"))
    assert blenders < 0.001, f"Blender's own image shows the surface's hue on {blenders:.2%}"
    assert ours > 0.02, f"the surface covers {ours:.2%} of the image"
    assert not log["left_behind"]


def test_viewport_render_with_surfaces_from_the_menu_shows_its_image_with_the_surface(window):
    """Invoked, as from the menu: Blender's own render.opengl invoked renders later, from a timer
    (after the meshes would be put back), so the operator renders first and then shows the image
    in Blender's render view."""
    log = window["viewport_render"]
    assert log["invoked"] == ["FINISHED"] and log["shown"]
    assert _green_share(ARTIFACTS / log["invoked_file"]) > 0.02


def _clicked_class(window, shot):
    """What the float64 truth puts under a click: "surface", "mesh" or None (background); "edge"
    where the click lies within BORDER pixels of a boundary between them (not judged)."""
    region = shot["regions"][0]
    row, col = region["height"] - 1 - shot["click"]["y"], shot["click"]["x"]
    stride = 4
    t, rows, cols = judge.truth(window, shot, region, stride)
    i, j = np.argmin(np.abs(rows - row)), np.argmin(np.abs(cols - col))
    if not judge.judged(t, stride)[i, j]:
        return "edge"
    return "surface" if t.surface_nearer[i, j] else "mesh" if t.mesh_nearer[i, j] else None


def test_a_click_selects_what_is_drawn_under_it(window):
    """A click where float64 truth puts the surface nearest selects the surface object (and
    makes it active), one where the mesh is nearest the mesh, one on the background nothing,
    each from nothing selected; each click's place is first checked against the truth."""
    for what in ("surface", "mesh", None):
        shot = _shot(window, f"click_{what or 'background'}")
        names = shot["names"]
        assert _clicked_class(window, shot) == what, shot["click"]
        assert shot["selected"] == ([names[what]] if what else []), (what, shot["selected"])
        assert shot["active"] == (names[what] if what else None), (what, shot["active"])


def test_shift_click_on_a_surface_adds_it_to_the_selection(window):
    """A click on the mesh, then a Shift-click on the surface: both selected, the surface
    active."""
    first, second = _shot(window, "click_mesh_again"), _shot(window, "click_shift_surface")
    names = first["names"]
    assert (_clicked_class(window, first), _clicked_class(window, second)) == ("mesh", "surface")
    assert first["selected"] == [names["mesh"]]
    assert set(second["selected"]) == {names["mesh"], names["surface"]}
    assert second["active"] == names["surface"]
