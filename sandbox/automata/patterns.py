"""A small library of Game of Life patterns, stored as RLE text, and helpers to place them.

Each entry is the RLE of the pattern's smallest bounding box (row 0 at the top), written
from the cell coordinates in the pattern collections (LifeWiki); :func:`pattern` reads it
with :func:`sandbox.automata.life.parse_rle`. The behaviour each one is known for, and that the
tests check:

==================  ==========================================================================
glider              moves one cell down and one right every 4 generations (period 4)
blinker             oscillator, period 2
toad                oscillator, period 2
beacon              oscillator, period 2
pulsar              oscillator, period 3
pentadecathlon      oscillator, period 15
gosper glider gun   period 30: a new glider every 30 generations (Gosper 1970)
r-pentomino         methuselah: settles after 1103 generations at 116 cells (6 gliders escape)
acorn               methuselah: settles after 5206 generations at 633 cells (13 gliders)
diehard             vanishes completely at generation 130
==================  ==========================================================================

Taught in: chapters/12_cellular_automata.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import cast

import numpy as np
import numpy.typing as npt

from ..checks import check_int
from . import life
from .life import check_board
from .rle import parse_rle

__all__ = ["PATTERNS", "pattern", "place"]

#: Pattern name -> RLE text.
PATTERNS: dict[str, str] = {
    "glider": """#N Glider
#C The smallest spaceship: travels diagonally at c/4.
x = 3, y = 3, rule = B3/S23
bo$2bo$3o!""",
    "blinker": """#N Blinker
#C The smallest oscillator, period 2.
x = 3, y = 1, rule = B3/S23
3o!""",
    "toad": """#N Toad
#C Period-2 oscillator.
x = 4, y = 2, rule = B3/S23
b3o$3o!""",
    "beacon": """#N Beacon
#C Period-2 oscillator: two blocks that blink at their touching corners.
x = 4, y = 4, rule = B3/S23
2o$2o$2b2o$2b2o!""",
    "pulsar": """#N Pulsar
#C Period-3 oscillator with fourfold symmetry.
x = 13, y = 13, rule = B3/S23
2b3o3b3o2$o4bobo4bo$o4bobo4bo$o4bobo4bo$2b3o3b3o2$2b3o3b3o$o4bobo4bo$
o4bobo4bo$o4bobo4bo2$2b3o3b3o!""",
    "pentadecathlon": """#N Pentadecathlon
#C Period-15 oscillator.
x = 10, y = 3, rule = B3/S23
2bo4bo$2ob4ob2o$2bo4bo!""",
    "gosper glider gun": """#N Gosper glider gun
#C The first known gun (Bill Gosper, 1970): emits a glider every 30 generations.
x = 36, y = 9, rule = B3/S23
24bo$22bobo$12b2o6b2o12b2o$11bo3bo4b2o12b2o$2o8bo5bo3b2o$2o8bo3bob2o4b
obo$10bo5bo7bo$11bo3bo$12b2o!""",
    "r-pentomino": """#N R-pentomino
#C Methuselah: stabilises at generation 1103 with 116 cells, 6 gliders among them.
x = 3, y = 3, rule = B3/S23
b2o$2o$bo!""",
    "acorn": """#N Acorn
#C Methuselah (Charles Corderman): stabilises at generation 5206 with 633 cells.
x = 7, y = 3, rule = B3/S23
bo$3bo$2o2b3o!""",
    "diehard": """#N Diehard
#C Vanishes after 130 generations.
x = 8, y = 3, rule = B3/S23
6bo$2o$bo3b3o!""",
}


def pattern(name: str) -> np.ndarray:
    """The cells of a library pattern: a boolean array, its smallest bounding box.

    Parameters
    ----------
    name : str
        A key of :data:`PATTERNS` (case-insensitive; ``"Gosper glider gun"``).

    Examples
    --------
    >>> pattern("glider").astype(int).tolist()
    [[0, 1, 0], [0, 0, 1], [1, 1, 1]]
    """
    if not isinstance(name, str):
        raise ValueError(f"`name` must be a pattern name such as 'glider'; got {name!r}")
    key = name.strip().lower()
    if key not in PATTERNS:
        known = ", ".join(repr(k) for k in PATTERNS)
        raise ValueError(f"`name` must be one of {known}; got {name!r}")
    return cast(np.ndarray, parse_rle(PATTERNS[key]))  # without metadata: the board alone


def place(
    cells: npt.ArrayLike,
    shape: Sequence[int] | None = None,
    at: Sequence[int] | None = None,
    board: npt.ArrayLike | None = None,
) -> np.ndarray:
    """Copy ``cells`` into a board (a new one of ``shape``, or a copy of ``board``).

    Parameters
    ----------
    cells : array-like of bool, shape (m, n)
        The pattern; its live cells are set (dead ones leave the board as it was).
    shape : (int, int), optional
        Size of a new empty board (give ``shape`` or ``board``).
    at : (int, int), optional
        Row and column of the pattern's top-left corner (default: centred).
    board : array-like of bool, shape (h, w), optional
        A board to draw onto; it is copied, not modified.

    Raises
    ------
    ValueError
        If the pattern does not fit at ``at``, or neither/both of ``shape`` and ``board``;
        a ``shape`` or ``at`` that is not two integers; a new board larger than
        :data:`sandbox.automata.life.MAX_CELLS` (refused before it is allocated).

    Examples
    --------
    >>> place(pattern("blinker"), (3, 5)).astype(int).tolist()
    [[0, 0, 0, 0, 0], [0, 1, 1, 1, 0], [0, 0, 0, 0, 0]]
    """
    p = check_board(cells, "cells")
    if (shape is None) == (board is None):
        raise ValueError("give exactly one of `shape` (a new board) and `board` (one to draw on)")
    if board is None:
        rows, columns = _pair("shape", shape, low=1)
        if rows * columns > life.MAX_CELLS:
            raise ValueError(
                f"`shape` {rows} x {columns} has {rows * columns:,} cells, more than the limit "
                f"MAX_CELLS = {life.MAX_CELLS:,}; set sandbox.automata.life.MAX_CELLS higher on "
                "purpose "
                "if you have the memory (about 10 bytes per cell)"
            )
        out = np.zeros((rows, columns), dtype=bool)
    else:
        out = check_board(board)
    h, w = out.shape
    m, n = p.shape
    r, c = ((h - m) // 2, (w - n) // 2) if at is None else _pair("at", at)
    if r < 0 or c < 0 or r + m > h or c + n > w:
        raise ValueError(
            f"a {m} x {n} pattern at row {r}, column {c} does not fit a {h} x {w} board; "
            "choose another `at` or a larger board"
        )
    out[r : r + m, c : c + n] |= p
    return out


def _pair(name: str, value: object, low: int | None = None) -> tuple[int, int]:
    """Two integers (rows, columns), from a tuple, list or array."""
    if (
        isinstance(value, (str, bytes))
        or not isinstance(value, (Sequence, np.ndarray))
        or len(value) != 2
    ):
        raise ValueError(f"`{name}` must be two integers (row, column); got {value!r}")
    first, second = (check_int(f"{name}[{i}]", v, low=low) for i, v in enumerate(value))
    return first, second
