"""Bad input and resource guards of sandbox.automata.life, sandbox.automata._bitpacked and sandbox.automata.patterns:
limits that cannot be switched off or bypassed, work bounded before it starts, every argument
checked at the public entry with a message that names it."""

import re
import warnings

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from memory_use import refusal_peak

import sandbox.automata.life as life
from sandbox.automata import (
    check_board, history, neighbour_counts, period, Rule, run, settled_at, step,
)
from sandbox.automata._bitpacked import (
    GENERATION_COST,
    PackedLife,
    check_updates,
    compile_rule,
    pack_board,
    popcount,
    unpack_board,
)
from sandbox.automata import pattern, place

BLINKER = np.zeros((6, 6), bool)
BLINKER[2, 1:4] = True




# -- guards that could be bypassed or came too late ------------------------------------------------
@pytest.mark.parametrize("limit", [float("nan"), float("inf"), -1.0, np.float64("nan"), "1e9", True, 1j])
@pytest.mark.parametrize("entry", [
    lambda limit: run(BLINKER, 10**9, max_updates=limit),
    lambda limit: period(BLINKER, max_period=10**9, max_updates=limit),
    lambda limit: PackedLife(BLINKER, {3}, {2, 3}, "dead").step(10**9, max_updates=limit),
])
def test_a_work_limit_cannot_be_switched_off(entry, limit):
    with pytest.raises(ValueError, match="`max_updates` must be a finite number >= 0"):
        entry(limit)


@pytest.mark.parametrize("entry, words", [
    (lambda: run(np.zeros((1, 1), bool), 4 * 10**10), "pass max_updates="),
    (lambda: run(np.zeros((1, 1), bool), 4 * 10**10, population=True), "pass max_updates="),
    (lambda: history(np.zeros((1, 1), bool), 10**7), "store fewer generations"),
    (lambda: period(BLINKER, max_period=10**7), "smaller `max_period`"),
    (lambda: PackedLife(BLINKER, {3}, {2, 3}, "dead").step(10**9), "pass max_updates="),
])
def test_work_is_bounded_before_it_starts_even_on_tiny_boards(entry, words):
    """A generation costs at least GENERATION_COST updates, so a tiny board cannot be stepped
    for ever; the refusal comes before anything is allocated (a population array of 4e10
    counts would be 320 GB)."""
    peak, info = refusal_peak(entry)
    assert words in str(info.value)
    assert peak < 2_000_000


def test_settled_at_bounds_its_comparisons():
    """max_period * len(population) comparisons: a long history with repeats=0 is refused."""
    with pytest.raises(ValueError, match=r"1e\+12 comparisons, more than MAX_UPDATES.*smaller `max_period`"):
        settled_at(np.arange(10**6), max_period=10**6, repeats=0)
    assert settled_at(np.r_[np.arange(50), np.zeros(10**4)], max_period=10**4) == 50


def test_the_work_model_charges_a_minimum_per_generation():
    assert check_updates(100, (100, 100)) == 1e6  # 100 x 100 boards: exactly generations * cells
    assert check_updates(100, (2, 3)) == 100 * GENERATION_COST
    with pytest.raises(ValueError, match=r"1e\+06 cell updates \(a generation counts as at least 10,000\)"):
        check_updates(100, (2, 3), 1e5)
    assert run(BLINKER, 100, max_updates=100 * GENERATION_COST).sum() == 3
    assert period(BLINKER, max_period=2, max_updates=2 * GENERATION_COST) == 2
    with pytest.raises(ValueError, match="smaller `max_period`"):  # the whole search is charged first
        period(BLINKER, max_period=3, max_updates=2 * GENERATION_COST)


def test_place_refuses_a_huge_board_before_allocating_it():
    peak, info = refusal_peak(lambda: place(pattern("glider"), shape=(100_000, 100_000)))
    assert "MAX_CELLS" in str(info.value) and "`shape`" in str(info.value)
    assert peak < 1_000_000


@given(generations=st.integers(0, 40), rows=st.integers(1, 12), columns=st.integers(1, 70))
@example(generations=0, rows=1, columns=1)
def test_period_agrees_with_stepping_the_board(generations, rows, columns):
    """The packed comparison of period() against the plain rule: the first return to the start."""
    board = np.random.default_rng(rows * 100 + columns).random((rows, columns)) < 0.4
    found = period(board, boundary="torus", max_period=max(generations, 1))
    current, expected = board, None
    for p in range(1, max(generations, 1) + 1):
        current = life.reference_step(current, boundary="torus")
        if np.array_equal(current, board):
            expected = p
            break
    assert found == expected


# -- complex and other non-real numbers ------------------------------------------------------------
@pytest.mark.parametrize("entry, name", [
    (lambda: check_board(np.ones((3, 3)) * (1 + 0j)), "board"),
    (lambda: step(np.ones((3, 3)) * (1 + 1j)), "board"),
    (lambda: Rule({3}, {2, 3}).next_state(BLINKER, np.zeros((6, 6)) + 2j), "neighbours"),
    (lambda: Rule({3}, {2, 3}).next_state(np.ones(3) * 1j, np.zeros(3, int)), "alive"),
    (lambda: run(BLINKER, 3, max_updates=1e6 + 0j), "max_updates"),
    (lambda: settled_at(np.array([1, 2, 2, 2, 2]) + 0j), "population"),
    (lambda: Rule({3 + 0j}, {2}), "birth"),
    (lambda: place(pattern("glider"), (8 + 0j, 8)), "shape[0]"),
    (lambda: place(pattern("glider"), (8, 8), at=(np.complex128(1), 1)), "at[0]"),
])
def test_complex_input_is_refused_not_reduced_to_its_real_part(entry, name):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ComplexWarning would mean the real part was taken
        with pytest.raises(ValueError, match=re.escape(f"`{name}`")):
            entry()


# -- arguments checked at the public entry, messages naming the parameter ---------------------------
@pytest.mark.parametrize("entry, name", [
    (lambda: check_board([[0, 1], [1]]), "board"),
    (lambda: step(BLINKER, boundary=np.array(["dead", "torus"])), "boundary"),
    (lambda: neighbour_counts(BLINKER, boundary=None), "boundary"),
    (lambda: run(BLINKER, 3, population=np.array([1, 2])), "population"),
    (lambda: run(BLINKER, 3, population="yes"), "population"),
    (lambda: period(BLINKER, max_period=2.0), "max_period"),
    (lambda: period(BLINKER, max_period=True), "max_period"),
    (lambda: period(BLINKER, max_period=float("nan")), "max_period"),
    (lambda: settled_at([[1, 2], [3]]), "population"),
    (lambda: settled_at([1, 2, 3], max_period=2.5), "max_period"),
    (lambda: settled_at([1, 2, 3], repeats=-1), "repeats"),
    (lambda: settled_at([1, 2, float("nan")]), "population"),
    (lambda: settled_at(np.array(["5", "4", "4"])), "population"),
    (lambda: Rule(frozenset({9}), frozenset()), "birth"),
    (lambda: Rule(frozenset({3}), 3), "survival"),
    (lambda: Rule({3}, {True}), "survival"),
    (lambda: Rule({3}, {2}).next_state(np.ones((2, 3)), np.ones((4, 5), int)), "neighbours"),
    (lambda: Rule({3}, {2}).next_state([1], [2.5]), "neighbours"),
    (lambda: Rule({3}, {2}).next_state([2], [3]), "alive"),
    (lambda: pack_board([[1, 0], [1]]), "board"),
    (lambda: pack_board(np.zeros(5)), "board"),
    (lambda: unpack_board(pack_board(BLINKER), 65), "width"),
    (lambda: unpack_board(pack_board(BLINKER), 6.0), "width"),
    (lambda: unpack_board(np.zeros(3, np.uint64), 6), "words"),
    (lambda: popcount(np.ones(3)), "words"),
    (lambda: popcount(np.array([-5])), "words"),
    (lambda: compile_rule({3}, "23"), "survival"),
    (lambda: compile_rule(3, {2, 3}), "birth"),
    (lambda: PackedLife([[1, 0]], {3}, {2, 3}, "wrap"), "boundary"),
    (lambda: PackedLife([[1, 0], [1]], {3}, {2, 3}, "dead"), "board"),
    (lambda: PackedLife(BLINKER, {3}, {2, 3}, "dead").step(2.0), "generations"),
    (lambda: PackedLife(BLINKER, {3}, {2, 3}, "dead").step(2, population=[0, 0]), "population"),
    (lambda: PackedLife(BLINKER, {3}, {2, 3}, "dead").step(2, population=np.zeros(3)), "population"),
    (lambda: pattern(["glider"]), "name"),
    (lambda: place(pattern("glider"), shape=(8.5, 8)), "shape[0]"),
    (lambda: place(pattern("glider"), shape=(float("nan"), 8)), "shape[0]"),
    (lambda: place(pattern("glider"), shape=8), "shape"),
    (lambda: place(pattern("glider"), shape=(8, 8, 8)), "shape"),
    (lambda: place(pattern("glider"), shape=(8, 8), at=(1.5, 1)), "at[0]"),
    (lambda: place(pattern("glider"), shape=(8, 8), at=(1, True)), "at[1]"),
    (lambda: place(pattern("glider"), shape=(8, 8), at=1), "at"),
    (lambda: place([[1, 0], [1]], shape=(8, 8)), "cells"),
])
def test_bad_arguments_are_refused_naming_the_parameter(entry, name):
    with pytest.raises(ValueError) as info:
        entry()
    assert f"`{name}`" in str(info.value), str(info.value)


def test_rules_accept_any_collection_of_counts_and_store_frozensets():
    rule = Rule([3, np.int64(6)], range(2, 4))
    assert rule == Rule(frozenset({3, 6}), frozenset({2, 3})) and str(rule) == "B36/S23"
    assert isinstance(rule.birth, frozenset) and hash(rule) == hash(life.parse_rule("B36/S23"))
    np.testing.assert_array_equal(rule.next_state([[1, 0, 0]], [[2, 3, 6]]), [[True, True, True]])


def test_the_checked_engine_still_matches_the_reference():
    board = np.random.default_rng(7).random((9, 70)) < 0.35
    engine = PackedLife(board.astype(int), [3], [2, 3], "torus")  # 0/1 numbers and lists accepted
    counts = np.zeros(3, np.int64)
    engine.step(3, counts)
    expected = board
    for _ in range(3):
        expected = life.reference_step(expected, boundary="torus")
    np.testing.assert_array_equal(engine.board, expected)
    assert counts[-1] == expected.sum() == popcount(engine.words)
    np.testing.assert_array_equal(unpack_board(engine.words, 70), expected)
