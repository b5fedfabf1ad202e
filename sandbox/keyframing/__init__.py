"""Keyframing (section 17.2): tracks through keys with step, linear, Catmull-Rom and
Kochanek-Bartels interpolation, key edits, and animations made of several tracks.

Taught in: chapters/02_keyframing.ipynb.
"""

from .interval_lookup import (
    IntervalLookup,
    search_interval,
)
from .keyed_curve import (
    Interpolant,
    KeyedCurve,
    SegmentTimes,
    check_key_times,
    frame_times,
)
from .keysets import (
    Animation,
    delete_key,
    insert_key,
    move_key,
    nearest_key,
)
from .track import (
    END_CONDITIONS,
    TRACK_EXTRAPOLATIONS,
    TRACK_INTERPOLATIONS,
    Keys,
    Track,
    check_keys,
    hermite_segment,
    printed_tcb_tangents,
    tcb_tangents,
)

__all__ = [
    "Animation",
    "check_key_times",
    "check_keys",
    "delete_key",
    "END_CONDITIONS",
    "frame_times",
    "hermite_segment",
    "insert_key",
    "Interpolant",
    "IntervalLookup",
    "KeyedCurve",
    "Keys",
    "move_key",
    "nearest_key",
    "printed_tcb_tangents",
    "search_interval",
    "SegmentTimes",
    "tcb_tangents",
    "Track",
    "TRACK_EXTRAPOLATIONS",
    "TRACK_INTERPOLATIONS",
]
