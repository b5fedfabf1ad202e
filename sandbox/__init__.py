"""Anima Sandbox core: the algorithms of computer animation on numpy arrays.

One subpackage per chapter theme, each re-exporting its chapter's API, for example
``from sandbox.rotations import quat_slerp, matrix_from_quat``: :mod:`sandbox.principles`,
:mod:`~sandbox.keyframing`, :mod:`~sandbox.motion`, :mod:`~sandbox.rotations`,
:mod:`~sandbox.deformation`, :mod:`~sandbox.kinematics`, :mod:`~sandbox.face`,
:mod:`~sandbox.automata`, :mod:`~sandbox.lsystems`, :mod:`~sandbox.flocking`,
:mod:`~sandbox.particles` and the exercise checkers in :mod:`~sandbox.exercises`. The
validators every package shares are in :mod:`sandbox.checks`, row norms and unit vectors in
:mod:`sandbox.vectors`, vertex normals of triangle meshes in :mod:`sandbox.mesh_normals`. The
core imports numpy and scipy only; views live in ``widgets``.

Conventions (decided once, see chapters/00_welcome.ipynb): right-handed, y-up,
active rotations of column vectors, radians and seconds, quaternions scalar-first
``[s, x, y, z]`` with the Hamilton product.
"""

__version__ = "0.1.0"
