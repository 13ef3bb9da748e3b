"""SURFER .jsurf files: what we read, the round trip, and malformed files."""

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
camera_type=ORTHOGRAPHIC_CAMERA
camera_height=2.0
light_status_0=ON
surface_equation=(x^2+y^2+z^2-1*(0.5+2*a)^2)^2-1*(3.0*((0.5+2*a)^2)-1*1.0)/(3.0-1*((0.5+2*a)^2))\\
*(1-1*z-1*sqrt(2)*x)*(1-1*z+sqrt(2)*x)*(1+z+sqrt(2)*y)*(1+z-1*sqrt(2)*y)
"""


def test_reads_equation_parameters_radius_rotation_colours_and_camera():
    s = jsurf.load(FIXTURE.encode())
    assert s.equation.startswith("(x^2+y^2+z^2-1*(0.5+2*a)^2)^2") and s.equation.endswith("(1+z-1*sqrt(2)*y)")
    assert s.params == {"a": 0.5}
    assert s.radius == pytest.approx(10**0.3000002)
    assert np.allclose(s.rotation @ s.rotation.T, np.eye(3), atol=1e-5)  # 8 digits in the file
    assert s.front_color == pytest.approx((0.7058824, 0.44313726, 0.0627451))
    assert s.camera_type == "ORTHOGRAPHIC_CAMERA" and s.camera_height == 2.0
    assert jsurf.validate(s).degree == 4


def test_dump_then_load_keeps_equation_parameters_radius_rotation_and_colours():
    s = jsurf.load(FIXTURE.encode())
    t = jsurf.load(jsurf.dump(s).encode())
    assert t.equation == s.equation and t.params == s.params
    assert math.isclose(t.radius, s.radius, rel_tol=1e-12)
    assert np.allclose(t.rotation, s.rotation, atol=1e-12)
    assert t.front_color == s.front_color and t.back_color == s.back_color


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("scale_factor=0.1\n", "no surface_equation"),
        ("surface_equation=x^2-1\nscale_factor=big\n", "scale_factor"),
        ("surface_equation=x^2-1\nrotation_matrix=1 0 0\n", "rotation_matrix"),
        ("surface_equation=x^2-1\nrotation_matrix=" + " ".join(["2"] * 16) + "\n", "not a rotation"),
        ("surface_equation=x^2-1\nsurface_color=1 2 3\n", "unknown key"),
        ("surface_equation=x^2-1\nfront_material_color=1 nan 0\n", "finite"),
        ("surface_equation=x^2-1\nthis line has no separator at all\n", "unknown key"),
    ],
)
def test_malformed_files_get_a_clear_error(text, fragment):
    with pytest.raises(jsurf.JsurfError, match=fragment):
        jsurf.load(text.encode())


def test_non_utf8_bytes_are_refused():
    with pytest.raises(jsurf.JsurfError, match="UTF-8"):
        jsurf.load(b"surface_equation=x^2-1 \xff\xfe\n")
