"""File → Import/Export → SURFER surface in Blender."""

import numpy as np
import pytest
from test_core_jsurf import FIXTURE

pytestmark = pytest.mark.blender


def test_import_creates_the_surface_with_rotation_and_animatable_parameters(clean_scene, tmp_path):
    bpy = clean_scene
    path = tmp_path / "kummer.jsurf"
    path.write_text(FIXTURE)
    bpy.ops.import_scene.algebraic_surface_jsurf(filepath=str(path), add_camera=True)
    obj = bpy.context.active_object
    props = obj.algebraic_surface
    assert props.degree == 4 and props.error == ""
    assert props.params["a"].value == pytest.approx(0.5)
    assert props.params["a"].keyframe_insert("value")
    assert props.radius == pytest.approx(10**0.3000002)
    assert np.allclose(np.array(obj.matrix_world.to_3x3()) @ np.array(obj.matrix_world.to_3x3()).T,
                       np.eye(3), atol=1e-5)  # fmt: skip
    assert bpy.context.scene.camera is not None and bpy.context.scene.camera.data.type == "ORTHO"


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
    bpy.ops.import_scene.algebraic_surface_jsurf(filepath=str(path))
    copy = bpy.context.active_object
    assert copy != obj
    a, b = obj.algebraic_surface, copy.algebraic_surface
    assert b.equation == a.equation and b.radius == pytest.approx(a.radius)
    assert b.params["mu"].value == pytest.approx(1.3)
    assert tuple(b.front_color)[:3] == pytest.approx((0.1, 0.2, 0.3))
    assert np.allclose(np.array(copy.matrix_world.to_3x3()), np.array(obj.matrix_world.to_3x3()), atol=1e-6)


@pytest.mark.parametrize(
    "content",
    [
        b"scale_factor=0.1\n",
        b"surface_equation=x^2+\n",
        b"surface_equation=x^2-1\nbogus=1\n",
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
