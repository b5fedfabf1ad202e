"""The principles of animation as computations (section 17.1): easing, squash and stretch,
a bouncing ball, follow-through with a spring chain, anticipation and exaggeration.

Taught in: chapters/01_principles.ipynb.
"""

from .anticipation import (
    ThreePhaseMotion,
    three_phase_motion,
)
from .bounce import (
    BallTrajectory,
    bouncing_ball,
)
from .easing import (
    EASINGS,
    CubicBezierEasing,
    Easing,
    cubic_bezier,
    ease,
    ease_derivative,
    smoothstep,
)
from .exaggeration import (
    exaggerate,
)
from .follow_through import (
    StabilityWarning,
    spring_chain,
    spring_chain_max_dt,
)
from .squash_and_stretch import (
    deformation_matrix,
    quat_aligning_y,
    squash_stretch,
)

__all__ = [
    "BallTrajectory",
    "bouncing_ball",
    "cubic_bezier",
    "CubicBezierEasing",
    "deformation_matrix",
    "ease",
    "ease_derivative",
    "Easing",
    "EASINGS",
    "exaggerate",
    "quat_aligning_y",
    "smoothstep",
    "spring_chain",
    "spring_chain_max_dt",
    "squash_stretch",
    "StabilityWarning",
    "three_phase_motion",
    "ThreePhaseMotion",
]
