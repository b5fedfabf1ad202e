"""Articulated figures (section 17.4): skeletons, forward kinematics with a matrix stack,
inverse kinematics, and skinning a mesh to the bones.

Taught in: chapters/06_skeletons_ik.ipynb and chapters/07_skinning.ipynb.
"""

from .examples import (
    humanoid,
    planar_chain,
    serial_chain,
)
from .forward import (
    MIN_STEP,
    FKStep,
    dof_axes,
    finite_difference_jacobian,
    forward_kinematics,
    forward_kinematics_vectorized,
    jacobian,
    joint_positions,
    local_transforms,
)
from .ik import (
    METHODS,
    Goal,
    IKReport,
    TwoLinkSolution,
    solve,
    two_link_ik,
)
from .skeleton import (
    JOINT_TYPES,
    Skeleton,
    check_limits,
    check_skeleton,
)
from .skinning import (
    TubeArm,
    bone_distances,
    corrective_bulge,
    dense_weights,
    distance_weights,
    linear_blend_skin,
    nearest_joint,
    normalize_weights,
    point_segment_distance,
    rigid_skin,
    skinning_matrices,
    tube_arm,
)

__all__ = [
    "bone_distances",
    "check_limits",
    "check_skeleton",
    "corrective_bulge",
    "dense_weights",
    "distance_weights",
    "dof_axes",
    "finite_difference_jacobian",
    "FKStep",
    "forward_kinematics",
    "forward_kinematics_vectorized",
    "Goal",
    "humanoid",
    "IKReport",
    "jacobian",
    "joint_positions",
    "JOINT_TYPES",
    "linear_blend_skin",
    "local_transforms",
    "METHODS",
    "MIN_STEP",
    "nearest_joint",
    "normalize_weights",
    "planar_chain",
    "point_segment_distance",
    "rigid_skin",
    "serial_chain",
    "Skeleton",
    "skinning_matrices",
    "solve",
    "tube_arm",
    "TubeArm",
    "two_link_ik",
    "TwoLinkSolution",
]
