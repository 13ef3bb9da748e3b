"""Runs inside a real Blender window (Debian's blender under Xvfb), driven by bpy.app.timers.

Loads the add-on, builds a scene (a surface and a mesh crossing it), then for every shot sets the
view and shading, lets Blender redraw, and saves a screenshot of the window with the region's
own matrices. blender_tests/test_window.py starts it and judges the screenshots against the
float64 reference.

    blender FILE.blend -p 0 0 W H --enable-event-simulate --python driver.py -- REPO OUT_DIR [ZIP]

Loading: Blender 4.2 and newer install the extension from the zip, as users do; older ones
(Debian 12 ships 3.4.1, which has no extension system) import the package from the checkout
and call its register(), which is all a legacy add-on's loader does.
"""

import contextlib
import json
import math
import os
import sys
import traceback

import bpy
from mathutils import Euler

ARGS = sys.argv[sys.argv.index("--") + 1 :]
REPO, OUT = ARGS[0], ARGS[1]
ZIP = ARGS[2] if len(ARGS) > 2 else ""

SURFACE_COLOR = (0.05, 0.75, 0.05, 1.0)  # green both sides: the screenshot tells it by hue
MESH_COLOR = (0.05, 0.05, 0.8, 1.0)  # blue
OBLIQUE = Euler((math.radians(62), 0.0, math.radians(38))).to_quaternion()


def load_addon():
    if bpy.app.version >= (4, 2, 0) and ZIP:
        bpy.ops.extensions.package_install_files(filepath=ZIP, repo="user_default", enable_on_install=True)
        return "extension from " + os.path.basename(ZIP)
    sys.path.insert(0, REPO)
    import addon

    addon.register()
    return "test-only legacy loader (import + register) from the checkout"


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    return window, area


def override(region_type="WINDOW"):
    window, area = view3d()
    region = next(r for r in area.regions if r.type == region_type)
    return bpy.context.temp_override(window=window, area=area, region=region)


def build_scene():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    with override():
        bpy.ops.object.algebraic_surface_add(preset="dervish")
    surface = bpy.context.active_object
    props = surface.algebraic_surface
    props.front_color = SURFACE_COLOR
    props.back_color = SURFACE_COLOR
    mesh = bpy.data.meshes.new("crossing")
    half = 1.6
    verts = [(x * half, y * half, z * half) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    mesh.from_pydata(verts, [], faces)
    material = bpy.data.materials.new("crossing")
    material.diffuse_color = MESH_COLOR
    material.use_nodes = True
    bsdf = material.node_tree.nodes.get("Principled BSDF")
    bsdf.inputs["Base Color"].default_value = MESH_COLOR
    mesh.materials.append(material)
    cube = bpy.data.objects.new("Crossing Cube", mesh)
    cube.color = MESH_COLOR
    cube.location = (0.9, -0.6, 0.7)
    cube.rotation_euler = (0.3, 0.2, 0.5)
    bpy.context.scene.collection.objects.link(cube)
    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    camera.location = (11.0, -8.0, 6.5)
    camera.rotation_euler = (math.radians(65), 0.0, math.radians(54))
    camera.data.lens = 40
    camera.data.shift_x = 0.08
    camera.data.shift_y = -0.05
    camera.data.sensor_fit = "VERTICAL"
    camera.data.clip_start = 2.0
    camera.data.clip_end = 60.0
    bpy.context.scene.collection.objects.link(camera)
    bpy.context.scene.camera = camera
    bpy.context.scene.render.resolution_x, bpy.context.scene.render.resolution_y = 1200, 900
    return surface, cube


def set_view(kind, rotation=None, distance=11.0, clip=(0.01, 1000.0)):
    window, area = view3d()
    space = area.spaces.active
    space.clip_start, space.clip_end = clip
    rv3d = space.region_3d
    if kind in ("TOP", "FRONT", "RIGHT"):
        with override():
            bpy.ops.view3d.view_axis(type=kind)
        rv3d.view_location = (0.0, 0.0, 0.0)
        rv3d.view_distance = distance
        return
    rv3d.view_perspective = "PERSP" if kind in ("PERSP", "ORTHO") else kind
    if rotation is not None:
        rv3d.view_rotation = rotation
    rv3d.view_location = (0.0, 0.0, 0.0)
    rv3d.view_distance = distance
    if kind == "ORTHO":
        rv3d.view_perspective = "ORTHO"
    if kind == "CAMERA":
        rv3d.view_camera_zoom = 0.0
        rv3d.view_camera_offset = (0.0, 0.0)


def set_shading(kind, xray=False, overlays=False, light="STUDIO"):
    _, area = view3d()
    space = area.spaces.active
    shading = space.shading
    shading.type = kind
    if kind == "SOLID":
        shading.light = light
        shading.color_type = "OBJECT"
        shading.show_xray = xray
    if kind == "WIREFRAME":
        shading.show_xray_wireframe = True
    space.overlay.show_overlays = overlays
    space.show_gizmo = False
    space.show_region_toolbar = False
    if overlays:
        for name in ("show_floor", "show_axis_x", "show_axis_y", "show_cursor", "show_text", "show_stats"):
            setattr(space.overlay, name, False)


def matrices(region, rv3d):
    return {
        "x": region.x,
        "y": region.y,
        "width": region.width,
        "height": region.height,
        "view": [list(r) for r in rv3d.view_matrix],
        "window": [list(r) for r in rv3d.window_matrix],
        "perspective": rv3d.view_perspective,
        "is_perspective": rv3d.is_perspective,
    }


def visible_regions():
    """Every WINDOW region of the 3D view with its region_3d (four in quad view)."""
    _, area = view3d()
    space = area.spaces.active
    regions = [r for r in area.regions if r.type == "WINDOW"]
    if len(space.region_quadviews) == 0:
        return [(regions[-1], space.region_3d)]
    return [(r, r.data) for r in regions]


PANEL_DRAWN = [False]  # set when the add-on's main panel draws (reset before each shot)


def watch_panel():
    panel = bpy.types.VIEW3D_PT_algebraic_surface
    original = panel.draw

    def draw(this, context):
        PANEL_DRAWN[0] = True
        original(this, context)

    panel.draw = draw


class PanelTab:
    """Brings the sidebar's Algebraic tab to the front: Blender 3.4 has no API for the active
    tab, so the tab strip at the sidebar's right edge is clicked (simulated events, hence
    --enable-event-simulate) from the top down until the add-on's panel draws."""

    STEP = 20  # pixels between clicks along the tab strip

    def __init__(self):
        self.clicks = 0

    def __call__(self):
        if PANEL_DRAWN[0]:
            return True
        window, area = view3d()
        sidebar = next(r for r in area.regions if r.type == "UI")
        x = sidebar.x + sidebar.width - 10
        y = sidebar.y + sidebar.height - 10 - self.STEP * self.clicks
        self.clicks += 1
        window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=x, y=y)
        window.event_simulate(type="LEFTMOUSE", value="PRESS", x=x, y=y)
        window.event_simulate(type="LEFTMOUSE", value="RELEASE", x=x, y=y)
        return False


class Driver:
    def __init__(self):
        self.manifest = {"blender": bpy.app.version_string, "shots": []}
        self.steps = []
        self.wait = 0
        self.ready = None

    def shot(self, name, setup, expect, surface_visible=True, mesh_visible=True, ready=None):
        """ready: called on each frame until it returns True (at most 40 frames)."""
        self.steps.append((name, setup, expect, surface_visible, mesh_visible, ready))

    def run(self):
        try:
            return self._tick()
        except Exception:
            traceback.print_exc()
            self.manifest["error"] = traceback.format_exc()
            self.finish()
            return None

    def _tick(self):
        if self.ready is not None and self.tries < 40:
            self.tries += 1
            if self.ready():
                self.ready = None
            self.redraw()
            return 0.25
        if self.wait:
            if bpy.app.is_job_running("SHADER_COMPILATION") if hasattr(bpy.app, "is_job_running") else False:
                return 0.5
            self.wait -= 1
            self.redraw()
            return 0.25
        if getattr(self, "pending", None):
            self.capture(*self.pending)
            self.pending = None
        if not self.steps:
            self.finish()
            return None
        name, setup, expect, surface_visible, mesh_visible, self.ready = self.steps.pop(0)
        self.tries = 0
        PANEL_DRAWN[0] = False
        self.surface.hide_viewport = not surface_visible
        self.cube.hide_viewport = not mesh_visible
        setup()
        self.pending = (name, expect, surface_visible, mesh_visible)
        self.wait = 3
        self.redraw()
        return 0.25

    def redraw(self):
        _, area = view3d()
        area.tag_redraw()

    def capture(self, name, expect, surface_visible, mesh_visible):
        path = os.path.join(OUT, name + ".png")
        window, area = view3d()
        with bpy.context.temp_override(window=window, area=area):
            bpy.ops.screen.screenshot(filepath=path)
        shading = area.spaces.active.shading
        self.manifest["shots"].append(
            {
                "name": name,
                "file": os.path.basename(path),
                "expect": expect,
                "surface_visible": surface_visible,
                "mesh_visible": mesh_visible,
                "shading": shading.type,
                "xray": shading.show_xray if shading.type != "WIREFRAME" else shading.show_xray_wireframe,
                "window": [window.width, window.height],
                "regions": [matrices(r, rv3d) for r, rv3d in visible_regions()],
                "panel_drawn": PANEL_DRAWN[0],
                "sidebar": next([r.x, r.y, r.width, r.height] for r in area.regions if r.type == "UI"),
                "surface_matrix": [list(r) for r in self.surface.matrix_world],
                "mesh_matrix": [list(r) for r in self.cube.matrix_world],
                "click": getattr(self, "click", None) if expect == "click" else None,
                "selected": sorted(o.name for o in bpy.context.view_layer.objects if o.select_get()),
                "active": getattr(bpy.context.view_layer.objects.active, "name", None),
                "names": {"surface": self.surface.name, "mesh": self.cube.name},
            }
        )

    def finish(self):
        with open(os.path.join(OUT, "manifest.json"), "w") as fh:
            json.dump(self.manifest, fh, indent=1)
        bpy.ops.wm.quit_blender()


def baked_meshes():
    return [o for o in bpy.data.objects if o.type == "MESH" and o.algebraic_bake.source]


def bake_steps(driver):
    """Object → Convert → Algebraic Surface to Mesh as a user runs it: invoked from the viewport
    (modal, progress in the status bar), cancelled with Esc while it runs, run to the end, then
    undone. What each step leaves behind goes into the manifest's "bake"."""
    log = driver.manifest.setdefault("bake", {})
    names = (driver.surface.name, driver.cube.name)

    def invoke(resolution):
        def setup():
            for obj in bpy.context.view_layer.objects.selected:
                obj.select_set(False)
            driver.surface.select_set(True)
            bpy.context.view_layer.objects.active = driver.surface
            window, area = view3d()
            region = next(r for r in area.regions if r.type == "WINDOW")
            with bpy.context.temp_override(window=window, area=area, region=region):
                bpy.ops.ed.undo_push(message="before baking")
                log.setdefault("invoked", []).append(
                    sorted(bpy.ops.object.algebraic_surface_to_mesh("INVOKE_DEFAULT", resolution=resolution))
                )

        return setup

    class Escape:
        def __init__(self):
            self.pressed = False

        def __call__(self):
            window, _ = view3d()
            if not self.pressed:
                log["meshes_while_running"] = len(baked_meshes())
                window.event_simulate(type="ESC", value="PRESS")
                window.event_simulate(type="ESC", value="RELEASE")
                self.pressed = True
                return False
            log["meshes_after_esc"] = len(baked_meshes())
            return True

    def finished():
        meshes = baked_meshes()
        if meshes:
            log["faces_after_finish"] = len(meshes[0].data.polygons)
        return bool(meshes)

    def undo():
        window, area = view3d()
        with bpy.context.temp_override(window=window, area=area):
            bpy.ops.ed.undo()

    def after_undo():
        driver.surface, driver.cube = (bpy.data.objects[n] for n in names)  # undo reloads the data
        log["meshes_after_undo"] = len(baked_meshes())
        return True

    driver.shot("bake_cancel", invoke(220), "bake", ready=Escape())
    driver.shot("bake_finish", invoke(40), "bake", ready=finished)
    driver.shot("bake_undo", undo, "bake", ready=after_undo)


def viewport_render_steps(driver):
    """View ▸ Viewport Render Image with Surfaces as a user runs it from the viewport, then
    Blender's own Viewport Render Image of the same view: each image saved, and whether the
    first left anything behind (it bakes a mesh for the image and removes it), in the
    manifest's "viewport_render"."""
    log = driver.manifest.setdefault("viewport_render", {})

    def data():
        return sorted(o.name for o in bpy.data.objects), len(bpy.data.meshes), len(bpy.data.materials)

    @contextlib.contextmanager
    def image_size():
        r = bpy.context.scene.render
        size = r.resolution_x, r.resolution_y, r.resolution_percentage
        r.resolution_x, r.resolution_y, r.resolution_percentage = 320, 240, 100
        try:
            yield
        finally:
            r.resolution_x, r.resolution_y, r.resolution_percentage = size

    def render():
        set_view("PERSP", OBLIQUE)
        set_shading("SOLID")
        _, area = view3d()
        area.spaces.active.shading.color_type = "MATERIAL"  # the surface's colour, on its mesh too
        before = data()
        with image_size():
            for name, operator in (("ours", bpy.ops.render.algebraic_viewport_render),
                                   ("blender", bpy.ops.render.opengl)):  # fmt: skip
                with override():
                    log[name] = sorted(operator(resolution=48) if name == "ours" else operator())
                path = os.path.join(OUT, f"viewport_render_{name}.png")
                bpy.data.images["Render Result"].save_render(path)
                log[name + "_file"] = os.path.basename(path)
        log["left_behind"] = data() != before

    def invoked():
        """From the menu (invoked): the image rendered with the surface, then shown in a render
        view, which is closed again for the shots that follow."""
        windows = list(bpy.context.window_manager.windows)
        with image_size():
            with override():
                log["invoked"] = sorted(
                    bpy.ops.render.algebraic_viewport_render("INVOKE_DEFAULT", resolution=48)
                )
            path = os.path.join(OUT, "viewport_render_invoked_image.png")  # not the shot's own name
            bpy.data.images["Render Result"].save_render(path)
        log["invoked_file"] = os.path.basename(path)
        log["shown"] = any(
            area.type == "IMAGE_EDITOR" and getattr(area.spaces.active.image, "type", None) == "RENDER_RESULT"
            for window in bpy.context.window_manager.windows
            for area in window.screen.areas
        )
        for window in [w for w in bpy.context.window_manager.windows if w not in windows]:
            with bpy.context.temp_override(window=window):
                bpy.ops.wm.window_close()

    driver.shot("viewport_render", render, "viewport_render")
    driver.shot("viewport_render_invoked", invoked, "viewport_render")


# Where clicks land, as fractions of the region: on the surface, on the mesh, on the background
# (each at least 40 pixels from any boundary in this view; the test checks that against truth).
CLICKS = {"surface": (0.344, 0.358), "mesh": (0.5, 0.5), "background": (0.15, 0.85)}


def click_steps(driver, setup_view):
    """A click on the surface, the mesh and the background, each from nothing selected, then a
    click on the mesh and a Shift-click on the surface: the selection each leaves is recorded
    with the click's place (the test judges what is under it)."""

    def click(where, shift=False, clear=True):
        def setup():
            if clear:  # else the view and the selection stay as the last click left them
                setup_view()
                for obj in bpy.context.view_layer.objects:
                    obj.select_set(False)
                bpy.context.view_layer.objects.active = None
            window, area = view3d()
            region = next(r for r in area.regions if r.type == "WINDOW")
            fx, fy = CLICKS[where]
            x, y = region.x + int(fx * region.width), region.y + int(fy * region.height)
            window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=x, y=y)
            window.event_simulate(type="LEFTMOUSE", value="PRESS", x=x, y=y, shift=shift)
            window.event_simulate(type="LEFTMOUSE", value="RELEASE", x=x, y=y, shift=shift)
            driver.click = {"x": x - region.x, "y": y - region.y, "shift": shift, "aim": where}

        return setup

    for where in CLICKS:
        driver.shot(f"click_{where}", click(where), "click")
    driver.shot("click_mesh_again", click("mesh"), "click")
    driver.shot("click_shift_surface", click("surface", shift=True, clear=False), "click")


def main():
    driver = Driver()
    driver.manifest["loaded"] = load_addon()
    surface, cube = build_scene()
    driver.surface, driver.cube = surface, cube
    props = surface.algebraic_surface
    driver.manifest["surface"] = {
        "equation": props.equation,
        "params": {p.name: p.value for p in props.params},
        "view_transform": bpy.context.scene.view_settings.view_transform,
        "radius": props.radius,
        "clip": props.clip.lower(),
        "color": list(SURFACE_COLOR),
    }
    driver.manifest["mesh"] = {"half": 1.6, "color": list(MESH_COLOR)}
    watch_panel()

    def view(kind, rotation=None, shading="SOLID", xray=False, overlays=False, select=False, light="STUDIO",
             distance=11.0, clip=(0.01, 1000.0)):  # fmt: skip
        def setup():
            set_view(kind, rotation, distance, clip)
            set_shading(shading, xray, overlays, light)
            for obj in (surface, cube):
                obj.select_set(select and obj is surface)
            bpy.context.view_layer.objects.active = surface if select else None

        return setup

    opaque = "opaque"
    driver.shot("persp_solid", view("PERSP", OBLIQUE), opaque)
    driver.shot("top_ortho", view("TOP"), opaque)
    driver.shot("front_ortho", view("FRONT"), opaque)
    driver.shot("oblique_ortho", view("ORTHO", OBLIQUE), opaque)
    driver.shot("camera_view", view("CAMERA"), opaque)
    driver.shot("persp_near_clip", view("PERSP", OBLIQUE, distance=9.0, clip=(7.0, 100.0)), opaque)
    driver.shot("ortho_clip_end", view("ORTHO", OBLIQUE, clip=(0.01, 5.0)), opaque)
    driver.shot("persp_flat", view("PERSP", OBLIQUE, light="FLAT"), "flat_colour")
    driver.shot("persp_material", view("PERSP", OBLIQUE, shading="MATERIAL"), opaque)
    driver.shot("persp_selected", view("PERSP", OBLIQUE, overlays=True, select=True), opaque)
    driver.shot("persp_selected_no_overlay", view("PERSP", OBLIQUE, select=True), "overlay_baseline")
    click_steps(driver, view("PERSP", OBLIQUE, overlays=True))
    for visible in ("both", "surface", "mesh", "none"):
        surface_on, mesh_on = visible in ("both", "surface"), visible in ("both", "mesh")
        for name, shading, xray in (("xray", "SOLID", True), ("wire", "WIREFRAME", True)):
            driver.shot(f"persp_{name}_{visible}", view("PERSP", OBLIQUE, shading=shading, xray=xray),
                        "translucent", surface_on, mesh_on)  # fmt: skip

    def panel():
        set_view("PERSP", OBLIQUE)
        set_shading("SOLID", overlays=True)
        with override():
            bpy.ops.object.algebraic_surface_add(preset="kummer")  # active: the panel shows it
        bpy.context.active_object.location = (12.0, 0.0, 0.0)  # beside the judged scene
        _, area = view3d()
        area.spaces.active.show_region_ui = True

    def scroll(steps):
        def setup():
            window, area = view3d()
            sidebar = next(r for r in area.regions if r.type == "UI")
            x, y = sidebar.x + sidebar.width // 2, sidebar.y + sidebar.height // 2
            window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=x, y=y)
            for _ in range(abs(steps)):
                wheel = "WHEELDOWNMOUSE" if steps > 0 else "WHEELUPMOUSE"
                window.event_simulate(type=wheel, value="PRESS", x=x, y=y)
            window.event_simulate(type="MOUSEMOVE", value="NOTHING", x=5, y=window.height // 2)  # no tooltip

        return setup

    def bad_equation():
        scroll(-40)()
        bpy.context.active_object.algebraic_surface.equation = "(x^2+y^2+z^2-mu^2)^2-lambda*(x+"

    bake_steps(driver)
    viewport_render_steps(driver)
    driver.shot("panel_top", panel, "panel", ready=PanelTab())
    driver.shot("panel_bottom", scroll(40), "panel")
    driver.shot("panel_error", bad_equation, "panel")

    def quad():
        _, area = view3d()
        area.spaces.active.show_region_ui = False
        bpy.data.objects.remove(bpy.context.active_object)
        set_view("PERSP", OBLIQUE)
        set_shading("SOLID")
        with override():
            bpy.ops.screen.region_quadview()

    driver.shot("quad_view", quad, opaque)
    bpy.app.timers.register(driver.run, first_interval=1.0)


main()
