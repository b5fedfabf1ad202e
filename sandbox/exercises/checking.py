"""The result every exercise checker returns, and the checks and comparison they share."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import check_int, check_rng

# The chapters' API is the result type; the helpers below are for the checkers of this package.
__all__ = ["CheckResult"]

MAX_CASES = 10_000
"""Most cases a checker runs in one call; raise it (``sandbox.exercises.checking.MAX_CASES``)
on purpose."""


@dataclass(frozen=True)
class CheckResult:
    """Outcome of a checker: ``passed`` and a message for the student.

    It prints as its message, so a notebook cell ending in a check shows the verdict.
    """

    passed: bool
    message: str

    def __bool__(self) -> bool:
        return self.passed

    def __repr__(self) -> str:
        return ("PASSED: " if self.passed else "NOT YET: ") + self.message


def check_function(name: str, fn: object) -> None:
    """Refuse a student's "function" that cannot be called (a number, say)."""
    if not callable(fn):
        raise TypeError(f"`{name}` must be your function (callable); got {type(fn).__name__}")


def check_cases(name: str, cases: object, low: int = 1) -> int:
    """The number of cases to run: an integer >= ``low`` (a checker that compares nothing
    must not pass) and at most :data:`MAX_CASES`."""
    return check_int(
        name,
        cases,
        low=low,
        high=MAX_CASES,
        hint="; raise sandbox.exercises.checking.MAX_CASES to allow more",
    )


def check_arguments(
    fn: object,
    cases: object,
    seed: object,
    low: int = 1,
    fn_name: str = "fn",
    cases_name: str = "cases",
):
    """The shared entry checks of a checker: (cases, a Generator from ``seed``)."""
    check_function(fn_name, fn)
    return check_cases(cases_name, cases, low), check_rng("seed", seed)


def call_student(fn, *args):
    """Call the student's function; turn an exception into a readable failure."""
    try:
        raw = np.asarray(fn(*args))
        if raw.dtype.kind == "c":
            return None, CheckResult(
                False, "your function returned complex numbers; the answer is real"
            )
        return raw.astype(float), None
    except Exception as exc:  # a student's bug must not end the lesson
        return None, CheckResult(False, f"your function raised {type(exc).__name__}: {exc}")


def first_difference(
    got: np.ndarray, expected: np.ndarray, rtol: float = 1e-8, atol: float = 1e-10
):
    """Index of the first entry where two arrays differ beyond tolerance, or None."""
    if got.shape != expected.shape:
        return "shape"
    bad = ~np.isclose(got, expected, rtol=rtol, atol=atol)
    if not bad.any():
        return None
    return tuple(int(i) for i in np.argwhere(bad)[0])
