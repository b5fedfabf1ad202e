"""Conway's Game of Life and the other Life-like cellular automata, with RLE patterns.

A board is a 2-D boolean array ``board[row, column]``: ``True`` is a live cell, row 0 is
the top row (the order of RLE files and of images), column 0 the left one. Every cell has
eight neighbours; one *generation* applies the rule to all cells at once (§17.6 of
*Fundamentals of Computer Graphics*):

* a dead cell with exactly 3 live neighbours is **born**;
* a live cell with 2 or 3 live neighbours **survives**;
* every other cell is dead in the next generation.

Life-like rules change only the two lists of counts and are written in B/S notation:
``"B3/S23"`` is Conway's Life, ``"B36/S23"`` HighLife, ``"B2/S"`` Seeds, ``"B3678/S34678"``
Day & Night. :func:`parse_rule` reads that notation (also ``"S23/B3"`` and the classic
survival/birth form ``"23/3"``); :data:`RULES` names a few well-known rules.

Outside the board, the ``boundary`` is either ``"dead"`` (cells beyond the edge are dead
forever, so gliders crash into it) or ``"torus"`` (the left edge touches the right one and
the top touches the bottom).

:func:`step` and :func:`run` use a bit-packed engine (:mod:`sandbox.automata._bitpacked`, 64
cells per machine word, counted with bitwise adders); :func:`reference_step` is the plain
numpy version (a sum of eight shifted copies of the board, ``np.roll``) kept as the
reference the tests and the benchmark compare against. ``parse_rle`` and ``to_rle``
(in :mod:`sandbox.automata.rle`) read and write the run-length
encoded text format used by pattern collections on the web (Golly, LifeWiki).

References
----------
Gardner, "Mathematical Games: The fantastic combinations of John Conway's new solitaire game
'life'", *Scientific American* 223 (1970); the RLE format as described on LifeWiki ("Run
Length Encoded") and in Golly's file-format help.

Taught in: chapters/12_cellular_automata.ipynb
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from ..checks import as_finite_array, check_choice, check_int
from . import _bitpacked as life_bitpacked
from ._bitpacked import PackedLife, check_counts, check_updates, pack_board

__all__ = [
    "BOUNDARIES",
    "MAX_CELLS",
    "MAX_HISTORY_CELLS",
    "MAX_UPDATES",
    "RULES",
    "Rule",
    "check_board",
    "history",
    "neighbour_counts",
    "parse_rule",
    "period",
    "reference_step",
    "run",
    "settled_at",
    "step",
]

BOUNDARIES = ("dead", "torus")
MAX_CELLS = 1 << 26
"""Largest board accepted (67,108,864 cells, 8192 x 8192); raise ``sandbox.automata.life.MAX_CELLS``
on purpose if you have the memory (about 10 bytes per cell while stepping)."""
MAX_UPDATES = life_bitpacked.MAX_UPDATES
"""Largest amount of work one :func:`run`, :func:`history` or :func:`period` accepts, in
cell updates: ``generations * cells``, a generation counting at least
:data:`~sandbox.automata._bitpacked.GENERATION_COST` (5e10 by default); pass
``max_updates=`` to go further."""
MAX_HISTORY_CELLS = 10**8
"""Largest ``(generations + 1) * cells`` :func:`history` stores (one byte each)."""

#: Well-known Life-like rules by name (menu order).
RULES = {
    "Conway's Life": "B3/S23",
    "HighLife": "B36/S23",
    "Seeds": "B2/S",
    "Day & Night": "B3678/S34678",
    "Life without Death": "B3/S012345678",
    "Maze": "B3/S12345",
    "Replicator": "B1357/S1357",
    "Diamoeba": "B35678/S5678",
    "2x2": "B36/S125",
    "Morley": "B368/S245",
}


@dataclass(frozen=True)
class Rule:
    """A Life-like rule: the neighbour counts that give birth and those that keep a cell alive.

    Attributes
    ----------
    birth : frozenset of int
        Counts (0-8) of live neighbours for which a dead cell becomes alive.
    survival : frozenset of int
        Counts (0-8) for which a live cell stays alive.

    Examples
    --------
    >>> str(Rule(frozenset({3, 6}), frozenset({2, 3})))
    'B36/S23'
    """

    birth: frozenset
    survival: frozenset

    def __post_init__(self) -> None:
        # any collection of counts 0-8 is accepted and stored as a frozenset
        object.__setattr__(self, "birth", check_counts("birth", self.birth))
        object.__setattr__(self, "survival", check_counts("survival", self.survival))

    def __str__(self) -> str:
        return (
            "B"
            + "".join(map(str, sorted(self.birth)))
            + "/S"
            + "".join(map(str, sorted(self.survival)))
        )

    @property
    def notation(self) -> str:
        """The rule in B/S notation, ``"B3/S23"``."""
        return str(self)

    def next_state(self, alive: npt.ArrayLike, neighbours: npt.ArrayLike) -> np.ndarray:
        """The rule applied to states and counts of any shape (boolean result).

        ``alive`` holds booleans or 0/1, ``neighbours`` whole numbers from 0 to 8; the two
        broadcast against each other.
        """
        alive = _as_cells("alive", alive)
        neighbours = _as_array("neighbours", neighbours)
        if neighbours.dtype.kind not in "biuf" or neighbours.dtype == bool:
            raise ValueError(
                f"`neighbours` must hold whole numbers from 0 to 8; got dtype {neighbours.dtype}"
            )
        bad = ~np.isin(neighbours, np.arange(9))
        if bad.any():
            raise ValueError(
                f"`neighbours` must be whole numbers from 0 to 8; got "
                f"{neighbours[bad].ravel()[0]!r}"
            )
        try:
            shape = np.broadcast_shapes(alive.shape, neighbours.shape)
        except ValueError:
            raise ValueError(
                f"`alive` {alive.shape} and `neighbours` {neighbours.shape} must have "
                "shapes that broadcast together"
            ) from None
        born = np.zeros(shape, dtype=bool)
        stays = born.copy()
        for count in self.birth:
            born |= neighbours == count
        for count in self.survival:
            stays |= neighbours == count
        return np.where(alive, stays, born)


_RULE_PART = re.compile(r"([BbSs])([0-9]*)")


def parse_rule(rule: str | Rule) -> Rule:
    """Read a Life-like rule in B/S notation (or a name from :data:`RULES`).

    Accepted spellings: ``"B3/S23"``, ``"b3/s23"``, ``"B3S23"``, ``"S23/B3"``, the classic
    survival/birth form ``"23/3"``, and the names of :data:`RULES` (case-insensitive,
    ``"Conway's Life"``, ``"HighLife"``...). An empty list is allowed: ``"B2/S"`` (Seeds)
    has no survival counts.

    Parameters
    ----------
    rule : str or Rule
        The rule; a :class:`Rule` is returned unchanged.

    Returns
    -------
    Rule

    Raises
    ------
    ValueError
        Naming what is wrong and where: a count outside 0-8, an unexpected character, a
        missing or repeated B or S part.

    Examples
    --------
    >>> parse_rule("B36/S23")
    Rule(birth=frozenset({3, 6}), survival=frozenset({2, 3}))
    >>> str(parse_rule("23/3")), str(parse_rule("seeds"))
    ('B3/S23', 'B2/S')

    Taught in: chapters/12_cellular_automata.ipynb
    """
    if isinstance(rule, Rule):
        return rule
    if not isinstance(rule, str):
        raise ValueError(f"`rule` must be a string such as 'B3/S23' or a Rule; got {rule!r}")
    text = rule.strip()
    named = {name.lower(): value for name, value in RULES.items()}
    if text.lower() in named:
        text = named[text.lower()]
    if not text:
        raise ValueError(
            "`rule` is empty; write it like 'B3/S23' (born with 3, survives with 2 or 3)"
        )
    if re.fullmatch(r"[0-9]*/[0-9]*", text):  # classic survival/birth: "23/3"
        survival, birth = text.split("/")
        return _make_rule(rule, {"B": (birth, text.index("/") + 2), "S": (survival, 1)})
    parts: dict[str, tuple[str, int]] = {}
    pos = 0
    while pos < len(text):
        if text[pos] in "/ _" and parts:
            pos += 1
            continue
        match = _RULE_PART.match(text, pos)
        if match is None:
            raise ValueError(
                f"`rule` {rule!r}: unexpected {text[pos]!r} at character {pos + 1}; "
                "write it like 'B3/S23'"
            )
        letter = match.group(1).upper()
        if letter in parts:
            raise ValueError(
                f"`rule` {rule!r}: the {letter} part appears twice (character {pos + 1})"
            )
        parts[letter] = (match.group(2), match.start(2) + 1)
        pos = match.end()
    for letter, meaning in (("B", "birth"), ("S", "survival")):
        if letter not in parts:
            raise ValueError(
                f"`rule` {rule!r}: the {meaning} part '{letter}...' is missing; write it like "
                f"'B3/S23' ('{letter}' with no digits means no counts)"
            )
    return _make_rule(rule, parts)


def _make_rule(original: str, parts: dict[str, tuple[str, int]]) -> Rule:
    counts = {}
    for letter, (digits, start) in parts.items():
        for i, d in enumerate(digits):
            if d == "9":
                raise ValueError(
                    f"`rule` {original!r}: {d} is not a neighbour count (character {start + i}); "
                    "a cell has 8 neighbours, so counts run from 0 to 8"
                )
        counts[letter] = frozenset(int(d) for d in digits)
    return Rule(counts["B"], counts["S"])


# -- boards ----------------------------------------------------------------------------------
def check_board(board: npt.ArrayLike, name: str = "board") -> np.ndarray:
    """Return ``board`` as a new 2-D boolean array, or raise a ValueError saying what is wrong.

    Accepts booleans or the numbers 0 and 1; refuses other values, other dimensions, empty
    boards and boards larger than :data:`MAX_CELLS`.
    """
    arr = _as_array(name, board)
    if arr.ndim != 2:
        raise ValueError(f"`{name}` must be a 2-D array (rows, columns); got shape {arr.shape}")
    if arr.shape[0] == 0 or arr.shape[1] == 0:
        raise ValueError(
            f"`{name}` must have at least one row and one column; got shape {arr.shape}"
        )
    if arr.size > MAX_CELLS:
        raise ValueError(
            f"`{name}` has {arr.size:,} cells ({arr.shape[0]} x {arr.shape[1]}), more than the "
            f"limit MAX_CELLS = {MAX_CELLS:,}; set sandbox.automata.life.MAX_CELLS higher on "
            "purpose "
            "if you have the memory (about 10 bytes per cell)"
        )
    return _as_cells(name, arr).copy()


def _as_array(name: str, values: Any) -> np.ndarray:
    try:
        return np.asarray(values)
    except ValueError:  # ragged nested lists
        raise ValueError(
            f"`{name}` must be a rectangular array; got rows of different lengths"
        ) from None


def _as_cells(name: str, values: Any) -> np.ndarray:
    """Booleans or the numbers 0 and 1 (any shape), as a boolean array."""
    arr = _as_array(name, values)
    if arr.dtype == bool:
        return arr
    if arr.dtype.kind not in "biuf":
        raise ValueError(f"`{name}` must hold booleans or 0/1; got dtype {arr.dtype}")
    bad = (arr != 0) & (arr != 1)
    if bad.any():
        where = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"`{name}` must hold booleans or 0/1; got {arr[where].item()!r} at index {where}"
        )
    return arr.astype(bool)


def _check_boundary(boundary: Any) -> str:
    if not isinstance(boundary, str):
        raise ValueError(
            f"`boundary` must be one of {', '.join(map(repr, BOUNDARIES))}; got {boundary!r}"
        )
    return check_choice("boundary", boundary, BOUNDARIES)


def neighbour_counts(board: npt.ArrayLike, boundary: str = "dead") -> np.ndarray:
    """Number of live neighbours of every cell (0-8), shape (h, w), by summing shifted copies.

    .. math::

        N_{ij} = \\sum_{(di, dj) \\ne (0, 0)} b_{i + di, j + dj}, \\qquad di, dj \\in \\{-1, 0, 1\\}

    With ``boundary="dead"`` the board is padded with a frame of dead cells first; with
    ``"torus"`` ``np.roll`` wraps the indices.

    Examples
    --------
    >>> neighbour_counts([[1, 1], [0, 1]]).tolist()
    [[2, 2], [3, 2]]
    """
    b = check_board(board)
    _check_boundary(boundary)
    if boundary == "dead":
        b = np.pad(b, 1)
    b = b.astype(np.uint8)
    counts = np.zeros_like(b)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                counts += np.roll(b, (di, dj), axis=(0, 1))
    return counts[1:-1, 1:-1] if boundary == "dead" else counts


def reference_step(
    board: npt.ArrayLike, rule: str | Rule = "B3/S23", boundary: str = "dead"
) -> np.ndarray:
    """One generation the plain numpy way: neighbour sums of shifted copies, then the rule.

    The same result as :func:`step`, several times slower; the reference for tests and
    benchmarks.

    Examples
    --------
    >>> reference_step([[0, 1, 0], [0, 1, 0], [0, 1, 0]]).astype(int).tolist()
    [[0, 0, 0], [1, 1, 1], [0, 0, 0]]
    """
    b = check_board(board)
    r = parse_rule(rule)
    return r.next_state(b, neighbour_counts(b, boundary))


def step(board: npt.ArrayLike, rule: str | Rule = "B3/S23", boundary: str = "dead") -> np.ndarray:
    """The next generation of ``board`` under a Life-like ``rule``.

    Parameters
    ----------
    board : array-like of bool, shape (h, w)
        ``board[row, column]``, row 0 at the top; booleans or 0/1. Not modified.
    rule : str or Rule, optional
        B/S notation (``"B3/S23"``, Conway's Life, by default), see :func:`parse_rule`.
    boundary : {"dead", "torus"}, optional
        Dead cells beyond the edges, or opposite edges joined.

    Returns
    -------
    ndarray of bool, shape (h, w)
        A new board.

    Raises
    ------
    ValueError
        A board that is not 2-D, not boolean/0-1, empty or larger than :data:`MAX_CELLS`;
        a malformed rule; an unknown boundary.

    Examples
    --------
    >>> blinker = np.zeros((3, 3), bool); blinker[1] = True
    >>> step(blinker).astype(int).tolist()
    [[0, 1, 0], [0, 1, 0], [0, 1, 0]]

    Taught in: chapters/12_cellular_automata.ipynb
    """
    return cast(np.ndarray, run(board, 1, rule, boundary))  # without population: the board


def run(
    board: npt.ArrayLike,
    generations: int,
    rule: str | Rule = "B3/S23",
    boundary: str = "dead",
    population: bool = False,
    *,
    max_updates: float | None = None,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Advance ``board`` by ``generations`` steps with the bit-packed engine.

    Parameters
    ----------
    board : array-like of bool, shape (h, w)
        The starting generation (not modified).
    generations : int
        Number of steps, >= 0.
    rule, boundary
        As for :func:`step`.
    population : bool, optional
        Also return the number of live cells of every generation.
    max_updates : float, optional
        Largest ``generations * h * w`` allowed, a generation counting at least
        :data:`~sandbox.automata._bitpacked.GENERATION_COST` (default :data:`MAX_UPDATES`), so
        that a typo cannot hang the lesson. A finite number: NaN and infinity are refused.

    Returns
    -------
    board : ndarray of bool, shape (h, w)
        Generation ``generations``.
    population : ndarray of int, shape (generations + 1,)
        Only with ``population=True``: live cells of generations 0, 1, ..., ``generations``.

    Raises
    ------
    ValueError
        As for :func:`step`; a negative or non-integer ``generations``; a ``max_updates``
        that is not a finite number >= 0; more work than ``max_updates`` (the message gives
        the amount and how to allow it).

    Examples
    --------
    >>> glider = np.zeros((6, 6), bool); glider[0, 1] = glider[1, 2] = True; glider[2, :3] = True
    >>> moved = run(glider, 4)
    >>> np.array_equal(moved[1:, 1:], glider[:-1, :-1])
    True
    >>> run(glider, 2, population=True)[1].tolist()
    [5, 5, 5]

    Taught in: chapters/12_cellular_automata.ipynb
    """
    b = check_board(board)
    r = parse_rule(rule)
    _check_boundary(boundary)
    generations = _check_generations(generations)
    if not isinstance(population, (bool, np.bool_)):
        raise ValueError(f"`population` must be True or False; got {population!r}")
    limit = MAX_UPDATES if max_updates is None else max_updates
    check_updates(generations, b.shape, limit)
    engine = PackedLife(b, r.birth, r.survival, boundary)
    if not population:
        engine.step(generations, max_updates=limit)
        return engine.board
    counts = np.empty(generations + 1, dtype=np.int64)
    counts[0] = engine.population
    engine.step(generations, counts[1:], max_updates=limit)
    return engine.board, counts


def history(
    board: npt.ArrayLike,
    generations: int,
    rule: str | Rule = "B3/S23",
    boundary: str = "dead",
) -> np.ndarray:
    """Every generation from 0 to ``generations``, stacked: shape (generations + 1, h, w).

    For playing a run back frame by frame. At most :data:`MAX_HISTORY_CELLS` cells are
    stored, and at most :data:`MAX_UPDATES` cell updates done (as :func:`run` counts them).

    Examples
    --------
    >>> blinker = np.zeros((3, 3), bool); blinker[1] = True
    >>> frames = history(blinker, 2)
    >>> frames.shape, np.array_equal(frames[0], frames[2])
    ((3, 3, 3), True)
    """
    b = check_board(board)
    r = parse_rule(rule)
    _check_boundary(boundary)
    generations = _check_generations(generations)
    check_updates(
        generations,
        b.shape,
        MAX_UPDATES,
        hint="store fewer generations, or set sandbox.automata.life.MAX_UPDATES higher on purpose",
    )
    total = (generations + 1) * b.size
    if total > MAX_HISTORY_CELLS:
        raise ValueError(
            f"storing {generations + 1:,} generations of a {b.shape[0]} x {b.shape[1]} board "
            f"takes {total:,} cells, more than MAX_HISTORY_CELLS = {MAX_HISTORY_CELLS:,}; "
            "store fewer generations, or set sandbox.automata.life.MAX_HISTORY_CELLS higher on "
            "purpose"
        )
    frames = np.empty((generations + 1,) + b.shape, dtype=bool)
    frames[0] = b
    engine = PackedLife(b, r.birth, r.survival, boundary)
    for g in range(1, generations + 1):
        engine.step(1)
        frames[g] = engine.board
    return frames


def period(
    board: npt.ArrayLike,
    rule: str | Rule = "B3/S23",
    boundary: str = "dead",
    max_period: int = 100,
    *,
    max_updates: float | None = None,
) -> int | None:
    """Smallest p <= ``max_period`` with step^p(board) == board (an oscillator's period;
    1 for a still life), or None.

    With a dead boundary the board must have room around the pattern (a pattern touching
    the edge loses cells that would grow outside).

    Parameters
    ----------
    board, rule, boundary
        As for :func:`step`.
    max_period : int, optional
        Largest period looked for, >= 1.
    max_updates : float, optional
        As for :func:`run`: ``max_period`` generations of the board must stay within it
        (default :data:`MAX_UPDATES`).

    Examples
    --------
    >>> blinker = np.zeros((5, 5), bool); blinker[2, 1:4] = True
    >>> period(blinker)
    2
    """
    start = check_board(board)
    r = parse_rule(rule)
    _check_boundary(boundary)
    max_period = check_int("max_period", max_period, low=1)
    limit = MAX_UPDATES if max_updates is None else max_updates
    check_updates(
        max_period,
        start.shape,
        limit,
        hint="give a smaller `max_period`, or pass max_updates= to look anyway",
    )
    engine = PackedLife(start, r.birth, r.survival, boundary)
    packed = pack_board(start)
    for p in range(1, max_period + 1):
        engine.step(1, max_updates=limit)
        if np.array_equal(engine.words, packed):
            return p
    return None


def settled_at(population: npt.ArrayLike, max_period: int = 30, repeats: int = 4) -> int | None:
    """First generation from which the population count repeats with a short period.

    A methuselah such as the R-pentomino churns for a long time, then leaves only still
    lifes, oscillators and gliders flying away; from then on its population is periodic.
    This returns the smallest ``g`` such that ``population[g:]`` is periodic with some
    period ``p <= max_period`` and the tail holds at least ``repeats`` periods, or None.

    It looks at counts only, so it is a heuristic: run well past the expected end and check
    the tail is long (``repeats``); a glider hitting a dead boundary changes the count.

    The work, ``max_period * len(population)`` comparisons, is limited to
    :data:`MAX_UPDATES`.

    Examples
    --------
    >>> settled_at([5, 9, 7, 6, 4, 4, 4, 4, 4, 4])
    4
    """
    raw = _as_array("population", population)
    if raw.dtype.kind in "USb":
        raise ValueError(f"`population` must be a 1-D sequence of counts; got dtype {raw.dtype}")
    pop = as_finite_array("population", raw, ndim=1)
    if pop.size == 0:
        raise ValueError("`population` must be a 1-D sequence of counts; got an empty one")
    max_period = check_int("max_period", max_period, low=1)
    repeats = check_int("repeats", repeats, low=0)
    longest = min(max_period, pop.size // (repeats + 1))
    if float(longest) * pop.size > MAX_UPDATES:
        raise ValueError(
            f"looking for periods up to {longest:,} in {pop.size:,} counts takes "
            f"{float(longest) * pop.size:.3g} comparisons, more than MAX_UPDATES = "
            f"{MAX_UPDATES:.3g}; give a smaller `max_period`, or set "
            "sandbox.automata.life.MAX_UPDATES higher on purpose"
        )
    best = None
    for p in range(1, longest + 1):
        if pop.size < (repeats + 1) * p:
            break
        same = pop[p:] == pop[:-p]
        # g is the start of the final run of True in `same` (pop[g + i] == pop[g + i + p])
        bad = np.flatnonzero(~same)
        g = 0 if bad.size == 0 else int(bad[-1]) + 1
        if pop.size - g >= (repeats + 1) * p and (best is None or g < best):
            best = g
    return best


def _check_generations(generations: Any) -> int:
    if isinstance(generations, (bool, np.bool_)) or not isinstance(generations, (int, np.integer)):
        raise ValueError(f"`generations` must be a whole number >= 0; got {generations!r}")
    if generations < 0:
        raise ValueError(f"`generations` must be >= 0; got {generations}")
    return int(generations)
