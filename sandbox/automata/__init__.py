"""Cellular automata (section 17.6): Conway's Game of Life on a board, its patterns and
the RLE file format, and a 3-D automaton that grows clouds.

Taught in: chapters/12_cellular_automata.ipynb.
"""

from .clouds import (
    cloud_run,
    cloud_step,
    diffuse,
    random_vapour,
    saturation_profile,
    voxel_points,
)
from .life import (
    BOUNDARIES,
    RULES,
    Rule,
    check_board,
    history,
    neighbour_counts,
    parse_rule,
    period,
    reference_step,
    run,
    settled_at,
    step,
)
from .patterns import (
    PATTERNS,
    pattern,
    place,
)
from .rle import (
    parse_rle,
    to_rle,
)

__all__ = [
    "BOUNDARIES",
    "check_board",
    "cloud_run",
    "cloud_step",
    "diffuse",
    "history",
    "neighbour_counts",
    "parse_rle",
    "parse_rule",
    "pattern",
    "PATTERNS",
    "period",
    "place",
    "random_vapour",
    "reference_step",
    "Rule",
    "RULES",
    "run",
    "saturation_profile",
    "settled_at",
    "step",
    "to_rle",
    "voxel_points",
]
