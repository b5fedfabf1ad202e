"""Tests for sandbox.automata.rle: reference decodes, round trips, a cell-by-cell oracle, bad input,
and the memory a read costs."""


import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from memory_use import peak_bytes

import sandbox.automata.life as life
from sandbox.automata import parse_rule
from sandbox.automata import pattern, PATTERNS
from sandbox.automata import parse_rle, to_rle


# -- the slow obvious oracle -------------------------------------------------------------------
def oracle_cells(body):
    """Decode the cells of an RLE body one character at a time (no header, no checks)."""
    rows, row, count = [], [], ""
    for ch in body:
        if ch.isspace():
            continue
        if ch in "0123456789":
            count += ch
            continue
        n = int(count) if count else 1
        count = ""
        if ch == "!":
            break
        if ch == "$":
            rows += [row] + [[] for _ in range(n - 1)]
            row = []
        else:
            row += [ch == "o"] * n
    if row:
        rows.append(row)
    board = np.zeros((max(len(rows), 1), max([len(r) for r in rows] + [1])), dtype=bool)
    for i, cells in enumerate(rows):
        board[i, :len(cells)] = cells
    return board




def refusal(function, *args, **kwargs):
    """The message of the ValueError that ``function(*args, **kwargs)`` raises."""
    with pytest.raises(ValueError) as info:
        function(*args, **kwargs)
    return str(info.value)


def assert_says(message, words):
    missing = [w for w in words if w not in message]
    assert not missing, f"{missing} not in {message!r}"


# -- (a) reference decodes ----------------------------------------------------------------------
def test_rle_of_the_glider_and_multiline_input():
    assert to_rle(pattern("glider")).splitlines()[-1] == "bo$2bo$3o!"
    text = "#N test\n#C two lines\nx = 5, y = 4, rule = B36/S23\n2o\n2bo$\n$5o!\ntrailing text"
    board, info = parse_rle(text, metadata=True)
    assert board.shape == (4, 5) and info["rule"] == parse_rule("B36/S23")
    assert info["name"] == "test" and info["comments"] == ["two lines"]
    np.testing.assert_array_equal(board.astype(int), [[1, 1, 0, 0, 1], [0] * 5, [1] * 5, [0] * 5])
    np.testing.assert_array_equal(parse_rle("bo$2bo$3o!"), pattern("glider"))  # no header


def test_gosper_glider_gun_on_one_line_and_the_library_against_the_oracle():
    one_line = ("x = 36, y = 9, rule = B3/S23\n24bo$22bobo$12b2o6b2o12b2o$11bo3bo4b2o12b2o$2o8bo5bo3b"
                "2o$2o8bo3bob2o4bobo$10bo5bo7bo$11bo3bo$12b2o!")
    gun = parse_rle(one_line)
    np.testing.assert_array_equal(gun, pattern("Gosper glider gun"))
    assert gun.shape == (9, 36) and gun.sum() == 36
    for name, text in PATTERNS.items():
        body = text[text.index("\n", text.index("x =")):]
        np.testing.assert_array_equal(parse_rle(text), oracle_cells(body), err_msg=name)


def test_uppercase_header_and_comments_after_the_header_are_read():
    text = "#N glider\nX = 3, Y = 3, RULE = B36/S23\n#C after the header\nbo$2bo$\n#O someone\n3o!\n#C after"
    board, info = parse_rle(text, metadata=True)
    np.testing.assert_array_equal(board, pattern("glider"))
    assert info["rule"] == parse_rule("B36/S23")
    assert info["name"] == "glider" and info["comments"] == ["after the header", "someone"]
    np.testing.assert_array_equal(parse_rle("x=3,Y=1\n3o!"), np.ones((1, 3), bool))


# -- (b) round trips and the oracle -------------------------------------------------------------
def test_rle_round_trips():
    rng = np.random.default_rng(8)
    for case in range(40):
        shape = tuple(int(v) for v in rng.integers(1, 120, 2))
        b = rng.random(shape) < rng.choice([0.0, 0.02, 0.3, 0.9, 1.0])
        if case == 1:
            b[:] = False
            b[5 % shape[0], 0] = True  # leading empty rows
        text = to_rle(b, "B36/S23", name="random", comments=["seeded"])
        assert all(len(line) <= 70 for line in text.splitlines())
        back, info = parse_rle(text, metadata=True)
        np.testing.assert_array_equal(back, b)
        assert info["rule"] == parse_rule("B36/S23")
        assert info["name"] == "random" and info["comments"] == ["seeded"]


@given(board=hnp.arrays(bool, hnp.array_shapes(min_dims=2, max_dims=2, min_side=1, max_side=40)),
       line_length=st.integers(1, 80))
@example(board=np.eye(3, dtype=bool), line_length=1)
def test_rle_round_trip_hypothesis(board, line_length):
    text = to_rle(board, line_length=line_length)
    assert all(text.splitlines()), "no empty lines"
    np.testing.assert_array_equal(parse_rle(text), board)


RUNS = st.lists(st.tuples(st.one_of(st.none(), st.integers(1, 12)), st.sampled_from("bbo$"),
                          st.sampled_from(["", "", " ", "\n", "\n\n"]), st.booleans()),
                max_size=30)


@given(runs=RUNS, header=st.booleans())
@example(runs=[(12, "o", "", True)], header=False)  # a count cut by a line end: 1, then 2o
@example(runs=[(None, "o", "", False), (3, "$", "", False)], header=True)  # empty rows at the end
def test_rle_reads_as_the_cell_by_cell_oracle(runs, header):
    parts = []
    for count, tag, gap, cut in runs:
        digits = "" if count is None else str(count)
        if cut and len(digits) > 1:
            digits = digits[0] + "\n" + digits[1:]
        parts.append(digits + tag + gap)
    body = "".join(parts) + "!"
    expected = oracle_cells(body)
    text = f"x = {expected.shape[1]}, y = {expected.shape[0]}\n{body}" if header else body
    np.testing.assert_array_equal(parse_rle(text), expected)


# -- bad input ----------------------------------------------------------------------------------
@pytest.mark.parametrize("text, words", [
    ("x = 3, y = 3\nbo$2bx$3o!", ["line 2, column 6", "unexpected 'x'"]),
    ("x = 3, y = 3\nbo$2bo$3o", ["must end with '!'", "lines 2 to 2"]),
    ("", ["must end with '!'"]),
    ("x = 2, y = 3\nbo$2bo$3o!", ["line 2, column 6", "row 2 has 3 cells", "x = 2"]),
    ("x = 3, y = 2\nbo$2bo$3o!", ["line 2", "row 3", "y = 2"]),
    ("x = 3 y = 3\nbo!", ["line 1", "header must look like"]),
    ("x = 0, y = 3\nbo!", ["line 1", "x and y must be >= 1", "x = 0"]),
    ("x = -3, y = 3\nbo!", ["line 1", "x in the header", "digits 0-9", "'-3'"]),
    ("x = 3, y = 3, rule = B9/S23\nbo!", ["line 1", "9 is not a neighbour count"]),
    ("x = 3, y = 3\nbo$12!", ["line 2, column 4", "count 12 has no"]),
    ("x = 3, y = 3\nbo$1\n2", ["line 2, column 4", "count 12 has no"]),
    ("x = 3, y = 3\n0bo!", ["line 2, column 1", ">= 1"]),
])
def test_malformed_rle_says_what_and_where(text, words):
    assert_says(refusal(parse_rle, text), words)


@pytest.mark.parametrize("text, words", [
    ("x = 3, y = 1\n²o!", ["line 2, column 1", "digits 0-9", "'²'"]),
    ("x = 3, y = 1\n３o!", ["line 2, column 1", "digits 0-9", "'３'"]),
    ("1٣o!", ["line 1, column 2", "digits 0-9", "'٣'"]),
    ("x = ３, y = 1\no!", ["line 1", "x in the header", "digits 0-9", "'３'"]),
    ("x = 3, y = ²\no!", ["line 1", "y in the header", "digits 0-9", "'²'"]),
])
def test_counts_in_other_digits_than_ascii_are_refused(text, words):
    assert_says(refusal(parse_rle, text), words)


@pytest.mark.parametrize("text, words", [
    ("x = 3, y = 1\n999999999999o!", ["line 2", "row 1 has 999,999,999,999 cells", "x = 3"]),
    ("x = 3, y = 1\n999999999999b!", ["line 2", "999,999,999,999 cells", "x = 3"]),
    ("x = 3, y = 3\no999999999999$o!", ["line 2", "row 1,000,000,000,000", "y = 3"]),
    ("1000000000o!", ["line 1, column 11", "1,000,000,000 x 1", "MAX_CELLS = 67,108,864"]),
    ("o999999999999$!", ["line 1", "1 x 999,999,999,999", "MAX_CELLS"]),
    ("x = 1000000000, y = 1\n100000000o!", ["line 1:", "1,000,000,000 x 1", "MAX_CELLS"]),
    ("x = 100000, y = 100000\no!", ["line 1:", "larger than MAX_CELLS", "set sandbox.automata.life.MAX_CELLS"]),
    ("o" + "9" * 5000 + "o!", ["line 1, column 2", "run count has 5000 digits", "MAX_CELLS"]),
    ("x = " + "9" * 5000 + ", y = 1\no!", ["line 1", "x in the header has 5000 digits"]),
])
def test_huge_counts_and_headers_are_refused_before_anything_is_stored(text, words):
    message, peak = peak_bytes(refusal, parse_rle, text)
    assert_says(message, words)
    assert peak < 1_000_000, f"{peak:,} bytes held before refusing"


def test_the_cell_limit_can_be_raised_or_lowered(monkeypatch):
    monkeypatch.setattr(life, "MAX_CELLS", 10_000)
    with pytest.raises(ValueError, match=r"101 x 100 cells is larger than MAX_CELLS = 10,000"):
        parse_rle("x = 101, y = 100\no!")
    with pytest.raises(ValueError, match=r"line 2, column 4: a pattern of 100 x 101 cells"):
        parse_rle("100o$\n100$o!")
    assert parse_rle("x = 100, y = 100\no!").shape == (100, 100)
    monkeypatch.setattr(life, "MAX_CELLS", 20_000)
    assert parse_rle("100o$\n100$o!").shape == (102, 100)


def test_bad_arguments_name_the_parameter():
    with pytest.raises(ValueError, match="`text` must be a string of RLE; got bytes"):
        parse_rle(b"o!")
    with pytest.raises(ValueError, match="`metadata` must be True or False; got 'yes'"):
        parse_rle("o!", metadata="yes")
    with pytest.raises(ValueError, match="`board` must hold booleans or 0/1; got dtype complex128"):
        to_rle([[1j, 0]])
    with pytest.raises(ValueError, match="`board` must be a 2-D array"):
        to_rle("bo$2bo$3o!")
    with pytest.raises(ValueError, match="`rule` must be a string"):
        to_rle([[1]], rule=3)
    with pytest.raises(ValueError, match="`line_length` must be an integer >= 1; got 0"):
        to_rle([[1]], line_length=0)
    with pytest.raises(ValueError, match="`line_length` must be an integer >= 1; got 2.5"):
        to_rle([[1]], line_length=2.5)
    with pytest.raises(ValueError, match="`comments` must be a list or tuple of strings.*got 'seeded'"):
        to_rle([[1]], comments="seeded")
    with pytest.raises(ValueError, match=r"`comments\[1\]` must be a string; got 7"):
        to_rle([[1]], comments=["ok", 7])
    with pytest.raises(ValueError, match="`name` must be a string; got 3"):
        to_rle([[1]], name=3)


@pytest.mark.parametrize("kwargs, words", [
    ({"comments": ["one", "two\nx = 9, y = 9"]}, ["`comments[1]`", "'\\n' at index 3", "own entry"]),
    ({"comments": ["carriage\rreturn"]}, ["`comments[0]`", "'\\r' at index 8"]),
    ({"comments": ["line\u2028separator"]}, ["`comments[0]`", "index 4"]),
    ({"name": "Glider\n#C injected"}, ["`name`", "'\\n' at index 6", "one name"]),
])
def test_a_line_break_in_a_name_or_comment_is_refused(kwargs, words):
    assert_says(refusal(to_rle, pattern("glider"), **kwargs), words)


# -- memory -------------------------------------------------------------------------------------
@pytest.mark.parametrize("header", [True, False])
def test_an_all_live_board_reads_in_about_its_own_size(header):
    board = np.ones((3000, 3000), dtype=bool)  # 9 MB, under MAX_CELLS
    text = to_rle(board)
    if not header:
        text = text.split("\n", 1)[1]
    back, peak = peak_bytes(parse_rle, text)
    assert back.shape == board.shape and back.all()
    assert peak < 4 * board.nbytes, f"peak {peak:,} bytes for a board of {board.nbytes:,}"
