"""The facial-animation exercise checker accepts a right blend and explains wrong ones."""

import numpy as np

from sandbox.exercises.face import check_blend


def right(neutral, fields, weights):
    out = neutral.copy()
    for k, w in weights.items():
        out += w * fields[k]
    return out


def test_right_blend_passes():
    result = check_blend(right)
    assert result.passed, result.message


def test_per_vertex_loop_passes_too():
    def loop(neutral, fields, weights):
        out = np.array(neutral)
        for i in range(len(out)):
            for k, w in weights.items():
                out[i] += w * fields[k][i]
        return out
    assert check_blend(loop, cases=3).passed


def test_displacement_only_is_explained():
    result = check_blend(lambda n, f, w: right(n, f, w) - n)
    assert not result.passed and "neutral" in result.message


def test_unweighted_fields_are_explained():
    result = check_blend(lambda n, f, w: n + sum((f[k] for k in w), np.zeros_like(n)))
    assert not result.passed and "intensity" in result.message


def test_wrong_shape_and_exceptions_are_reported():
    assert "shape" in check_blend(lambda n, f, w: n[:, :2]).message
    result = check_blend(lambda n, f, w: 1 / 0)
    assert not result.passed and "ZeroDivisionError" in result.message
