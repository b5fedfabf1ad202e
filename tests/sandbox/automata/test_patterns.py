"""Tests for sandbox.automata.patterns: the library patterns against their pictures and
their RLE, placing a pattern on a board, and bad input."""

import numpy as np
import pytest

from sandbox.automata import parse_rle, parse_rule, pattern, PATTERNS, place


def picture(rows):
    return np.array([[ch == "O" for ch in row] for row in rows], dtype=bool)


def test_library_patterns_match_their_pictures():
    assert np.array_equal(pattern("glider"), picture([".O.", "..O", "OOO"]))
    assert np.array_equal(pattern("toad"), picture([".OOO", "OOO."]))
    assert np.array_equal(pattern("beacon"), picture(["OO..", "OO..", "..OO", "..OO"]))
    assert np.array_equal(pattern("pentadecathlon"), picture(["..O....O..", "OO.OOOO.OO", "..O....O.."]))
    assert np.array_equal(pattern("r-pentomino"), picture([".OO", "OO.", ".O."]))
    assert np.array_equal(pattern("acorn"), picture([".O.....", "...O...", "OO..OOO"]))
    assert np.array_equal(pattern("diehard"), picture(["......O.", "OO......", ".O...OOO"]))
    gun = picture([
        "........................O...........",
        "......................O.O...........",
        "............OO......OO............OO",
        "...........O...O....OO............OO",
        "OO........O.....O...OO..............",
        "OO........O...O.OO....O.O...........",
        "..........O.....O.......O...........",
        "...........O...O....................",
        "............OO......................",
    ])
    assert np.array_equal(pattern("Gosper glider gun"), gun)
    pulsar = pattern("pulsar")
    assert pulsar.sum() == 48 and np.array_equal(pulsar, pulsar.T) and np.array_equal(pulsar, pulsar[::-1])
    for name, text in PATTERNS.items():
        board, info = parse_rle(text, metadata=True)
        assert info["rule"] == parse_rule("B3/S23") and info["name"]
        assert board[0].any() and board[-1].any() and board[:, 0].any() and board[:, -1].any(), name


def test_place_centres_or_puts_the_pattern_at_a_corner_and_leaves_the_rest_dead():
    glider = pattern("glider")
    board = place(glider, (9, 11))
    rows, cols = np.nonzero(board)
    assert board.shape == (9, 11) and int(board.sum()) == int(glider.sum())
    np.testing.assert_array_equal(board[3:6, 4:7], glider)  # the middle
    assert rows.min() == 3 and cols.min() == 4
    at = place(glider, (9, 11), at=(0, 8))
    np.testing.assert_array_equal(at[0:3, 8:11], glider)
    assert int(at.sum()) == int(glider.sum())


def test_pattern_names_are_read_in_any_case():
    np.testing.assert_array_equal(pattern("Gosper Glider Gun"), pattern("gosper glider gun"))


def test_bad_patterns_and_places_are_refused():
    with pytest.raises(ValueError, match="does not fit"):
        place(pattern("gosper glider gun"), (10, 10))
    with pytest.raises(ValueError, match="must be one of 'glider'"):
        pattern("spaceship")
    with pytest.raises(ValueError, match="pattern name"):
        pattern(3)
