"""Tests for sandbox.automata.life: known patterns and what they do, rules, populations,
periods, and bad input. (The bit-packed engine is tested against the readable
``reference_step`` in test_bitpacked.py; the pattern library in test_patterns.py.)"""

import numpy as np
import pytest
from scipy import ndimage

import sandbox.automata.life as life
from sandbox.automata import (
    history, neighbour_counts, parse_rule, Rule, RULES, run, settled_at, step,
)
from sandbox.automata import pattern, place


def random_rule(rng):
    return Rule(frozenset(np.flatnonzero(rng.random(9) < 0.35).tolist()),
                frozenset(np.flatnonzero(rng.random(9) < 0.35).tolist()))


def picture(rows):
    return np.array([[ch == "O" for ch in row] for row in rows], dtype=bool)


def period(board, limit, rule="B3/S23"):
    """Smallest p <= limit with run(board, p) == board (None if none)."""
    b = board
    for p in range(1, limit + 1):
        b = step(b, rule)
        if np.array_equal(b, board):
            return p
    return None


# -- (d) the fast engine against the oracle and the np.roll reference ---------------------------


# -- (a) known patterns -------------------------------------------------------------------------


def test_glider_moves_one_cell_diagonally_every_four_generations():
    board = place(pattern("glider"), (12, 12), at=(1, 1))
    for k in range(1, 4):
        moved = run(board, 4 * k)
        np.testing.assert_array_equal(moved, np.roll(board, (k, k), axis=(0, 1)))
    for g in (1, 2, 3):
        assert not np.array_equal(np.roll(board, (1, 1), axis=(0, 1)), run(board, g))
    torus = place(pattern("glider"), (8, 8))
    np.testing.assert_array_equal(run(torus, 32, boundary="torus"), torus)  # 8 moves of (1, 1)


@pytest.mark.parametrize("name, expected, size", [
    ("blinker", 2, 7), ("toad", 2, 8), ("beacon", 2, 8), ("pulsar", 3, 19), ("pentadecathlon", 15, 24),
])
def test_oscillator_periods(name, expected, size):
    board = place(pattern(name), (size, size + 4))
    assert period(board, 30) == expected


def test_diehard_vanishes_at_generation_130():
    _, pop = run(place(pattern("diehard"), (60, 60)), 135, population=True)
    assert pop[129] > 0 and pop[130] == 0 and not pop[130:].any()


def test_gosper_gun_emits_a_glider_every_30_generations():
    board = place(pattern("gosper glider gun"), (80, 80), at=(1, 1))
    frames = [board] + [None] * 6
    for k in range(1, 7):
        frames[k] = run(frames[k - 1], 30)
    gun_box = (slice(0, 10), slice(0, 39))  # the gun (rows 1-9); gliders leave below it
    _, pop = run(board, 180, population=True)
    for k in range(1, 7):
        np.testing.assert_array_equal(frames[k][gun_box], board[gun_box])  # the gun repeats
    assert [int(pop[30 * k]) for k in range(7)] == [36 + 5 * k for k in range(7)]
    # outside the gun, the board holds k separate gliders, each a 5-cell component
    outside = frames[5].copy()
    outside[gun_box] = False
    labels, count = ndimage.label(outside, np.ones((3, 3)))
    assert count == 5 and (ndimage.sum(outside, labels, range(1, count + 1)) == 5).all()


def test_r_pentomino_stabilises_after_1103_generations_at_116_cells():
    board = place(pattern("r-pentomino"), (720, 720))
    _, pop = run(board, 1250, population=True)
    assert pop[1103] == 116 and pop[1102] != 116
    assert settled_at(pop) == 1103 and (pop[1103:] == 116).all()


def _glider_shapes():
    g = pattern("glider")
    phases = [np.array(run(place(g, (7, 7)), k)) for k in range(4)]
    shapes = set()
    for p in phases:
        rows, cols = np.nonzero(p)
        box = p[rows.min():rows.max() + 1, cols.min():cols.max() + 1]
        for turn in range(4):
            shapes.add(np.rot90(box, turn).tobytes())
    return shapes


def test_acorn_stabilises_after_5206_generations_at_633_cells():
    """Acorn's 13 gliders fly 1300 cells by generation 5206. Instead of a 3000 x 3000 board
    (about 10 s), a 480 x 480 one with a glider sink: every 40 generations, clusters in a
    40-cell band along the edges must be gliders flying out (checked: one of the glider's
    16 phase/orientation shapes); they are counted and removed before reaching the edge.
    Gliders that left never interact again, so population = board + 5 * removed.
    About 0.5 s on an idle core (5,400 generations of 230,400 cells)."""
    shapes, band, chunk = _glider_shapes(), 40, 40
    board = place(pattern("acorn"), (480, 480))
    removed, populations = 0, [int(board.sum())]
    inner = np.zeros(board.shape, bool)
    inner[band:-band, band:-band] = True
    for _ in range(5400 // chunk):
        board, pop = run(board, chunk, population=True)
        populations.extend((pop[1:] + 5 * removed).tolist())
        if board[~inner].any():
            # cells within 2 of each other form one cluster: label the board grown by one cell
            labels, _ = ndimage.label(ndimage.binary_dilation(board, np.ones((3, 3))), np.ones((3, 3)))
            labels[~board] = 0
            for index, box in enumerate(ndimage.find_objects(labels), start=1):
                if box is None or inner[box][labels[box] == index].any():
                    continue  # gone, or still touching the inner region: leave it
                rows, cols = np.nonzero(labels[box] == index)
                cluster = labels[box][rows.min():rows.max() + 1, cols.min():cols.max() + 1] == index
                assert cluster.tobytes() in shapes, "debris that is not a glider reached the edge band"
                board[box][labels[box] == index] = False
                removed += 1
    pop = np.array(populations)
    assert removed == 13
    assert settled_at(pop) == 5206 and pop[5206] == 633


def test_rules_in_the_menu_and_their_properties():
    rng = np.random.default_rng(2)
    board = rng.random((40, 50)) < 0.45
    seeds = step(board, RULES["Seeds"])
    assert not (seeds & board).any()  # Seeds: no cell survives
    grown = step(board, "Life without Death")
    assert (grown | board).sum() == grown.sum()  # nothing dies
    for _ in range(5):  # Day & Night treats live and dead cells alike (on a torus)
        np.testing.assert_array_equal(step(~board, "B3678/S34678", "torus"),
                                      ~step(board, "B3678/S34678", "torus"))
        board = rng.random((40, 50)) < 0.45
    # HighLife's replicator makes copies of itself: after 12 generations, two of them
    replicator = picture(["..OOO", ".O..O", "O...O", "O..O.", "OOO.."])
    b = place(replicator, (40, 40))
    assert run(b, 12, "HighLife").sum() == 2 * replicator.sum()
    assert run(b, 12, "B3/S23").sum() != 2 * replicator.sum()


# -- (b) seeded properties ----------------------------------------------------------------------
def test_symmetries_of_the_rule():
    """Life-like rules are isotropic: stepping commutes with flips, transposes and, on a
    torus, with shifts."""
    rng = np.random.default_rng(4)
    for case in range(20):
        b = rng.random(tuple(int(v) for v in rng.integers(3, 60, 2))) < 0.4
        rule = random_rule(rng)
        for boundary in ("dead", "torus"):
            s = step(b, rule, boundary)
            np.testing.assert_array_equal(step(b.T, rule, boundary), s.T)
            np.testing.assert_array_equal(step(b[::-1, ::-1], rule, boundary), s[::-1, ::-1])
        shift = tuple(int(v) for v in rng.integers(-9, 9, 2))
        np.testing.assert_array_equal(step(np.roll(b, shift, (0, 1)), rule, "torus"),
                                      np.roll(step(b, rule, "torus"), shift, (0, 1)))


def test_run_population_and_history_agree_with_steps():
    rng = np.random.default_rng(9)
    b = rng.random((33, 70)) < 0.3
    final, pop = run(b, 12, "B36/S23", "torus", population=True)
    frames = history(b, 12, "B36/S23", "torus")
    assert frames.shape == (13, 33, 70) and pop.shape == (13,)
    np.testing.assert_array_equal(pop, frames.sum(axis=(1, 2)))
    np.testing.assert_array_equal(frames[-1], final)
    s = b
    for g in range(1, 13):
        s = step(s, "B36/S23", "torus")
        np.testing.assert_array_equal(frames[g], s)
    assert np.array_equal(run(b, 0), b) and run(b, 0) is not b


def test_inputs_are_not_modified_and_0_1_boards_are_accepted():
    b = np.zeros((5, 5), int)
    b[2, 1:4] = 1
    before = b.copy()
    out = step(b)
    assert out.dtype == bool and out[1:4, 2].all()
    np.testing.assert_array_equal(b, before)


def test_neighbour_counts_closed_form():
    full = np.ones((4, 5), bool)
    counts = neighbour_counts(full, "dead")
    assert counts[0, 0] == 3 and counts[0, 2] == 5 and counts[1, 1] == 8
    assert (neighbour_counts(full, "torus") == 8).all()


def test_settled_at():
    assert settled_at([1, 2, 3, 4, 5, 6, 6, 6, 6, 6]) == 5
    assert settled_at([9, 3, 4, 3, 4, 3, 4, 3, 4, 3, 4]) == 1
    assert settled_at(list(range(20))) is None


# -- rules --------------------------------------------------------------------------------------
@pytest.mark.parametrize("text, birth, survival", [
    ("B3/S23", {3}, {2, 3}), ("b36/s23", {3, 6}, {2, 3}), ("B2/S", {2}, set()),
    ("B3678/S34678", {3, 6, 7, 8}, {3, 4, 6, 7, 8}), ("S23/B3", {3}, {2, 3}), ("23/3", {3}, {2, 3}),
    ("B3S23", {3}, {2, 3}), (" HighLife ", {3, 6}, {2, 3}), ("B/S012345678", set(), set(range(9))),
])
def test_parse_rule(text, birth, survival):
    rule = parse_rule(text)
    assert rule.birth == birth and rule.survival == survival
    assert parse_rule(str(rule)) == rule


@pytest.mark.parametrize("text, words", [
    ("B39/S23", ["9 is not a neighbour count", "character 3", "0 to 8"]),
    ("B3/S2x", ["unexpected 'x'", "character 6"]),
    ("B3", ["survival part", "missing"]),
    ("S23", ["birth part", "missing"]),
    ("B3/B4", ["B part appears twice"]),
    ("", ["empty"]),
    ("Life?", ["unexpected 'L'"]),
])
def test_malformed_rules_say_what_and_where(text, words):
    with pytest.raises(ValueError) as info:
        parse_rule(text)
    for w in words:
        assert w in str(info.value), str(info.value)


def test_rule_notation_and_next_state():
    rule = parse_rule("B36/S23")
    assert str(rule) == rule.notation == "B36/S23"
    np.testing.assert_array_equal(rule.next_state([0, 0, 1, 1, 1], [3, 6, 2, 4, 3]), [1, 1, 1, 0, 1])
    with pytest.raises(ValueError, match="string such as 'B3/S23'"):
        parse_rule(23)


# -- guards and bad input -----------------------------------------------------------------------
def test_bad_boards_and_arguments():
    with pytest.raises(ValueError, match="2-D array"):
        step(np.zeros(5, bool))
    with pytest.raises(ValueError, match="2-D array"):
        step(np.zeros((2, 2, 2), bool))
    with pytest.raises(ValueError, match="at least one row"):
        step(np.zeros((0, 4), bool))
    with pytest.raises(ValueError, match=r"booleans or 0/1; got 2 at index \(1, 0\)"):
        step([[0, 1], [2, 0]])
    with pytest.raises(ValueError, match="`boundary` must be one of 'dead', 'torus'; got 'wrap'"):
        step(np.zeros((3, 3)), boundary="wrap")
    with pytest.raises(ValueError, match="`generations` must be >= 0"):
        run(np.zeros((3, 3)), -1)
    with pytest.raises(ValueError, match="whole number"):
        run(np.zeros((3, 3)), 2.5)


def test_guards_against_huge_boards_and_runs(monkeypatch):
    monkeypatch.setattr(life, "MAX_CELLS", 10_000)
    with pytest.raises(ValueError, match=r"MAX_CELLS = 10,000; set sandbox.automata.life.MAX_CELLS higher"):
        step(np.zeros((101, 100), bool))
    monkeypatch.setattr(life, "MAX_CELLS", 1 << 26)
    with pytest.raises(ValueError, match=r"1e\+06 cell updates, more than the limit 1e\+05; pass max_updates"):
        run(np.zeros((100, 100), bool), 100, max_updates=1e5)
    assert run(np.zeros((100, 100), bool), 100, max_updates=1e6).shape == (100, 100)
    monkeypatch.setattr(life, "MAX_HISTORY_CELLS", 1000)
    with pytest.raises(ValueError, match="MAX_HISTORY_CELLS = 1,000"):
        history(np.zeros((10, 10), bool), 10)


def test_period_of_known_oscillators_and_a_still_life():
    from sandbox.automata import period
    from sandbox.automata import pattern, place

    expected = {"blinker": 2, "toad": 2, "beacon": 2, "pulsar": 3, "pentadecathlon": 15}
    for name, p in expected.items():
        cells = pattern(name)
        assert period(place(cells, (cells.shape[0] + 12, cells.shape[1] + 12))) == p, name
    block = np.zeros((6, 6), bool)
    block[2:4, 2:4] = True
    assert period(block) == 1
    glider = place(pattern("glider"), (20, 20))
    assert period(glider, max_period=20) is None  # it moves: never returns to the same board
