"""Turtle interpretation of L-system strings: segments and leaves in 2D or 3D.

The turtle has a position and a frame of three unit vectors: heading ``H`` (where it
moves), left ``L`` and up ``U``, with ``H x L = U`` (ABOP §1.5). It reads the string one
symbol at a time:

=========  ========================================================================
``F f``    move forward one ``step`` drawing a segment (the chapter draws with ``f``;
           ``draw=`` changes the set)
``g``      move forward without drawing (``move=`` changes the set; ABOP uses ``f``)
``+ -``    turn left / right by ``angle``: a rotation about ``U``
``& ^``    pitch down / up: a rotation about ``L`` (3D only)
``\\ /``    roll: a rotation about ``H`` (3D only)
``|``      turn around (180 degrees about ``U``)
``[ ]``    push / pop the position and frame (start and end a branch)
``@``      a leaf at the current position
others     ignored (non-terminals such as ``A``); with ``marks=True`` their positions
           are recorded, to show where they will grow
=========  ========================================================================

Every turn is a right-handed rotation by the signed angle about the turtle's own axis:
``+`` is +angle about ``U`` (to the left when seen from the tip of ``U``), ``&`` +angle
about ``L`` (the nose goes down, away from ``U``), ``\\`` +angle about ``H``.

The turtle starts at the origin heading up the screen/world: ``H = +y``, ``L = -x``,
``U = +z`` (y up, as the whole project). In 2D it stays in the x-y plane.

Parametric strings (``F(2.5)+(30)@(0.4)``) give the length of a move, the angle of a turn
(in the unit of ``angle``) and the size of a leaf.

Taught in: chapters/13_lsystems.ipynb
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any, NamedTuple

import numpy as np

from ..checks import check_flag, check_int
from .notation import parse_modules

__all__ = ["MAX_SYMBOLS", "TurtleDrawing", "turtle"]

MAX_SYMBOLS = 5_000_000
"""Longest string :func:`turtle` reads, so that a runaway derivation cannot hang the lesson;
raise with ``max_symbols=``."""
_TURNS = {
    "+": ("U", 1),
    "-": ("U", -1),
    "&": ("L", 1),
    "^": ("L", -1),
    "\\": ("H", 1),
    "/": ("H", -1),
}
_OUT_OF_PLANE = set("&^\\/")


class TurtleDrawing(NamedTuple):
    """What the turtle drew (``d`` = ``dims``, 2 or 3).

    Attributes
    ----------
    segments : ndarray, shape (m, 2, d)
        Start and end point of every drawn segment, in drawing order.
    depth : ndarray of int, shape (m,)
        Branch depth of each segment (number of open ``[``): 0 for the trunk.
    leaves : ndarray, shape (k, d)
        Positions of the leaves (``@``).
    leaf_frames : ndarray, shape (k, 3, 3)
        The turtle's frame at each leaf, columns ``H, L, U`` in world coordinates (3D
        even when ``dims=2``); orients a leaf mesh.
    leaf_size : ndarray, shape (k,)
        The parameter of ``@(size)``, or ``step`` for a plain ``@``.
    marks : ndarray, shape (j, d)
        Positions of other symbols, when asked for (``marks=True``), else empty.
    mark_symbols : tuple of str, length j
        Those symbols.
    """

    segments: np.ndarray
    depth: np.ndarray
    leaves: np.ndarray
    leaf_frames: np.ndarray
    leaf_size: np.ndarray
    marks: np.ndarray
    mark_symbols: tuple


def turtle(
    string: str,
    angle: float,
    step: float = 1.0,
    dims: int = 3,
    *,
    degrees: bool = False,
    draw: str = "Ff",
    move: str = "g",
    marks: bool = False,
    max_symbols: int | None = None,
) -> TurtleDrawing:
    """Interpret ``string`` with a turtle (see the module docstring for the symbols).

    Parameters
    ----------
    string : str
        An L-system string, plain or parametric.
    angle : float
        Turn angle for ``+ - & ^ \\ /`` (radians, or degrees with ``degrees=True``).
    step : float, optional
        Length of a forward move, > 0.
    dims : {2, 3}, optional
        2 keeps the turtle in the x-y plane (3D turns are then an error).
    degrees : bool, optional
        ``angle`` (and parametric turn angles) in degrees, as L-system books write them.
    draw, move : str, optional
        Symbols that move forward drawing a segment / without drawing.
    marks : bool, optional
        Record where the other symbols (non-terminals) sit.
    max_symbols : int, optional
        Longest string accepted (default :data:`MAX_SYMBOLS`).

    Returns
    -------
    TurtleDrawing

    Raises
    ------
    ValueError
        An unmatched ``]``, a 3D turn with ``dims=2``, bad parameters, a string longer
        than ``max_symbols``; a drawing whose coordinates leave the floating-point range
        (a huge ``step`` or move parameter), rather than infinite points.

    Examples
    --------
    >>> d = turtle("F+F", 90, degrees=True, dims=2)
    >>> d.segments.round(12).tolist()
    [[[0.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [-1.0, 1.0]]]

    Taught in: chapters/13_lsystems.ipynb
    """
    dims, angle, step, limit = _check_options(
        string, angle, step, dims, degrees, marks, draw, move, max_symbols
    )
    if len(string) > limit:
        raise ValueError(
            f"`string` has {len(string):,} symbols, more than max_symbols = {limit:,}; "
            f"pass max_symbols={len(string)} to draw it anyway"
        )
    unit = math.pi / 180.0 if degrees else 1.0
    modules: Any
    if "(" in string:
        modules = [(s, tuple(_number(a, s) for a in args)) for s, args in parse_modules(string)]
    else:
        modules = string  # plain characters: iterate directly (fast path)
    if dims == 2:
        _check_planar(modules)
    walked = _walk(modules, angle * unit, step, unit, set(draw), set(move), bool(marks))
    return _drawing(*walked, dims=dims, step=step)


def _check_options(
    string: object,
    angle: object,
    step: object,
    dims: object,
    degrees: object,
    marks: object,
    draw: object,
    move: object,
    max_symbols: object,
) -> tuple[int, float, float, int]:
    """The checked ``dims``, ``angle``, ``step`` and symbol limit of :func:`turtle`."""
    if not isinstance(string, str):
        raise ValueError(f"`string` must be a str; got {type(string).__name__}")
    if (
        isinstance(dims, (bool, np.bool_))
        or not isinstance(dims, (int, np.integer))
        or dims not in (2, 3)
    ):
        raise ValueError(f"`dims` must be 2 or 3; got {dims!r}")
    angle = _real("angle", angle)
    step = _real("step", step)
    if not step > 0:
        raise ValueError(f"`step` must be a positive number; got {step}")
    check_flag("degrees", degrees)
    check_flag("marks", marks)
    for name, symbols in (("draw", draw), ("move", move)):
        if not isinstance(symbols, str):
            raise ValueError(f"`{name}` must be a string of symbols such as 'Ff'; got {symbols!r}")
    limit = MAX_SYMBOLS if max_symbols is None else check_int("max_symbols", max_symbols, low=0)
    return int(dims), angle, step, limit


def _walk(
    modules: Iterable,
    angle: float,
    step: float,
    unit: float,
    draw: set,
    move: set,
    marks: bool,
) -> tuple[list, list, list, list]:
    """Read the modules with the turtle: segments, their depths, leaves and marked symbols.

    The position and the frame ``H, L, U`` are kept as plain floats (no arrays): one turn
    is then a dozen multiplications, which is what makes a string of millions of symbols
    quick to draw. A turn by the angle of cosine ``c`` and sine ``s`` about one axis mixes
    the other two, ``a`` and ``b`` (from ``a`` towards ``b``): a <- c a + s b, b <- c b - s a.
    """
    turns = {k: (a, g, math.cos(angle), g * math.sin(angle)) for k, (a, g) in _TURNS.items()}
    x = y = z = 0.0
    hx, hy, hz = 0.0, 1.0, 0.0
    lx, ly, lz = -1.0, 0.0, 0.0
    ux, uy, uz = 0.0, 0.0, 1.0
    stack: list = []
    segments: list = []
    depth: list = []
    leaves: list = []
    marked: list = []
    add_segment, add_depth = segments.append, depth.append
    for index, item in enumerate(modules):
        sym, args = (item, ()) if type(item) is str else item
        if sym in draw or sym in move:
            length = args[0] if args else step
            nx, ny, nz = x + hx * length, y + hy * length, z + hz * length
            if sym in draw:
                add_segment((x, y, z, nx, ny, nz))
                add_depth(len(stack))
            x, y, z = nx, ny, nz
        elif sym in turns:
            axis, sign, c, s = turns[sym]
            if args:
                c, s = math.cos(args[0] * unit), sign * math.sin(args[0] * unit)
            if axis == "U":  # H -> cH + sL, L -> cL - sH
                hx, lx = c * hx + s * lx, c * lx - s * hx
                hy, ly = c * hy + s * ly, c * ly - s * hy
                hz, lz = c * hz + s * lz, c * lz - s * hz
            elif axis == "L":  # U -> cU + sH, H -> cH - sU
                ux, hx = c * ux + s * hx, c * hx - s * ux
                uy, hy = c * uy + s * hy, c * hy - s * uy
                uz, hz = c * uz + s * hz, c * hz - s * uz
            else:  # L -> cL + sU, U -> cU - sL
                lx, ux = c * lx + s * ux, c * ux - s * lx
                ly, uy = c * ly + s * uy, c * uy - s * ly
                lz, uz = c * lz + s * uz, c * uz - s * lz
        elif sym == "[":
            stack.append((x, y, z, hx, hy, hz, lx, ly, lz, ux, uy, uz))
        elif sym == "]":
            if not stack:
                raise ValueError(f"unmatched ']' at position {index + 1}: nothing to pop")
            x, y, z, hx, hy, hz, lx, ly, lz, ux, uy, uz = stack.pop()
        elif sym == "|":
            hx, hy, hz, lx, ly, lz = -hx, -hy, -hz, -lx, -ly, -lz
        elif sym == "@":
            leaves.append((x, y, z, hx, hy, hz, lx, ly, lz, ux, uy, uz, args[0] if args else step))
        elif marks and not sym.isspace():
            marked.append((x, y, z, sym))
    return segments, depth, leaves, marked


def _check_planar(modules: Any) -> None:
    """Refuse the first turn out of the x-y plane (``& ^ \\ /``) of a 2D drawing."""
    symbols = modules if isinstance(modules, str) else "".join(sym for sym, _ in modules)
    found = [i for i in (symbols.find(ch) for ch in _OUT_OF_PLANE) if i >= 0]
    if found:
        index = min(found)
        raise ValueError(
            f"{symbols[index]!r} at position {index + 1} turns out of the plane; use dims=3"
        )


def _drawing(
    segments: list,
    depth: list,
    leaves: list,
    marked: list,
    dims: int,
    step: float,
) -> TurtleDrawing:
    """The walk's lists as arrays; refuses coordinates beyond the floating-point range."""
    seg = np.array(segments, dtype=float).reshape(-1, 2, 3)[..., :dims]
    leaf = np.array(leaves, dtype=float).reshape(-1, 13)
    frames = leaf[:, 3:12].reshape(-1, 3, 3).transpose(0, 2, 1)  # rows H, L, U -> columns
    points = np.array([m[:3] for m in marked], dtype=float).reshape(-1, 3)[:, :dims]
    if not (
        np.isfinite(seg).all() and np.isfinite(leaf[:, :3]).all() and np.isfinite(points).all()
    ):
        raise ValueError(
            f"the drawing leaves the floating-point range (coordinates beyond about 1.8e308): "
            f"`step` = {step:g} or the lengths in the string are too large; draw with shorter moves"
        )
    return TurtleDrawing(
        segments=np.ascontiguousarray(seg),
        depth=np.array(depth, dtype=int),
        leaves=np.ascontiguousarray(leaf[:, :dims]),
        leaf_frames=np.ascontiguousarray(frames),
        leaf_size=leaf[:, 12].copy(),
        marks=points,
        mark_symbols=tuple(m[3] for m in marked),
    )


def _real(name: str, value: object) -> float:
    """A finite real scalar: refuses bools, complex numbers (also numpy's), strings, arrays."""
    if isinstance(value, (bool, np.bool_, complex, np.complexfloating)) or not isinstance(
        value, (int, float, np.integer, np.floating)
    ):
        raise ValueError(f"`{name}` must be a real number; got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise ValueError(f"`{name}` must be finite; got {value!r}")
    return number


def _number(text: str, symbol: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"the parameter of {symbol!r} must be a number; got {text!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"the parameter of {symbol!r} must be finite; got {text!r}")
    return value
