"""widgets.inbetween_views headless: arcs and straight lines share the timing and differ in
the path; pose to pose hits every pose, straight ahead does not."""

import numpy as np
import pytest
from clip_views import F32, shipped, sweep_extremes

from widgets.inbetween_views import ArcsView, PoseToPoseView


def test_arc_and_straight_share_the_timing_and_differ_in_the_path():
    view = ArcsView(dip=0.4)
    p = view.state["p"]
    middle = np.argmin(np.abs(p["straight"][:, 0]))
    assert p["arc"][middle, 1] < ArcsView.ROWS["arc"] - 0.3  # the arc dips
    np.testing.assert_allclose(p["straight"][:, 1], ArcsView.ROWS["straight"])
    view.dip.value = 0.0
    p = view.state["p"]
    np.testing.assert_allclose(p["arc"][:, [0, 2]], p["straight"][:, [0, 2]], atol=1e-9)
    assert sweep_extremes(view) == ""


def test_pose_to_pose_hits_every_pose_and_straight_ahead_does_not():
    view = PoseToPoseView()
    assert view.state["misses"]["pose"].max() < 1e-12
    assert view.state["misses"]["straight"].max() > 0.1
    _, p = shipped(view, view.balls["pose"], "position")
    np.testing.assert_allclose(p[view.state["key_frames"]], PoseToPoseView.POSES, **F32)
    assert "pose to pose <b>0.000</b>" in view.readout.value
    assert sweep_extremes(view) == ""


@pytest.mark.parametrize("cls", [ArcsView, PoseToPoseView])
def test_every_view_starts_clean_with_one_player(cls):
    view = cls()
    assert view.message.text == ""
    assert view.player.widget in view.children
    assert view.player.duration == pytest.approx(view.state["duration"])
