"""Flock views headless: the skinned cones (geometry, skin weights, bone tracks) against the
core's clip and a per-boid rotation oracle, the turn-back scene, and extreme sliders as
messages."""

import numpy as np
import pytest

from sandbox.flocking import obstacle_course, turnback
from sandbox.rotations import quat_rotate
from widgets.base.convert import threejs_quat_from_quat
from widgets.flock_views import (
    BODY_UP,
    FORWARD,
    FlockLab,
    TurnbackComparison,
    cone_geometry,
    flock_metrics_figure,
    flock_tracks,
    skinned_flock,
    urges_figure,
)


def _posed_vertices(geometry, position, quaternion):
    """Slow oracle of rigid skinning: vertex j of boid i = p_i + q_i c_j q_i^-1."""
    local = geometry.attributes["position"].array
    bone = geometry.attributes["skinIndex"].array[:, 0].astype(int)
    return np.array([position[b] + quat_rotate(quaternion[b], c) for c, b in zip(local, bone)])


def test_cone_geometry_binds_five_vertices_to_each_bone():
    g = cone_geometry(4, 0.5, 0.15, colors=np.tile([1.0, 0.0, 0.0], (4, 1)))
    index = g.index.array
    assert index.shape == (72,) and index.max() == 19 and index.dtype == np.uint16
    assert g.attributes["color"].array.shape == (20, 3)
    skin = g.attributes["skinIndex"].array
    weight = g.attributes["skinWeight"].array
    np.testing.assert_array_equal(skin[:, 0], np.repeat(np.arange(4), 5))
    np.testing.assert_array_equal(weight, np.tile([1.0, 0.0, 0.0, 0.0], (20, 1)))
    local = g.attributes["position"].array[:5]
    np.testing.assert_allclose(local[0], [0.3, 0.0, 0.0])  # the tip, 0.6 length along +x
    np.testing.assert_allclose(local[1:, 0], -0.2)          # the base, 0.4 length behind
    with pytest.raises(ValueError, match="one row per boid"):
        cone_geometry(4, colors=np.ones((3, 3)))


def test_bone_tracks_pose_the_cones_along_the_velocity():
    clip = obstacle_course(1, 20).run(6, 1 / 30, forward=FORWARD, body_up=BODY_UP)
    mesh, bones = skinned_flock("f", 20)
    assert len(mesh.skeleton.bones) == 20 and mesh.material.skinning
    tracks = flock_tracks(bones, clip)
    for i in (0, 7, 19):
        t, p = tracks[bones[i]]["position"]
        np.testing.assert_array_equal(p, clip.positions[:, i])
        np.testing.assert_array_equal(tracks[bones[i]]["quaternion"][1], clip.quaternions[:, i])
    posed = _posed_vertices(mesh.geometry, clip.positions[-1], clip.quaternions[-1])
    cones = posed.reshape(20, 5, 3)
    axis = cones[:, 0] - cones[:, 1:].mean(axis=1)
    v = clip.velocities[-1]
    cos = np.sum(axis * v, axis=1) / np.linalg.norm(axis, axis=1) / np.linalg.norm(v, axis=1)
    assert cos.min() > 0.999
    with pytest.raises(ValueError, match="one bone per boid"):
        flock_tracks(bones[:3], clip)


@pytest.fixture(scope="module")
def lab():
    return FlockLab(2, n=40, steps=30, dt=1 / 30, record_every=2)


def test_lab_ships_the_cores_clip(lab):
    expected = obstacle_course(2, 40, "allocate", **lab.overrides()).run(
        30, 1 / 30, 2, forward=FORWARD, body_up=BODY_UP)
    np.testing.assert_array_equal(lab.clip.positions, expected.positions)  # same seed, same run
    by_name = {track.name: track for track in lab.player.tracks}
    assert len(by_name) == 2 * 40 and len(lab.bones) == 40
    for i in (0, 17, 39):
        bone = lab.bones[i].name
        np.testing.assert_allclose(by_name[f"{bone}.position"].values,
                                   expected.positions[:, i], atol=1e-5)
        np.testing.assert_allclose(by_name[f"{bone}.quaternion"].values,
                                   threejs_quat_from_quat(expected.quaternions[:, i]), atol=1e-6)
        np.testing.assert_allclose(by_name[f"{bone}.position"].times, expected.t, atol=1e-6)
    assert lab.message.widget.value == "" and "40 boids" in lab.summary.value
    assert lab.progress.value == 30


def test_lab_recompute_follows_the_controls(lab):
    lab.combine.value = "average"
    lab.sliders["cohesion"].value = 2.0
    lab.count.value = 60
    lab.update()
    assert lab.clip.positions.shape == (16, 60, 3)
    assert lab.cones.geometry.attributes["position"].array.shape == (300, 3)
    # a new flock size brings bones with new names (the browser caches bindings by name)
    names = [b.name for b in lab.bones]
    assert len(set(names)) == 60 and all(n in lab.viewer for n in names)
    assert {t.name.rsplit(".", 1)[0] for t in lab.player.tracks} == set(names)
    expected = obstacle_course(2, 60, "average", **lab.overrides()).run(30, 1 / 30, 2)
    np.testing.assert_array_equal(lab.clip.positions, expected.positions)


def test_extreme_budget_shows_a_warning_and_keeps_playing(lab):
    lab.budget.value = 0.5  # a boid at 4 units/s needs 16 units to stop: a warning, not a crash
    lab.update()
    assert "may enter obstacles" in lab.message.widget.value
    assert lab.clip is not None
    lab.budget.value = 12.0
    lab.update()
    assert lab.message.widget.value == ""


def test_turnback_comparison_shows_the_cancellation():
    view = TurnbackComparison(0, steps=60, n_followers=6)
    by_name = {track.name: track for track in view.player.tracks}
    for combine in ("average", "allocate"):
        expected = turnback(0, combine, 6).run(60, 1 / 30, forward=FORWARD, body_up=BODY_UP)
        np.testing.assert_array_equal(view.clips[combine].positions, expected.positions)
        shipped = by_name[f"turnback-{combine}-3.position"].values  # follower 3, side by side
        want = expected.positions[:, 3] + np.array(view.OFFSETS[combine])
        np.testing.assert_allclose(shipped, want, atol=1e-5)
    # allocation: the followers turn west after the leader; averaging: they keep drifting east
    vx = {k: c.velocities[-1, 1:, 0].mean() for k, c in view.clips.items()}
    assert vx["allocate"] < 0 < vx["average"]
    assert view.children[0] is view.player.widget and view.figure.widget in view.children


def test_figures_draw_each_clip_and_each_urge():
    flock = obstacle_course(0, 15)
    clip = flock.run(5, 1 / 30)
    fig = flock_metrics_figure({"a": clip, "b": clip})
    assert len(fig.axes[0].lines) == 2 and len(fig.axes[1].lines) == 4
    desired = flock.desired_velocities()
    fig = urges_figure(flock.positions, desired, flock.velocities)
    titles = [ax.get_title() for ax in fig.axes if ax.get_visible()]
    assert titles == list(desired)
    with pytest.raises(ValueError, match="at least one urge"):
        urges_figure(flock.positions, {})


def test_the_views_take_a_seed_or_a_generator_and_refuse_anything_else():
    with pytest.raises(ValueError, match="`rng` must be a numpy Generator"):
        FlockLab(-1, n=10, steps=2)
    with pytest.raises(ValueError, match="`rng` must be a numpy Generator"):
        TurnbackComparison("0", steps=2, n_followers=2)
    # a Generator gives both runs of the comparison one start
    view = TurnbackComparison(np.random.default_rng(3), steps=2, n_followers=4)
    np.testing.assert_array_equal(view.clips["average"].positions[0],
                                  view.clips["allocate"].positions[0])
