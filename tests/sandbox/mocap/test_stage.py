"""Tests for sandbox.mocap.stage: noise-free pixels of unhidden markers come back exactly;
with noise the error falls as cameras are added; with the body hiding markers, adding a
camera never loses a marker (the camera sets are nested); the capsules run along the bones;
a frustum's corners project onto the image's corners."""

import numpy as np
import pytest

from sandbox.mocap import (
    body_capsules,
    capture,
    error_by_cameras,
    frustum,
    identity_kept,
    optical_readings,
    relabel,
    triangulate,
    skin_markers,
    stage_cameras,
    walk,
)


@pytest.fixture(scope="module")
def take():
    performance = walk(n_steps=2)
    markers, _ = skin_markers(performance)
    return performance, markers[::6]


def test_noise_free_unhidden_markers_come_back_exactly(take):
    _, markers = take
    result = capture(markers, n_cameras=3, pixel_noise=0.0, rng=0)
    assert result.recovered == 1.0 and result.valid.all()
    assert result.rms < 1e-9
    np.testing.assert_allclose(result.points, markers, atol=1e-9)


def test_error_falls_as_cameras_are_added(take):
    _, markers = take
    counts, rms, recovered = error_by_cameras(markers, pixel_noise=1.0, seed=3)
    assert counts.tolist() == [2, 3, 4, 5, 6, 7, 8]
    assert (recovered == 1.0).all()
    assert rms[-1] < 0.7 * rms[0]  # 8 cameras against 2
    assert np.polyfit(counts, np.log(rms), 1)[0] < 0  # a falling trend, not one lucky pair


def test_with_the_body_hiding_markers_a_new_camera_never_loses_one(take):
    performance, markers = take
    segments, radii = body_capsules(performance)
    occluders = (segments[::6], radii)
    seen = [capture(markers, n, 0.5, 0, occluders).valid for n in range(2, 9)]
    for fewer, more in zip(seen, seen[1:], strict=False):
        assert (more | ~fewer).all()  # every marker seen with n cameras is seen with n + 1
    assert seen[0].mean() < seen[-1].mean() < 1.0  # some markers stay hidden from all


def test_capsules_run_along_the_bones(take):
    performance, _ = take
    segments, radii = body_capsules(performance, radius=0.03)
    P = performance.joint_positions()
    bones = performance.skeleton.bones
    np.testing.assert_allclose(segments[:, :, 0], P[:, bones[:, 0]], atol=1e-12)
    np.testing.assert_allclose(segments[:, :, 1], P[:, bones[:, 1]], atol=1e-12)
    assert (radii == 0.03).all()


def test_cameras_are_nested_and_frusta_project_onto_the_image_corners():
    eight = stage_cameras(8, (0.0, 1.0, 0.0))
    three = stage_cameras(3, (0.0, 1.0, 0.0))
    for a, b in zip(three, eight, strict=False):
        np.testing.assert_allclose(a.center, b.center, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(eight[0].center - eight[1].center),
                               np.hypot(5.0, 5.0), atol=1e-12)  # 90 degrees apart on r = 5
    pyramid = frustum(eight[2], depth=0.7)
    np.testing.assert_allclose(pyramid[0], eight[2].center, atol=1e-12)
    np.testing.assert_allclose(eight[2].project(pyramid[1:]),
                               [[0, 0], [640, 0], [640, 480], [0, 480]], atol=1e-9)
    np.testing.assert_allclose(eight[2].depth(pyramid[1:]), 0.7, atol=1e-12)


@pytest.mark.parametrize("call, word", [
    (lambda m: capture(m, n_cameras=1), "n_cameras"),
    (lambda m: capture(m, n_cameras=9), "n_cameras"),
    (lambda m: capture(m[0]), "markers"),
    (lambda m: capture(np.full_like(m, np.nan)), "markers"),
    (lambda m: error_by_cameras(m, counts=(2, 12)), "counts"),
    (lambda m: body_capsules(m), "performance"),
    (lambda m: stage_cameras(3, radius=0.0), "radius"),
])
def test_bad_input_names_the_parameter(take, call, word):
    with pytest.raises(ValueError, match=word):
        call(take[1])


def test_identity_kept_counts_the_slots_and_the_tracks_that_keep_their_marker():
    labels = np.array([[0, 1, 2], [0, 1, 2], [1, 0, 2], [1, 0, 2]])  # 0 and 1 swap at frame 2
    assert identity_kept(labels) == pytest.approx(8 / 12)
    undone = np.array([[0, 1, 2], [0, 1, 2], [1, 0, 2], [1, 0, -1]])  # a tracker's slots
    assert identity_kept(labels, undone) == 1.0
    assert identity_kept(labels, np.zeros((4, 3), dtype=int)) == 0.5  # all on slot 0
    with pytest.raises(ValueError, match="source"):
        identity_kept(labels, np.zeros((2, 3), dtype=int))


def test_relabelling_undoes_the_optical_models_swaps(take):
    performance, _ = take
    markers, _ = skin_markers(performance)
    cams = stage_cameras(6, markers.reshape(-1, 3).mean(axis=0))
    seen = optical_readings(cams, markers, 0.3, 0, swap_distance=0.06)
    assert len(seen.swaps) > 0 and identity_kept(seen.labels) < 0.99
    found = triangulate(cams, seen.pixels, seen.visible)
    tracks = relabel(found.points, found.valid, max_jump=0.04)
    assert identity_kept(seen.labels, tracks.source) == 1.0
