"""The principles checkers accept a correct answer and explain a wrong one."""

import numpy as np

from sandbox.principles import ease, ease_derivative
from sandbox.exercises.principles import check_smoothstep, check_squash_scales
from sandbox.principles import squash_stretch


def test_correct_smoothstep_passes():
    result = check_smoothstep(lambda x: ease("smoothstep", x),
                              lambda x: ease_derivative("smoothstep", x))
    assert result.passed and "at rest" in result.message


def test_linear_timing_is_named():
    result = check_smoothstep(lambda x: x, lambda x: np.ones_like(x))
    assert not result.passed and "linear timing" in result.message


def test_wrong_derivative_at_the_ends_gets_the_slow_in_hint():
    result = check_smoothstep(lambda x: 3 * x**2 - 2 * x**3, lambda x: 6 * x * (1 - x) + 0.1)
    assert not result.passed and "0 at both ends" in result.message


def test_shapes_and_exceptions_are_explained():
    assert "shape" in check_smoothstep(lambda x: 0.5, lambda x: x).message
    raising = check_smoothstep(lambda x: 1 / 0, lambda x: x)
    assert not raising.passed and "ZeroDivisionError" in raising.message


def test_correct_squash_scales_pass_and_agree_with_the_core():
    def scales(k):
        return np.column_stack([k**-0.5, k, k**-0.5])

    assert check_squash_scales(scales).passed
    # the checker's expected scales are the core's: a stretch k along y at some speed
    core, _ = squash_stretch([[0.0, 3.0, 0.0]], gain=0.4, max_stretch=2.5)
    np.testing.assert_allclose(core[0], scales(np.array([core[0, 1]]))[0], rtol=1e-15)


def test_volume_changes_and_wrong_axes_are_explained():
    grows = check_squash_scales(lambda k: np.column_stack([np.ones_like(k), k, np.ones_like(k)]))
    assert not grows.passed and "volume" in grows.message
    wrong_axis = check_squash_scales(lambda k: np.column_stack([k, k**-0.5, k**-0.5]))
    assert not wrong_axis.passed and "along y" in wrong_axis.message
    transposed = check_squash_scales(lambda k: (k**-0.5, k, k**-0.5))
    assert not transposed.passed and "shape" in transposed.message
