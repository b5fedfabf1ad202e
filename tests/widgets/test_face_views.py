"""Headless checks of the face views: what is shipped to three.js equals what the core computes."""

import numpy as np
import pytest

from sandbox.face import conform, generic_face, head_transform
from sandbox.face import action_unit_displacements, ACTION_UNITS, blend, pose
from sandbox.keyframing import Track
from sandbox.rotations import matrix_from_quat
from widgets.base.convert import threejs_quat_tuple
from widgets.face_views import (
    MAX_INFLUENCES,
    MORPH_KEYS,
    ExpressionKeysView,
    FaceLab,
    LipSyncView,
    default_expression_tracks,
    expression_frames,
    morph_influences,
)

DENSITY = 0.5  # the smallest face: fast, same code paths


@pytest.fixture(scope="module")
def lab():
    return FaceLab(density=DENSITY)


def _positions(lab):
    return np.asarray(lab.mesh.geometry.attributes["position"].array, dtype=float)


def _shown(lab):
    """What three.js draws: position + sum of influence * (target - position)."""
    base = _positions(lab)
    targets = [np.asarray(a.array, dtype=float) for a in lab.mesh.geometry.morphAttributes["position"]]
    return base + sum(w * (t - base) for w, t in zip(lab.mesh.morphTargetInfluences, targets))


def test_shipped_morph_targets_equal_the_core_fields(lab):
    face = lab.face
    halves = action_unit_displacements(face, sided=True)
    both = action_unit_displacements(face)
    targets = lab.mesh.geometry.morphAttributes["position"]
    assert len(targets) == len(MORPH_KEYS) == len(lab.mesh.morphTargetInfluences)
    for key, attr in zip(MORPH_KEYS, targets):
        field = both[key] if key in both else halves[key]
        np.testing.assert_allclose(np.asarray(attr.array) - face.vertices, field, atol=2e-6)
    np.testing.assert_allclose(_positions(lab), face.vertices, atol=1e-6)


def test_sliders_set_influences_equal_to_intensities(lab):
    lab.set_emotions({})
    lab.set_action_units({"AU12": 0.7, "AU26": 0.4, "AU1L": 0.3})
    assert lab.path == "morph"
    infl = dict(zip(MORPH_KEYS, lab.mesh.morphTargetInfluences))
    assert infl["AU12"] == pytest.approx(0.7) and infl["AU26"] == pytest.approx(0.4)
    assert infl["AU1L"] == pytest.approx(0.3) and infl["AU1R"] == 0.0 and infl["AU1"] == 0.0
    assert sum(1 for v in infl.values() if v) == 3
    np.testing.assert_allclose(_shown(lab), blend(lab.face, {"AU12": 0.7, "AU26": 0.4, "AU1L": 0.3}),
                               atol=1e-5)


def test_symmetric_box_moves_the_other_side(lab):
    lab.set_action_units({})
    lab.au_sliders["AU12L"].value = 0.5
    assert lab.au_sliders["AU12R"].value == 0.5
    lab.symmetric.value = False
    lab.au_sliders["AU15L"].value = 0.8
    assert lab.au_sliders["AU15R"].value == 0.0
    assert dict(zip(MORPH_KEYS, lab.mesh.morphTargetInfluences))["AU15L"] == pytest.approx(0.8)
    lab.symmetric.value = True


def test_more_than_eight_targets_fall_back_to_the_core_blend(lab):
    lopsided = {f"AU{n}L": 0.5 for n in (1, 2, 4, 6, 7, 10, 12, 14, 15)}
    lab.set_emotions({})
    lab.set_action_units(lopsided)
    assert morph_influences(lab.weights)[1] > MAX_INFLUENCES
    assert lab.path == "blend" and not any(lab.mesh.morphTargetInfluences)
    np.testing.assert_allclose(_positions(lab), blend(lab.face, lopsided), atol=1e-5)
    assert "core's blend" in lab.readout.value
    lab.set_action_units({"AU26": 1.0})  # back under 8: neutral buffer, influences again
    assert lab.path == "morph"
    np.testing.assert_allclose(_positions(lab), lab.face.vertices, atol=1e-6)
    np.testing.assert_allclose(_shown(lab), blend(lab.face, {"AU26": 1.0}), atol=1e-5)


def test_emotions_and_eyes_match_pose(lab):
    lab.set_action_units({})
    lab.eye_opening.value = -0.5
    lab.set_emotions({"surprise": 1.0, "anger": 0.5})
    expected = pose(lab.face, emotions={"surprise": 1.0, "anger": 0.5}, eye_opening=-0.5)
    assert lab.weights == expected.action_units
    np.testing.assert_allclose(_shown(lab), expected.vertices, atol=1e-5)
    lab.eye_opening.value = 0.0


def test_head_group_turns_about_the_neck_like_pose(lab):
    lab.head_yaw.value, lab.head_pitch.value, lab.head_roll.value = 20.0, -10.0, 5.0
    q, position = head_transform(lab.face, *np.radians([20.0, -10.0, 5.0]))  # the core's turn
    assert lab.head.quaternion == pytest.approx(threejs_quat_tuple(q), abs=1e-12)
    assert lab.head.position == pytest.approx(tuple(position), abs=1e-12)
    # what three.js draws (R p + position) is the core's posed head
    moved = lab.face.vertices @ matrix_from_quat(q).T + np.asarray(lab.head.position)
    np.testing.assert_allclose(moved, pose(lab.face, head_rotation=q).vertices, atol=1e-12)
    lab.head_yaw.value = lab.head_pitch.value = lab.head_roll.value = 0.0
    assert lab.head.quaternion == pytest.approx((0.0, 0.0, 0.0, 1.0), abs=1e-12)


def test_extreme_sliders_show_a_message_and_never_raise(lab):
    for s in [*lab.au_sliders.values(), *lab.emotion_sliders.values()]:
        s.value = s.max
    lab.eye_opening.value = 1.0
    for s in lab.conform_sliders.values():
        s.value = s.min
    assert "saturated" in lab.message.text
    assert np.isfinite(_positions(lab)).all()
    for s in lab.conform_sliders.values():
        s.value = s.max
    lab.set_action_units({})
    lab.set_emotions({})
    lab.eye_opening.value = -1.0
    assert lab.message.text == "" and lab.message.level == ""
    lab.eye_opening.value = 0.0


def test_preset_individual_ships_its_own_fields():
    lab = FaceLab(density=DENSITY)
    lab.preset.value = "child"
    child = conform(generic_face(DENSITY), preset="child")
    np.testing.assert_allclose(lab.face.vertices, child.vertices)
    field = action_unit_displacements(child)["AU26"]
    attr = lab.mesh.geometry.morphAttributes["position"][MORPH_KEYS.index("AU26")]
    np.testing.assert_allclose(np.asarray(attr.array) - child.vertices, field, atol=2e-6)
    assert lab.conform_sliders["eye_size"].value == 1.15


def test_morph_influences_use_two_sided_targets_when_symmetric():
    infl, active = morph_influences({f"AU{n}{s}": 1.0 for n, au in ACTION_UNITS.items()
                                     if au.sided for s in "LR"})
    assert active == sum(au.sided for au in ACTION_UNITS.values())
    assert all(infl[MORPH_KEYS.index(f"AU{n}L")] == 0 for n, au in ACTION_UNITS.items() if au.sided)


def test_lip_sync_frames_follow_the_core():
    view = LipSyncView(density=DENSITY)
    assert view.influences.max() <= 1.0 and view.influences.min() >= 0.0
    assert max(np.count_nonzero(row) for row in view.influences) <= MAX_INFLUENCES
    # at the apex of "OW" (0.56 s) the mouth is O: lips part, jaw half open, rounded
    view.player.seek(0.56)
    row = dict(zip(view.morph_keys, view.mesh.morphTargetInfluences))
    assert row["AU25"] > 0.9 and row["AU22"] > 0.5
    shown = view.face.vertices + sum(
        w * (np.asarray(a.array) - view.face.vertices)
        for w, a in zip(view.mesh.morphTargetInfluences, view.mesh.geometry.morphAttributes["position"]))
    weights = {key: float(w) for key, w in zip(view.morph_keys, view.mesh.morphTargetInfluences) if w}
    np.testing.assert_allclose(shown, blend(view.face, weights), atol=1e-5)
    view.player.play()  # no event loop here: shows the end, the mouth at rest
    assert np.allclose(view.mesh.morphTargetInfluences, 0.0, atol=1e-9)
    assert view.player.time_slider.value == pytest.approx(view.times[-1])  # the timeline follows
    view.player.time_slider.value = 0.56  # a drag of the scrubber shows that frame
    assert dict(zip(view.morph_keys, view.mesh.morphTargetInfluences))["AU25"] > 0.9
    assert view.player.widget in view.children and view.message.widget in view.children


def test_expression_keys_follow_the_tracks_through_the_core():
    tracks = default_expression_tracks()
    view = ExpressionKeysView(density=DENSITY)
    assert set(view.morph_keys) <= set(MORPH_KEYS) and "AU12" in view.morph_keys
    for i in (0, 20, 30, 45, 70):
        t = float(view.times[i])
        view.show_frame(i)
        expected = pose(view.face, emotions={"happiness": max(0.0, float(tracks["happiness"](t)))},
                        eye_opening=float(tracks["eye opening"](t)))
        infl, _ = morph_influences(expected.action_units)
        shipped = dict(zip(view.morph_keys, view.mesh.morphTargetInfluences))
        for key, value in zip(MORPH_KEYS, infl):
            assert shipped.get(key, 0.0) == pytest.approx(value, abs=1e-12), (t, key)
        q, position = head_transform(view.face, float(tracks["head yaw"](t)), 0.0, 0.0)
        assert view.head.quaternion == pytest.approx(threejs_quat_tuple(q), abs=1e-12)
        assert view.head.position == pytest.approx(tuple(position), abs=1e-12)
    # the blink key (t = 1.0 s, a frame) closes the eyes fully; the smile reaches full AU12
    view.player.seek(1.0)
    assert dict(zip(view.morph_keys, view.mesh.morphTargetInfluences))["AU43"] == pytest.approx(1.0)
    assert view.influences[:, view.morph_keys.index("AU12")].max() == pytest.approx(1.0)
    view.player.play()  # no event loop: shows the last frame, head straight, face at rest
    assert np.allclose(view.mesh.morphTargetInfluences, 0.0, atol=1e-9)
    assert view.player.time_slider.value == pytest.approx(view.times[-1])
    assert view.head.quaternion == pytest.approx((0.0, 0.0, 0.0, 1.0), abs=1e-12)


def test_expression_tracks_that_overshoot_or_are_unknown_are_refused():
    face = generic_face(DENSITY)
    with pytest.raises(ValueError, match="unknown names"):
        expression_frames(face, {"smile": Track([0.0, 1.0], [0.0, 1.0])})
    # tension 0 overshoots past 1 between these keys: pose refuses the weight
    with pytest.raises(ValueError, match="happiness"):
        expression_frames(face, {"happiness": Track([0.0, 0.5, 1.0, 1.5], [0.0, 1.0, 1.0, 0.0])})


def test_the_timer_steps_the_lip_sync_frames_on_the_face():
    import asyncio

    view = LipSyncView((("AA1", 0.0, 0.15),), density=DENSITY)  # a 0.4 s clip: a short test
    seen = []
    view.mesh.observe(lambda change: seen.append(tuple(change["new"])), names="morphTargetInfluences")
    asyncio.run(view.player.run())
    assert len(seen) >= 3, f"the mesh changed {len(seen)} times during playback"
    assert seen[-1] == pytest.approx(tuple(view.influences[-1]))
    assert view.player.time_slider.value == pytest.approx(view.times[-1])
