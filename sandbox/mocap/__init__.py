"""Motion capture (section 17.4.2): motion clips and BVH files, a synthetic performer with
skin markers, electromagnetic and optical sensor models, camera calibration and
triangulation, marker tracking, gap filling and filtering, joint centres, foot-skate cleanup,
retargeting and transitions between clips.

Taught in: chapters/09_motion_capture.ipynb.
"""

from .bvh import (
    BVH,
    EXAMPLE_BVH,
    bvh_from_clip,
    read_bvh,
    write_bvh,
)
from .cameras import (
    Camera,
    ParallaxWarning,
    Triangulation,
    calibrate_dlt,
    look_at_camera,
    ring_of_cameras,
    triangulate,
)
from .clip import (
    MotionClip,
)
from .footskate import (
    FootSkate,
    SkateCleanup,
    clean_foot_skate,
    contact_intervals,
    foot_contacts,
    foot_skate,
)
from .joint_centres import (
    PoseFit,
    bone_lengths,
    fit_poses,
    joint_centres_from_pairs,
    joint_centres_from_single,
)
from .performer import (
    MarkerSet,
    Performance,
    skin_markers,
    walk,
)
from .retargeting import (
    ConstraintErrors,
    Retargeted,
    RetargetSweep,
    leg_length,
    retarget,
    retarget_errors,
    scaled_humanoid,
)
from .sensors import (
    OpticalReadings,
    electromagnetic_readings,
    optical_readings,
    segment_distance,
)
from .stage import (
    BONE_RADIUS,
    STAGE_ANGLES,
    Capture,
    body_capsules,
    capture,
    error_by_cameras,
    frustum,
    stage_cameras,
)
from .tracking import (
    FilterEffect,
    Markers,
    Relabelled,
    fill_gaps,
    filter_effect,
    relabel,
    smooth,
)
from .transitions import (
    Stitched,
    Transition,
    align,
    best_transition,
    blend_weights,
    crossfade,
    heading,
    pose_distance,
    stitch,
)

__all__ = [
    "align",
    "best_transition",
    "blend_weights",
    "body_capsules",
    "bone_lengths",
    "BONE_RADIUS",
    "BVH",
    "bvh_from_clip",
    "calibrate_dlt",
    "Camera",
    "Capture",
    "capture",
    "clean_foot_skate",
    "ConstraintErrors",
    "contact_intervals",
    "crossfade",
    "electromagnetic_readings",
    "error_by_cameras",
    "EXAMPLE_BVH",
    "fill_gaps",
    "filter_effect",
    "FilterEffect",
    "fit_poses",
    "foot_contacts",
    "foot_skate",
    "FootSkate",
    "frustum",
    "heading",
    "joint_centres_from_pairs",
    "joint_centres_from_single",
    "leg_length",
    "look_at_camera",
    "Markers",
    "MarkerSet",
    "MotionClip",
    "optical_readings",
    "OpticalReadings",
    "ParallaxWarning",
    "Performance",
    "pose_distance",
    "PoseFit",
    "read_bvh",
    "relabel",
    "Relabelled",
    "retarget",
    "retarget_errors",
    "Retargeted",
    "RetargetSweep",
    "ring_of_cameras",
    "scaled_humanoid",
    "segment_distance",
    "SkateCleanup",
    "skin_markers",
    "smooth",
    "STAGE_ANGLES",
    "stage_cameras",
    "stitch",
    "Stitched",
    "Transition",
    "triangulate",
    "Triangulation",
    "walk",
    "write_bvh",
]
