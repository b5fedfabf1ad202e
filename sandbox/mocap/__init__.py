"""Motion capture (section 17.4.2): motion clips and BVH files, a synthetic performer with
skin markers, electromagnetic and optical sensor models, camera calibration and
triangulation, marker tracking, gap filling and filtering, joint centres, foot-skate cleanup,
retargeting and transitions between clips.

Taught in: chapters/09_motion_capture.ipynb.
"""

from .clip import (
    MotionClip,
)

__all__ = [
    "MotionClip",
]
