"""The RLE (run-length encoded) text format of Life patterns: :func:`parse_rle`, :func:`to_rle`.

Pattern collections on the web (LifeWiki, Golly's library) publish patterns as RLE::

    #N Glider                      optional comment lines: #N name, #C comment, #O author
    x = 3, y = 3, rule = B3/S23    header: width, height, optional rule
    bo$2bo$3o!                     cells: b dead, o alive, $ end of row, ! end

Both functions are also importable from :mod:`sandbox.automata.life`. Boards follow that module's
convention: ``board[row, column]``, row 0 at the top (the first RLE row).

Reading costs about the size of the board: every count is checked against the header (or,
without a header, against :data:`sandbox.automata.life.MAX_CELLS`) before anything is stored,
and a run of cells is written into the board as one slice.

References
----------
"Run Length Encoded", LifeWiki; Golly's help page on file formats.

Taught in: chapters/12_cellular_automata.ipynb
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import Any

import numpy as np
import numpy.typing as npt

from ..checks import check_int
from . import life as _life
from .life import Rule, check_board, parse_rule

__all__ = ["parse_rle", "to_rle"]

_HEADER = re.compile(
    r"x\s*=\s*([^\s,]*)\s*,\s*y\s*=\s*([^\s,]*)\s*(?:,\s*rule\s*=\s*(.*?))?\s*", re.IGNORECASE
)
_TOKEN = re.compile(r"([0-9]*)([^\s0-9])|([0-9]+)")  # count and tag, or a count a line end cuts
_DIGITS = re.compile(r"[0-9]+")  # not str.isdigit(): that also accepts '²' and '３'
_LINE_BREAK = re.compile("[\n\r\v\f\x1c\x1d\x1e\x85\u2028\u2029]")  # where str.splitlines splits
_MAX_DIGITS = 18  # a longer number is beyond any board; refused before int() reads it


def parse_rle(text: str, metadata: bool = False) -> np.ndarray | tuple[np.ndarray, dict]:
    """Read a pattern in RLE (run-length encoded) text.

    The format::

        #N Glider                      optional comment lines: #N name, #C comment, #O author
        x = 3, y = 3, rule = B3/S23    header: width, height, optional rule
        bo$2bo$3o!                     cells: b dead, o alive, $ end of row, ! end

    A number before a tag repeats it (``3o`` = three live cells, ``2$`` ends a row and skips
    an empty one). Rows may run over several lines; dead cells at the end of a row may be
    left out. Without a header the size is taken from the cells. The header may be written
    in capitals (``X = 3, Y = 3``); a line starting with ``#`` is a comment wherever it stands
    before the ``!``; text after the ``!`` is ignored.

    Parameters
    ----------
    text : str
        The RLE text (pasted from the web, or from :func:`to_rle`).
    metadata : bool, optional
        Also return ``{"rule": Rule or None, "name": str or None, "comments": [str]}``.

    Returns
    -------
    board : ndarray of bool, shape (y, x)
        ``board[row, column]``, row 0 the first RLE row.
    info : dict
        Only with ``metadata=True``.

    Raises
    ------
    ValueError
        Saying what and where (line and column): a malformed header or rule, an unknown
        character, a count not written in the digits 0-9, a count with nothing after it, a row
        longer than ``x`` or more rows than ``y``, a missing ``!``, a pattern larger than
        :data:`sandbox.automata.life.MAX_CELLS` (refused as soon as the header or a count says so).

    Examples
    --------
    >>> parse_rle("x = 3, y = 3\\nbo$2bo$3o!").astype(int).tolist()
    [[0, 1, 0], [0, 0, 1], [1, 1, 1]]

    Taught in: chapters/12_cellular_automata.ipynb
    """
    if not isinstance(text, str):
        raise ValueError(f"`text` must be a string of RLE; got {type(text).__name__}")
    if not isinstance(metadata, (bool, np.bool_)):
        raise ValueError(f"`metadata` must be True or False; got {metadata!r}")
    info: dict[str, Any] = {"rule": None, "name": None, "comments": []}
    size, body = _split_lines(text.splitlines(), info)
    if size is None:  # a first pass finds the size, making every check on the way
        size = _read_cells(body, None, None)
    board = np.zeros((size[1], size[0]), dtype=bool)
    _read_cells(body, size, board)
    return (board, info) if metadata else board


def _split_lines(
    lines: list[str], info: dict
) -> tuple[tuple[int, int] | None, list[tuple[int, str]]]:
    """Sort the lines of an RLE text into comments, the header and the lines of cells.

    Parameters
    ----------
    lines : list of str
        The text, one entry a line.
    info : dict
        Receives the name and the comments (``#N``, ``#C``, ``#c``, ``#O`` lines).

    Returns
    -------
    size : (int, int) or None
        ``(x, y)`` from the header, checked; None without a header.
    body : list of (int, str)
        The lines of cells with their line numbers (from 1), up to the one holding ``!``.
    """
    size = None
    body: list[tuple[int, str]] = []
    for number, line in enumerate(lines, start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped[0] == "#":
            kind, rest = stripped[:2], stripped[2:].strip()
            if kind == "#N":
                info["name"] = rest
            elif kind in ("#C", "#c", "#O"):
                info["comments"].append(rest)
        elif stripped[0] in "xX" and size is None and not body:
            size = _parse_header(stripped, number, info)
        else:
            body.append((number, line))
            if "!" in line:
                break
    return size, body


def _parse_header(line: str, number: int, info: dict) -> tuple[int, int]:
    """Read ``x = 3, y = 3, rule = B3/S23`` (keys in any case), refusing a size over the limit.

    Returns ``(x, y)`` and puts the rule, if any, in ``info["rule"]``.
    """
    where = f"RLE line {number}"
    match = _HEADER.fullmatch(line)
    if match is None:
        raise ValueError(
            f"{where}: the header must look like 'x = 3, y = 3, rule = B3/S23'; got {line!r}"
        )
    width = _whole_number(match.group(1), "x in the header", where)
    height = _whole_number(match.group(2), "y in the header", where)
    if width == 0 or height == 0:
        raise ValueError(
            f"{where}: the header's x and y must be >= 1; got x = {width}, y = {height}"
        )
    _check_cells(width, height, where)
    if match.group(3):
        try:
            info["rule"] = parse_rule(match.group(3))
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None
    return width, height


def _read_cells(
    body: list[tuple[int, str]], size: tuple[int, int] | None, board: np.ndarray | None
) -> tuple[int, int]:
    """Walk the tokens of the cells, check each against ``size`` and write live runs into ``board``.

    Parameters
    ----------
    body : list of (int, str)
        Numbered lines of cells, as :func:`_split_lines` returns them.
    size : (int, int) or None
        ``(x, y)`` of the header; without one, the cells so far are checked against
        :data:`sandbox.automata.life.MAX_CELLS` after every token.
    board : ndarray of bool, shape (y, x), or None
        Receives ``board[row, start:stop] = True`` for every run of live cells; None only checks.

    Returns
    -------
    (int, int)
        ``(x, y)`` of the cells: the longest row and the rows up to the last cell.
    """
    row = col = width = 0
    count, count_at = "", ""  # a count may run on over several lines
    for number, line in body:
        for match in _TOKEN.finditer(line):
            digits, tag, cut = match.groups()
            if digits or cut:
                count_at = count_at or f"RLE line {number}, column {match.start() + 1}"
                count += digits or cut
            if tag is None:
                continue
            repeat = _repeat(count, count_at, tag) if count else 1
            count = count_at = ""
            if tag == "o" or tag == "b":
                col += repeat
                if size is not None and (col > size[0] or row >= size[1]):
                    raise _outside(size, row, col, number, match.start(2) + 1)
                if tag == "o" and board is not None:
                    board[row, col - repeat : col] = True
                if col > width:
                    width = col
            elif tag == "$":
                row, col = row + repeat, 0
            elif tag == "!":
                return max(width, 1), max(row + (col > 0), 1)
            else:
                raise _unexpected(tag, number, match.start(2) + 1)
            if size is None:
                where = f"RLE line {number}, column {match.start(2) + 1}"
                _check_cells(max(width, 1), row + (col > 0), where)
    if count:
        raise ValueError(f"{count_at}: the count {count} has no b, o or $ after it")
    lines = f"lines {body[0][0]} to {body[-1][0]}" if body else "the text, which has no cells"
    raise ValueError(f"RLE: the pattern must end with '!'; none found in {lines}")


def _repeat(count: str, count_at: str, tag: str) -> int:
    """The number of times ``tag`` repeats: the ``count`` (ASCII digits) written before it."""
    if tag == "!":
        raise ValueError(f"{count_at}: the count {count} has no b, o or $ after it")
    short = len(count) <= _MAX_DIGITS
    value = int(count) if short else _whole_number(count, "a run count", count_at)
    if value == 0:
        raise ValueError(f"{count_at}: a run count must be >= 1; got {count}")
    return value


def _outside(size: tuple[int, int], row: int, stop: int, number: int, column: int) -> ValueError:
    """The error for cells up to column ``stop`` of ``row`` (from 0) outside the header's size."""
    where = f"RLE line {number}, column {column}"
    if stop > size[0]:
        return ValueError(
            f"{where}: row {row + 1:,} has {stop:,} cells but the header says x = {size[0]}"
        )
    return ValueError(f"{where}: cells in row {row + 1:,} but the header says y = {size[1]}")


def _unexpected(token: str, number: int, column: int) -> ValueError:
    """The error for a character that is no tag, naming a digit other than 0-9 as such."""
    where = f"RLE line {number}, column {column}"
    if token.isdigit():
        return ValueError(f"{where}: a count must be written with the digits 0-9; got {token!r}")
    return ValueError(
        f"{where}: unexpected {token!r}; cells are written b (dead), o (alive), "
        "$ (end of row), ! (end), with optional counts"
    )


def _whole_number(digits: str, what: str, where: str) -> int:
    """The value of ``digits``, refusing other characters and numbers beyond any board."""
    if not _DIGITS.fullmatch(digits):
        raise ValueError(
            f"{where}: {what} must be a whole number written with the digits 0-9; got {digits!r}"
        )
    if len(digits.lstrip("0")) > _MAX_DIGITS:
        raise ValueError(
            f"{where}: {what} has {len(digits)} digits, more than any board holds "
            f"(MAX_CELLS = {_life.MAX_CELLS:,})"
        )
    return int(digits)


def _check_cells(width: int, height: int, where: str) -> None:
    """Raise if a ``width`` x ``height`` board has more than
    :data:`sandbox.automata.life.MAX_CELLS` cells."""
    if width * height > _life.MAX_CELLS:
        raise ValueError(
            f"{where}: a pattern of {width:,} x {height:,} cells is larger than "
            f"MAX_CELLS = {_life.MAX_CELLS:,}; set sandbox.automata.life.MAX_CELLS higher on "
            "purpose if you have the memory"
        )


def to_rle(
    board: npt.ArrayLike,
    rule: str | Rule = "B3/S23",
    name: str | None = None,
    comments: tuple[str, ...] | list[str] = (),
    line_length: int = 70,
) -> str:
    """Write ``board`` as RLE text (the inverse of :func:`parse_rle`).

    The header records the full board size, so ``parse_rle(to_rle(b))`` equals ``b``
    exactly; dead cells at the end of a row and empty rows at the end are left out, and
    lines are broken before ``line_length`` characters (a single run longer than that
    stands on a line of its own).

    Parameters
    ----------
    board : array-like of bool or 0/1, shape (rows, columns)
        ``board[row, column]``, row 0 at the top (written first).
    rule : str or Rule, optional
        The rule for the header, in any spelling :func:`sandbox.automata.life.parse_rule` reads.
    name : str, optional
        One line of text, written as ``#N name``.
    comments : list or tuple of str, optional
        One ``#C`` line each. A line break inside a name or a comment is refused, since it
        would start a line of its own (a second header, say): pass each line as its own entry.
    line_length : int, optional
        Longest line of cells, >= 1.

    Returns
    -------
    str
        Comment lines, the header ``x = ..., y = ..., rule = ...`` and the cells, ending in ``!``.

    Raises
    ------
    ValueError
        For a board :func:`sandbox.automata.life.check_board` refuses, a malformed rule, a name or a
        comment that is not one line of text, a ``line_length`` that is not an integer >= 1.

    Examples
    --------
    >>> glider = [[0, 1, 0], [0, 0, 1], [1, 1, 1]]
    >>> print(to_rle(glider, name="Glider"))
    #N Glider
    x = 3, y = 3, rule = B3/S23
    bo$2bo$3o!

    Taught in: chapters/12_cellular_automata.ipynb
    """
    length = check_int("line_length", line_length, low=1)
    out = _comment_lines(name, comments)
    r = parse_rule(rule)
    b = check_board(board)
    out.append(f"x = {b.shape[1]}, y = {b.shape[0]}, rule = {r}")
    line = ""
    for token in _cell_tokens(b):
        if line and len(line) + len(token) > length:
            out.append(line)
            line = ""
        line += token
    out.append(line)
    return "\n".join(out)


def _comment_lines(name: str | None, comments: Any) -> list[str]:
    """The ``#N`` and ``#C`` lines, refusing anything that is not one line of text."""
    if isinstance(comments, str) or not isinstance(comments, (list, tuple)):
        raise ValueError(
            f"`comments` must be a list or tuple of strings, one per line; got {comments!r}"
        )
    if name is not None:
        _one_line("name", name, "a pattern has one name")
    lines = [f"#N {name}"] if name else []
    for i, comment in enumerate(comments):
        lines.append(
            f"#C {_one_line(f'comments[{i}]', comment, 'pass each line as its own entry')}"
        )
    return lines


def _one_line(name: str, value: Any, hint: str) -> str:
    """Return ``value`` if it is a string without a line break, else raise naming ``name``."""
    if not isinstance(value, str):
        raise ValueError(f"`{name}` must be a string; got {value!r}")
    found = _LINE_BREAK.search(value)
    if found:
        raise ValueError(
            f"`{name}` must be one line of text; got {value!r} with the line break "
            f"{found.group()!r} at index {found.start()}; {hint}"
        )
    return value


def _cell_tokens(b: np.ndarray) -> Iterator[str]:
    """The RLE tokens of a boolean board: runs such as ``3o`` and ``2b``, row ends ``$``, ``!``."""
    ends = 0  # row ends owed before the next live row: none are written after the last one
    for row in b:
        if row.any():
            if ends:
                yield f"{ends if ends > 1 else ''}$"
            ends = 0
            last = int(np.flatnonzero(row)[-1]) + 1
            changes = np.flatnonzero(np.diff(row[:last].astype(np.int8))) + 1
            starts = np.concatenate([[0], changes])
            stops = np.concatenate([changes, [last]])
            for s, e in zip(starts, stops, strict=True):
                n = int(e - s)
                yield f"{n if n > 1 else ''}{'o' if row[s] else 'b'}"
        ends += 1
    yield "!"
