"""Orientations (section 17.2.2): quaternions, their interpolation (slerp, nlerp, squad),
Euler and fixed angles with their gimbal lock, rotation matrices, keyframed orientations.

Conventions: quaternions scalar-first ``[s, x, y, z]``, Hamilton product, active rotations
of column vectors, radians.

Taught in: chapters/04_rotations.ipynb.
"""

from .conversions import (
    check_rotation_matrix,
    matrix_from_quat,
    matrix_lerp,
    quat_from_matrix,
)
from .euler import (
    euler_from_matrix,
    euler_from_quat,
    EULER_ORDERS,
    euler_rates_jacobian,
    GIMBAL_LOCK_TOL,
    GimbalLockWarning,
    matrix_from_euler,
    quat_from_euler,
)
from .interpolation import (
    align_keys,
    quat_de_casteljau,
    quat_nlerp,
    quat_slerp,
    quat_squad,
    quat_squad_segment,
    squad_control_points,
)
from .quaternion import (
    axis_angle_from_quat,
    check_quat,
    quat_angle_between,
    quat_canonical,
    quat_conjugate,
    quat_distance,
    quat_exp,
    quat_from_axis_angle,
    quat_identity,
    quat_inverse,
    quat_log,
    quat_multiply,
    quat_norm,
    quat_normalize,
    quat_rotate,
    random_quat,
    ZERO_NORM,
)
from .quaternion_track import (
    EXTRAPOLATIONS,
    INTERPOLATIONS,
    QuaternionKeys,
    QuaternionTrack,
)

__all__ = [
    "align_keys",
    "axis_angle_from_quat",
    "check_quat",
    "check_rotation_matrix",
    "euler_from_matrix",
    "euler_from_quat",
    "EULER_ORDERS",
    "euler_rates_jacobian",
    "EXTRAPOLATIONS",
    "GIMBAL_LOCK_TOL",
    "GimbalLockWarning",
    "INTERPOLATIONS",
    "matrix_from_euler",
    "matrix_from_quat",
    "matrix_lerp",
    "quat_angle_between",
    "quat_canonical",
    "quat_conjugate",
    "quat_de_casteljau",
    "quat_distance",
    "quat_exp",
    "quat_from_axis_angle",
    "quat_from_euler",
    "quat_from_matrix",
    "quat_identity",
    "quat_inverse",
    "quat_log",
    "quat_multiply",
    "quat_nlerp",
    "quat_norm",
    "quat_normalize",
    "quat_rotate",
    "quat_slerp",
    "quat_squad",
    "quat_squad_segment",
    "QuaternionKeys",
    "QuaternionTrack",
    "random_quat",
    "squad_control_points",
    "ZERO_NORM",
]
