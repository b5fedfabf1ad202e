"""The motion-control checkers accept a correct answer and explain a wrong one."""

import numpy as np

from sandbox.exercises.motion import check_chord_table, check_u_of_s


def chord_table(points):
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])


def slow_u_of_s(u_nodes, s_nodes, s):
    """An obvious per-value search, written independently of the core."""
    out = []
    for value in s:
        i = 0
        while i < len(s_nodes) - 2 and s_nodes[i + 1] < value:
            i += 1
        w = (value - s_nodes[i]) / (s_nodes[i + 1] - s_nodes[i])
        out.append(u_nodes[i] + w * (u_nodes[i + 1] - u_nodes[i]))
    return np.array(out)


def test_correct_answers_pass():
    assert check_chord_table(chord_table).passed
    assert check_u_of_s(slow_u_of_s).passed
    assert check_u_of_s(lambda u, s_nodes, s: np.interp(s, s_nodes, u)).passed


def test_a_table_without_the_leading_zero_fails():
    result = check_chord_table(lambda p: np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
    assert not result.passed and "shape" in result.message
    shifted = check_chord_table(lambda p: chord_table(p) + 1.0)
    assert not shifted.passed and "starts at s = 0" in shifted.message


def test_an_unclipped_search_is_caught_at_the_end_of_the_table():
    def unclipped(u_nodes, s_nodes, s):
        i = np.searchsorted(s_nodes, s, side="right") - 1  # s = length gives the last entry
        i = np.minimum(i, len(s_nodes) - 1)
        j = np.minimum(i + 1, len(s_nodes) - 1)            # ... so the interval is empty
        w = np.divide(s - s_nodes[i], s_nodes[j] - s_nodes[i], out=np.full(s.shape, np.nan),
                      where=j > i)
        return u_nodes[i] + w * (u_nodes[j] - u_nodes[i])

    result = check_u_of_s(unclipped)
    assert not result.passed and "the total length" in result.message


def test_nearest_entry_without_interpolation_fails():
    def nearest_entry(u, s_nodes, s):
        return u[np.clip(np.searchsorted(s_nodes, s), 0, len(u) - 1)]

    result = check_u_of_s(nearest_entry)
    assert not result.passed and "expected" in result.message
