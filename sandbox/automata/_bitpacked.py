"""The fast engine behind :mod:`sandbox.automata.life`: boards packed 64 cells to a word, neighbours
counted with bitwise adders.

A row of the board is stored as ``uint64`` words, bit ``j`` of word ``k`` holding column
``64 k + j``. One numpy operation on a word array then acts on 64 cells at once, and the
eight-neighbour count is built *bit-sliced*: instead of one small integer per cell we keep
the count's binary digits in separate word arrays ``n0, n1, n2, n3`` and form them with
full adders (sum ``a ^ b ^ c``, carry ``(a & b) | (c & (a ^ b))``):

1. shift each row one column west and east (``W``, ``E``, carrying the bit that crosses a
   word boundary from the neighbouring word);
2. per row, add ``W + E`` (two bits ``t1 t0``) and ``W + C + E`` (``s1 s0``);
3. per cell, add the three-cell sums of the rows above and below to the two-cell sum of
   its own row: ``(s1 s0)[r-1] + (t1 t0)[r] + (s1 s0)[r+1]`` gives ``n3 n2 n1 n0``.

The birth/survival rule is then a boolean function of ``n2, n1, n0`` (``n3`` is set only for
a count of 8) and the cell's own state. :func:`compile_rule` turns it into a short list of
word operations by Shannon expansion (a multiplexer tree over the count bits, with
constants folded and shared sub-trees merged), trying every variable order and keeping the
shortest; Conway's B3/S23 becomes ``~n2 & n1 & (n0 | alive)``. Rows are processed in blocks
(:func:`sandbox.vectors.row_blocks`) small enough for the temporaries to stay in the CPU
cache.

Boundaries: ``"dead"`` keeps a frame of dead cells (a zero word on each side of every row
and a zero row above and below); ``"torus"`` copies the opposite rows into that frame and
patches the two bits that wrap around each row.

References
----------
Knuth, *The Art of Computer Programming* 4A, §7.1.3 (bitwise tricks, "broadword" computing);
the same bit-sliced adder network is used by fast Life programs such as Golly's QuickLife.

Taught in: chapters/12_cellular_automata.ipynb
"""

from __future__ import annotations

from collections.abc import Iterable
from itertools import permutations

import numpy as np

from ..checks import check_int
from ..vectors import row_blocks

__all__ = [
    "GENERATION_COST",
    "MAX_UPDATES",
    "PackedLife",
    "check_counts",
    "check_updates",
    "compile_rule",
    "pack_board",
    "popcount",
    "unpack_board",
]

MAX_UPDATES = 5 * 10**10
"""Default largest amount of work (cell updates, see :func:`check_updates`) one call of
:meth:`PackedLife.step` may do; :func:`sandbox.automata.life.run` passes its own ``max_updates``."""
GENERATION_COST = 10_000
"""Cell updates charged for a generation at the least: stepping any board, however small,
costs a fixed run of numpy calls, about as long as updating a 100 x 100 board."""

_U = np.uint64
_ONE, _63 = _U(1), _U(63)
_TEMPORARY_BYTES = 1 << 16  # each temporary of a row block: 8192 words (about 17 of them)


def check_updates(
    generations: int, shape: tuple[int, int], max_updates: float | None = None, hint: str = ""
) -> float:
    """Refuse more than ``max_updates`` cell updates of work; return the amount.

    .. math::

        \\text{work} = \\text{generations} \\times \\max(h w, \\text{generation cost})

    Parameters
    ----------
    generations : int
        Number of steps, >= 0.
    shape : (int, int)
        Board size (h, w).
    max_updates : float, optional
        The limit, a finite number >= 0 (default :data:`MAX_UPDATES`). NaN and infinity are
        refused, so that a limit cannot be switched off by accident.
    hint : str, optional
        Appended to the message: how to allow more.

    Raises
    ------
    ValueError
        Naming ``max_updates`` when it is not a finite number >= 0, or giving the amount of
        work and the limit when the work is larger.

    Examples
    --------
    >>> check_updates(100, (200, 300))
    6000000.0
    """
    limit = MAX_UPDATES if max_updates is None else _check_limit("max_updates", max_updates)
    h, w = shape
    work = float(generations) * max(h * w, GENERATION_COST)
    if work > limit:
        note = (
            f" (a generation counts as at least {GENERATION_COST:,})"
            if h * w < GENERATION_COST
            else ""
        )
        raise ValueError(
            f"{generations:,} generations of a {h} x {w} board are {work:.3g} cell updates{note}, "
            f"more than the limit {limit:.3g}; "
            f"{hint or f'pass max_updates={work:.3g} to run it anyway'}"
        )
    return work


def _check_limit(name: str, value: object) -> float:
    """A work limit: a finite real number >= 0 (not a bool, not NaN, not infinite)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(
        value, (int, float, np.integer, np.floating)
    ):
        raise ValueError(f"`{name}` must be a finite number >= 0; got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        number = float("inf")
    if not np.isfinite(number) or number < 0:
        raise ValueError(f"`{name}` must be a finite number >= 0; got {value!r}")
    return number


def check_counts(name: str, counts: object) -> frozenset:
    """Neighbour counts of a rule: a collection of integers from 0 to 8, as a frozenset."""
    if isinstance(counts, (str, bytes)) or not isinstance(counts, Iterable):
        raise ValueError(
            f"`{name}` must be a collection of neighbour counts 0-8 such as {{2, 3}}; "
            f"got {counts!r}"
        )
    if isinstance(counts, np.ndarray) and counts.ndim != 1:
        raise ValueError(
            f"`{name}` must be a flat collection of neighbour counts; got shape {counts.shape}"
        )
    out = set()
    for c in counts:
        if (
            isinstance(c, (bool, np.bool_))
            or not isinstance(c, (int, np.integer))
            or not 0 <= c <= 8
        ):
            raise ValueError(
                f"`{name}` must hold neighbour counts, integers from 0 to 8; got {c!r}"
            )
        out.add(int(c))
    return frozenset(out)


def _check_cells(name: str, board: object) -> np.ndarray:
    """A 2-D array of booleans (or the numbers 0 and 1), as a boolean array."""
    try:
        arr = np.asarray(board)
    except ValueError:
        raise ValueError(
            f"`{name}` must be a 2-D array of booleans; got rows of different lengths"
        ) from None
    if arr.ndim != 2 or 0 in arr.shape:
        raise ValueError(
            f"`{name}` must be a non-empty 2-D array (rows, columns); got shape {arr.shape}"
        )
    if arr.dtype == bool:
        return arr
    if arr.dtype.kind not in "biuf" or ((arr != 0) & (arr != 1)).any():
        raise ValueError(f"`{name}` must hold booleans or 0/1; got dtype {arr.dtype}")
    return arr.astype(bool)


def _check_words(name: str, words: object) -> np.ndarray:
    try:
        arr = np.asarray(words)
    except ValueError:
        raise ValueError(
            f"`{name}` must be a rectangular array of words; got rows of different lengths"
        ) from None
    if arr.dtype.kind not in "iu":
        raise ValueError(
            f"`{name}` must be an array of unsigned 64-bit words; got dtype {arr.dtype}"
        )
    if arr.dtype.kind == "i" and arr.size and arr.min() < 0:
        raise ValueError(f"`{name}` must hold unsigned words (>= 0); got {arr.min()}")
    return arr


def pack_board(board: np.ndarray) -> np.ndarray:
    """Pack a boolean board (h, w) into words (h, ceil(w / 64)), bit j of word k = column 64k+j.

    Bits beyond column ``w - 1`` in the last word are zero.

    Examples
    --------
    >>> pack_board([[True, False, True]]).tolist()
    [[5]]
    """
    board = _check_cells("board", board)
    h, w = board.shape
    nw = max((w + 63) // 64, 1)
    if w == nw * 64:
        padded = np.ascontiguousarray(board, dtype=bool)
    else:
        padded = np.zeros((h, nw * 64), dtype=bool)
        padded[:, :w] = board
    return np.packbits(padded, axis=1, bitorder="little").view("<u8").astype(_U, copy=False)


def unpack_board(words: np.ndarray, width: int) -> np.ndarray:
    """Inverse of :func:`pack_board`: words (h, nw) to a boolean board (h, width).

    Examples
    --------
    >>> unpack_board(np.array([[5]], np.uint64), 3).tolist()
    [[True, False, True]]
    """
    words = _check_words("words", words)
    if words.ndim != 2:
        raise ValueError(
            f"`words` must be a 2-D array (rows, words per row); got shape {words.shape}"
        )
    width = check_int(
        "width",
        width,
        low=0,
        high=64 * words.shape[1],
        hint=f" (64 bits in each of the {words.shape[1]} words of a row)",
    )
    as_bytes = np.ascontiguousarray(words, dtype="<u8").view(np.uint8)
    bits = np.unpackbits(as_bytes, axis=1, bitorder="little")
    return np.ascontiguousarray(bits[:, :width]).view(bool)


def popcount(words: np.ndarray) -> int:
    """Number of set bits in a word array.

    Examples
    --------
    >>> popcount(np.array([7, 1], np.uint64))
    4
    """
    words = _check_words("words", words)
    if words.dtype.itemsize != 8 or words.dtype.kind != "u":
        words = words.astype(_U)
    if hasattr(np, "bitwise_count"):  # numpy >= 2.0
        return int(np.bitwise_count(words).sum(dtype=np.int64))
    return int(np.unpackbits(np.ascontiguousarray(words).view(np.uint8)).sum(dtype=np.int64))


# -- the rule as a boolean function of the count bits -------------------------------------------
# Expressions are hash-consed tuples: ("const", 0|1), ("var", name), ("not", e), and
# (op, e1, e2) for op in "and", "or", "xor". Equal expressions are the same tuple, so a
# dictionary of them is a common-subexpression table.
_ZERO, _ONE_E = ("const", 0), ("const", 1)


def _not(e):
    if e[0] == "const":
        return ("const", 1 - e[1])
    return e[1] if e[0] == "not" else ("not", e)


def _op(op, a, b):
    return (op,) + tuple(sorted((a, b)))  # commutative: one spelling per pair


def _mux(s, hi, lo):
    """The expression ``hi if s else lo``, simplified."""
    if hi == lo:
        return hi
    if hi == _ONE_E and lo == _ZERO:
        return s
    if hi == _ZERO and lo == _ONE_E:
        return _not(s)
    if hi == _ONE_E:
        return _op("or", s, lo)
    if hi == _ZERO:
        return _op("and", _not(s), lo)
    if lo == _ZERO:
        return _op("and", s, hi)
    if lo == _ONE_E:
        return _op("or", _not(s), hi)
    if hi == _not(lo):
        return _op("xor", s, lo)
    return _op("xor", lo, _op("and", s, _op("xor", hi, lo)))


def _leaf(count: int, birth: frozenset, survival: frozenset):
    born, stays = count in birth, count in survival
    alive = ("var", "alive")
    return {
        (False, False): _ZERO,
        (True, True): _ONE_E,
        (False, True): alive,
        (True, False): _not(alive),
    }[(born, stays)]


def _tree(order: tuple[str, ...], leaves: list) -> tuple:
    """Shannon expansion of ``leaves`` (indexed by count 0..7) over the bits in ``order``."""
    weight = {"n2": 4, "n1": 2, "n0": 1}

    def expand(level: int, fixed: int) -> tuple:
        if level == len(order):
            return leaves[fixed]
        bit = order[level]
        hi = expand(level + 1, fixed | weight[bit])
        lo = expand(level + 1, fixed)
        return _mux(("var", bit), hi, lo)

    return expand(0, 0)


def _nodes(e, seen: dict) -> None:
    if e in seen or e[0] in ("const", "var"):
        return
    for child in e[1:]:
        _nodes(child, seen)
    seen[e] = len(seen)


def compile_rule(birth: frozenset, survival: frozenset) -> tuple[tuple, list]:
    """The next-state function of a Life-like rule as a list of word operations.

    Returns ``(expression, program)``: the simplified boolean expression over the variables
    ``n0, n1, n2, n3, alive``, and its operations in evaluation order, each
    ``(node, op, operands)``. The shortest program over all orders of ``n2, n1, n0`` wins.

    Examples
    --------
    >>> expression, program = compile_rule({3}, {2, 3})   # ~n2 & n1 & (n0 | alive)
    >>> [node[0] for node in program]
    ['or', 'and', 'not', 'and']
    """
    birth, survival = check_counts("birth", birth), check_counts("survival", survival)
    leaves = [_leaf(c, birth, survival) for c in range(8)]
    leaf8 = _leaf(8, birth, survival)
    best = None
    for order in permutations(("n2", "n1", "n0")):
        expr = _tree(order, leaves)
        if leaf8 != leaves[0]:  # a count of 8 is n3 = 1 with n2 = n1 = n0 = 0
            expr = _mux(("var", "n3"), leaf8, expr)
        seen: dict = {}
        _nodes(expr, seen)
        if best is None or len(seen) < len(best[1]):
            best = (expr, list(seen))
    assert best is not None  # six orders were tried
    return best


_UFUNCS = {"and": np.bitwise_and, "or": np.bitwise_or, "xor": np.bitwise_xor}


class PackedLife:
    """A board held in packed form, stepped in place by the bit-sliced adder network.

    Parameters
    ----------
    board : ndarray of bool, shape (h, w)
        Row 0 is the top row; column 0 the left one.
    birth, survival : frozenset of int
        Neighbour counts (0-8) for which a dead cell is born / a live cell survives.
    boundary : {"dead", "torus"}
        Dead cells outside the board, or opposite edges joined.

    Examples
    --------
    >>> blinker = np.zeros((5, 5), bool); blinker[2, 1:4] = True
    >>> life = PackedLife(blinker, frozenset({3}), frozenset({2, 3}), "dead")
    >>> life.step(1); life.board[1:4, 2].tolist()
    [True, True, True]
    """

    def __init__(
        self, board: np.ndarray, birth: frozenset, survival: frozenset, boundary: str
    ) -> None:
        board = _check_cells("board", board)
        birth, survival = check_counts("birth", birth), check_counts("survival", survival)
        if not isinstance(boundary, str) or boundary not in ("dead", "torus"):
            raise ValueError(f"`boundary` must be one of 'dead', 'torus'; got {boundary!r}")
        self.height, self.width = board.shape
        self.torus = boundary == "torus"
        words = pack_board(board)
        self.nw = words.shape[1]
        self._grid = np.zeros((self.height + 2, self.nw + 2), dtype=_U)
        self._grid[1:-1, 1:-1] = words
        self._next = np.zeros_like(self._grid)
        tail = self.width - 64 * (self.nw - 1)  # bits used in the last word, 1..64
        self._tail_mask = _U((1 << tail) - 1) if tail < 64 else None
        self._tail_bit = _U(tail - 1)
        self.expression, self._program = compile_rule(frozenset(birth), frozenset(survival))
        self.generation = 0
        # blocks of rows sized by one temporary (8 bytes a word), the same for every step
        self._blocks = list(row_blocks(self.height, 8 * self.nw, _TEMPORARY_BYTES))
        rows = self._blocks[0].stop - self._blocks[0].start
        shape_pad, shape = (rows + 2, self.nw), (rows, self.nw)
        self._wide = [np.empty(shape_pad, _U) for _ in range(6)]  # W E t0 t1 s0 s1
        self._narrow = [np.empty(shape, _U) for _ in range(5)]  # x y c n0 n1
        self._regs = [np.empty(shape, _U) for _ in range(len(self._program) + 2)]
        self._inputs = {v for node in self._program for v in node[1:] if v[0] == "var"}
        if self.expression[0] == "var":
            self._inputs.add(self.expression)

    # -- public --------------------------------------------------------------------------------
    @property
    def board(self) -> np.ndarray:
        """The current board as a new boolean array (h, w)."""
        return unpack_board(self._grid[1:-1, 1:-1], self.width)

    @property
    def words(self) -> np.ndarray:
        """The current board in packed form (a new array, as :func:`pack_board` gives it)."""
        return self._grid[1:-1, 1:-1].copy()

    @property
    def population(self) -> int:
        """Number of live cells."""
        return popcount(self._grid[1:-1, 1:-1])

    def step(
        self,
        generations: int = 1,
        population: np.ndarray | None = None,
        *,
        max_updates: float | None = None,
    ) -> None:
        """Advance ``generations`` steps; if given, write the population after each step into
        ``population`` (shape (generations,)).

        At most ``max_updates`` cell updates (default :data:`MAX_UPDATES`, counted as in
        :func:`check_updates`) are done in one call; more is refused before the first step.
        """
        generations = check_int("generations", generations, low=0)
        check_updates(
            generations,
            (self.height, self.width),
            max_updates,
            hint="pass max_updates= to step further in one call",
        )
        if population is not None and (
            not isinstance(population, np.ndarray)
            or population.shape != (generations,)
            or population.dtype.kind not in "iuf"
        ):
            shown = getattr(population, "shape", type(population).__name__)
            raise ValueError(
                f"`population` must be a numeric array of shape ({generations},), one "
                f"count per generation; got {shown}"
            )
        h = self.height
        for g in range(generations):
            grid, nxt = self._grid, self._next
            if self.torus:
                grid[0] = grid[h]
                grid[h + 1] = grid[1]
            for block in self._blocks:
                r0, r1 = block.start, block.stop
                self._block(grid, r0, r1, nxt[r0 + 1 : r1 + 1, 1:-1])
            if self._tail_mask is not None:
                nxt[1:-1, -2] &= self._tail_mask
            self._grid, self._next = nxt, grid
            self.generation += 1
            if population is not None:
                population[g] = self.population

    # -- one block of rows ------------------------------------------------------------------------
    def _block(self, grid: np.ndarray, r0: int, r1: int, out: np.ndarray) -> None:
        n = r1 - r0
        rows = slice(r0, r1 + 2)  # the block plus one row above and below
        C, west, east = grid[rows, 1:-1], grid[rows, :-2], grid[rows, 2:]
        W, E, t0, t1, s0, s1 = (a[: n + 2] for a in self._wide)
        x, y, c, n0, n1 = (a[:n] for a in self._narrow)
        # cells shifted one column: W holds each cell's west neighbour, E its east one
        np.left_shift(C, _ONE, out=W)
        np.right_shift(west, _63, out=t0)
        np.bitwise_or(W, t0, out=W)
        np.right_shift(C, _ONE, out=E)
        np.left_shift(east, _63, out=t0)
        np.bitwise_or(E, t0, out=E)
        if self.torus:  # column w-1 is west of column 0, and column 0 east of column w-1
            np.bitwise_or(W[:, 0], (C[:, -1] >> self._tail_bit) & _ONE, out=W[:, 0])
            np.bitwise_or(E[:, -1], (C[:, 0] & _ONE) << self._tail_bit, out=E[:, -1])
        # per row: W + E = (t1 t0), W + C + E = (s1 s0)
        np.bitwise_xor(W, E, out=t0)
        np.bitwise_and(W, E, out=t1)
        np.bitwise_xor(t0, C, out=s0)
        np.bitwise_and(C, t0, out=s1)
        np.bitwise_or(s1, t1, out=s1)
        a0, a1, b0, b1 = s0[:-2], s1[:-2], s0[2:], s1[2:]
        m0, m1 = t0[1:-1], t1[1:-1]
        # count bit 0 and its carry c
        np.bitwise_xor(a0, b0, out=x)
        np.bitwise_xor(x, m0, out=n0)
        np.bitwise_and(x, m0, out=x)
        np.bitwise_and(a0, b0, out=c)
        np.bitwise_or(c, x, out=c)
        # weight-2 digits a1 + b1 + m1 + c: bit 1, and the weight-4 carries y and k
        np.bitwise_xor(a1, b1, out=x)
        np.bitwise_and(a1, b1, out=y)
        np.bitwise_and(x, m1, out=n1)
        np.bitwise_or(y, n1, out=y)
        np.bitwise_xor(x, m1, out=x)
        np.bitwise_xor(x, c, out=n1)
        np.bitwise_and(x, c, out=c)  # k
        self._apply_rule(y, c, n0, n1, C[1:-1], out)

    def _apply_rule(self, y, k, n0, n1, alive, out) -> None:
        n = out.shape[0]
        free = iter(r[:n] for r in self._regs)
        env = {("var", "n0"): n0, ("var", "n1"): n1, ("var", "alive"): alive}
        if ("var", "n2") in self._inputs:  # count bit 2 (4-7), and bit 3 (a count of 8)
            env[("var", "n2")] = np.bitwise_xor(y, k, out=next(free))
        if ("var", "n3") in self._inputs:
            env[("var", "n3")] = np.bitwise_and(y, k, out=next(free))
        if not self._program:  # a constant or a bare variable
            expr = self.expression
            out[...] = (~_U(0) if expr[1] else _U(0)) if expr[0] == "const" else env[expr]
            return
        last = len(self._program) - 1
        for i, node in enumerate(self._program):
            target = out if i == last else next(free)
            if node[0] == "not":
                np.invert(env[node[1]], out=target)
            else:
                _UFUNCS[node[0]](env[node[1]], env[node[2]], out=target)
            env[node] = target
