"""A gallery of L-systems for the lessons: the chapter's own grammar and classics from ABOP.

Each entry of :data:`EXAMPLES` holds the grammar (``axiom``, ``productions`` and, where
used, ``ignore`` and ``stages``) and how to draw it (``angle`` in degrees, suggested
``steps``, ``dims``). :func:`example` builds the :class:`~sandbox.lsystems.lsystem.LSystem`.

The chapter's example (§17.6, Figure 17.27) has two productions for ``A`` and two for
``B``, so which string comes out depends on the choices made at each step.
:data:`CHAPTER_CHOICES` are the choices that give the derivation printed in the book, and
:data:`CHAPTER_PRINTED` is that derivation as printed. Its last step is misprinted: in
``[+ff@]f[+fB]fB`` the final ``fB`` can only become ``ffB`` or ``ff@``, so the printed
``...fff@`` has one ``f`` too many; the productions give ``[+ff@]f[+ff@]ff@``.

References
----------
Prusinkiewicz & Lindenmayer, *The Algorithmic Beauty of Plants* (1990): the algae
(§1.2), the quadratic Koch island (Fig. 1.8), the plant of Fig. 1.24f, the stochastic
plant of Fig. 1.27, the signal of §1.8 and the parametric system of §1.10.1.

Taught in: chapters/13_lsystems.ipynb
"""

from __future__ import annotations

from typing import Any

from .lsystem import LSystem

__all__ = ["CHAPTER_CHOICES", "CHAPTER_PRINTED", "EXAMPLES", "example"]

#: Choice of alternative at each occurrence with alternatives, per step (0 = first listed).
CHAPTER_CHOICES = [[], [0], [0, 0], [1, 0, 1], [1, 1]]
#: The derivation exactly as printed in §17.6 (last step misprinted, see the module docstring).
CHAPTER_PRINTED = ["S", "A", "[+B]fA", "[+fB]f[+B]fA", "[+ff@]f[+fB]fB", "[+ff@]f[+ff@]fff@"]

EXAMPLES: dict[str, dict[str, Any]] = {
    "chapter 17.6": dict(
        axiom="S",
        productions=["S -> A", "A -> [+B]fA", "A -> B", "B -> fB", "B -> f@"],
        angle=60.0,
        steps=5,
        dims=2,
        note="the chapter's grammar (Figure 17.27); A and B have two productions each",
    ),
    "algae": dict(
        axiom="A",
        productions={"A": "AB", "B": "A"},
        angle=0.0,
        steps=7,
        dims=2,
        note="Lindenmayer's algae: string lengths are Fibonacci numbers",
    ),
    "quadratic Koch island": dict(
        axiom="F+F+F+F",
        productions={"F": "F+F-F-FF+F+F-F"},
        angle=90.0,
        steps=2,
        dims=2,
        note="ABOP Fig. 1.8: every F becomes eight; the island stays closed",
    ),
    "fractal plant": dict(
        axiom="X",
        productions={"X": "F-[[X]+X]+F[+FX]-X", "F": "FF"},
        angle=22.5,
        steps=5,
        dims=2,
        note="ABOP Fig. 1.24f: a bracketed plant in 2D",
    ),
    "stochastic plant": dict(
        axiom="F",
        productions=["F -> F[+F]F[-F]F : 0.33", "F -> F[+F]F : 0.33", "F -> F[-F]F : 0.34"],
        angle=25.7,
        steps=5,
        dims=2,
        note="ABOP Fig. 1.27: each seed grows a different plant of the same species",
    ),
    "signal": dict(
        axiom="b[a]a[a]aaa",
        productions=["b < a -> b", "b -> a"],
        angle=45.0,
        steps=4,
        dims=2,
        note="ABOP §1.8: a context-sensitive signal travels from the base along every branch",
    ),
    "parametric": dict(
        axiom="B(2)A(4,4)",
        productions=[
            "A(x,y) : y <= 3 -> A(x*2, x+y)",
            "A(x,y) : y > 3 -> B(x)A(x/y, 0)",
            "B(x) : x < 1 -> C",
            "B(x) : x >= 1 -> B(x-1)",
        ],
        angle=0.0,
        steps=5,
        dims=2,
        note="ABOP §1.10.1: parameters, conditions and their derivation",
    ),
    "parametric tree": dict(
        axiom="A(1)",
        productions=[
            "A(s) : s >= 0.25 -> F(s)[&(40)A(s*0.72)]/(137.5)[&(35)A(s*0.66)]/(137.5)A(s*0.8)",
            "A(s) : s < 0.25 -> F(s)@(0.25)",
        ],
        angle=25.0,
        steps=9,
        dims=3,
        note="branch length shrinks with each order; leaves once the twigs are short",
    ),
    "3D bush": dict(
        axiom="A",
        productions={
            "A": "[&FLA]/////[&FLA]///////[&FLA]",
            "F": "S/////F",
            "S": "FL",
            "L": "[^^@]",
        },
        angle=22.5,
        steps=6,
        dims=3,
        note="after ABOP Fig. 1.25: branches roll by 112.5 and 157.5 degrees, leaves along them",
    ),
    "young and old": dict(
        axiom="FA",
        productions={"A": "F[&&A]////////[&&A]////////[&&A]"},
        stages={3: {"A": "F[&&&&@]/////F[&&&&@]/////A"}},
        angle=15.0,
        steps=7,
        dims=3,
        note="productions that change with age: branching for 3 steps, then only growing leaves",
    ),
}


def example(name: str) -> LSystem:
    """The L-system of :data:`EXAMPLES` ``name``.

    Examples
    --------
    >>> example("algae").derive(5)
    'ABAABABAABAAB'
    """
    if not isinstance(name, str) or name not in EXAMPLES:
        known = ", ".join(repr(k) for k in EXAMPLES)
        raise ValueError(f"`name` must be one of {known}; got {name!r}")
    spec = EXAMPLES[name]
    return LSystem(
        spec["axiom"], spec["productions"], ignore=spec.get("ignore", ""), stages=spec.get("stages")
    )
