"""The real capture files shipped with the package, for the chapter and its tests.

Two BVH files from the test data of the public ``bvh-python`` project (MIT licence, kept
beside them in ``sandbox/mocap/data/``): ``mocapbank.bvh``, a 455-frame capture of an
18-joint skeleton, and ``freebvh.bvh``, a 69-frame clip on a Mixamo rig (§17.4.2's real data).

Taught in: chapters/09_motion_capture.ipynb
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..checks import check_choice
from .bvh import BVH, read_bvh

__all__ = ["SAMPLE_BVH_FILES", "sample_bvh", "sample_bvh_path"]

SAMPLE_BVH_FILES = ("mocapbank.bvh", "freebvh.bvh")
"""The capture files shipped with the package."""


def sample_bvh_path(name: str) -> Path:
    """Where the shipped file ``name`` (one of :data:`SAMPLE_BVH_FILES`) lies."""
    check_choice("name", name, SAMPLE_BVH_FILES)
    return Path(str(resources.files("sandbox.mocap") / "data" / name))


def sample_bvh(name: str) -> BVH:
    """The shipped file ``name`` (one of :data:`SAMPLE_BVH_FILES`), read."""
    return read_bvh(sample_bvh_path(name))
