"""Every exercise checker refuses a run that would compare nothing, and checks its arguments.

A checker called with ``cases=0`` used to report PASSED for any function; two crashed for
small sample counts. Here every checker is driven through the same bad arguments.
"""

import inspect

import numpy as np
import pytest

from sandbox import exercises
from sandbox.principles import ease, ease_derivative
from sandbox.exercises import checking
from sandbox.exercises.checking import MAX_CASES, call_student
from sandbox.keyframing import hermite_segment
from sandbox.rotations import quat_multiply

CHECKERS_WITH_CASES = sorted(
    name for name in exercises.__all__
    if name.startswith("check_") and "cases" in inspect.signature(getattr(exercises, name)).parameters
)


def wrong(*args):
    """An answer that is wrong for every exercise (and of no exercise's shape)."""
    return 12345.0


def test_the_table_holds_every_checker_with_cases():
    # all 26 checkers but smoothstep (``samples``, tested below), the cell rule (which
    # always runs its 18 cases) and the composition-order question (a letter, no cases)
    others = {"check_smoothstep", "check_cell_rule", "check_composition_order"}
    assert sorted(set(exercises.__all__) - others - {"CheckResult"}) == CHECKERS_WITH_CASES
    assert len(CHECKERS_WITH_CASES) == 23


@pytest.mark.parametrize("name", CHECKERS_WITH_CASES)
@pytest.mark.parametrize("cases", [0, -1])
def test_a_run_with_no_cases_is_refused(name, cases):
    with pytest.raises(ValueError, match=r"`cases` must be an integer >= 1; got -?\d"):
        getattr(exercises, name)(wrong, cases=cases)


@pytest.mark.parametrize("name", CHECKERS_WITH_CASES)
@pytest.mark.parametrize("cases", [2.0, True, "3", None, 1 + 0j])
def test_cases_must_be_an_integer(name, cases):
    with pytest.raises(ValueError, match="`cases` must be an integer"):
        getattr(exercises, name)(wrong, cases=cases)


@pytest.mark.parametrize("name", CHECKERS_WITH_CASES)
def test_cases_have_a_documented_limit(name, monkeypatch):
    with pytest.raises(ValueError, match=r"`cases` = 10,001 exceeds the limit 10,000; raise "
                                         r"sandbox.exercises.checking.MAX_CASES"):
        getattr(exercises, name)(wrong, cases=MAX_CASES + 1)
    monkeypatch.setattr(checking, "MAX_CASES", 1)
    with pytest.raises(ValueError, match="limit 1;"):
        getattr(exercises, name)(wrong, cases=2)


@pytest.mark.parametrize("name", CHECKERS_WITH_CASES)
@pytest.mark.parametrize("seed", [-1, 0.5, "0", None])
def test_the_seed_must_be_a_generator_or_a_non_negative_integer(name, seed):
    with pytest.raises(ValueError, match="`seed` must be a numpy Generator or a non-negative"):
        getattr(exercises, name)(wrong, cases=1, seed=seed)


@pytest.mark.parametrize("name", CHECKERS_WITH_CASES + ["check_cell_rule", "check_smoothstep"])
@pytest.mark.parametrize("fn", [3.0, None, "my_function"])
def test_something_that_is_not_a_function_is_refused(name, fn):
    first, more = ("value", (wrong,)) if name == "check_smoothstep" else ("fn", ())
    with pytest.raises(TypeError, match=f"`{first}` must be your function"):
        getattr(exercises, name)(fn, *more)


@pytest.mark.parametrize("name", CHECKERS_WITH_CASES)
def test_one_case_is_enough_to_fail_a_wrong_answer(name):
    assert not getattr(exercises, name)(wrong, cases=1).passed
    assert not exercises.check_smoothstep(wrong, wrong, samples=3).passed


def test_one_case_is_enough_to_pass_a_right_answer():
    assert exercises.check_quat_multiply(quat_multiply, cases=1).passed
    assert exercises.check_hermite_segment(hermite_segment, cases=1).passed
    assert exercises.check_smoothstep(lambda x: ease("smoothstep", x),
                                      lambda x: ease_derivative("smoothstep", x), samples=3).passed


def test_the_seed_may_be_a_generator():
    seeded = exercises.check_hermite_segment(hermite_segment, cases=3, seed=7)
    generated = exercises.check_hermite_segment(hermite_segment, cases=3,
                                                seed=np.random.default_rng(7))
    assert seeded.passed and generated.passed


@pytest.mark.parametrize("cases", [1, 2, 3, 4])
def test_squash_scales_runs_for_small_counts_and_compares_that_many(cases):
    seen = []

    def scales(k):
        seen.append(np.array(k))
        return np.column_stack([k**-0.5, k, k**-0.5])

    result = exercises.check_squash_scales(scales, cases=cases)
    assert result.passed and f"on {cases} stretch factors" in result.message
    assert seen[0].shape == (cases,)
    np.testing.assert_array_equal(seen[0][:3], [1.0, 2.0, 0.5][:cases])


@pytest.mark.parametrize("samples", [0, 1, 2])
def test_smoothstep_needs_its_three_fixed_samples(samples):
    with pytest.raises(ValueError, match=r"`samples` must be an integer >= 3"):
        exercises.check_smoothstep(lambda x: x, lambda x: x, samples=samples)
    with pytest.raises(ValueError, match=r"`samples` must be an integer"):
        exercises.check_smoothstep(lambda x: x, lambda x: x, samples=3.0)
    with pytest.raises(ValueError, match="`seed`"):
        exercises.check_smoothstep(lambda x: x, lambda x: x, seed=-2)


def test_smoothstep_checks_its_second_function():
    with pytest.raises(TypeError, match="`derivative` must be your function"):
        exercises.check_smoothstep(lambda x: x, 2.0)


def test_a_complex_answer_is_not_read_as_its_real_part():
    got, failure = call_student(lambda: np.array([1.0 + 1e-3j]))
    assert got is None and not failure.passed and "complex" in failure.message
    result = exercises.check_hermite_segment(lambda *a: hermite_segment(*a) + 0j, cases=1)
    assert not result.passed and "complex" in result.message
