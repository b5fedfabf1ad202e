"""The cellular-automata checkers accept correct answers and explain wrong ones."""

import numpy as np

from sandbox.exercises.life import check_cell_rule, check_neighbour_counts


def conway(alive, n):
    return n == 3 or (alive and n == 2)


def test_correct_rule_passes_and_wrong_rules_are_explained():
    assert check_cell_rule(conway).passed
    assert check_cell_rule(lambda alive, n: n in (2, 3) if alive else n in (3, 6), "B36/S23").passed
    result = check_cell_rule(lambda alive, n: n in (2, 3))  # forgets that a dead cell needs 3
    assert not result.passed and "A dead cell with 2 live neighbours should be dead" in result.message
    result = check_cell_rule(lambda alive, n: n == 3 or (alive and n in (2, 3, 4)))
    assert not result.passed and "A live cell with 4" in result.message and "B3/S23" in result.message
    assert "ZeroDivisionError" in check_cell_rule(lambda alive, n: 1 / 0).message
    assert "True or False" in check_cell_rule(lambda alive, n: np.zeros(2)).message


def padded_counts(board):
    b = np.pad(board.astype(int), 1)
    return sum(np.roll(np.roll(b, i, 0), j, 1) for i in (-1, 0, 1) for j in (-1, 0, 1)
               if (i, j) != (0, 0))[1:-1, 1:-1]


def test_neighbour_counts_pass_and_common_mistakes_get_hints():
    assert check_neighbour_counts(padded_counts).passed
    wrapped = lambda b: sum(np.roll(np.roll(b.astype(int), i, 0), j, 1)  # noqa: E731
                            for i in (-1, 0, 1) for j in (-1, 0, 1) if (i, j) != (0, 0))
    result = check_neighbour_counts(wrapped)
    assert not result.passed and "wrap around the edges" in result.message
    result = check_neighbour_counts(lambda b: padded_counts(b) + b)
    assert not result.passed and "the cell itself" in result.message
    assert "shape" in check_neighbour_counts(lambda b: np.zeros(3)).message
