"""The written form of L-system productions and module strings, and safe parameter expressions.

Used by :mod:`sandbox.lsystems.lsystem`; see its docstring for the notation. This module reads text
into :class:`Production` objects and module lists, evaluates the small arithmetic
expressions of parametric systems without ``eval`` of arbitrary code, and formats modules
back into text.

Parameters are real numbers and expressions are evaluated in floating point: every number
written in an expression is read as a float, ``floor`` and ``ceil`` give floats, and ``**``
raises an error instead of overflowing. So an expression such as ``9**9**9`` fails at once
(a Python integer power would try to build a number with 370 million digits), and a value
that is not a finite real number (``(-8)**(1/3)``, ``1e300 * 1e300``) is an error naming
the production.

Taught in: chapters/13_lsystems.ipynb
"""

from __future__ import annotations

import ast
import math
import re
from dataclasses import dataclass
from typing import Any

__all__ = ["Module", "Production", "format_modules", "parse_modules", "parse_production"]

#: A module: a one-character symbol and its parameters (a tuple, empty if it has none).
Module = tuple[str, tuple]

_RESERVED = set("(),:<>")
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z_0-9]*\Z")


def _floor(x: float) -> float:
    return float(math.floor(x))


def _ceil(x: float) -> float:
    return float(math.ceil(x))


def _pow(base: Any, exponent: Any) -> float:
    """``base ** exponent`` in floating point; an OverflowError when out of range."""
    result = float(base) ** float(exponent)  # float ** float raises OverflowError, never hangs
    if isinstance(result, complex):
        raise ValueError(f"{base:g} ** {exponent:g} is not a real number")
    return result


_FUNCTIONS: dict[str, Any] = {
    "sqrt": math.sqrt,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "exp": math.exp,
    "log": math.log,
    "abs": abs,
    "min": min,
    "max": max,
    "floor": _floor,
    "ceil": _ceil,
}
_POW = "__pow"  # the name ``**`` is compiled to (not a name a formula can spell)
_CONSTANTS = {"pi": math.pi, "e": math.e}
_NODES = (
    ast.Expression,
    ast.BinOp,
    ast.UnaryOp,
    ast.BoolOp,
    ast.Compare,
    ast.IfExp,
    ast.Call,
    ast.Name,
    ast.Load,
    ast.Constant,
    ast.Add,
    ast.Sub,
    ast.Mult,
    ast.Div,
    ast.FloorDiv,
    ast.Mod,
    ast.Pow,
    ast.USub,
    ast.UAdd,
    ast.Not,
    ast.And,
    ast.Or,
    ast.Eq,
    ast.NotEq,
    ast.Lt,
    ast.LtE,
    ast.Gt,
    ast.GtE,
)


@dataclass(frozen=True)
class Production:
    """One production ``left < predecessor > right : condition -> successor : probability``.

    Attributes
    ----------
    predecessor : str
        The symbol rewritten (one character).
    successor : tuple
        What replaces it: modules ``(symbol, params)``; in a parametric system each param
        is a compiled expression (evaluate with :meth:`expand`).
    params : tuple of str
        Formal parameter names of the predecessor (parametric systems).
    left, right : tuple of modules
        Context: the symbols that must precede / follow (with formal parameter names).
    condition : str or None
        A boolean expression over the formal parameters.
    probability : float or None
        Chance of this production among the alternatives with the same predecessor,
        context and condition (a stochastic L-system).
    text : str
        The production as written, for messages.
    """

    predecessor: str
    successor: tuple
    params: tuple = ()
    left: tuple = ()
    right: tuple = ()
    condition: str | None = None
    probability: float | None = None
    text: str = ""
    parametric: bool = False
    _condition_code: Any = None

    @property
    def has_context(self) -> bool:
        return bool(self.left or self.right)

    @property
    def group(self) -> tuple:
        """Alternatives share predecessor, context and condition."""
        return (self.predecessor, self.left, self.right, self.condition)

    def holds(self, names: dict) -> bool:
        """Whether the condition is true for the bound parameters ``names``."""
        if self._condition_code is None:
            return True
        return bool(_run(self._condition_code, names, self.text))

    def expand(self, names: dict) -> list:
        """The successor's modules with their parameter expressions evaluated.

        Raises ValueError naming the production when a parameter is not a finite real number.
        """
        if not self.parametric:
            return list(self.successor)
        return [
            (
                sym,
                tuple(
                    _parameter(_run(code, names, self.text), names, self.text) for code in params
                ),
            )
            for sym, params in self.successor
        ]


def _scope(names: dict) -> str:
    return ", ".join(f"{k}={v:g}" for k, v in names.items())


def _run(code: Any, names: dict, text: str) -> Any:
    try:
        return eval(code, {"__builtins__": {}}, {**_FUNCTIONS, **_CONSTANTS, _POW: _pow, **names})  # noqa: S307 - checked AST
    except (ArithmeticError, ValueError, TypeError) as exc:
        raise ValueError(
            f"production {text!r} with {_scope(names)}: {type(exc).__name__}: {exc}"
        ) from None


def _parameter(value: Any, names: dict, text: str) -> float:
    """A computed parameter as a float; refuses values that are not finite real numbers."""
    if isinstance(value, complex) or not isinstance(value, (int, float)):
        raise ValueError(
            f"production {text!r} with {_scope(names)}: a parameter must be a real "
            f"number; got {value!r}"
        )
    number = float(value)  # ints here are small: constants are floats, and bools are 0 or 1
    if not math.isfinite(number):
        raise ValueError(
            f"production {text!r} with {_scope(names)}: a parameter came out as "
            f"{number}; parameters must stay finite"
        )
    return number


class _Floats(ast.NodeTransformer):
    """Numbers written as floats, and ``a ** b`` as a call of the float power."""

    def __init__(self, where: str) -> None:
        self.where = where

    def visit_Constant(self, node: ast.Constant) -> ast.AST:
        if isinstance(node.value, bool) or not isinstance(node.value, int):
            return node
        try:
            value = float(node.value)
        except OverflowError:
            raise ValueError(
                f"{self.where}: the number {str(node.value)[:20]}... is too large "
                "(parameters are floats, at most about 1.8e308)"
            ) from None
        return ast.copy_location(ast.Constant(value), node)

    def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
        self.generic_visit(node)
        if not isinstance(node.op, ast.Pow):
            return node
        call = ast.Call(func=ast.Name(_POW, ast.Load()), args=[node.left, node.right], keywords=[])
        return ast.copy_location(call, node)


def compile_expression(source: str, names: tuple[str, ...], where: str) -> Any:
    """Compile an arithmetic/boolean expression over ``names``; refuse anything else.

    Numbers are read as floats and ``**`` is the float power (see the module docstring).

    Examples
    --------
    >>> code = compile_expression("x ** 2 + 1", ("x",), "example")
    >>> eval(code, {"__builtins__": {}}, {"__pow": _pow, "x": 3.0})
    10.0
    """
    if not isinstance(source, str):
        raise ValueError(f"`source` must be an expression string; got {source!r}")
    if not isinstance(where, str):
        raise ValueError(f"`where` must be a string (used in messages); got {where!r}")
    if isinstance(names, str) or not all(isinstance(n, str) for n in _iterable("names", names)):
        raise ValueError(f"`names` must be a tuple of parameter names; got {names!r}")
    try:
        tree = ast.parse(source.strip(), mode="eval")
    except SyntaxError:
        raise ValueError(f"{where}: cannot read the expression {source.strip()!r}") from None
    except (RecursionError, MemoryError):
        raise ValueError(f"{where}: the expression is nested too deeply to read") from None
    except ValueError as exc:  # an integer literal with too many digits
        raise ValueError(f"{where}: cannot read the expression: {exc}") from None
    for node in ast.walk(tree):
        if not isinstance(node, _NODES):
            raise ValueError(
                f"{where}: {type(node).__name__} is not allowed in an expression "
                f"({source.strip()!r}); use numbers, parameters, + - * / ** and comparisons"
            )
        if isinstance(node, ast.Constant) and not isinstance(node.value, (int, float)):
            raise ValueError(f"{where}: only numbers may appear in expressions; got {node.value!r}")
        if isinstance(node, ast.Call) and not (
            isinstance(node.func, ast.Name) and node.func.id in _FUNCTIONS
        ):
            raise ValueError(
                f"{where}: unknown function in {source.strip()!r}; "
                f"allowed: {', '.join(sorted(_FUNCTIONS))}"
            )
        if (
            isinstance(node, ast.Name)
            and node.id not in names
            and node.id not in _FUNCTIONS
            and node.id not in _CONSTANTS
        ):
            known = ", ".join(names) if names else "none"
            raise ValueError(
                f"{where}: {node.id!r} is not a parameter of the predecessor or its "
                f"context (parameters: {known})"
            )
    tree = ast.fix_missing_locations(_Floats(where).visit(tree))
    try:
        return compile(tree, "<production>", "eval")
    except (RecursionError, MemoryError):
        raise ValueError(f"{where}: the expression is nested too deeply to compile") from None


def _iterable(name: str, value: Any) -> Any:
    try:
        return iter(value)
    except TypeError:
        raise ValueError(f"`{name}` must be a tuple of parameter names; got {value!r}") from None


def _split_top(text: str, sep: str) -> list[str]:
    """Split at ``sep`` outside parentheses."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += (ch == "(") - (ch == ")")
        if ch == sep and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return parts


def parse_modules(text: str, where: str = "string") -> list:
    """Read ``"F(1,2)+A"`` into modules ``[("F", ("1", "2")), ("+", ()), ("A", ())]``.

    Parameters stay text here; whitespace between modules is ignored.

    Examples
    --------
    >>> parse_modules("F(1, 2)+A")
    [('F', ('1', '2')), ('+', ()), ('A', ())]
    """
    if not isinstance(text, str):
        raise ValueError(f"`text` must be a string of modules such as 'F(1)+A'; got {text!r}")
    if not isinstance(where, str):
        raise ValueError(f"`where` must be a string (used in messages); got {where!r}")
    modules: list = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch.isspace():
            i += 1
            continue
        if ch in "),":
            raise ValueError(f"{where}: unexpected {ch!r} at character {i + 1} of {text!r}")
        if ch == "(":
            raise ValueError(f"{where}: '(' at character {i + 1} of {text!r} follows no symbol")
        j = i + 1
        if j < n and text[j] == "(":
            depth, k = 0, j
            while k < n:
                depth += (text[k] == "(") - (text[k] == ")")
                if depth == 0:
                    break
                k += 1
            if k >= n:
                raise ValueError(
                    f"{where}: the '(' at character {j + 1} of {text!r} is never closed"
                )
            args = [a.strip() for a in _split_top(text[j + 1 : k], ",")]
            if any(not a for a in args):
                raise ValueError(f"{where}: empty parameter in {text[i : k + 1]!r}")
            modules.append((ch, tuple(args)))
            i = k + 1
        else:
            modules.append((ch, ()))
            i += 1
    return modules


def parse_production(text: str, probability: float | None = None) -> Production:
    """Read one production, ``[left <] pred [> right] [: condition] -> succ [: probability]``.

    ``probability``, if given, is the chance of this production among its alternatives (a
    real number in (0, 1]), for a production written without one.

    Examples
    --------
    >>> p = parse_production("A(x) : x > 1 -> F(x)A(x / 2)")
    >>> p.predecessor, p.params, p.condition, p.expand({"x": 3.0})
    ('A', ('x',), 'x > 1', [('F', (3.0,)), ('A', (1.5,))])
    """
    if not isinstance(text, str):
        raise ValueError(f"`text`: a production must be a string like 'A -> AB'; got {text!r}")
    where = f"production {text.strip()!r}"
    if probability is not None:
        probability = _real_parameter("probability", probability)
        if not 0.0 < probability <= 1.0:
            raise ValueError(f"{where}: `probability` must lie in (0, 1]; got {probability:g}")
    if text.count("->") != 1:
        raise ValueError(f"{where}: write exactly one '->' between predecessor and successor")
    head, tail = text.split("->")
    successor_text, probability = _successor_and_probability(tail, probability, where)
    pred, left, right, condition = _read_head(head, where)
    names = _formal_names([pred, *left, *right], where)
    successor = parse_modules(successor_text, where)
    for sym, _ in [pred, *left, *right, *successor]:
        if sym in _RESERVED:
            raise ValueError(f"{where}: {sym!r} cannot be a symbol (reserved for the notation)")
    parametric = bool(names) or any(params for _, params in successor)
    code = compile_expression(condition, names, where) if condition else None
    if parametric:
        successor = [
            (sym, tuple(compile_expression(a, names, where) for a in params))
            for sym, params in successor
        ]
    return Production(
        predecessor=pred[0],
        successor=tuple(successor),
        params=pred[1],
        left=tuple(left),
        right=tuple(right),
        condition=condition,
        probability=probability,
        text=" ".join(text.split()),
        parametric=parametric,
        _condition_code=code,
    )


def _successor_and_probability(
    tail: str, probability: float | None, where: str
) -> tuple[str, float | None]:
    """Split ``"succ : 0.3"`` (the text after ``->``); the probability written or given."""
    pieces = _split_top(tail, ":")
    if len(pieces) > 2:
        raise ValueError(f"{where}: more than one ':' after '->'")
    if len(pieces) == 2:
        try:
            written = float(pieces[1])
        except ValueError:
            raise ValueError(
                f"{where}: the probability after ':' must be a number; got {pieces[1].strip()!r}"
            ) from None
        if probability is not None and written != probability:
            raise ValueError(
                f"{where}: two probabilities given ({written:g} in the text and "
                f"`probability` = {probability:g})"
            )
        probability = written
    if probability is not None and not (0.0 < float(probability) <= 1.0):
        raise ValueError(f"{where}: a probability must lie in (0, 1]; got {probability:g}")
    return pieces[0], None if probability is None else float(probability)


def _read_head(head: str, where: str) -> tuple[Module, list, list, str | None]:
    """Read ``left < pred > right : condition`` (the text before ``->``)."""
    parts = _split_top(head, ":")
    if len(parts) > 2:
        raise ValueError(f"{where}: more than one ':' before '->'")
    condition = parts[1].strip() if len(parts) == 2 else None
    if condition == "":
        raise ValueError(f"{where}: empty condition after ':'")
    core, left_text, right_text = parts[0], "", ""
    if "<" in core:
        left_text, core = core.split("<", 1)
    if ">" in core:
        core, right_text = core.split(">", 1)
    if "<" in core or ">" in core or "<" in right_text:
        raise ValueError(f"{where}: write contexts as 'left < predecessor > right'")
    pred = parse_modules(core, where)
    if len(pred) != 1:
        got = "nothing" if not pred else f"{len(pred)} symbols"
        raise ValueError(f"{where}: the predecessor must be one symbol; got {got}")
    return pred[0], parse_modules(left_text, where), parse_modules(right_text, where), condition


def _formal_names(modules: list, where: str) -> tuple[str, ...]:
    """The parameter names of the predecessor and its contexts: identifiers, each used once."""
    names: list[str] = []
    for _sym, params in modules:
        for name in params:
            if not _IDENTIFIER.match(name):
                raise ValueError(
                    f"{where}: a formal parameter must be a name like x or len; got {name!r}"
                )
            if name in names:
                raise ValueError(f"{where}: the parameter name {name!r} is used twice")
            names.append(name)
    return tuple(names)


def format_number(x: float) -> str:
    """A parameter as short text: ``2`` for 2.0, 12 significant digits otherwise.

    Examples
    --------
    >>> format_number(2.0), format_number(1 / 3)
    ('2', '0.333333333333')
    """
    x = _real_parameter("x", x)
    if x.is_integer() and abs(x) < 1e15:
        return str(int(x))
    return format(x, ".12g")


def format_modules(modules: list) -> str:
    """Modules back to text: ``[("F", (1.0,)), ("+", ())]`` -> ``"F(1)+"``.

    Examples
    --------
    >>> format_modules([("F", (1.0, 2.5)), ("+", ())])
    'F(1,2.5)+'
    """
    if isinstance(modules, (str, bytes)) or not isinstance(modules, (list, tuple)):
        raise ValueError(f"`modules` must be a list of (symbol, parameters) pairs; got {modules!r}")
    parts = []
    for i, module in enumerate(modules):
        if not (
            isinstance(module, tuple)
            and len(module) == 2
            and isinstance(module[0], str)
            and len(module[0]) == 1
            and isinstance(module[1], tuple)
        ):
            raise ValueError(
                f"`modules[{i}]` must be a pair (one-character symbol, tuple of numbers); "
                f"got {module!r}"
            )
        sym, params = module
        shown = [format_number(_real_parameter(f"modules[{i}]", p)) for p in params]
        parts.append(sym + ("(" + ",".join(shown) + ")" if params else ""))
    return "".join(parts)


def _real_parameter(name: str, value: Any) -> float:
    if isinstance(value, (bool, complex, str, bytes)) or not isinstance(value, (int, float)):
        if not (
            hasattr(value, "dtype") and value.dtype.kind in "iuf" and getattr(value, "ndim", 1) == 0
        ):
            raise ValueError(f"`{name}` must be a real number; got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        raise ValueError(
            f"`{name}` is too large for a parameter (at most about 1.8e308); got "
            f"{str(value)[:20]}..."
        ) from None
    if not math.isfinite(number):
        raise ValueError(f"`{name}` must be finite; got {number}")
    return number
