"""Tests for widgets.capture_views: the stage shows the core's capture of the frame (the red
points are the triangulated markers, the unrecovered ones parked away), the frusta are the
cameras', the readout quotes the core's scores; extreme sliders never raise or show NaN."""

import numpy as np
import pytest

from sandbox.mocap import body_capsules, capture, frustum, skin_markers, walk
from widgets.base.flipbook import PARKED
from widgets.capture_views import CaptureStageLab


@pytest.fixture(scope="module")
def lab():
    return CaptureStageLab(performance=walk(n_steps=2), frame=20)


def buffer(obj):
    return np.asarray(obj.geometry.attributes["position"].array, dtype=float)


def test_the_red_points_are_the_cores_capture_of_the_frame(lab):
    performance = lab.performance
    markers, _ = skin_markers(performance)
    segments, radii = body_capsules(performance)
    expected = capture(markers[20:21], 4, 0.5, np.random.default_rng(20),
                       (segments[20:21], radii))
    shown = lab.state["shown"]
    np.testing.assert_array_equal(shown.valid, expected.valid)
    np.testing.assert_allclose(shown.points, expected.points, atol=1e-12)
    red = buffer(lab.seen_points)
    np.testing.assert_allclose(red[expected.valid[0]], expected.points[0][expected.valid[0]],
                               atol=2e-6)
    np.testing.assert_allclose(red[~expected.valid[0]], np.broadcast_to(PARKED, red[
        ~expected.valid[0]].shape), atol=1e-3)
    np.testing.assert_allclose(buffer(lab.true_points), markers[20], atol=2e-6)
    assert f"{1000 * shown.rms:.1f} mm" in lab.readout.value


def test_the_frusta_are_the_cameras_pyramids(lab):
    lab.cameras_slider.value = 3
    cams = lab.state["cameras"]
    assert len(cams) == 3
    lines = buffer(lab.frusta).reshape(3, 8, 2, 3)
    for camera, edges in zip(cams, lines, strict=True):
        pyramid = frustum(camera, 0.8)
        np.testing.assert_allclose(edges[:4, 0], np.broadcast_to(pyramid[0], (4, 3)), atol=1e-5)
        np.testing.assert_allclose(edges[:4, 1], pyramid[1:], atol=1e-5)
    lab.cameras_slider.value = 4


def test_fewer_cameras_recover_fewer_markers(lab):
    recovered = {}
    for n in (2, 8):
        lab.cameras_slider.value = n
        recovered[n] = lab.state["take"].recovered
    assert recovered[2] < recovered[8]
    lab.occlusion_box.value = False
    lab.cameras_slider.value = 2
    assert lab.state["take"].recovered == 1.0  # nothing hides: two cameras see everything
    lab.occlusion_box.value = True
    lab.cameras_slider.value = 4


def test_extreme_sliders_never_raise(lab):
    for cams, noise, frame in [(2, 5.0, 0), (8, 0.0, lab.frame_slider.max), (2, 0.0, 1)]:
        lab.cameras_slider.value, lab.noise_slider.value = cams, noise
        lab.frame_slider.value = frame
        assert lab.message.text == ""
        assert np.isfinite(buffer(lab.seen_points)).all()
        assert "nan" not in lab.readout.value


@pytest.mark.parametrize("kwargs, word", [
    ({"cameras": 1}, "cameras"), ({"pixel_noise": 9.0}, "pixel_noise"),
    ({"frame": 10_000}, "frame"), ({"performance": "walk"}, "performance"),
])
def test_bad_arguments_name_the_parameter(kwargs, word):
    with pytest.raises(ValueError, match=word):
        CaptureStageLab(**kwargs)


def test_css_classes(lab):
    assert "anima-capture-stage" in lab._dom_classes
    for widget, css in [(lab.cameras_slider, "anima-stage-cameras"),
                        (lab.noise_slider, "anima-stage-noise"),
                        (lab.frame_slider, "anima-stage-frame"),
                        (lab.occlusion_box, "anima-stage-occlusion"),
                        (lab.readout, "anima-stage-readout")]:
        assert css in widget._dom_classes
