"""Physics-based animation (section 17.5): difference operators, explicit, implicit and
symplectic integrators and their stability, the heat equation on a grid, and a mass-spring
cloth stepped semi-implicitly or implicitly.

Taught in: chapters/10_physics.ipynb.
"""

from .cloth import (
    CLOTH_METHODS,
    CORNERS,
    Cloth,
    ClothClip,
    ClothInstabilityError,
)
from .colliders import (
    CollisionTests,
    check_colliders,
    close_pairs,
    collision_tests,
)
from .differences import (
    SCHEMES,
    backward_difference,
    central_difference,
    difference,
    difference_errors,
    fit_order,
    forward_difference,
    sampled_difference,
)
from .heat import (
    HEAT_METHODS,
    HeatGrid,
    HeatStencil,
    ftcs_limit,
    heat_stencil,
    sine_mode_factor,
)
from .integrators import (
    METHODS,
    OdeProblem,
    UnstableStepError,
    decay,
    integrate,
    oscillator_stability_limit,
    spring_oscillator,
    stability_limit,
)

__all__ = [
    "backward_difference",
    "central_difference",
    "check_colliders",
    "close_pairs",
    "Cloth",
    "CLOTH_METHODS",
    "ClothClip",
    "ClothInstabilityError",
    "collision_tests",
    "CollisionTests",
    "CORNERS",
    "decay",
    "difference",
    "difference_errors",
    "fit_order",
    "forward_difference",
    "ftcs_limit",
    "HEAT_METHODS",
    "heat_stencil",
    "HeatGrid",
    "HeatStencil",
    "integrate",
    "METHODS",
    "OdeProblem",
    "oscillator_stability_limit",
    "sampled_difference",
    "SCHEMES",
    "sine_mode_factor",
    "spring_oscillator",
    "stability_limit",
    "UnstableStepError",
]
