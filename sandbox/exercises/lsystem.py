"""Checkers for the L-systems chapter's exercises.

Taught in: chapters/13_lsystems.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..lsystems.interpretation import turtle
from ..lsystems.lsystem import LSystem
from .checking import CheckResult, check_arguments

__all__ = ["check_rewrite", "check_turtle_end"]


def _call(fn: Callable, *args):
    try:
        return fn(*args), None
    except Exception as exc:  # a student's bug must not end the lesson
        return None, CheckResult(False, f"your function raised {type(exc).__name__}: {exc}")


def _sequential(string: str, rules: dict[str, str]) -> str:
    for sym, succ in rules.items():
        string = string.replace(sym, succ)
    return string


def check_rewrite(fn: Callable, cases: int = 30, seed: int = 0) -> CheckResult:
    """Compare ``fn(string, rules) -> string`` (one parallel rewriting step) with the core.

    ``rules`` is a dict {symbol: successor string} (deterministic, context-free); symbols
    without a rule are copied.
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = [("A", {"A": "AB", "B": "A"}), ("F+F", {"F": "F-F"}), ("AB", {"A": "B", "B": "A"})]
    for case in range(cases):
        if case < len(fixed):
            string, rules = fixed[case]
        else:
            alphabet = list("ABF+-[]")
            string = "".join(rng.choice(alphabet, int(rng.integers(1, 12))))
            rules = {
                s: "".join(rng.choice(alphabet, int(rng.integers(0, 5))))
                for s in "ABF"
                if rng.random() < 0.7
            }
        got, failure = _call(fn, string, dict(rules))
        if failure is not None:
            return failure
        expected = LSystem(string, rules).derive(1) if string.strip() else string
        if got == expected:
            continue
        hint = ""
        if got == _sequential(string, rules):
            hint = (
                " You applied the rules one after another, so a symbol written by one rule was "
                "rewritten again by the next: every symbol must be replaced at the same time, "
                "from the old string."
            )
        return CheckResult(
            False, f"rewriting {string!r} with {rules}: expected {expected!r}, got {got!r}.{hint}"
        )
    return CheckResult(True, f"your rewriting step matches on {cases} grammars and strings.")


def check_turtle_end(fn: Callable, cases: int = 25, seed: int = 0) -> CheckResult:
    """Compare ``fn(string, angle_degrees) -> (x, y)``, where a 2D turtle ends, with the core.

    The strings use ``F`` (forward one unit), ``+`` (turn left), ``-`` (turn right),
    ``[`` and ``]``; the turtle starts at (0, 0) heading along +y.
    """
    cases, rng = check_arguments(fn, cases, seed)
    fixed = [("F", 90.0), ("F+F", 90.0), ("F-F", 90.0), ("F[+F]F", 45.0)]
    for case in range(cases):
        if case < len(fixed):
            string, angle = fixed[case]
        else:
            angle = float(rng.choice([30.0, 45.0, 60.0, 90.0, 25.7]))
            string = "".join(rng.choice(list("FF+-"), int(rng.integers(1, 14))))
            if rng.random() < 0.5:
                cut = int(rng.integers(0, len(string) + 1))
                string = (
                    string[:cut] + "[" + "".join(rng.choice(list("F+-"), 4)) + "]" + string[cut:]
                )
        got, failure = _call(fn, string, angle)
        if failure is not None:
            return failure
        try:
            got = np.asarray(got, dtype=float).reshape(2)
        except (TypeError, ValueError):
            return CheckResult(False, f"return the end point as (x, y); got {got!r}")
        drawing = turtle(string + "F", angle, degrees=True, dims=2)  # the start of one more step
        expected = drawing.segments[-1, 0]
        if not np.allclose(got, expected, atol=1e-9):
            hint = ""
            if np.allclose(
                got,
                turtle(
                    string.replace("+", "x").replace("-", "+").replace("x", "-") + "F",
                    angle,
                    degrees=True,
                    dims=2,
                ).segments[-1, 0],
                atol=1e-9,
            ):
                hint = " Your turns go the wrong way: + turns left (counter-clockwise)."
            return CheckResult(
                False,
                f"{string!r} at {angle:g} degrees should end at "
                f"({expected[0]:.4f}, {expected[1]:.4f}); you end at "
                f"({got[0]:.4f}, {got[1]:.4f}).{hint}",
            )
    return CheckResult(True, f"your turtle ends in the right place for {cases} strings.")
