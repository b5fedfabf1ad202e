"""Tests for sandbox.lsystems.notation: productions read from text, module strings read and
written back, and parameter expressions compiled safely and evaluated in floating point."""

import math
import re
import warnings

import numpy as np
import pytest
from hypothesis import example as hypothesis_example
from hypothesis import given
from hypothesis import strategies as st

from sandbox.lsystems import format_modules, LSystem, parse_modules, parse_production
from sandbox.lsystems.notation import compile_expression, format_number


# -- (a) reading and writing ---------------------------------------------------------------------
def test_a_production_is_read_into_its_parts():
    p = parse_production("b(x) < A(y) > c : x + y > 1 -> F(x * y)A(y / 2) : 0.5")
    assert (p.predecessor, p.params, p.left, p.right) == ("A", ("y",), (("b", ("x",)),),
                                                          (("c", ()),))
    assert p.condition == "x + y > 1" and p.probability == 0.5 and p.parametric
    assert p.has_context and p.holds({"x": 1.0, "y": 1.0}) and not p.holds({"x": 0.0, "y": 1.0})
    assert p.expand({"x": 2.0, "y": 3.0}) == [("F", (6.0,)), ("A", (1.5,))]
    assert p.text == "b(x) < A(y) > c : x + y > 1 -> F(x * y)A(y / 2) : 0.5"
    plain = parse_production("A  ->  [+B]fA")
    assert plain.successor == tuple((ch, ()) for ch in "[+B]fA") and not plain.parametric
    assert plain.probability is None and plain.condition is None and not plain.has_context
    assert parse_production("F -> FF", probability=0.25).probability == 0.25


def test_modules_read_and_written_back():
    rng = np.random.default_rng(3)
    for _ in range(50):  # seeded round trips: text -> modules -> text
        modules = [(str(rng.choice(list("FAB+-[]"))),
                    tuple(float(v) for v in rng.integers(-9, 9, rng.integers(0, 3)) / 4))
                   for _ in range(rng.integers(1, 8))]
        text = format_modules(modules)
        read = [(sym, tuple(float(a) for a in args)) for sym, args in parse_modules(text)]
        assert read == modules, text
    assert parse_modules(" F(1 , 2) + ") == [("F", ("1", "2")), ("+", ())]
    assert format_number(1e20) == "1e+20" and format_number(-0.5) == "-0.5"


# -- parameter expressions evaluated in floating point ------------------------------------------
POWER_TOWERS = ["9**9**9", "-(9**9**9)", "floor(9)**floor(9)**floor(9)", "abs(-9)**abs(-9)**abs(-9)",
                "ceil(x + 8)**99**99", "10**400", "2**10000", "(x + 8)**(x * 9)**9"]


@pytest.mark.parametrize("expression", POWER_TOWERS)
def test_integer_power_towers_fail_at_once(expression):
    """With Python integers 9**9**9 has 370 million digits and never finishes; as floats it
    overflows immediately and the production is named."""
    with pytest.raises(ValueError, match=r"production 'A\(x\) -> F\(.*OverflowError"):
        LSystem("A(1)", [f"A(x) -> F({expression})"]).derive(1)
    with pytest.raises(ValueError, match="OverflowError"):
        LSystem("A(1)", [f"A(x) : {expression} > 0 -> F"]).derive(1)
    if "x" not in expression:  # a constant expression in a production without parameters
        with pytest.raises(ValueError, match="OverflowError"):
            LSystem("F", [f"F -> F({expression})"]).derive(1)


@given(a=st.integers(-20, 20), b=st.integers(-4, 12), c=st.integers(0, 4))
@hypothesis_example(a=9, b=9, c=9 // 9 * 4)
@hypothesis_example(a=-8, b=1, c=0)
def test_powers_are_float_powers(a, b, c):
    """a ** b ** c in a production is the float power (right-associative), or a ValueError
    when the float power overflows, divides by zero or is not real."""
    ls = LSystem("A(1)", [f"A(x) -> F(({a}) ** ({b}) ** ({c}))"])
    try:
        expected = float(a) ** (float(b) ** float(c))
        ok = not isinstance(expected, complex) and math.isfinite(expected)
    except (OverflowError, ZeroDivisionError):
        ok = False
    if ok:
        assert ls.derive(1) == f"F({format_number(expected)})"
    else:
        with pytest.raises(ValueError, match="production 'A"):
            ls.derive(1)


def test_numbers_in_expressions_are_floats():
    assert LSystem("A(7)", ["A(x) -> F(x // 2)F(floor(x / 2))F(ceil(0.5))F(2 ** 3)"]).derive(1) == "F(3)F(3)F(1)F(8)"
    assert LSystem("A(1)", ["A(x) -> F((x > 0) + (x > 0))"]).derive(1) == "F(2)"
    with pytest.raises(ValueError, match="not a real number"):
        LSystem("A(1)", ["A(x) -> F((-8) ** (1 / 3))"]).derive(1)
    with pytest.raises(ValueError, match="too large"):
        LSystem("A(1)", ["A(x) -> F(" + "9" * 400 + ")"])
    with pytest.raises(ValueError, match="nested too deeply"):
        LSystem("A(1)", ["A(x) -> F(" + "-" * 20000 + "x)"])


@pytest.mark.parametrize("production, axiom, words", [
    ("A(x) -> A(x * x)", "A(2)", "x=1.34078e+154: a parameter came out as inf"),
    ("A(x) -> F(1e300 * 1e300)", "A(1)", "came out as inf"),
    ("A(x) -> F(0 * 1e400)", "A(1)", "came out as nan"),
    ("B(x) < A(y) -> A(x + y)", "B(1e308)A(1e308)", "came out as inf"),
])
def test_parameters_that_leave_the_float_range_are_errors(production, axiom, words):
    with pytest.raises(ValueError, match=re.escape(words)):
        LSystem(axiom, [production]).derive(12)


def test_numpy_numbers_are_numbers_in_the_notation():
    assert format_number(np.int64(3)) == "3" and format_number(np.float32(0.5)) == "0.5"
    assert format_modules([("F", (np.float64(2.0), 1))]) == "F(2,1)"


# -- bad input -----------------------------------------------------------------------------------
@pytest.mark.parametrize("entry, name", [
    (lambda: parse_modules(5), "text"),
    (lambda: parse_modules("F", where=5), "where"),
    (lambda: parse_production(5), "text"),
    (lambda: parse_production("F -> FF", probability=1j), "probability"),
    (lambda: parse_production("F -> FF", probability=np.complex128(0.5)), "probability"),
    (lambda: parse_production("F -> FF", probability=float("nan")), "probability"),
    (lambda: parse_production("F -> FF", probability=True), "probability"),
    (lambda: parse_production("F -> FF", probability=2), "probability"),
    (lambda: parse_production("F -> FF : 0.5", probability=0.4), "probability"),
    (lambda: format_modules("F(1)"), "modules"),
    (lambda: format_modules([("FF", ())]), "modules[0]"),
    (lambda: format_modules([("F", (float("nan"),))]), "modules[0]"),
    (lambda: format_modules([("F", (1j,))]), "modules[0]"),
    (lambda: format_number(1j), "x"),
    (lambda: format_number(np.complex128(1)), "x"),
    (lambda: format_number(float("inf")), "x"),
    (lambda: format_number(10**400), "x"),
    (lambda: format_number(True), "x"),
    (lambda: compile_expression(5, ("x",), "here"), "source"),
    (lambda: compile_expression("x", 5, "here"), "names"),
    (lambda: compile_expression("x", ("x",), 5), "where"),
])
def test_bad_arguments_are_refused_naming_the_parameter(entry, name):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ComplexWarning would mean the real part was taken
        with pytest.raises(ValueError) as info:
            entry()
    assert f"`{name}`" in str(info.value), str(info.value)
