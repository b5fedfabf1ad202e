"""Checkers for the "Try it" exercises: each compares a student's function with the core
on seeded random inputs and explains the first place they differ.
"""

from .checking import (
    CheckResult,
)
from .deformation import (
    check_attenuation,
    check_bernstein_point,
    check_composition_order,
    check_twist,
)
from .face import (
    check_blend,
)
from .flocking import (
    check_allocation,
    check_separation,
)
from .keyframing import (
    check_hermite_segment,
    check_tcb_tangents,
)
from .kinematics import (
    check_blend_vertex,
    check_fk_two_link,
    check_jacobian_column,
)
from .life import (
    check_cell_rule,
    check_neighbour_counts,
)
from .lsystem import (
    check_rewrite,
    check_turtle_end,
)
from .mocap import (
    check_crossfade,
    check_foot_contacts,
    check_joint_centre,
    check_triangulation,
)
from .motion import (
    check_chord_table,
    check_u_of_s,
)
from .principles import (
    check_smoothstep,
    check_squash_scales,
)
from .rotations import (
    check_quat_multiply,
    check_slerp,
)

__all__ = [
    "check_allocation",
    "check_attenuation",
    "check_bernstein_point",
    "check_blend",
    "check_blend_vertex",
    "check_cell_rule",
    "check_chord_table",
    "check_composition_order",
    "check_crossfade",
    "check_fk_two_link",
    "check_foot_contacts",
    "check_hermite_segment",
    "check_jacobian_column",
    "check_joint_centre",
    "check_neighbour_counts",
    "check_quat_multiply",
    "check_rewrite",
    "check_separation",
    "check_slerp",
    "check_smoothstep",
    "check_squash_scales",
    "check_tcb_tangents",
    "check_triangulation",
    "check_turtle_end",
    "check_twist",
    "check_u_of_s",
    "CheckResult",
]
