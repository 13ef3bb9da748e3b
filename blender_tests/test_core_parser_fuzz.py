"""Fuzzing the parser: it never crashes, hangs, or accepts a non-polynomial."""

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from addon.core.parser import EquationError
from addon.core.polynomial import Poly, evaluate, expand

ALPHABET = "xyzabe0123456789.+-*/^() " + "sqrtcosinpxl"


@settings(max_examples=3000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(alphabet=ALPHABET, max_size=40))
def test_random_text_gives_a_polynomial_or_an_equation_error(text):
    try:
        poly = expand(text, {"a": 0.5, "b": 2})
    except EquationError:
        return
    assert isinstance(poly, Poly) and 1 <= poly.degree <= 24


def _poly_expr():
    leaf = st.one_of(
        st.sampled_from(["x", "y", "z"]),
        st.integers(0, 9).map(str),
        st.sampled_from(["0.5", ".25", "1e-1", "sqrt(2)", "pi"]),
    )
    return st.recursive(
        leaf,
        lambda sub: st.one_of(
            st.tuples(sub, st.sampled_from(["+", "-", "*"]), sub).map(lambda t: f"({t[0]}{t[1]}{t[2]})"),
            st.tuples(sub, st.integers(0, 3)).map(lambda t: f"({t[0]})^{t[1]}"),
            sub.map(lambda s: f"-{s}"),
        ),
        max_leaves=12,
    )


def _python_value(text, x, y, z):
    # Independent truth: Python's own arithmetic on the same expression (trusted test input).
    expr = text.replace("^", "**")
    return eval(expr, {"x": x, "y": y, "z": z, "sqrt": math.sqrt, "pi": math.pi})  # noqa: S307


@settings(max_examples=1500, deadline=None)
@given(_poly_expr(), st.tuples(*[st.floats(-1.5, 1.5)] * 3))
def test_generated_polynomials_expand_to_what_python_computes(text, point):
    try:
        poly = expand(text)
    except EquationError as exc:
        assert "identically zero" in str(exc) or "constant" in str(exc) or "degree" in str(exc)
        return
    expected = _python_value(text, *point)
    got = float(evaluate(poly.to_array(), [point])[0])
    scale = max(1.0, abs(expected)) * 10 ** (poly.degree / 2)
    assert abs(got - expected) <= 1e-9 * scale


@settings(max_examples=1500, deadline=None)
@given(_poly_expr(), st.integers(0, 30), st.sampled_from(list("$@#,;x)(^*/2 ")))
def test_mutated_equations_never_crash(text, position, char):
    position = min(position, len(text))
    mutated = text[:position] + char + text[position:]
    try:
        expand(mutated)
    except EquationError:
        pass


def _linear_form():
    """a x + b y + c z + e with small whole coefficients, not all of a, b, c zero."""
    coefficient = st.integers(-4, 4)
    return (
        st.tuples(coefficient, coefficient, coefficient, coefficient)
        .filter(lambda t: any(t[:3]))
        .map(lambda t: f"({t[0]}*x+{t[1]}*y+{t[2]}*z+{t[3]})")
    )


@settings(max_examples=400, deadline=None)
@given(st.lists(_linear_form(), min_size=1, max_size=12), st.tuples(*[st.floats(-1.5, 1.5)] * 3))
def test_products_of_linear_forms_expand_to_their_degree_and_value(factors, point):
    """Every example is accepted and of degree 1-12 (the free-form fuzz above mostly ends in
    the error branch or at low degree): the degree is the number of factors and the value is
    Python's product at the point."""
    text = "*".join(factors)
    poly = expand(text)
    assert poly.degree == len(factors)
    expected = _python_value(text, *point)
    got = float(evaluate(poly.to_array(), [point])[0])
    scale = math.prod(4 * 1.5 * 3 + 4 for _ in factors)  # each factor's largest size on the box
    assert abs(got - expected) <= 1e-12 * scale
