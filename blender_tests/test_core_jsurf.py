"""SURFER .jsurf files: what we read, jsurf's view convention, the round trip, malformed files.

jsurf's pictures are the truth for the convention (test_jsurf_gallery.py); here, files of our
own with asymmetric rotations whose view follows from jsurf's source: a ray leaves the camera
(camera space: eye at the origin, looking along -z, y up) and reaches the polynomial through
M = scale(10^scale_factor) · rotation_matrix · camera_transform⁻¹ (FileFormat.load, RayCreator).
"""

import math

import numpy as np
import pytest

from addon.core import jsurf

ROTATION = "0.5272737 -0.8403951 -0.1254016 0.0 -0.19924057 -0.26575094 0.94323117 0.0 -0.8260085 -0.47235364 -0.30756372 0.0 0.0 0.0 0.0 1.0"  # noqa: E501

FIXTURE = f"""#jSurfer surface description
#a comment
surface_parameter_a=0.5
scale_factor=0.3000002
rotation_matrix={ROTATION}
front_material_color=0.7058824 0.44313726 0.0627451
back_material_color=0.8392157 0.8117647 0.47058824
front_material_specular_iIntensity=0.5
back_material_specular_intensity=0.25
front_material_shininess=30.0
camera_type=ORTHOGRAPHIC_CAMERA
camera_height=2.0
light_status_0=ON
light_position_0=-100.0 100.0 100.0
light_intensity_0=0.5
surface_equation=(x^2+y^2+z^2-1*(0.5+2*a)^2)^2-1*(3.0*((0.5+2*a)^2)-1*1.0)/(3.0-1*((0.5+2*a)^2))\\
*(1-1*z-1*sqrt(2)*x)*(1-1*z+sqrt(2)*x)*(1+z+sqrt(2)*y)*(1+z-1*sqrt(2)*y)
"""

# A small ball at +x, the view turned 90 degrees about z (x -> y): by jsurf's M, the camera's
# right is M(1,0,0) = (0,1,0) and its up M(0,1,0) = (-1,0,0), so the ball is seen straight
# below the centre of the picture, half way to the bottom edge.
QUARTER_TURN = """surface_equation=(x-0.5)^2+y^2+z^2-0.04
scale_factor=0.0
rotation_matrix=0 -1 0 0 1 0 0 0 0 0 1 0 0 0 0 1
camera_type=ORTHOGRAPHIC_CAMERA
camera_height=2.0
camera_transform=1 0 0 0 0 1 0 0 0 0 1 -1 0 0 0 1
"""


def test_reads_equation_parameters_radius_rotation_materials_lights_and_camera():
    s = jsurf.load(FIXTURE.encode())
    assert s.equation.startswith("(x^2+y^2+z^2-1*(0.5+2*a)^2)^2") and s.equation.endswith("(1+z-1*sqrt(2)*y)")
    assert s.params == {"a": 0.5}
    assert s.radius == pytest.approx(10**0.3000002)
    assert np.allclose(s.rotation @ s.rotation.T, np.eye(3), atol=1e-5)  # 8 digits in the file
    assert s.front_color == pytest.approx((0.7058824, 0.44313726, 0.0627451))
    assert s.camera_type == "ORTHOGRAPHIC_CAMERA" and s.camera_height == 2.0
    assert s.front.shininess == 30.0
    assert s.front.specular == 0.9, "jsurf ignores the iIntensity spelling: its default 0.9 applies"
    assert s.back.specular == 0.25
    [light] = s.lights_on()
    assert light.position == (-100.0, 100.0, 100.0) and light.intensity == 0.5
    assert jsurf.validate(s).degree == 4


def test_the_view_follows_jsurfs_camera_to_surface_matrix():
    s = jsurf.load(QUARTER_TURN.encode())
    cam = jsurf.view_camera(s, 64, 64)
    forward, right, up = cam.basis()
    assert np.allclose(right, (0, 1, 0)) and np.allclose(up, (-1, 0, 0)) and np.allclose(forward, (0, 0, -1))
    assert np.allclose(cam.eye, (0, 0, 1))  # M (0, 0, 0): the camera one radius up the z axis
    assert cam.ortho_height == pytest.approx(2.0 * 64 / 63)  # jsurf's edge pixel centres


def test_the_quarter_turned_ball_is_drawn_below_the_centre(gl_renderer):
    from addon.core.surface import Surface
    from addon.shadergen import generator

    s = jsurf.load(QUARTER_TURN.encode())
    surface = Surface(s.equation, s.params, s.radius)
    _, depth, _ = gl_renderer.render(surface, jsurf.view_camera(s, 64, 64), generator.make_key(2))
    rows, cols = np.nonzero(np.isfinite(depth))
    assert len(rows) > 50
    assert abs(rows.mean() - 47.5) < 1.0 and abs(cols.mean() - 31.5) < 1.0  # v = -0.5: 3/4 down


def test_lights_reach_the_polynomials_coordinates_through_m():
    s = jsurf.load(QUARTER_TURN.encode() + b"light_status_1=ON\nlight_position_1=1 0 0\n")
    [(position, light)] = jsurf.lights_in_world(s)
    assert np.allclose(position, (0, 1, 1))  # M (1, 0, 0, 1): right of the camera, at its height


def test_dump_uses_only_keys_jsurf_reads_and_round_trips():
    s = jsurf.load(FIXTURE.encode())
    text = jsurf.dump(s)
    # The keys de.mfo.jsurf.util.FileFormat.load (and the Camera, Material and LightSource it
    # calls) reads, as jsurf spells them.
    jsurf_reads = {"surface_equation", "scale_factor", "rotation_matrix", "transform_matrix",
                   "surface_transform_matrix", "background_color", "camera_type", "camera_fov_y",
                   "camera_height", "camera_transform"}  # fmt: skip
    jsurf_reads |= {
        f"{side}_material_{key}"
        for side in ("front", "back")
        for key in ("color", "ambient_intensity", "diffuse_intensity", "specular_intensity", "shininess")
    }
    jsurf_reads |= {
        f"light_{key}_{i}" for key in ("status", "position", "color", "intensity") for i in range(8)
    }
    keys = {line.split("=", 1)[0] for line in text.splitlines() if line and not line.startswith("#")}
    assert keys - {k for k in keys if k.startswith("surface_parameter_")} <= jsurf_reads
    t = jsurf.load(text.encode())
    assert t.equation == s.equation and t.params == s.params and t.warnings == []
    assert math.isclose(t.radius, s.radius, rel_tol=1e-12)
    assert np.allclose(t.camera_to_surface(), s.camera_to_surface(), atol=1e-12)
    assert t.front == s.front and t.back == s.back and t.lights == s.lights


def test_unknown_keys_are_ignored_with_a_warning():
    s = jsurf.load(b"surface_equation=x^2-1\nsurface_color=1 2 3\nthis line has no separator\n")
    assert s.equation == "x^2-1"
    assert any("surface_color" in w for w in s.warnings) and any("'this'" in w for w in s.warnings)


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("scale_factor=0.1\n", "no surface_equation"),
        ("surface_equation=x^2-1\nscale_factor=big\n", "scale_factor"),
        ("surface_equation=x^2-1\nrotation_matrix=1 0 0\n", "rotation_matrix"),
        ("surface_equation=x^2-1\nrotation_matrix=" + " ".join(["2"] * 16) + "\n", "projective"),
        ("surface_equation=x^2-1\nrotation_matrix=1 1 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n", "not a rotation"),
        ("surface_equation=x^2-1\nfront_material_color=1 nan 0\n", "finite"),
        ("surface_equation=x^2-1\ncamera_type=FISHEYE\n", "camera_type"),
        ("surface_equation=x^2-1\nlight_status_2=MAYBE\n", "light_status_2"),
    ],
)
def test_malformed_files_get_a_clear_error(text, fragment):
    with pytest.raises(jsurf.JsurfError, match=fragment):
        jsurf.load(text.encode())


def test_latin1_bytes_are_read_as_java_properties_read_them():
    s = jsurf.load(b"surface_equation=x^2-1\n#caf\xe9\n")
    assert s.equation == "x^2-1"
