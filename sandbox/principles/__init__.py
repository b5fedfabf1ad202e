"""The principles of animation as computations (section 17.1): easing, squash and stretch,
a bouncing ball, follow-through with a spring chain, anticipation and exaggeration.

Taught in: chapters/01_principles.ipynb.
"""

from .easing import (
    cubic_bezier,
    CubicBezierEasing,
    ease,
    ease_derivative,
    Easing,
    EASINGS,
    smoothstep,
)
from .principles import (
    BallTrajectory,
    bouncing_ball,
    deformation_matrix,
    exaggerate,
    quat_aligning_y,
    spring_chain,
    spring_chain_max_dt,
    squash_stretch,
    StabilityWarning,
    three_phase_motion,
    ThreePhaseMotion,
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
