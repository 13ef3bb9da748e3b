"""Baking random polynomials: every mesh keeps the bake's promises, judged against f itself.

Each case is drawn from its seed (numpy's generator, so the same every run): a sum of random
monomials, a product of two quadrics (a double curve where they cross), a square less a product
(nodes and worse), or a cubic times a plane nudged off it (close sheets); a random radius, clip,
lattice size and mode. Among them the cases that found a bug: seeds 32, 55 and 142 (a solid with
f < 0 all over the volume crashed on no crossings). A wider run of the same draw (sizes up to
128) found the other, a cap corner welded 1e-13 R off the box's face with a normal of length 0
(test_core_weld).

The presets at random parameters (a slider dragged), radii, clips and sizes are drawn the same
way: that draw found crossings Newton left 1e-5 to 0.06 R off f = 0 (seeds 68, 134, 214, 315,
342) and a cell's own vertex held 7e-5 R off (733), now put back on their lattice edges' roots or
on a segment to a corner of their cell (mesh._left_off_onto_edges)."""

import numpy as np
import pytest
from test_core_mesh import assert_closed, assert_singular

from addon.core import presets
from addon.core.mesh import NothingToMesh, bake, max_distance
from addon.core.parser import EquationError
from addon.core.surface import Surface

FOUND_BUGS = [32, 55, 142]
SEEDS = FOUND_BUGS + list(range(1000, 1040))


def _polynomial(rng, degree, terms):
    out = []
    for _ in range(terms):
        powers = rng.multinomial(rng.integers(0, degree + 1), [1 / 3] * 3)
        factor = "*".join(f"{'xyz'[a]}^{powers[a]}" for a in range(3) if powers[a]) or "1"
        out.append(f"({int(rng.integers(-5, 6)) or 1})*{factor}")
    return "+".join(out)


def _equation(rng):
    kind = rng.integers(0, 4)
    if kind == 0:
        return _polynomial(rng, rng.integers(2, 9), rng.integers(3, 12))
    if kind == 1:
        return f"({_polynomial(rng, 2, 4)})*({_polynomial(rng, 2, 4)})"
    if kind == 2:
        return f"({_polynomial(rng, 2, 4)})^2-({_polynomial(rng, 2, 3)})*({_polynomial(rng, 2, 3)})"
    return f"({_polynomial(rng, 3, 5)})*({_polynomial(rng, 1, 3)})+0.01*({_polynomial(rng, 2, 3)})"


def _case(seed):
    rng = np.random.default_rng(seed)
    equation = _equation(rng)
    clip = ["sphere", "box"][rng.integers(0, 2)]
    radius = float(rng.choice([0.7, 1.3, 2.0, 3.5]))
    n = int(rng.choice([16, 24, 33, 48, 64]))
    return equation, radius, clip, n, bool(rng.integers(0, 2))


PRESET_BUGS = [68, 134, 214, 315, 342, 733]
PRESET_SEEDS = PRESET_BUGS + list(range(2000, 2030))


def _preset_case(seed):
    """A preset as a user leaves it after dragging: each parameter anywhere in its range (an end
    one time in five), the radius scaled, the clip swapped one time in three, any size, either
    mode."""
    rng = np.random.default_rng(seed)
    names = sorted(presets.all_presets())
    preset = presets.get(names[rng.integers(len(names))])
    values = preset.param_values()
    for name, spec in preset.params.items():
        u = rng.random()
        end = spec.min if u < 0.1 else spec.max if u < 0.2 else None
        values[name] = float(rng.uniform(spec.min, spec.max) if end is None else end)
    radius = preset.radius * float(rng.choice([1.0, 1.0, 0.5, 0.8, 1.25, 1.6]))
    clip = preset.clip if rng.random() < 0.7 else {"sphere": "box", "box": "sphere"}[preset.clip]
    n = int(rng.choice([16, 20, 24, 32, 40, 48, 57, 64, 80, 96]))
    return preset.equation, values, radius, clip, n, bool(rng.integers(0, 2))


@pytest.mark.parametrize("seed", SEEDS)
def test_a_random_polynomial_bakes_to_a_closed_mesh_on_its_surface(seed):
    """Refused with the equation's clear error, or a mesh closed (solid) or closed up to the
    boundary, inside the volume, every vertex within 1e-6 R of f = 0 (first order, where grad f
    gives a tangent plane), every corner normal a unit vector, every joined point singular."""
    equation, radius, clip, n, solid = _case(seed)
    _assert_bake_keeps_its_promises(equation, {}, radius, clip, n, solid)


@pytest.mark.parametrize("seed", PRESET_SEEDS)
def test_a_preset_at_random_parameters_bakes_to_a_closed_mesh_on_its_surface(seed):
    """The same promises for the presets at random parameters, radii, clips and sizes."""
    _assert_bake_keeps_its_promises(*_preset_case(seed))


def _assert_bake_keeps_its_promises(equation, params, radius, clip, n, solid):
    try:
        surface = Surface(equation, params, radius, clip)
        mesh = bake(surface, n, solid)
    except (NothingToMesh, EquationError):
        return
    assert_closed(surface, mesh, solid)
    p = mesh.vertices
    extent = np.max(np.abs(p), axis=1) if clip == "box" else np.linalg.norm(p, axis=1)
    assert np.all(extent <= radius * (1 + 1e-12))
    assert max_distance(surface, mesh) <= 1e-6 * radius
    assert np.allclose(np.linalg.norm(mesh.normals, axis=-1), 1.0, atol=1e-5)
    if len(mesh.nodes):
        assert_singular(surface, mesh)


def test_the_cases_are_varied():
    """The draw reaches every kind, clip, mode and most sizes, and most cases bake (not refused):
    a fuzz of refusals would test nothing."""
    cases = [_case(seed) for seed in SEEDS]
    assert {c[2] for c in cases} == {"sphere", "box"} and {c[4] for c in cases} == {False, True}
    assert len({c[3] for c in cases}) >= 4
    baked = 0
    for equation, radius, clip, _n, solid in cases:
        try:
            bake(Surface(equation, {}, radius, clip), 16, solid)
            baked += 1
        except (NothingToMesh, EquationError):
            pass
    assert baked >= 0.7 * len(cases)
    drawn = [_preset_case(seed) for seed in PRESET_SEEDS]
    assert len({c[0] for c in drawn}) >= 15 and {c[3] for c in drawn} == {"sphere", "box"}
    assert {c[5] for c in drawn} == {False, True} and any(c[1] for c in drawn)


def test_a_near_singular_hessian_prints_no_warning():
    """Newton's step from a near-singular Hessian overflowed its norm, and inf / inf made the last
    steps' ratio: numpy's RuntimeWarnings, printed to Blender's console on every bake of such a
    surface (one of the fuzz's polynomials, degree 8, at N = 48). The step is held to nothing as
    before, the mesh the same; nothing is printed."""
    import warnings

    equation = "-x*y^3*z^4-5*x^2*y^2*z^3+4*y^3*z^3-4*x*y^2*z^4+2*x*y*z^3+z-3*x^3*y^3*z^2"
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        bake(Surface(equation, {}, 1.3, "sphere"), 48)
