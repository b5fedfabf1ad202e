"""Motion control along a path (section 17.2.1): arc length s(u) and its inverse, the
distance-time functions s(t), and test curves with known lengths.

Taught in: chapters/03_motion_control.ipynb.
"""

from .arclength import (
    METHODS,
    ArcLengthTable,
    ConvergenceWarning,
    arc_length,
)
from .curves import (
    CircleArc,
    CubicBezier,
    Helix,
)
from .distance_time import (
    PROFILES,
    ConstantAcceleration,
    ConstantSpeed,
    DistanceCurve,
    DistanceTime,
    EaseInOut,
    IntegratedDistance,
    Reparameterized,
    from_acceleration,
    from_velocity,
    reparameterize,
)

__all__ = [
    "arc_length",
    "ArcLengthTable",
    "CircleArc",
    "ConstantAcceleration",
    "ConstantSpeed",
    "ConvergenceWarning",
    "CubicBezier",
    "DistanceCurve",
    "DistanceTime",
    "EaseInOut",
    "from_acceleration",
    "from_velocity",
    "Helix",
    "IntegratedDistance",
    "METHODS",
    "PROFILES",
    "reparameterize",
    "Reparameterized",
]
