"""Particle systems (section 17.7): emitters, forces, colliders and the system that
steps them, with scenes (fountain, fireworks, smoke).

Taught in: chapters/15_particles.ipynb.
"""

from .colliders import (
    PlaneCollider,
    SphereCollider,
)
from .emitters import (
    BoxEmitter,
    ConeEmitter,
    Emitter,
    PointEmitter,
    SphereEmitter,
)
from .forces import (
    Attractor,
    Drag,
    Gravity,
    Wind,
)
from .scenes import (
    figure_17_29,
    fireworks,
    fountain,
    smoke,
    tunnelled_fraction,
    tunnelling,
)
from .system import (
    ParticleClip,
    ParticleSystem,
)

__all__ = [
    "Attractor",
    "BoxEmitter",
    "ConeEmitter",
    "Drag",
    "Emitter",
    "figure_17_29",
    "fireworks",
    "fountain",
    "Gravity",
    "ParticleClip",
    "ParticleSystem",
    "PlaneCollider",
    "PointEmitter",
    "smoke",
    "SphereCollider",
    "SphereEmitter",
    "tunnelled_fraction",
    "tunnelling",
    "Wind",
]
