"""Checkers for the cellular-automata chapter's exercises.

Taught in: chapters/12_cellular_automata.ipynb
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..automata.life import Rule, neighbour_counts, parse_rule
from .checking import CheckResult, call_student, check_arguments, check_function

__all__ = ["check_cell_rule", "check_neighbour_counts"]


def check_cell_rule(fn: Callable, rule: str | Rule = "B3/S23") -> CheckResult:
    """Compare ``fn(alive, neighbours) -> bool`` with ``rule`` for one cell.

    ``alive`` is a bool, ``neighbours`` an int from 0 to 8; all 18 cases are tried.
    """
    check_function("fn", fn)
    r = parse_rule(rule)
    for alive in (False, True):
        for n in range(9):
            try:
                got = fn(alive, n)
            except Exception as exc:  # a student's bug must not end the lesson
                return CheckResult(
                    False,
                    f"your function raised {type(exc).__name__}: {exc} "
                    f"(alive={alive}, neighbours={n})",
                )
            try:
                got = bool(got)
            except Exception:  # noqa: BLE001 - an array or other odd value
                return CheckResult(False, f"return True or False; got {got!r}")
            expected = bool(r.next_state(alive, n))
            if got != expected:
                state = "A live" if alive else "A dead"
                verdict = {True: "be alive", False: "be dead"}
                return CheckResult(
                    False,
                    f"{state} cell with {n} live neighbours should "
                    f"{verdict[expected]} next under {r}; your function says "
                    f"{'alive' if got else 'dead'}.",
                )
    return CheckResult(True, f"your rule matches {r} in all 18 cases (2 states x 0-8 neighbours).")


def check_neighbour_counts(fn: Callable, cases: int = 20, seed: int = 0) -> CheckResult:
    """Compare ``fn(board) -> counts`` (dead cells outside the board) with the core.

    ``board`` is a boolean array (h, w); the result must have the same shape, each entry
    the number of live cells among the 8 around it.
    """
    cases, rng = check_arguments(fn, cases, seed)
    for case in range(cases):
        shape = (int(rng.integers(3, 12)), int(rng.integers(3, 12)))
        board = rng.random(shape) < 0.45
        got, failure = call_student(fn, board.copy())
        if failure is not None:
            return failure
        expected = neighbour_counts(board, "dead")
        if got.shape != expected.shape:
            return CheckResult(
                False, f"return one count per cell, shape {expected.shape}; got shape {got.shape}"
            )
        bad = np.argwhere(got != expected)
        if bad.size:
            i, j = (int(v) for v in bad[0])
            hint = ""
            if np.array_equal(got, neighbour_counts(board, "torus")):
                hint = (
                    " Your counts wrap around the edges (np.roll does):"
                    " pad the board with dead cells first."
                )
            elif np.array_equal(got, expected + board):
                hint = " You count the cell itself too: leave out the offset (0, 0)."
            return CheckResult(
                False,
                f"case {case} ({shape[0]}x{shape[1]} board): cell ({i}, {j}) has "
                f"{int(expected[i, j])} live neighbours; you count {got[i, j]:g}.{hint}",
            )
    return CheckResult(True, f"your neighbour counts match on {cases} random boards.")
