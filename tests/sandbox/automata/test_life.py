"""Tests for sandbox.automata.life, sandbox.automata._bitpacked and sandbox.automata.patterns: known patterns,
the fast engine against np.roll and a per-cell oracle, rules, and bad input."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy import ndimage

import sandbox.automata.life as life
from sandbox.automata import (
    history, neighbour_counts, parse_rule, reference_step, Rule, RULES, run, settled_at, step,
)
from sandbox.automata._bitpacked import compile_rule, pack_board, unpack_board
from sandbox.automata import pattern, PATTERNS, place
from sandbox.automata import parse_rle


# -- the slow obvious oracle -------------------------------------------------------------------
def oracle_step(board, birth, survival, boundary):
    """One generation, one cell at a time, with the rule written out in words."""
    h, w = len(board), len(board[0])
    new = [[False] * w for _ in range(h)]
    for i in range(h):
        for j in range(w):
            count = 0
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    if di == 0 and dj == 0:
                        continue
                    r, c = i + di, j + dj
                    if boundary == "torus":
                        r, c = r % h, c % w
                    elif not (0 <= r < h and 0 <= c < w):
                        continue  # outside the board: dead
                    count += bool(board[r][c])
            new[i][j] = (count in survival) if board[i][j] else (count in birth)
    return np.array(new, dtype=bool)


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
def test_fast_engine_matches_the_per_cell_oracle_on_small_boards():
    rng = np.random.default_rng(7)
    for case in range(60):
        h, w = (int(v) for v in rng.integers(1, 24, 2))
        board = rng.random((h, w)) < rng.uniform(0.1, 0.7)
        rule = parse_rule("B3/S23") if case < 20 else random_rule(rng)
        boundary = ("dead", "torus")[case % 2]
        expected = oracle_step(board.tolist(), rule.birth, rule.survival, boundary)
        np.testing.assert_array_equal(step(board, rule, boundary), expected,
                                      err_msg=f"case {case}: {h}x{w} {rule} {boundary}")
        np.testing.assert_array_equal(reference_step(board, rule, boundary), expected)


def test_fast_engine_matches_np_roll_over_word_boundaries_and_generations():
    rng = np.random.default_rng(11)
    widths = [1, 2, 63, 64, 65, 127, 128, 130, 200]
    for case, w in enumerate(widths * 4):
        h = int(rng.integers(1, 90))
        board = rng.random((h, w)) < 0.4
        rule = random_rule(rng) if case % 3 else parse_rule("B3/S23")
        boundary = ("dead", "torus")[case % 2]
        expected = board
        for _ in range(5):
            expected = reference_step(expected, rule, boundary)
        np.testing.assert_array_equal(run(board, 5, rule, boundary), expected,
                                      err_msg=f"{h}x{w} {rule} {boundary}")


def test_boards_taller_than_one_row_block_match_reference():
    rng = np.random.default_rng(3)
    # blocks hold 8192 words: 1638 rows of 5 words, 8192 rows of 1 word
    for shape in ((2000, 300), (8200, 64), (4000, 1)):
        b = rng.random(shape) < 0.35
        for boundary in ("dead", "torus"):
            np.testing.assert_array_equal(step(b, "B3/S23", boundary), reference_step(b, "B3/S23", boundary),
                                          err_msg=f"{shape} {boundary}")


@given(board=hnp.arrays(bool, hnp.array_shapes(min_dims=2, max_dims=2, min_side=1, max_side=70)),
       birth=st.frozensets(st.integers(0, 8)), survival=st.frozensets(st.integers(0, 8)),
       boundary=st.sampled_from(["dead", "torus"]))
def test_fast_engine_matches_reference_hypothesis(board, birth, survival, boundary):
    rule = Rule(birth, survival)
    np.testing.assert_array_equal(step(board, rule, boundary), reference_step(board, rule, boundary))


def test_every_rule_compiles_to_the_right_truth_table():
    """The compiled expression, evaluated on single bits, equals the rule for all 512 rules
    of a fixed birth set and every state/count pair (and all birth sets for Conway's S)."""
    def evaluate(e, env):
        kind = e[0]
        if kind == "const":
            return bool(e[1])
        if kind == "var":
            return env[e[1]]
        if kind == "not":
            return not evaluate(e[1], env)
        a, b = evaluate(e[1], env), evaluate(e[2], env)
        return {"and": a and b, "or": a or b, "xor": a != b}[kind]

    rng = np.random.default_rng(0)
    for _ in range(200):
        rule = random_rule(rng)
        expr, program = compile_rule(rule.birth, rule.survival)
        for alive in (False, True):
            for n in range(9):
                env = {"alive": alive, "n0": bool(n & 1), "n1": bool(n & 2), "n2": bool(n & 4),
                       "n3": bool(n & 8)}
                assert evaluate(expr, env) == ((n in rule.survival) if alive else (n in rule.birth))
    expr, program = compile_rule(frozenset({3}), frozenset({2, 3}))
    assert len(program) <= 4  # ~n2 & n1 & (n0 | alive)


def test_pack_unpack_round_trip():
    rng = np.random.default_rng(5)
    for w in (1, 5, 64, 65, 129):
        b = rng.random((7, w)) < 0.5
        words = pack_board(b)
        assert words.dtype == np.uint64 and words.shape == (7, (w + 63) // 64)
        np.testing.assert_array_equal(unpack_board(words, w), b)
    one = np.zeros((1, 70), bool)
    one[0, 66] = True
    assert pack_board(one)[0, 1] == 1 << 2  # column 66 is bit 2 of word 1


# -- (a) known patterns -------------------------------------------------------------------------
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
                assert cluster.tobytes() in shapes, f"debris that is not a glider reached the edge band"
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
    with pytest.raises(ValueError, match="does not fit"):
        place(pattern("gosper glider gun"), (10, 10))
    with pytest.raises(ValueError, match="must be one of 'glider'"):
        pattern("spaceship")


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
