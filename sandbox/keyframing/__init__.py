"""Keyframing (section 17.2): tracks through keys with step, linear, Catmull-Rom and
Kochanek-Bartels interpolation, key edits, and animations made of several tracks.

Taught in: chapters/02_keyframing.ipynb.
"""

from .interval_lookup import (
    IntervalLookup,
    search_interval,
)
from .keysets import (
    Animation,
    delete_key,
    insert_key,
    move_key,
    nearest_key,
)
from .track import (
    check_keys,
    END_CONDITIONS,
    EXTRAPOLATIONS,
    frame_times,
    hermite_segment,
    INTERPOLATIONS,
    KeyedSpan,
    Keys,
    printed_tcb_tangents,
    tcb_tangents,
    Track,
)

__all__ = [
    "Animation",
    "check_keys",
    "delete_key",
    "END_CONDITIONS",
    "EXTRAPOLATIONS",
    "frame_times",
    "hermite_segment",
    "insert_key",
    "INTERPOLATIONS",
    "IntervalLookup",
    "KeyedSpan",
    "Keys",
    "move_key",
    "nearest_key",
    "printed_tcb_tangents",
    "search_interval",
    "tcb_tangents",
    "Track",
]
