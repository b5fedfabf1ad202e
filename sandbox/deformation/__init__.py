"""Deformations (section 17.3): global taper, twist and bend (Barr 1984) and non-uniform scale,
a local pull that spreads over the surface, and free-form deformation by a lattice of
control points (Sederberg and Parry 1986).

Taught in: chapters/05_deformations.ipynb.
"""

from .global_deform import (
    AXES,
    DEFORMER_KINDS,
    bend,
    compose,
    deformer,
    nonuniform_scale,
    taper,
    taper_jacobian,
    twist,
    twist_jacobian,
)
from .lattice import (
    BoundPoints,
    Lattice,
    bernstein,
    travelling_bulge,
)
from .lattice_keys import (
    KeyedLattice,
    squash_lean_pose,
)
from .local import (
    ATTENUATIONS,
    METRICS,
    LocalPull,
    attenuation,
    local_deform,
    local_pull,
    local_weights,
    surface_distances,
)
from .meshes import (
    SheetMesh,
    closed_lips,
    folded_strip,
    grid_mesh,
)
from .shapes import (
    SolidMesh,
    arm_mesh,
    bar_mesh,
    cylinder_mesh,
)
from .solids import (
    enclosing_lattice,
    lattice_edges,
    uv_sphere,
)

__all__ = [
    "arm_mesh",
    "attenuation",
    "ATTENUATIONS",
    "AXES",
    "bar_mesh",
    "bend",
    "bernstein",
    "BoundPoints",
    "closed_lips",
    "compose",
    "cylinder_mesh",
    "deformer",
    "DEFORMER_KINDS",
    "enclosing_lattice",
    "folded_strip",
    "grid_mesh",
    "KeyedLattice",
    "Lattice",
    "lattice_edges",
    "local_deform",
    "local_pull",
    "local_weights",
    "LocalPull",
    "METRICS",
    "nonuniform_scale",
    "SheetMesh",
    "SolidMesh",
    "squash_lean_pose",
    "surface_distances",
    "taper",
    "taper_jacobian",
    "travelling_bulge",
    "twist",
    "twist_jacobian",
    "uv_sphere",
]
