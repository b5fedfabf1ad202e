"""Deformations (section 17.3): global taper, twist and bend (Barr 1984) and non-uniform scale,
a local pull that spreads over the surface, and free-form deformation by a lattice of
control points (Sederberg and Parry 1986).

Taught in: chapters/05_deformations.ipynb.
"""

from .global_deform import (
    AXES,
    bend,
    compose,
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
from .local import (
    ATTENUATIONS,
    METRICS,
    attenuation,
    local_deform,
    surface_distances,
)
from .meshes import (
    SheetMesh,
    closed_lips,
    folded_strip,
    grid_mesh,
)

__all__ = [
    "attenuation",
    "ATTENUATIONS",
    "AXES",
    "bend",
    "bernstein",
    "BoundPoints",
    "closed_lips",
    "compose",
    "folded_strip",
    "grid_mesh",
    "Lattice",
    "local_deform",
    "METRICS",
    "nonuniform_scale",
    "SheetMesh",
    "surface_distances",
    "taper",
    "taper_jacobian",
    "travelling_bulge",
    "twist",
    "twist_jacobian",
]
