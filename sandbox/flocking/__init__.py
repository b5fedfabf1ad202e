"""Flocking (section 17.7): boids that see their neighbours, the urges they feel, the
allocation of a bounded acceleration among the urges, and scenes with obstacles and goals.

Taught in: chapters/14_flocking.ipynb.
"""

from .allocation import (
    allocate_acceleration,
    allocation_fractions,
    average_urges,
    clamp_norm,
    clamp_speed,
)
from .environment import (
    LeaderGoal,
    MigrationGoal,
    PathGoal,
    PlaneObstacle,
    SphereObstacle,
)
from .flock import (
    COMBINERS,
    URGES,
    Flock,
    FlockClip,
    FlockParams,
    order_parameter,
    spread,
)
from .heading import (
    quat_from_heading,
)
from .neighbours import (
    Neighbours,
    PairSearch,
    find_neighbours,
    nearest_neighbour_distances,
)
from .scenes import (
    obstacle_course,
    random_flock,
    turnback,
)
from .urges import (
    alignment_velocity,
    avoidance_velocity,
    cohesion_velocity,
    external_acceleration,
    external_velocity,
    leader_velocity,
    migration_velocity,
    path_velocity,
    separation_velocity,
    wander_velocity,
)

__all__ = [
    "alignment_velocity",
    "allocate_acceleration",
    "allocation_fractions",
    "average_urges",
    "avoidance_velocity",
    "clamp_norm",
    "clamp_speed",
    "cohesion_velocity",
    "COMBINERS",
    "external_acceleration",
    "external_velocity",
    "find_neighbours",
    "Flock",
    "FlockClip",
    "FlockParams",
    "leader_velocity",
    "LeaderGoal",
    "migration_velocity",
    "MigrationGoal",
    "nearest_neighbour_distances",
    "Neighbours",
    "obstacle_course",
    "order_parameter",
    "PairSearch",
    "path_velocity",
    "PathGoal",
    "PlaneObstacle",
    "quat_from_heading",
    "random_flock",
    "separation_velocity",
    "SphereObstacle",
    "spread",
    "turnback",
    "URGES",
    "wander_velocity",
]
