"""Parser and expansion: the contract's equation syntax, exact arithmetic, bounded work."""

import time
from fractions import Fraction
from pathlib import Path

import pytest

from addon.core.parser import MAX_DEGREE, EquationError, parse
from addon.core.polynomial import expand, parameters

SAMPLES = Path(__file__).resolve().parent.parent.parent / "shared" / "reference" / "jsurf-samples"


def coeffs(text, params=None):
    return expand(text, params).terms


def test_numbers_in_every_gallery_form_are_read_exactly():
    assert coeffs(".78*x") == {(1, 0, 0): Fraction(78, 100)}
    assert coeffs("1e-3*x") == {(1, 0, 0): Fraction(1, 1000)}
    assert coeffs("1*1* 27*x^5") == {(5, 0, 0): 27}
    assert coeffs("3*x + 0.25") == {(1, 0, 0): 3, (0, 0, 0): Fraction(1, 4)}


def test_binomial_identity_expands_exactly():
    terms = coeffs("(x+y)^7")
    from math import comb

    assert terms == {(i, 7 - i, 0): comb(7, i) for i in range(8)}


def test_leading_minus_and_unary_minus_bind_looser_than_power():
    assert coeffs("-x^2+y") == {(2, 0, 0): -1, (0, 1, 0): 1}
    assert coeffs("--x") == {(1, 0, 0): 1}
    assert coeffs("2^-0*x") == {(1, 0, 0): 1}


def test_power_is_right_associative_and_double_star_is_power():
    assert coeffs("x^2^2") == {(4, 0, 0): 1}
    assert coeffs("x**3") == {(3, 0, 0): 1}


def test_irrational_constants_make_float_coefficients():
    terms = coeffs("sqrt(2)*x + cos(2*pi/5)*y")
    assert abs(terms[(1, 0, 0)] - 2**0.5) < 1e-15
    assert abs(terms[(0, 1, 0)] - 0.30901699437494745) < 1e-15


def test_division_by_constant_is_exact():
    assert coeffs("x/3 - 9/80*y") == {(1, 0, 0): Fraction(1, 3), (0, 1, 0): Fraction(-9, 80)}


def test_parameters_are_named_and_supplied_at_expansion():
    assert parameters("a*x^2 + b - x*y*z") == ["a", "b"]
    assert coeffs("a*x", {"a": Fraction(3, 2)}) == {(1, 0, 0): Fraction(3, 2)}
    with pytest.raises(EquationError, match="unknown parameter 'b'"):
        expand("a*x+b", {"a": 1})


def test_expressions_without_variables_are_numbers_wherever_they_stand():
    # found by the fuzzer: x^0 and x-x evaluate to numbers, so they may divide
    assert coeffs("x/(x)^0") == {(1, 0, 0): 1}
    with pytest.raises(EquationError, match="division by"):
        expand("x/(x-x)")


def test_cancellation_lowers_the_degree():
    assert expand("(x+1)^2 - x^2").degree == 1


@pytest.mark.parametrize(
    "text, column, fragment",
    [
        ("x^2 + ", 7, "expected a number"),
        ("x + )", 5, "expected a number"),
        ("(x+1", 5, "expected ')'"),
        ("x $ y", 3, "unexpected character"),
        ("x^y", 2, "exponent containing x"),
        ("x^0.5", 2, "not an integer"),
        ("x^-1", 2, "negative exponent"),
        ("1/x", 2, "division by an expression"),
        ("sin(x)", 1, "sin() of an expression"),
        ("foo(2)*x", 1, "unknown function"),
        ("x/(1-1)", 2, "division by zero"),
        ("2x", 2, "unexpected 'x'"),
        ("sqrt(-1)*x", 1, "undefined"),
    ],
)
def test_bad_input_names_what_and_the_column(text, column, fragment):
    with pytest.raises(EquationError) as info:
        expand(text)
    assert fragment in info.value.message
    assert info.value.column == column


@pytest.mark.parametrize("text", ["", "   ", "0", "x-x", "3"])
def test_empty_zero_and_constant_equations_are_refused(text):
    with pytest.raises(EquationError):
        expand(text)


def test_pathological_inputs_are_refused_at_once():
    cases = [
        "(x+y+z)^400",
        "(" * 300 + "x" + ")" * 300,
        "x+" * 600_000 + "x",
        "x^" + "9" * 50,
        "((x+y+z+1)^12*(x+y+z+1)^12)" + "+((x+y+z+1)^12*(x+y+z+1)^12)" * 200,
    ]
    for text in cases:
        start = time.perf_counter()
        with pytest.raises(EquationError):
            expand(text)
        assert time.perf_counter() - start < 2.0, text[:40]


def test_maximum_degree_is_supported_and_one_more_is_refused():
    assert MAX_DEGREE >= 24
    assert expand(f"x^{MAX_DEGREE} - 1").degree == MAX_DEGREE
    with pytest.raises(EquationError, match="exceeds the maximum"):
        expand(f"x^{MAX_DEGREE + 1} - 1")


def test_no_python_evaluation_of_user_text():
    with pytest.raises(EquationError):
        parse("__import__('os').system('true')")


@pytest.mark.skipif(
    not SAMPLES.is_dir(), reason="jsurf's sample files (../shared/reference) are not beside the checkout"
)
def test_every_jsurf_sample_equation_parses():
    from addon.core import jsurf

    for path in sorted(SAMPLES.glob("*.jsurf")):
        surface = jsurf.load(path.read_bytes())
        poly = expand(surface.equation, surface.params)
        assert poly.degree >= 2, path.name
