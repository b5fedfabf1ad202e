"""Tests for sandbox.mocap.sensors: the electromagnetic distortion is the stated bump and the
noise has the stated spread; segment distances and occlusion agree with a brute-force loop
over points; labels swap exactly when two markers come closer than the distance; noise-free
optical pixels are the cameras' projections; bad input names the parameter."""

import numpy as np
import pytest

from sandbox.mocap import (
    Camera,
    electromagnetic_readings,
    optical_readings,
    ring_of_cameras,
    segment_distance,
    triangulate,
)


def point_segment_distance(x, a, b):
    d = b - a
    s = 0.0 if d @ d == 0 else min(max((x - a) @ d / (d @ d), 0.0), 1.0)
    return np.linalg.norm(x - (a + s * d))


def brute_segment_distance(p1, q1, p2, q2, samples=4001):
    """Oracle: the least point-to-segment distance over points sampled along the first one.
    The distance is 1-Lipschitz along the first segment, so the sampled minimum is at most
    half a sample spacing above the true one."""
    s = np.linspace(0.0, 1.0, samples)
    line = p1 + s[:, None] * (q1 - p1)
    d2 = q2 - p2
    if d2 @ d2 == 0:
        u = np.zeros(samples)
    else:
        u = np.clip((line - p2) @ d2 / (d2 @ d2), 0.0, 1.0)
    return np.linalg.norm(line - (p2 + u[:, None] * d2), axis=1).min()


def test_segment_distance_closed_forms():
    assert segment_distance([0, 0, 0], [2, 0, 0], [1, 1, -1], [1, 1, 1]) == pytest.approx(1.0)
    # parallel, overlapping: the distance between the lines
    assert segment_distance([0, 0, 0], [2, 0, 0], [1, 3, 0], [5, 3, 0]) == pytest.approx(3.0)
    # parallel, end to end: end point to end point
    assert segment_distance([0, 0, 0], [1, 0, 0], [4, 4, 0], [6, 4, 0]) == pytest.approx(5.0)
    # a point (zero-length segment) against a segment, both ways
    assert segment_distance([0, 2, 0], [0, 2, 0], [-1, 0, 0], [1, 0, 0]) == pytest.approx(2.0)
    assert segment_distance([-1, 0, 0], [1, 0, 0], [0, 0, 3], [0, 0, 3]) == pytest.approx(3.0)
    assert segment_distance([1, 1, 1], [1, 1, 1], [1, 1, 4], [1, 1, 4]) == pytest.approx(3.0)


def test_segment_distance_agrees_with_sampling():
    rng = np.random.default_rng(0)
    p1, q1, p2, q2 = rng.normal(0.0, 1.0, (4, 300, 3))
    q2[:20] = p2[:20]  # some spheres
    q1[20:40] = p1[20:40] + 1e-3 * (q1[20:40] - p1[20:40])  # some very short segments
    q2[40:60] = p2[40:60] + 2.0 * (q1[40:60] - p1[40:60])  # some parallel pairs
    fast = segment_distance(p1, q1, p2, q2)
    slow = np.array([brute_segment_distance(*ends) for ends in zip(p1, q1, p2, q2, strict=True)])
    spacing = np.linalg.norm(q1 - p1, axis=1) / 4000
    assert (fast <= slow + 1e-12).all()
    assert (slow - fast <= spacing).all()


def test_occlusion_agrees_with_a_per_point_loop():
    rng = np.random.default_rng(1)
    cams = ring_of_cameras(4, radius=3.0, height=1.5)
    F, M, K = 6, 15, 5
    markers = rng.uniform(-0.6, 0.6, (F, M, 3)) + [0.0, 1.0, 0.0]
    segments = rng.uniform(-0.5, 0.5, (F, K, 2, 3)) + [0.0, 1.0, 0.0]
    radii = rng.uniform(0.05, 0.15, K)
    seen = optical_readings(cams, markers, 0.0, rng=0, occluders=(segments, radii))
    checked = 0
    for c, cam in enumerate(cams):
        for f in range(F):
            for m in range(M):
                gaps = [brute_segment_distance(cam.center, markers[f, m], *segments[f, k])
                        - radii[k] for k in range(K)]
                if min(abs(g) for g in gaps) < 1e-3:  # within the oracle's sampling error
                    continue
                assert seen.visible[c, f, m] == all(g > 0 for g in gaps), (c, f, m)
                checked += 1
    assert checked > 0.95 * len(cams) * F * M
    assert 0.2 < seen.visible.mean() < 0.9  # the case tests both outcomes


def test_a_marker_behind_a_pillar_is_hidden_from_the_camera_behind_it_only():
    cams = ring_of_cameras(2, radius=3.0, height=1.0)  # at z = +3 and z = -3
    markers = np.array([[[0.0, 1.0, 0.5]]])
    pillar = ([[[0.0, 0.0, 1.0], [0.0, 2.0, 1.0]]], [0.1])  # between the marker and z = +3
    seen = optical_readings(cams, markers, 0.0, rng=0, occluders=pillar)
    assert seen.visible[:, 0, 0].tolist() == [False, True]
    assert (seen.pixels[0] == 0).all()  # a hidden marker's pixel is 0, never NaN


def test_noise_free_pixels_are_the_projections_and_triangulate_back():
    rng = np.random.default_rng(2)
    cams = ring_of_cameras(3)
    X = rng.uniform(-0.5, 0.5, (10, 4, 3)) + [0.0, 1.0, 0.0]
    seen = optical_readings(cams, X, 0.0, rng=0)
    assert seen.visible.all() and seen.swaps.shape == (0, 3)
    for c, cam in enumerate(cams):
        np.testing.assert_allclose(seen.pixels[c], cam.project(X), atol=1e-9)
    np.testing.assert_allclose(triangulate(cams, seen.pixels, seen.visible).points, X, atol=1e-9)


def test_pixel_noise_has_the_stated_spread_and_is_seeded():
    cams = ring_of_cameras(2)
    X = np.random.default_rng(3).uniform(-0.5, 0.5, (200, 10, 3)) + [0.0, 1.0, 0.0]
    clean = optical_readings(cams, X, 0.0, rng=0).pixels
    noisy = optical_readings(cams, X, 2.0, rng=5).pixels
    assert np.std(noisy - clean) == pytest.approx(2.0, rel=0.03)
    np.testing.assert_array_equal(noisy, optical_readings(cams, X, 2.0, rng=5).pixels)


def crossing_markers(frames=60):
    """Marker 0 along x, marker 1 along z: they pass each other near frame 30; marker 2 far."""
    s = np.arange(frames) * 0.02 - 0.6
    a = np.c_[s, np.full(frames, 1.0), np.zeros(frames)]
    b = np.c_[np.full(frames, 0.01), np.full(frames, 1.0), s + 0.01]
    c = np.c_[np.full(frames, 0.5), np.full(frames, 1.5), np.full(frames, 0.5)]
    return np.stack([a, b, c], axis=1)


def test_labels_swap_exactly_when_markers_pass_closer_than_the_distance():
    X = crossing_markers()
    d = np.linalg.norm(X[:, 0] - X[:, 1], axis=1)
    for distance in (0.05, 0.1, 0.2):
        seen = optical_readings(ring_of_cameras(2), X, 0.0, rng=0, swap_distance=distance)
        close = d < distance
        first = int(np.argmax(close))
        assert seen.swaps.tolist() == [[first, 0, 1]]
        assert (seen.labels[:first] == [0, 1, 2]).all()
        assert (seen.labels[first:] == [1, 0, 2]).all()
    none = optical_readings(ring_of_cameras(2), X, 0.0, rng=0, swap_distance=0.9 * d.min())
    assert none.swaps.shape == (0, 3) and (none.labels == [0, 1, 2]).all()


def test_two_encounters_swap_twice_and_pixels_follow_the_labels():
    X = crossing_markers(60)
    X = np.concatenate([X, X[::-1]])  # they meet again on the way back
    cams = ring_of_cameras(2)
    seen = optical_readings(cams, X, 0.0, rng=0, swap_distance=0.1)
    assert seen.swaps[:, 1:].tolist() == [[0, 1], [0, 1]]
    assert (seen.labels[-1] == [0, 1, 2]).all()
    reported = np.take_along_axis(X, seen.labels[:, :, None], axis=1)
    np.testing.assert_allclose(seen.pixels[1], cams[1].project(reported), atol=1e-9)


def test_electromagnetic_distortion_is_the_bump():
    x = np.array([[[0.0, 1.0, 0.0], [0.25, 1.0, 0.0], [0.49, 1.0, 0.0], [0.8, 1.0, 0.0]]])
    out = electromagnetic_readings(x, 0.0, rng=0, distortion_center=(0.0, 1.0, 0.0),
                                   distortion_radius=0.5, distortion_strength=0.1,
                                   distortion_direction=(0.0, 0.0, 2.0))
    r = np.array([0.0, 0.5, 0.98, 1.6])
    expected = 0.1 * np.where(r < 1, (1 - r**2) ** 2, 0.0)
    np.testing.assert_allclose(out[0, :, 2], expected, atol=1e-15)
    np.testing.assert_allclose(out[0, :, :2], x[0, :, :2], atol=1e-15)


def test_electromagnetic_noise_has_the_stated_spread_and_is_seeded():
    x = np.zeros((500, 20, 3))
    a = electromagnetic_readings(x, 0.01, rng=np.random.default_rng(4))
    assert np.std(a) == pytest.approx(0.01, rel=0.03) and abs(a.mean()) < 1e-3
    np.testing.assert_array_equal(a, electromagnetic_readings(x, 0.01, rng=4))


@pytest.mark.parametrize("change, word", [
    ({"positions": np.zeros((3, 2))}, "positions"),
    ({"positions": np.full((1, 1, 3), np.nan)}, "positions"),
    ({"noise": -0.1}, "noise"),
    ({"rng": "seed"}, "rng"),
    ({"distortion_radius": 0.0}, "distortion_radius"),
    ({"distortion_direction": (0, 0, 0)}, "distortion_direction"),
    ({"distortion_center": (0, 0)}, "distortion_center"),
])
def test_bad_electromagnetic_input_names_the_parameter(change, word):
    args = {"positions": np.zeros((1, 1, 3)), "noise": 0.0, "rng": 0} | change
    with pytest.raises(ValueError, match=word):
        electromagnetic_readings(**args)


@pytest.mark.parametrize("change, word", [
    ({"cameras": []}, "cameras"),
    ({"cameras": ["camera"]}, "cameras"),
    ({"positions": np.zeros((2, 3))}, "positions"),
    ({"pixel_noise": -1.0}, "pixel_noise"),
    ({"swap_distance": -1.0}, "swap_distance"),
    ({"occluders": np.zeros((1, 2, 3))}, "occluders"),
    ({"occluders": (np.zeros((1, 2, 3)), [-0.1])}, "radii"),
    ({"occluders": (np.zeros((2, 1, 2, 3)), [0.1])}, "segments"),
])
def test_bad_optical_input_names_the_parameter(change, word):
    cam = Camera(np.diag([100.0, 100.0, 1.0]), np.eye(3), [0.0, 0.0, 5.0])
    args = {"cameras": [cam], "positions": np.zeros((1, 2, 3)), "pixel_noise": 0.0,
            "rng": 0} | change
    with pytest.raises(ValueError, match=word):
        optical_readings(**args)
