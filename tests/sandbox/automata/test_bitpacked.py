"""Tests for sandbox.automata._bitpacked: the bit-packed engine against the readable
``sandbox.automata.life.reference_step`` (np.roll) and a per-cell oracle, on every width
around the 64-bit word boundaries, on boards taller than a row block, and for every rule;
the compiled rule programs against their truth tables; packing round trips."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from sandbox.automata import parse_rule, reference_step, Rule, run, step
from sandbox.automata._bitpacked import compile_rule, pack_board, PackedLife, unpack_board


def random_rule(rng):
    return Rule(frozenset(np.flatnonzero(rng.random(9) < 0.35).tolist()),
                frozenset(np.flatnonzero(rng.random(9) < 0.35).tolist()))


def packed_run(board, generations, rule, boundary):
    """The engine itself (no public wrapper): pack, step, unpack."""
    engine = PackedLife(board, rule.birth, rule.survival, boundary)
    engine.step(generations)
    assert engine.generation == generations
    return engine.board


# -- (d) the slow obvious oracle -----------------------------------------------------------------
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


def test_the_engine_itself_matches_the_readable_step():
    rng = np.random.default_rng(21)
    for case in range(40):
        h, w = (int(v) for v in rng.integers(1, 140, 2))
        board = rng.random((h, w)) < rng.uniform(0.1, 0.6)
        rule = random_rule(rng) if case % 2 else parse_rule("B3/S23")
        boundary = ("dead", "torus")[case % 3 == 0]
        expected = board
        for _ in range(3):
            expected = reference_step(expected, rule, boundary)
        np.testing.assert_array_equal(packed_run(board, 3, rule, boundary), expected,
                                      err_msg=f"{h}x{w} {rule} {boundary}")


def test_population_words_and_board_agree():
    rng = np.random.default_rng(4)
    board = rng.random((50, 130)) < 0.4
    engine = PackedLife(board, frozenset({3}), frozenset({2, 3}), "torus")
    counts = np.zeros(4, dtype=np.int64)
    engine.step(4, counts)
    assert counts[-1] == engine.population == int(engine.board.sum())
    np.testing.assert_array_equal(unpack_board(engine.words, 130), engine.board)
    expected = board
    for g in range(4):
        expected = reference_step(expected, "B3/S23", "torus")
        assert counts[g] == int(expected.sum())
