"""Particle views headless: the flipbook frames equal the core's clip, the scene menu and the
emitter sliders rebuild through the core, and extreme settings become messages."""

import numpy as np
import pytest

from sandbox.particles import fountain, tunnelled_fraction
from widgets.base.flipbook import PARKED
from widgets.particle_views import (
    SCENES,
    ParticleLab,
    TunnellingDemo,
    color_buffer,
    frame_geometries,
    scale_emitters,
)


@pytest.fixture(scope="module")
def lab():
    return ParticleLab(4, "fountain", capacity=3000, steps=20, dt=1 / 30)


def test_flipbook_frames_are_the_cores_live_particles(lab):
    expected = scale_emitters(fountain(4, capacity=16), capacity=3000, rng=4).run(
        20, 1 / 30, fields=("positions", "alive", "colors"))
    np.testing.assert_array_equal(lab.clip.positions, expected.positions)  # same seed, same run
    assert len(lab.frames) == 21
    assert not expected.alive[0].any()  # nothing born yet at t = 0: one parked point
    np.testing.assert_array_equal(lab.frames[0].geometry.attributes["position"].array, [PARKED])
    for k in (1, 9, 20):
        alive = expected.alive[k]
        shipped = lab.frames[k].geometry.attributes["position"].array
        assert shipped.dtype == np.float32 and shipped.shape == (alive.sum(), 3)
        np.testing.assert_array_equal(shipped, expected.positions[k][alive])
        colours = lab.frames[k].geometry.attributes["color"].array
        assert colours.dtype == np.uint8
        np.testing.assert_allclose(colours / 255, expected.colors[k][alive], atol=0.5 / 255)
    names = {track.name for track in lab.player.tracks}
    assert names == {f"{frame.name}.position" for frame in lab.frames}
    assert lab.player.interpolation == "step"
    assert lab.player.duration == pytest.approx(21 / 30)
    assert lab.clip.alive[-1].sum() > 100 and lab.message.widget.value == ""


def test_frame_geometries_oracle_on_a_tiny_clip():
    clip = fountain(0, capacity=60, rate=100.0).run(3, 0.1, fields=("positions", "alive", "colors"))
    assert 0 < clip.alive[-1].sum() < 60
    clip.alive[0] = False  # an empty frame holds one parked point
    geometries = frame_geometries(clip)
    np.testing.assert_array_equal(geometries[0].attributes["position"].array, [PARKED])
    for k in range(1, 4):
        pos = geometries[k].attributes["position"].array
        col = geometries[k].attributes["color"].array
        rows = [i for i in range(60) if clip.alive[k, i]]  # slow and obvious
        assert pos.shape == (len(rows), 3)
        for row, i in enumerate(rows):
            np.testing.assert_array_equal(pos[row], clip.positions[k, i].astype(np.float32))
            assert np.all(np.abs(col[row] / 255 - clip.colors[k, i]) <= 0.5 / 255 + 1e-9)
    np.testing.assert_array_equal(color_buffer(np.array([[-1.0, 0.5, 2.0]])), [[0, 128, 255]])


def test_sliders_scale_the_top_level_emitters_only():
    base = SCENES["fireworks"]["build"](0, capacity=16)
    scaled = scale_emitters(base, 0, rate=2.0, speed=0.5, lifetime=3.0, capacity=99)
    for a, b in zip(base.emitters, scaled.emitters, strict=True):
        assert b.rate == 2 * a.rate and b.speed == 0.5 * a.speed and b.lifetime == 3 * a.lifetime
        assert b.on_death is a.on_death  # sparks keep their own parameters
    assert scaled.capacity == 99


def test_rate_slider_and_scene_menu_recompute(lab):
    born = lab.system.born
    lab.rate.value = 2.0
    lab.update()
    assert lab.system.born > 1.6 * born
    lab.rate.value = 1.0
    lab.update()
    assert lab.message.widget.value == ""
    for name in SCENES:
        lab.scene.value = name
        assert lab.message.widget.value == "", name
        assert lab.viewer.widget in lab.children and lab.clip.t.shape == (21,)
        assert lab.player.controls in lab.children and len(lab.frames) == 21
    names = lab.viewer.names
    assert "collider0" in names and "wind0" in names  # Figure 17.29: the ball and the wind box
    assert lab.point_size.value == SCENES["Figure 17.29"]["size"]


def test_extreme_settings_show_messages(lab):
    lab.scene.value = "fountain"
    lab.capacity.value = 500
    lab.rate.value = 4.0
    lab.update()
    assert "capacity 500 is full" in lab.message.widget.value
    assert lab.clip.alive.shape[1] == 500  # it still plays what fitted
    lab.steps = 10**6  # a clip over the memory guard: an error, and the old clip stays
    before, state = lab.clip, lab.state
    lab.update()
    assert "MiB" in lab.message.widget.value and lab.message.level == "error"
    assert lab.clip is before and lab.state is state and state["clip"] is before
    lab.steps = 20


def test_sliders_wait_for_recompute_the_scene_menu_does_not(lab):
    lab.scene.value = "fountain"
    lab.rate.value = 1.0
    lab.capacity.value = 3000
    lab.update()
    state = lab.state
    lab.rate.value = 0.5
    lab.point_size.value = 0.3  # linked to the material in the browser: no run
    assert lab.state is state and "rate ×1," in lab.summary.value
    born = lab.system.born
    lab.recompute_button.click()
    assert lab.state is not state and lab.state["scales"] == (0.5, 1.0, 1.0)
    assert "rate ×0.5" in lab.summary.value and lab.system.born < 0.7 * born
    assert lab.progress.value == lab.progress.max == 20  # the run moved the bar to its end
    lab.scene.value = "smoke"  # the menu runs the new scene at once, at its point size
    assert lab.state["scene"] == "smoke" and lab.point_size.value == SCENES["smoke"]["size"]
    assert lab.children[0] is lab.viewer.widget and lab.children[1] is lab.player.controls
    assert "anima-recompute" in lab.recompute_button._dom_classes
    assert "anima-progress" in lab.progress._dom_classes
    events = []  # the page redraws every child when the first changes: the summary goes first
    lab.summary.observe(lambda _c: events.append("summary"), names="value")
    lab.observe(lambda _c: events.append("children"), names="children")
    lab.scene.value = "fountain"
    assert events == ["summary", "children"]
    lab.rate.value = 1.0
    lab.update()
    assert events == ["summary", "children", "summary"]  # same scene: same children


def test_tunnelling_demo_view_matches_the_core_and_warns():
    view = TunnellingDemo(0)
    assert view.discrete == [tunnelled_fraction(0, d) for d in view.DTS]
    assert max(view.continuous) == 0.0 and view.discrete[-1] > 0.3
    assert "tunnel" in view.message.widget.value  # 1/30 s: 40 x 1/30 > 0.5
    view.dt.value = 1 / 120  # a step of 0.33 < 2R but > R: a caught particle can be past the centre
    assert "radius" in view.message.widget.value and view.discrete[3] > 0
    view.dt.value = 1 / 960
    assert view.message.widget.value == "" and "<b>0%</b> pass" in view.readout.value
    assert view.state == {"dt": 1 / 960, "through": view.discrete[0],
                          "caught": view.continuous[0]}
    assert list(view._mark.get_xdata()) == [1 / 960, 1 / 960]  # the plot marks the chosen step
    assert view.children[0] is view.figure.widget and "anima-tunnel" in view._dom_classes


def test_the_views_take_a_seed_or_a_generator_and_refuse_anything_else():
    with pytest.raises(ValueError, match="`rng` must be a numpy Generator"):
        ParticleLab(None, "fountain", capacity=600, steps=2)
    with pytest.raises(ValueError, match="`rng` must be a numpy Generator"):
        TunnellingDemo(1.5)
    with pytest.raises(ValueError, match="`rng` must be a numpy Generator"):
        scale_emitters(fountain(0, capacity=16), -2)
    lab = ParticleLab(np.random.default_rng(0), "fountain", capacity=600, steps=6)
    first = lab.clip.positions
    lab.update()  # a Generator draws new births on each Recompute
    assert lab.message.widget.value == "" and not np.array_equal(first, lab.clip.positions)
