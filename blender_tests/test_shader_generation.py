"""Generated GLSL: every supported degree compiles and draws a surface that needs every one of
its coefficients, checked in depth; sources are what the key says."""

import numpy as np
import pytest

from addon.core import compare, presets, reference
from addon.core.camera import Camera
from addon.core.parser import MAX_DEGREE
from addon.core.surface import Surface
from addon.shadergen import generator

SIZE = 24


def surface_of_degree(d):
    return presets.product_of_planes(d)


def judged(renderer, d, root_finder):
    s = surface_of_degree(d)
    assert s.degree == d
    cam = Camera((3.0, -2.0, 2.0), width=SIZE, height=SIZE)
    _, depth, _ = renderer.render(s, cam, generator.make_key(d, root_finder))
    return compare.judge(depth, reference.render(s.monomials, cam, 1.0), 1.0)


@pytest.mark.parametrize("degree", range(1, MAX_DEGREE + 1))
def test_default_finder_draws_a_product_of_d_planes_in_depth(gl_renderer, degree):
    """compare.judge: <= 0.5% of the entering rays wrong (hit/miss or 1e-3 R off), p99 within
    1e-3 R. From degree 10 this needs the frustum form (the default):
    the volume's own form put 1-4% of these rays off at degrees 10-12; from degree 19 double precision
    (generator.DOUBLE_FROM_DEGREE, the test below)."""
    verdict = judged(gl_renderer, degree, None)
    assert verdict.common > 10 and verdict.passes(), str(verdict)


@pytest.mark.parametrize("degree", [20, 24])
def test_single_precision_puts_rays_of_a_product_of_planes_on_wrong_sheets_above_18(gl_renderer, degree):
    """What the double path guards against: float32 (with the frustum form) puts 2-40% of
    these rays on a wrong sheet from degree 19 (measured), though hit/miss agrees."""
    s = surface_of_degree(degree)
    cam = Camera((3.0, -2.0, 2.0), width=SIZE, height=SIZE)
    _, depth, _ = gl_renderer.render(s, cam, generator.make_key(degree, ISOLATE_DOUBLE=0))
    verdict = compare.judge(depth, reference.render(s.monomials, cam, 1.0), 1.0)
    assert verdict.wrong > 0.02 * verdict.rays and verdict.hit_miss <= 0.03 * verdict.rays, str(verdict)


@pytest.mark.parametrize("degree", range(1, generator.SEED_MAX_DEGREE + 1))
def test_seed_finder_compiles_and_draws_to_degree_12(gl_renderer, degree):
    """The 2007 baseline: in depth to degree 5; above, its volume form puts 0.5-53% of the rays
    on a wrong sheet of the planes (measured), but it finds where they are (hit/miss >= 97%)."""
    verdict = judged(gl_renderer, degree, "seed")
    assert verdict.common > 10
    if degree <= 5:
        assert verdict.passes(), str(verdict)
    assert verdict.hit_miss <= 0.03 * verdict.rays, str(verdict)


@pytest.mark.parametrize("degree, domain", [(2, "tetrahedron"), (12, "adaptive"), (22, "adaptive"),
                                            (24, "adaptive")])  # fmt: skip
def test_the_uniform_block_the_generator_budgets_is_the_one_packed(degree, domain):
    """block_bytes, which decides whether the inner ball's slot fits in 64 KB, counts what
    uniforms.pack writes (std140 floats)."""
    from addon.shadergen import uniforms

    s = surface_of_degree(degree)
    cam = Camera((3.0, -2.0, 2.0), width=8, height=8)
    near, far = cam.clip_range(1.0)
    data = uniforms.pack(s, domain, np.eye(4), cam.view_matrix(), cam.projection_matrix(near, far))
    assert data.nbytes == generator.block_bytes(degree, generator.tetrahedron_count(domain, degree))
    assert data.nbytes <= generator.UNIFORM_BLOCK_LIMIT


def test_seed_refuses_above_its_degree_with_a_clear_message():
    with pytest.raises(generator.GenerationError, match="supports degrees 1 to 12"):
        generator.make_key(13, "seed")


def test_only_programs_with_rays_off_the_pixel_centres_hold_the_volumes_path():
    """View rays through pixel centres read the frustum form; the volume's path (blossom, fan,
    inner ball) is compiled in only where something else casts rays: `aa`'s supersamples,
    `shadows`' rays towards the light, FRUSTUM=0, the double path (which reads no frustum form)."""
    plain = generator.make_key(6)
    assert not generator.volume_rays(plain)
    assert "#define VOLUME_RAYS 0" in generator.fragment_source(plain)
    for key in (
        generator.make_key(6, effect_set=("aa", "lighting", "two_sided")),
        generator.make_key(6, effect_set=("lighting", "shadows", "two_sided")),
        generator.make_key(6, FRUSTUM=0),
        generator.make_key(20),
    ):
        assert generator.volume_rays(key), key
        assert "#define VOLUME_RAYS 1" in generator.fragment_source(key)
    with pytest.raises(generator.GenerationError, match="FRUSTUM is 0"):
        generator.make_key(6, FRUSTUM=2)


def test_two_surfaces_of_one_degree_share_one_compiled_program(gl_renderer):
    """Coefficients travel in the uniform block: a second quadric draws (differently) with the
    first one's program, no compile (counted from an empty cache)."""
    renderer = gl_renderer
    renderer.cache.clear()
    before = renderer.cache.compile_count
    cam = Camera((3.0, -2.0, 2.0), width=16, height=16)
    a, b = Surface("x^2+y^2+z^2-1"), Surface("3*x^2-y^2+z*x-0.1")
    _, depth_a, _ = renderer.render(a, cam, generator.make_key(a.degree))
    _, depth_b, _ = renderer.render(b, cam, generator.make_key(b.degree))
    assert renderer.cache.compile_count - before == 1
    assert not np.array_equal(np.isfinite(depth_a), np.isfinite(depth_b))


def test_generated_source_is_readable_and_named():
    src = generator.fragment_source(generator.make_key(3, "seed"))
    assert any(line.startswith("/* Generated by algebraic_surfaces") for line in src.splitlines()[:3])
    assert "degree 3, root finder seed" in src
    assert "float b_0_0_0 = surf.coef[base + 0].x;" in src  # packed a1, a2, a3: (3,0,0) is the 20th
    assert "float b_3_0_0 = surf.coef[base + 4].w;" in src
    assert "c[3] = " in src
    assert "#define SEED_MAX_LEVEL 18" in src


def test_templates_are_instantiated_under_their_own_names():
    """horner_point.glsl serves the gradient (duals) and the curvature (jets): each copy is
    named and typed, and no template syntax reaches the compiler."""
    src = generator.fragment_source(generator.make_key(8, effect_set=("curvature",)))
    assert "DUAL dual_at(vec3 q)" in src and "Jet hessian_jet(vec3 q)" in src
    assert "power4 = jet_times(power4, beta.w, grad4);" in src
    assert "$" not in src and "@template" not in src


def test_program_cache_compiles_each_key_once(gl_renderer):
    s = surface_of_degree(3)
    cam = Camera((3.0, -2.0, 2.0), width=4, height=4)
    key = generator.make_key(3, None, ISOLATE_MAX_LEVEL=19)
    before = gl_renderer.cache.compile_count
    for _ in range(3):
        gl_renderer.render(s, cam, key)
    gl_renderer.render(Surface("x^3-y*z+0.1"), cam, key)
    assert gl_renderer.cache.compile_count == before + 1
