"""L-systems (section 17.6): parallel string rewriting, its written notation, a gallery
of grammars, and the turtle that draws the strings as plants.

Taught in: chapters/13_lsystems.ipynb.
"""

from .examples import (
    CHAPTER_CHOICES,
    CHAPTER_PRINTED,
    EXAMPLES,
    example,
)
from .interpretation import (
    TurtleDrawing,
    turtle,
)
from .lsystem import (
    LSystem,
    parse_productions,
    parse_stages,
)
from .notation import (
    Module,
    Production,
    format_modules,
    parse_modules,
    parse_production,
)

__all__ = [
    "CHAPTER_CHOICES",
    "CHAPTER_PRINTED",
    "example",
    "EXAMPLES",
    "format_modules",
    "LSystem",
    "Module",
    "parse_modules",
    "parse_production",
    "parse_productions",
    "parse_stages",
    "Production",
    "turtle",
    "TurtleDrawing",
]
