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
