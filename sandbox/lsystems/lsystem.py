"""L-systems: parallel string rewriting that grows plants (Lindenmayer 1968).

A grammar has *terminal* symbols, which the turtle (:mod:`sandbox.lsystems.interpretation`)
turns into geometry (``f`` forward, ``+`` turn, ``[`` push, ``]`` pop, ``@`` leaf ...), and
*non-terminal* symbols (capital letters by habit) which only stand for what will grow
there. Starting from the axiom, every step rewrites **all** symbols at once, each by a
production for it (symbols without one are copied), until only terminals remain or for
``n`` steps (§17.6 of *Fundamentals of Computer Graphics*; Prusinkiewicz & Lindenmayer
1990, *The Algorithmic Beauty of Plants*, ABOP below).

Notation of a production (one per line or list item)::

    [left <] predecessor [> right] [: condition] -> successor [: probability]

* ``A -> [+B]fA``                      deterministic (context-free)
* ``F -> F[+F]F : 0.33``                stochastic: alternatives for the same predecessor
  (and context and condition) carry probabilities that sum to 1, chosen per occurrence
  with the ``rng`` passed to :meth:`LSystem.derive`; alternatives without probabilities
  are equally likely, or picked one by one with ``choices=``
* ``b < a -> b``,  ``a > b -> c``,  ``x y < a > z -> ...``
                                        context-sensitive: the symbols that must come
  before/after. Symbols in ``ignore`` are skipped when matching; brackets are followed
  like branches (the left context of the first symbol in ``[...]`` is the symbol before
  the ``[``; a whole ``[...]`` branch is skipped when looking right). A production with a
  context wins over a context-free one for the same symbol.
* ``A(x, y) : y > 3 -> B(x) A(x / y, 0)``
                                        parametric: symbols carry numbers, the
  predecessor names them, the condition and the successor's parameters are arithmetic
  expressions of them (``+ - * / ** %``, comparisons, ``and or not``, ``sqrt sin cos tan
  exp log abs min max floor ceil``, ``pi``).

Productions may be given as such lines (a list, or one string with one per line; blank
lines and lines starting with ``#`` are skipped), or as a dict ``{"A": "AB"}``,
``{"A": ["[+B]fA", "B"]}`` or ``{"F": [("F[+F]F", 0.5), ("F[-F]F", 0.5)]}``.

*Productions that change with age*: ``stages={k: productions}`` replaces the productions
from derivation step ``k`` on (step 0 rewrites the axiom), so a young plant can branch
profusely and an older one only extend its branches. In text, a line ``from step k:``
starts such a block (:func:`parse_stages`).

Growth is exponential, so every derivation stops with a ValueError before a string would
exceed ``max_length`` symbols (default :data:`MAX_LENGTH`, 10^7), naming the length it
would have reached. The time is bounded too: at most :data:`MAX_STEPS` steps, and at most
:data:`MAX_WORK` symbols rewritten in one call, counted before each step (a grammar that
does not grow can otherwise run for ever on a long string).

Taught in: chapters/13_lsystems.ipynb
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..checks import check_int, check_rng
from .notation import Production, format_modules, parse_modules, parse_production

__all__ = [
    "MAX_LENGTH",
    "MAX_STEPS",
    "MAX_WORK",
    "LSystem",
    "parse_productions",
    "parse_stages",
]

MAX_LENGTH = 10_000_000
"""Default largest string a derivation may produce (symbols); raise with ``max_length=``."""
MAX_STEPS = 10_000
"""Largest number of steps one derivation may take (``n`` and ``max_steps``); raise
``sandbox.lsystems.lsystem.MAX_STEPS`` on purpose."""
MAX_WORK = 200_000_000
"""Largest number of symbols one call may rewrite, summed over its steps and counted before
each step, so that a typo cannot hang the lesson. A symbol of a deterministic context-free
grammar counts 1 (plain string replacement); with alternatives to choose from it counts 50,
and a module of a parametric, context-sensitive or conditional grammar 1000, as those paths
are slower by about that much. Raise ``sandbox.lsystems.lsystem.MAX_WORK`` on purpose."""
_SUM_TOLERANCE = 1e-9


def parse_productions(productions: Any) -> tuple[Production, ...]:
    """Read productions in any of the accepted forms (see the module docstring)."""
    if isinstance(productions, Production):
        return (productions,)
    if isinstance(productions, str):
        lines = [line.strip() for line in productions.splitlines()]
        return tuple(parse_production(line) for line in lines if line and not line.startswith("#"))
    if isinstance(productions, Mapping):
        out = []
        for key, value in productions.items():
            if not isinstance(key, str):
                raise ValueError(
                    f"`productions` keys must be predecessor strings such as 'A' or 'A(x)'; "
                    f"got {key!r}"
                )
            if isinstance(value, str):
                out.append(parse_production(f"{key} -> {value}"))
                continue
            items = [value] if _is_weighted(value) else value
            if not isinstance(items, (list, tuple)) or not items:
                raise ValueError(
                    f"productions[{key!r}] must be a successor string, a list of them, "
                    f"or (successor, probability) pairs; got {value!r}"
                )
            for item in items:
                if isinstance(item, str):
                    out.append(parse_production(f"{key} -> {item}"))
                elif _is_weighted(item):
                    out.append(parse_production(f"{key} -> {item[0]}", probability=float(item[1])))
                else:
                    raise ValueError(
                        f"productions[{key!r}]: expected a successor string or a "
                        f"(successor, probability) pair; got {item!r}"
                    )
        return tuple(out)
    if isinstance(productions, Sequence):
        out = []
        for item in productions:
            out.extend(parse_productions(item))
        return tuple(out)
    raise ValueError(
        f"`productions` must be a dict, a list of 'A -> ...' lines or one such string; "
        f"got {type(productions).__name__}"
    )


_STAGE_HEADER = re.compile(r"^from\s+step\s+(\d+)\s*:?\s*$", re.IGNORECASE)


def parse_stages(text: str) -> tuple[tuple[Production, ...], dict[int, tuple[Production, ...]]]:
    """Read productions written as text, with optional ``from step k:`` lines.

    The lines before the first header are the productions from step 0; each header starts
    the productions that replace them from step ``k`` on (see ``stages`` of
    :class:`LSystem`).

    Examples
    --------
    >>> base, stages = parse_stages("A -> BA\\nfrom step 2:\\nA -> CA")
    >>> [p.text for p in base], {k: [p.text for p in v] for k, v in stages.items()}
    (['A -> BA'], {2: ['A -> CA']})
    """
    if not isinstance(text, str):
        raise ValueError(f"`text` must be a string of productions; got {type(text).__name__}")
    blocks: dict[int, list[str]] = {0: []}
    current = 0
    for number, line in enumerate(text.splitlines(), start=1):
        header = _STAGE_HEADER.match(line.strip())
        if header:
            current = int(header.group(1))
            if current < 1 or current in blocks and current != 0:
                raise ValueError(f"line {number}: 'from step {current}' must name a new step >= 1")
            blocks[current] = []
        elif line.strip().lower().startswith("from step"):
            raise ValueError(
                f"line {number}: write a stage header as 'from step 3:'; got {line.strip()!r}"
            )
        else:
            blocks[current].append(line)
    base = parse_productions("\n".join(blocks.pop(0)))
    return base, {k: parse_productions("\n".join(v)) for k, v in blocks.items()}


def _is_weighted(item: Any) -> bool:
    return (
        isinstance(item, tuple)
        and len(item) == 2
        and isinstance(item[0], str)
        and isinstance(item[1], (int, float))
        and not isinstance(item[1], bool)
    )


def _check_groups(productions: tuple[Production, ...]) -> dict[tuple, list[Production]]:
    """Group alternatives and check their probabilities; groups keep the order given."""
    groups: dict[tuple, list[Production]] = {}
    for p in productions:
        groups.setdefault(p.group, []).append(p)
    for members in groups.values():
        given = [p.probability is not None for p in members]
        name = members[0].predecessor
        if any(given) and not all(given):
            raise ValueError(
                f"the productions for {name!r} ({'; '.join(p.text for p in members)}) must "
                "all carry a probability or none"
            )
        if all(given):
            total = sum(float(p.probability or 0.0) for p in members)
            if abs(total - 1.0) > _SUM_TOLERANCE:
                raise ValueError(
                    f"the probabilities of the productions for {name!r} must sum to 1; "
                    f"got {' + '.join(f'{p.probability:g}' for p in members)} = {total:g}"
                )
    return groups


class _Plan:
    """The productions in effect at one stage, arranged for rewriting."""

    def __init__(self, productions: tuple[Production, ...]) -> None:
        self.productions = productions
        groups = _check_groups(productions)
        self.by_symbol: dict[str, list[list[Production]]] = {}
        for members in groups.values():  # context groups first: they win over context-free ones
            self.by_symbol.setdefault(members[0].predecessor, []).append(members)
        for options in self.by_symbol.values():
            options.sort(key=lambda members: not members[0].has_context)
        self.parametric = any(p.parametric for p in productions)
        self.contextual = any(p.has_context for p in productions)
        self.simple = (
            not self.parametric
            and not self.contextual
            and not any(p.condition for p in productions)
        )
        self.deterministic = all(len(g) == 1 for opts in self.by_symbol.values() for g in opts)
        # symbols of work per symbol read (see MAX_WORK)
        self.cost = 1000 if not self.simple else (1 if self.deterministic else 50)
        if self.simple:
            self.successors = {
                sym: ["".join(s for s, _ in p.successor) for p in opts[0]]
                for sym, opts in self.by_symbol.items()
            }


class LSystem:
    """An L-system: an axiom and productions, rewritten in parallel.

    Parameters
    ----------
    axiom : str
        The start string (the chapter's start symbol ``"S"``); parametric modules are
        written ``A(1, 2.5)``.
    productions : dict, list of str, or str
        See the module docstring for the notation.
    ignore : str, optional
        Symbols skipped when matching contexts (typically the turtle's ``"+-&^/\\\\|"``
        or ``"+-F"``).
    stages : dict {int: productions}, optional
        Productions that replace the current ones from that derivation step on.
    max_length : int, optional
        Largest string a derivation may make (default :data:`MAX_LENGTH`).

    Examples
    --------
    >>> algae = LSystem("A", {"A": "AB", "B": "A"})
    >>> algae.derivation(4)
    ['A', 'AB', 'ABA', 'ABAAB', 'ABAABABA']
    >>> chapter = LSystem("S", ["S -> A", "A -> [+B]fA", "A -> B", "B -> fB", "B -> f@"])
    >>> chapter.derive(choices=[[], [0], [0, 0], [1, 0, 1], [1, 1]])
    '[+ff@]f[+ff@]ff@'

    Taught in: chapters/13_lsystems.ipynb
    """

    def __init__(
        self,
        axiom: str,
        productions: Any,
        ignore: str = "",
        stages: Mapping[int, Any] | None = None,
        max_length: int = MAX_LENGTH,
    ) -> None:
        if not isinstance(axiom, str) or not axiom.strip():
            raise ValueError(f"`axiom` must be a non-empty string; got {axiom!r}")
        if not isinstance(ignore, str):
            raise ValueError(f"`ignore` must be a string of symbols; got {ignore!r}")
        self.axiom = axiom.strip()
        self.ignore = frozenset(ignore) - set(" ")
        self.max_length = _check_limit(max_length)
        self.productions = parse_productions(productions)
        stage_map = {0: self.productions}
        if stages is not None and not isinstance(stages, Mapping):
            raise ValueError(
                f"`stages` must be a dict {{step: productions}}; got {type(stages).__name__}"
            )
        for step, prods in (stages or {}).items():
            if isinstance(step, bool) or not isinstance(step, (int, np.integer)) or step < 1:
                raise ValueError(f"`stages` keys must be derivation steps >= 1; got {step!r}")
            stage_map[int(step)] = parse_productions(prods)
        self._starts = sorted(stage_map)
        self._plans = [_Plan(stage_map[k]) for k in self._starts]
        self.parametric = any(p.parametric for p in self._plans) or "(" in self.axiom
        modules = parse_modules(self.axiom, "`axiom`")
        if self.parametric:
            self._axiom_modules = _numeric(modules, "axiom", self.axiom)
        self.nonterminals = frozenset(s for plan in self._plans for s in plan.by_symbol)

    # -- public ------------------------------------------------------------------------------
    def productions_at(self, step: int) -> tuple[Production, ...]:
        """The productions that rewrite string ``step`` into string ``step + 1``."""
        return self._plan(check_int("step", step, low=0)).productions

    def is_terminal(self, string: str, step: int | None = None) -> bool:
        """True when no symbol of ``string`` has a production (at ``step``, or at any stage)."""
        if not isinstance(string, str):
            raise ValueError(f"`string` must be a str; got {type(string).__name__}")
        if step is not None:
            step = check_int("step", step, low=0)
        symbols = {s for s, _ in parse_modules(string)} if self.parametric else set(string)
        pool = self._plan(step).by_symbol if step is not None else self.nonterminals
        return not (symbols & set(pool))

    def derive(
        self,
        n: int | None = None,
        rng: np.random.Generator | None = None,
        choices: Sequence[Sequence[int]] | None = None,
        max_length: int | None = None,
    ) -> str:
        """The string after ``n`` steps (or once only terminals remain, if ``n`` is None).

        Parameters
        ----------
        n : int, optional
            Number of parallel rewriting steps, 0 to :data:`MAX_STEPS`.
        rng : numpy.random.Generator or int, optional
            Needed when a symbol has alternatives (stochastic systems): a Generator or a
            seed (a non-negative integer); the same seed gives the same plant.
        choices : list of list of int, optional
            Instead of ``rng``: for each step, the index of the alternative to use at each
            occurrence that has alternatives, left to right.
        max_length : int, optional
            Overrides the system's limit for this call.

        Raises
        ------
        ValueError
            A string would exceed ``max_length`` (the message gives the length it would
            reach); more than :data:`MAX_STEPS` steps or :data:`MAX_WORK` work;
            alternatives without ``rng`` or ``choices``; wrong ``choices``.
        """
        last = self.axiom
        for last in self._iterate(n, rng, choices, max_length, 1000):  # noqa: B007 (keep the last)
            pass
        return last

    def derivation(
        self,
        n: int | None = None,
        rng: np.random.Generator | None = None,
        choices: Sequence[Sequence[int]] | None = None,
        max_length: int | None = None,
        max_steps: int = 1000,
    ) -> list[str]:
        """Every string from the axiom to step ``n`` (``n + 1`` strings); arguments as
        :meth:`derive`.

        With ``n=None`` the derivation runs until only terminals remain (at most
        ``max_steps`` steps, itself at most :data:`MAX_STEPS`).
        """
        return list(self._iterate(n, rng, choices, max_length, max_steps))

    def _iterate(self, n, rng, choices, max_length, max_steps):
        """Yield the axiom, then the string after each step (see :meth:`derivation`)."""
        hint = "; set sandbox.lsystems.lsystem.MAX_STEPS higher on purpose"
        if n is not None:
            n = check_int("n", n, low=0, high=MAX_STEPS, hint=hint)
        max_steps = check_int("max_steps", max_steps, low=0, high=MAX_STEPS, hint=hint)
        if rng is not None and choices is not None:
            raise ValueError("give `rng` (random choices) or `choices` (explicit ones), not both")
        rng = None if rng is None else check_rng("rng", rng)
        choices = None if choices is None else _check_choices(choices)
        limit = self.max_length if max_length is None else _check_limit(max_length)
        state: Any = self._axiom_modules if self.parametric else self.axiom
        text = self.axiom
        yield text
        step = 0
        work = 0
        while n is None or step < n:
            if n is None:
                if self.is_terminal(text, step):
                    return
                if step >= max_steps:
                    raise ValueError(
                        f"still non-terminal symbols after {max_steps} steps; "
                        "give `n` for a grammar that never ends (such as F -> F+F), or "
                        "a larger `max_steps`"
                    )
            picks = None
            if choices is not None:
                if step >= len(choices):
                    raise ValueError(
                        f"`choices` covers {len(choices)} step(s); step {step} needs one more"
                    )
                picks = choices[step]
            work = self._charge(work, len(state), step)
            state = self._rewrite(state, step, rng, picks, limit)
            text = format_modules(state) if self.parametric else state
            yield text
            step += 1

    def rewrite(
        self,
        string: str,
        step: int = 0,
        rng: np.random.Generator | None = None,
        choices: Sequence[int] | None = None,
        max_length: int | None = None,
    ) -> str:
        """One parallel rewriting step of any ``string`` with the productions of ``step``.

        ``choices`` is one list (the index of the alternative at each occurrence that has
        some); the other arguments are as for :meth:`derive`.
        """
        if not isinstance(string, str):
            raise ValueError(f"`string` must be a str; got {type(string).__name__}")
        step = check_int("step", step, low=0)
        if rng is not None and choices is not None:
            raise ValueError("give `rng` (random choices) or `choices` (explicit ones), not both")
        rng = None if rng is None else check_rng("rng", rng)
        picks = None if choices is None else _check_picks("choices", choices)
        limit = self.max_length if max_length is None else _check_limit(max_length)
        state: Any = string
        if self.parametric:
            state = _numeric(parse_modules(string, "`string`"), "string", string)
        self._charge(0, len(state), step)
        state = self._rewrite(state, step, rng, picks, limit)
        return format_modules(state) if self.parametric else state

    def __repr__(self) -> str:
        rules = "; ".join(p.text for p in self.productions)
        return f"LSystem(axiom={self.axiom!r}, productions=[{rules}])"

    # -- rewriting ------------------------------------------------------------------------------
    def _charge(self, work: int, length: int, step: int) -> int:
        """Add the cost of rewriting ``length`` symbols at ``step``; refuse to exceed MAX_WORK."""
        work += length * self._plan(step).cost
        if work > MAX_WORK:
            raise ValueError(
                f"step {step + 1} would bring this derivation to {work:,} symbols of work, "
                f"more than MAX_WORK = {MAX_WORK:,} (a string of {length:,} symbols, each "
                f"counting {self._plan(step).cost}); derive fewer steps, or set "
                "sandbox.lsystems.lsystem.MAX_WORK higher on purpose"
            )
        return work

    def _plan(self, step: int) -> _Plan:
        index = int(np.searchsorted(self._starts, step, side="right")) - 1
        return self._plans[max(index, 0)]

    def _rewrite(self, state: Any, step: int, rng, picks, limit: int) -> Any:
        plan = self._plan(step)
        if plan.simple and not self.parametric:
            return _rewrite_simple(state, plan, step, rng, picks, limit)
        modules = state if self.parametric else [(ch, ()) for ch in state]
        result = _rewrite_general(modules, plan, self.ignore, step, rng, picks, limit)
        return result if self.parametric else "".join(s for s, _ in result)


def _numeric(modules: list, name: str, text: str) -> list:
    """Modules with their parameters read as finite floats."""
    out = []
    for sym, args in modules:
        values = []
        for a in args:
            try:
                number = float(a)
            except ValueError:
                raise ValueError(
                    f"`{name}` parameters must be numbers; got {a!r} in {text[:60]!r}"
                ) from None
            if not np.isfinite(number):
                raise ValueError(f"`{name}` parameters must be finite; got {a!r} in {text[:60]!r}")
            values.append(number)
        out.append((sym, tuple(values)))
    return out


def _check_picks(name: str, picks: Any) -> list[int]:
    if isinstance(picks, (str, bytes)) or not isinstance(picks, (Sequence, np.ndarray)):
        raise ValueError(
            f"`{name}` must be a list of alternative indices (integers); got {picks!r}"
        )
    return [check_int(f"{name}[{i}]", c, low=0) for i, c in enumerate(picks)]


def _check_choices(choices: Any) -> list[list[int]]:
    if isinstance(choices, (str, bytes)) or not isinstance(choices, (Sequence, np.ndarray)):
        raise ValueError(
            f"`choices` must be a list with one list of indices per step; got {choices!r}"
        )
    return [_check_picks(f"choices[{k}]", picks) for k, picks in enumerate(choices)]


def _check_limit(value: Any) -> int:
    return check_int("max_length", value, low=1)


def _too_long(step: int, length: int, limit: int) -> ValueError:
    return ValueError(
        f"step {step + 1} would make a string of {length:,} symbols, more than max_length = "
        f"{limit:,}; derive fewer steps, or pass max_length={length} if you mean it"
    )


class _Picker:
    """Chooses among alternatives: from explicit ``choices`` or at random with ``rng``."""

    def __init__(self, step: int, rng, picks) -> None:
        self.step, self.rng, self.picks, self.used = step, rng, picks, 0

    def __call__(self, members: list[Production]) -> int:
        k = len(members)
        if self.picks is not None:
            if self.used >= len(self.picks):
                raise ValueError(
                    f"`choices` for step {self.step} has {len(self.picks)} entries; "
                    "more occurrences with alternatives need one"
                )
            c = self.picks[self.used]
            self.used += 1
            if not 0 <= c < k:
                raise ValueError(
                    f"`choices` for step {self.step}, entry {self.used - 1}: "
                    f"{members[0].predecessor!r} has {k} alternatives (0 to {k - 1}); got {c}"
                )
            return c
        if self.rng is None:
            raise ValueError(
                f"{members[0].predecessor!r} has {k} alternative productions; pass rng="
                "np.random.default_rng(seed) to choose at random, or choices= to pick them"
            )
        return int(self.rng.choice(k, p=_probabilities(members)))

    def finish(self) -> None:
        if self.picks is not None and self.used != len(self.picks):
            raise ValueError(
                f"`choices` for step {self.step} has {len(self.picks)} entries but the "
                f"string has {self.used} occurrence(s) with alternatives"
            )


def _probabilities(members: list[Production]) -> np.ndarray:
    if members[0].probability is None:
        return np.full(len(members), 1.0 / len(members))
    p = np.array([m.probability for m in members])
    return p / p.sum()


def _replace_all(string: str, rules: dict[str, str]) -> str:
    """Parallel replacement of single characters by strings with ``str.replace``.

    Each predecessor first becomes a placeholder character that occurs nowhere in the
    string or the successors, then each placeholder becomes its successor: ``str.replace``
    runs at memory speed, faster than ``str.translate`` with strings as values (the
    figures are in docs/design-notes/face.md).
    """
    rules = {sym: succ for sym, succ in rules.items() if succ != sym}
    if not rules:
        return string
    taken = "".join(rules.values()) + "".join(rules)
    candidates = (chr(c) for c in [*range(1, 32), *range(0xE000, 0xF900)])
    marks = {}
    for sym in rules:
        for c in candidates:
            if c not in taken and c not in string:
                marks[sym] = c
                break
        else:  # pragma: no cover - needs 6,000 distinct symbols in one string
            return string.translate({ord(k): v for k, v in rules.items()})
    for sym, mark in marks.items():
        string = string.replace(sym, mark)
    for sym, mark in marks.items():
        string = string.replace(mark, rules[sym])
    return string


def _rewrite_simple(string: str, plan: _Plan, step: int, rng, picks, limit: int) -> str:
    """Context-free, condition-free, non-parametric: string replacement or a numpy gather.

    A deterministic grammar is one parallel replacement (:func:`_replace_all`). With
    alternatives, each symbol gets the token of its successor (:func:`_successor_tokens`)
    and the new string is gathered from the successors in one go (:func:`_gather`).
    """
    if plan.deterministic:
        growth = sum(
            string.count(sym) * (len(succ[0]) - 1) for sym, succ in plan.successors.items()
        )
        if len(string) + growth > limit:
            raise _too_long(step, len(string) + growth, limit)
        return _replace_all(string, {sym: succ[0] for sym, succ in plan.successors.items()})
    codes = np.frombuffer(string.encode("utf-32-le"), dtype=np.uint32)
    pieces, token = _successor_tokens(codes, plan, step, rng, picks)
    return _gather(codes, pieces, token, step, limit)


def _successor_tokens(
    codes: np.ndarray, plan: _Plan, step: int, rng, picks
) -> tuple[list[str], np.ndarray]:
    """Every successor string (``pieces``) and, per symbol, the index of its successor
    among them (-1 for a symbol copied as it is), alternatives chosen by ``picks`` or ``rng``."""
    pieces: list[str] = []
    token = np.full(codes.size, -1, dtype=np.int64)
    multi = {sym for sym, succ in plan.successors.items() if len(succ) > 1}
    if picks is not None:
        occurrences = np.flatnonzero(np.isin(codes, [ord(s) for s in multi]))
        if len(picks) != occurrences.size:
            raise ValueError(
                f"`choices` for step {step} has {len(picks)} entries but the string has "
                f"{occurrences.size} occurrence(s) with alternatives"
            )
        picked = np.asarray(picks, dtype=np.int64)
    for sym, succ in plan.successors.items():
        ids = np.arange(len(pieces), len(pieces) + len(succ))
        pieces.extend(succ)
        where = np.flatnonzero(codes == ord(sym))
        if len(succ) == 1:
            token[where] = ids[0]
            continue
        if picks is not None:
            chosen = picked[np.searchsorted(occurrences, where)]
            bad = np.flatnonzero((chosen < 0) | (chosen >= len(succ)))
            if bad.size:
                raise ValueError(
                    f"`choices` for step {step}: {sym!r} has {len(succ)} alternatives "
                    f"(0 to {len(succ) - 1}); got {int(chosen[bad[0]])}"
                )
        elif rng is None:
            raise ValueError(
                f"{sym!r} has {len(succ)} alternative productions; pass rng="
                "np.random.default_rng(seed) to choose at random, or choices= to pick them"
            )
        else:
            chosen = rng.choice(
                len(succ), size=where.size, p=_probabilities(plan.by_symbol[sym][0])
            )
        token[where] = ids[chosen]
    return pieces, token


def _gather(codes: np.ndarray, pieces: list[str], token: np.ndarray, step: int, limit: int) -> str:
    """The rewritten string: each symbol's successor ``pieces[token]`` (itself where the
    token is -1), copied by one index gather from the successors followed by the input."""
    lengths_table = np.array([len(p) for p in pieces], dtype=np.int64)
    kept = token < 0
    lengths = np.where(kept, 1, lengths_table[np.maximum(token, 0)])
    total = int(lengths.sum())
    if total > limit:
        raise _too_long(step, total, limit)
    source = np.frombuffer("".join(pieces).encode("utf-32-le"), dtype=np.uint32)
    starts_table = (
        np.concatenate([[0], np.cumsum(lengths_table)[:-1]]) if pieces else np.zeros(0, np.int64)
    )
    # gather from [all successors..., the input string]: kept symbols copy themselves
    source = np.concatenate([source, codes])
    start = np.where(
        kept,
        source.size - codes.size + np.arange(codes.size),
        starts_table[np.maximum(token, 0)] if pieces else 0,
    )
    out_start = np.cumsum(lengths) - lengths
    index = np.repeat(start - out_start, lengths) + np.arange(total)
    return source[index].tobytes().decode("utf-32-le")


def _neighbours(modules: list, ignore: frozenset) -> tuple[list, list]:
    """Index of each module's left and right context module (None at an end), following
    branches: ``[`` and ``]`` are structure, symbols in ``ignore`` are skipped."""
    n = len(modules)
    left: list = [None] * n
    right: list = [None] * n
    last: int | None = None
    stack: list = []
    for i, (sym, _) in enumerate(modules):
        if sym == "[":
            stack.append(last)
        elif sym == "]":
            if not stack:
                raise ValueError(f"unmatched ']' at position {i + 1} of the string")
            last = stack.pop()
        else:
            left[i] = last
            if sym not in ignore:
                last = i
    nxt, stack = None, []
    for i in range(n - 1, -1, -1):
        sym = modules[i][0]
        if sym == "]":
            stack.append(nxt)
            nxt = None
        elif sym == "[":
            nxt = stack.pop() if stack else None
        else:
            right[i] = nxt
            if sym not in ignore:
                nxt = i
    return left, right


def _bind(names: dict, pattern: tuple, modules: list, i: int, link: list) -> bool:
    """Match context ``pattern`` walking from module ``i`` along ``link``; bind parameters."""
    j = i
    for sym, formal in pattern:
        j = link[j]
        if j is None or modules[j][0] != sym or len(modules[j][1]) != len(formal):
            return False
        names.update(zip(formal, modules[j][1], strict=True))
    return True


def _rewrite_general(
    modules: list, plan: _Plan, ignore: frozenset, step: int, rng, picks, limit: int
) -> list:
    left: list = []
    right: list = []
    if plan.contextual:
        left, right = _neighbours(modules, ignore)
    pick = _Picker(step, rng, picks)
    chosen: list = []
    total = 0
    for i, (sym, values) in enumerate(modules):
        selected = None
        for members in plan.by_symbol.get(sym, ()):
            head = members[0]
            if len(head.params) != len(values):
                continue
            names = dict(zip(head.params, values, strict=True))
            if head.left and not _bind(names, tuple(reversed(head.left)), modules, i, left):
                continue
            if head.right and not _bind(names, head.right, modules, i, right):
                continue
            if not head.holds(names):
                continue
            selected = (members[pick(members)] if len(members) > 1 else head, names)
            break
        chosen.append(selected)
        total += 1 if selected is None else len(selected[0].successor)
    pick.finish()
    if total > limit:
        raise _too_long(step, total, limit)
    out: list = []
    for module, selected in zip(modules, chosen, strict=True):
        if selected is None:
            out.append(module)
        else:
            out.extend(selected[0].expand(selected[1]))
    return out
