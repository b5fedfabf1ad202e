"""What every function checker of ``sandbox.exercises`` promises a student, asserted once.

Each chapter's checker tests call these with their own (checker, right answer) pairs:
NaN or infinity is named, a wrong shape says what to return, something that is not a function
is refused by name, the case count and seed are checked, and a student's function that writes
into its arguments still passes.
"""

import numpy as np
import pytest


def assert_nan_or_infinity_is_named(checker, right, bad):
    with np.errstate(invalid="ignore"):  # the student's inf * 0
        result = checker(lambda *a: np.asarray(right(*a), dtype=float) * bad)
    assert not result.passed and "NaN or infinity" in result.message, result.message


def assert_the_shape_message_says_what_to_return(checker):
    message = checker(lambda *a: np.zeros(5)).message
    assert "your function must return" in message and "got shape (5,)" in message


def assert_a_non_function_is_refused_by_name(checker, fn):
    with pytest.raises(TypeError, match="`fn` must be your function"):
        checker(fn)


def assert_the_case_count_and_seed_are_checked(checker, right):
    with pytest.raises(ValueError, match="`cases` must be an integer >= 1"):
        checker(right, cases=0)
    with pytest.raises(ValueError, match="`seed`"):
        checker(right, seed=-1)
    assert checker(right, cases=1, seed=np.random.default_rng(4)).passed


def assert_inputs_written_into_do_not_matter(checker, right):
    """A student's function that writes into its arguments still passes: each call gets copies."""
    def scribbles(*args):
        out = np.array(right(*args), copy=True)
        for a in args:
            if isinstance(a, np.ndarray):
                a[...] = 0.0
        return out
    assert checker(scribbles).passed
