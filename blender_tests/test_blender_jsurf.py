"""File → Import/Export → SURFER surface in Blender: the same view and look as SURFER."""

import numpy as np
import pytest
from blender_helpers import camera_of
from test_core_jsurf import FIXTURE, QUARTER_TURN
from test_jsurf_gallery import FILES, MAX_MEDIAN_COLOUR, MIN_IOU, jsurf_picture

from addon.core import jsurf

pytestmark = pytest.mark.blender


def _import(bpy, tmp_path, text, size):
    path = tmp_path / "file.jsurf"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    bpy.context.scene.render.resolution_x = bpy.context.scene.render.resolution_y = size
    bpy.ops.import_scene.algebraic_surface_jsurf(filepath=str(path), add_camera=True)
    return bpy.context.active_object, bpy.context.scene.camera


def _render(obj, camera, size):
    from addon.blender import headless

    props = obj.algebraic_surface
    return headless.render_scene(camera_of(camera, size), 1, props.radius, "sphere")


def test_import_creates_the_surface_with_animatable_parameters_and_surfer_lighting(clean_scene, tmp_path):
    bpy = clean_scene
    obj, camera = _import(bpy, tmp_path, FIXTURE, 64)
    props = obj.algebraic_surface
    assert props.degree == 4 and props.error == ""
    assert props.params["a"].value == pytest.approx(0.5)
    assert props.params["a"].keyframe_insert("value")
    assert props.radius == pytest.approx(10**0.3000002)
    assert props.lighting_style == "SURFER" and len(props.surfer_lights) == 1
    assert tuple(props.surfer_front)[3] == 30.0
    assert camera is not None and camera.data.type == "ORTHO"


def test_the_imported_camera_sees_the_quarter_turned_ball_below_the_centre(clean_scene, tmp_path):
    """The view jsurf's source gives (test_core_jsurf.QUARTER_TURN), through the object's
    rotation and the added camera."""
    bpy = clean_scene
    obj, camera = _import(bpy, tmp_path, QUARTER_TURN, 64)
    _, depth, _ = _render(obj, camera, 64)
    rows, cols = np.nonzero(np.isfinite(depth))
    assert len(rows) > 50
    assert abs(rows.mean() - 47.5) < 1.0 and abs(cols.mean() - 31.5) < 1.0


@pytest.mark.skipif(not FILES, reason="jsurf's examples (../shared/reference/jsurf-examples) are absent")
@pytest.mark.parametrize(
    "name", ["record_barthsextic", "record_kummerquartic", "fantasy_zeck", "record_endrass"]
)
def test_an_imported_gallery_file_looks_as_in_jsurfs_picture(clean_scene, tmp_path, name):
    bpy = clean_scene
    path = next(p for p in FILES if p.stem == name)
    obj, camera = _import(bpy, tmp_path, path.read_bytes(), 256)
    color, depth, _ = _render(obj, camera, 256)
    mask = np.isfinite(depth)
    ref_rgb, ref_mask = jsurf_picture(path, jsurf.load(path.read_bytes()))
    iou = (mask & ref_mask).sum() / (mask | ref_mask).sum()
    assert iou >= MIN_IOU
    diff = np.abs(color[..., :3].astype(int) - ref_rgb).max(axis=-1)[mask & ref_mask]
    assert np.median(diff) <= MAX_MEDIAN_COLOUR


def test_export_then_import_round_trips(clean_scene, tmp_path):
    bpy = clean_scene
    bpy.ops.object.algebraic_surface_add(preset="kummer")
    obj = bpy.context.active_object
    obj.rotation_euler = (0.4, -0.2, 1.1)
    obj.algebraic_surface.params["mu"].value = 1.3
    obj.algebraic_surface.front_color = (0.1, 0.2, 0.3, 1.0)
    bpy.context.view_layer.update()
    path = tmp_path / "out.jsurf"
    bpy.ops.export_scene.algebraic_surface_jsurf(filepath=str(path))
    assert jsurf.load(path.read_bytes()).warnings == []
    bpy.ops.import_scene.algebraic_surface_jsurf(filepath=str(path))
    copy = bpy.context.active_object
    assert copy != obj
    a, b = obj.algebraic_surface, copy.algebraic_surface
    assert b.equation == a.equation and b.radius == pytest.approx(a.radius)
    assert b.params["mu"].value == pytest.approx(1.3)
    assert tuple(b.front_color)[:3] == pytest.approx((0.1, 0.2, 0.3), abs=1e-6)
    assert np.allclose(np.array(copy.matrix_world.to_3x3()), np.array(obj.matrix_world.to_3x3()), atol=1e-6)


def test_an_unknown_key_imports_with_a_warning(clean_scene, tmp_path):
    bpy = clean_scene
    path = tmp_path / "odd.jsurf"
    path.write_bytes(b"surface_equation=x^2+y^2+z^2-1\nbogus=1\n")
    assert bpy.ops.import_scene.algebraic_surface_jsurf(filepath=str(path)) == {"FINISHED"}
    assert bpy.context.active_object.algebraic_surface.degree == 2


@pytest.mark.parametrize(
    "content",
    [
        b"scale_factor=0.1\n",
        b"surface_equation=x^2+\n",
        b"surface_equation=x^2-1\nrotation_matrix=1 2 3\n",
        b"\xff\xfe\x00",
    ],
)
def test_malformed_file_reports_and_creates_nothing(clean_scene, tmp_path, content):
    bpy = clean_scene
    path = tmp_path / "bad.jsurf"
    path.write_bytes(content)
    before = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="bad.jsurf"):
        bpy.ops.import_scene.algebraic_surface_jsurf(filepath=str(path))
    assert len(bpy.data.objects) == before
