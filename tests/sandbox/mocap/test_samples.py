"""Tests for sandbox.mocap.samples: the shipped BVH files are byte for byte the shared ones
(whose published facts test_bvh checks), and read with the counts their headers state."""

from pathlib import Path

import pytest

from sandbox.mocap import SAMPLE_BVH_FILES, sample_bvh, sample_bvh_path

SHARED = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "bvh"


@pytest.mark.parametrize("name", SAMPLE_BVH_FILES)
def test_the_shipped_files_are_the_shared_ones(name):
    if not SHARED.is_dir():
        pytest.fail(f"the shared BVH files are missing: expected them in {SHARED}")
    assert sample_bvh_path(name).read_bytes() == (SHARED / name).read_bytes()


@pytest.mark.parametrize("name, joints, frames", [("mocapbank.bvh", 19, 455),
                                                  ("freebvh.bvh", 55, 69)])
def test_the_shipped_files_read(name, joints, frames):
    bvh = sample_bvh(name)
    assert len(bvh.joints) == joints and bvh.motion.shape[0] == frames


def test_an_unknown_sample_is_named():
    with pytest.raises(ValueError, match="name"):
        sample_bvh("walk.bvh")
