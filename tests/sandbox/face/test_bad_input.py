"""Bad input at every public entry of the face, FACS and viseme modules.

As in test_bad_input_kinematics.py, one section per kind of fault: resource and range guards,
complex numbers, finite input that must not turn into inf or NaN, objects of the wrong kind,
and messages that name the public parameter.
"""

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from sandbox.face import conform, generic_face, mesh_report
from sandbox.face import (
    action_unit_basis, action_unit_displacements, blend, canonical_key, feature_weights,
    mix_emotions, parse_facs, pose,
)
from sandbox.face import (
    lip_sync_action_units, lip_sync_track, MIN_DURATION, phoneme_to_viseme, viseme_action_units,
    VISEME_NAMES,
)
from sandbox.face.visemes import MAX_TIME

TETRA = np.array([[0.0, 0, 0], [1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
TETRA_FACES = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]
CLIP = lip_sync_track([("M", 0.0, 0.2), ("AA", 0.2, 0.4)])


@pytest.fixture(scope="module")
def face():
    return generic_face()


def named(param):
    return "`" + param.replace("[", r"\[").replace("]", r"\]").replace(".", r"\.") + "`"


def track(start=0.0, end=0.2, **kwargs):
    return lip_sync_track([("M", start, end), ("AA", 0.3, 0.5)], **kwargs)


# -- guards: work and ranges are bounded ---------------------------------------------------------

def test_morph_targets_may_be_named_once_so_the_stack_stays_bounded(face):
    with pytest.raises(ValueError, match="`keys` must name each target once; got AU1 twice"):
        action_unit_basis(face, ["AU1"] * 100_000)
    with pytest.raises(ValueError, match="got AU12L twice"):
        action_unit_basis(face, ["AU12L", "L12"])
    names, stack = action_unit_basis(face, ["AU12", "AU12L", "AU12R"])
    assert names == ("AU12", "AU12L", "AU12R") and stack.shape[0] == 3


@pytest.mark.parametrize("start, end, message", [
    (0.0, 1e-300, "must last at least 1e-06 s"),
    (0.0, 0.5 * MIN_DURATION, "must last at least"),
    (-1e300, 0.2, "within ±1e\\+06 s"),
    (0.0, MAX_TIME * 2, "within ±1e\\+06 s"),
])
def test_phoneme_times_have_documented_bounds(start, end, message):
    with pytest.raises(ValueError, match=r"`phonemes\[0\]`.*" + message):
        lip_sync_track([("M", start, end)])


def test_the_shortest_phoneme_and_the_latest_time_still_give_a_finite_track():
    clip = lip_sync_track([("M", MAX_TIME - 1.0, MAX_TIME - 1.0 + MIN_DURATION),
                           ("AA", MAX_TIME - 1.0 + MIN_DURATION, MAX_TIME)])
    w = clip.weights(np.linspace(MAX_TIME - 1.0, MAX_TIME, 7))
    assert np.isfinite(w).all()
    assert clip.visemes == ("rest", "MBP", "AI", "rest")


# -- complex input is refused ------------------------------------------------------------------

COMPLEX_CASES = [
    (lambda face, v: generic_face(density=v), "density"),
    (lambda face, v: conform(face, nose_length=v), "nose_length"),
    (lambda face, v: blend(face, {"AU12": v}), "au_intensities['AU12']"),
    (lambda face, v: mix_emotions({"sadness": v}), "weights['sadness']"),
    (lambda face, v: pose(face, {"AU1": v}), "action_units['AU1']"),
    (lambda face, v: pose(face, emotions={"anger": v}), "emotions['anger']"),
    (lambda face, v: pose(face, eye_opening=v), "eye_opening"),
    (lambda face, v: pose(face, gaze=[v, 0.0]), "gaze"),
    (lambda face, v: pose(face, head_rotation=[v, 0, 0, 0]), "head_rotation"),
    (lambda face, v: pose(face, feature_moves={"nose_tip": [v, 0, 0]}),
     "feature_moves['nose_tip']"),
    (lambda face, v: feature_weights(face, "nose_tip", radius=v), "radius"),
    (lambda face, v: mesh_report(TETRA * v, TETRA_FACES), "vertices"),
    (lambda face, v: viseme_action_units(np.eye(len(VISEME_NAMES))[1] * v), "weights"),
    (lambda face, v: track(start=v * 0.0), "phonemes[0]"),
    (lambda face, v: track(end=v * 0.2), "phonemes[0]"),
    (lambda face, v: track(rest_gap=v), "rest_gap"),
    (lambda face, v: CLIP.weights(v * 0.1), "t"),
    (lambda face, v: lip_sync_action_units(CLIP, [0.1, v]), "t"),
]


@pytest.mark.parametrize("value", [1 + 2j, np.complex128(1 + 0j)])
@pytest.mark.parametrize("call, param", COMPLEX_CASES, ids=[p for _, p in COMPLEX_CASES])
def test_complex_input_is_refused_by_name(face, call, param, value):
    with pytest.raises(ValueError, match=named(param)):
        call(face, value)


# -- finite input never comes back as inf or NaN -------------------------------------------------

@given(st.integers(-100, 100))
@example(-100)
@example(100)
def test_mesh_report_scales_areas_and_volumes_and_counts_no_false_degenerates(exponent):
    scale = 10.0 ** exponent
    ref = mesh_report(TETRA, TETRA_FACES)
    got = mesh_report(TETRA * scale, TETRA_FACES)
    assert got["degenerate"] == 0 and got["boundary_edges"] == ref["boundary_edges"]
    assert got["min_area"] == pytest.approx(ref["min_area"] * scale**2, rel=1e-12)
    assert got["volume"] == pytest.approx(ref["volume"] * scale**3, rel=1e-12)


def test_mesh_report_refuses_meshes_whose_volume_would_overflow():
    with pytest.raises(ValueError, match="`vertices` must have coordinates of at most 1e100"):
        mesh_report(TETRA * 1e300, TETRA_FACES)


def test_a_tiny_feature_radius_moves_only_the_landmark(face):
    w = feature_weights(face, "nose_tip", radius=1e-300)
    assert np.isfinite(w).all()
    np.testing.assert_array_equal(np.flatnonzero(w), [face.landmarks["nose_tip"]])


def test_huge_moves_and_head_quaternions_are_measured_without_overflow(face):
    with pytest.raises(ValueError, match=r"`feature_moves\['nose_tip'\]` must be at most .* got 1e\+300"):
        pose(face, feature_moves={"nose_tip": [1e300, 0.0, 0.0]})
    turn = np.array([np.cos(0.15), 0.0, np.sin(0.15), 0.0])
    ref = pose(face, head_rotation=turn)
    for scale in (1e300, 1e-300):
        np.testing.assert_allclose(pose(face, head_rotation=turn * scale).vertices, ref.vertices,
                                   atol=1e-12)
    with pytest.raises(ValueError, match="`head_rotation` must be a non-zero quaternion"):
        pose(face, head_rotation=[1e-320, 0, 0, 0])


# -- objects of the wrong kind ---------------------------------------------------------------------

@pytest.mark.parametrize("wrong", [3.0, "face", None, np.zeros((4, 3))])
@pytest.mark.parametrize("entry", [
    lambda f: conform(f), lambda f: blend(f, {}), lambda f: action_unit_displacements(f),
    lambda f: action_unit_basis(f), lambda f: feature_weights(f, "nose_tip"), lambda f: pose(f),
], ids=["conform", "blend", "action_unit_displacements", "action_unit_basis",
        "feature_weights", "pose"])
def test_a_number_where_a_face_is_expected(entry, wrong):
    with pytest.raises(ValueError, match="`face` must be a Face"):
        entry(wrong)


@pytest.mark.parametrize("call, param", [
    (lambda f: conform(f, preset=["child"]), "preset"),
    (lambda f: conform(f, nose_length=[[1.1]]), "nose_length"),
    (lambda f: action_unit_displacements(f, sided="yes"), "sided"),
    (lambda f: action_unit_basis(f, keys="AU12"), "keys"),
    (lambda f: action_unit_basis(f, keys=12), "keys"),
    (lambda f: blend(f, {"AU12": [[0.5]]}), "au_intensities['AU12']"),
    (lambda f: blend(f, {"AU12": True}), "au_intensities['AU12']"),
    (lambda f: blend(f, [("AU12", 0.5)]), "au_intensities"),
    (lambda f: mix_emotions({"sadness": [0.5]}), "weights['sadness']"),
    (lambda f: feature_weights(f, ["nose_tip"]), "landmark"),
    (lambda f: pose(f, action_units=0), "action_units"),
    (lambda f: pose(f, emotions=[("anger", 1.0)]), "emotions"),
    (lambda f: pose(f, feature_moves=[0.1, 0.0, 0.0]), "feature_moves"),
    (lambda f: pose(f, feature_moves={"ear": [0.01, 0, 0]}), "feature_moves"),
    (lambda f: parse_facs(12), "code"),
    (lambda f: viseme_action_units(np.ones(3)), "weights"),
    (lambda f: lip_sync_track([("M", "0", 0.2)]), "phonemes[0]"),
    (lambda f: lip_sync_track([("M", True, 0.2)]), "phonemes[0]"),
    (lambda f: lip_sync_track([("M", [0.0], 0.2)]), "phonemes[0]"),
    (lambda f: lip_sync_action_units(CLIP, "soon"), "t"),
])
def test_wrong_kinds_and_shapes_are_named(face, call, param):
    with pytest.raises(ValueError, match=named(param)):
        call(face)


# -- messages name the public parameter --------------------------------------------------------

@pytest.mark.parametrize("call, param", [
    (lambda f: canonical_key(3), "key"),
    (lambda f: canonical_key(-1), "key"),
    (lambda f: canonical_key(10**10), "key"),
    (lambda f: blend(f, {3: 0.5}), "au_intensities"),
    (lambda f: pose(f, {"AU26L": 0.5}), "action_units"),
    (lambda f: pose(f, emotions={"joy": 0.5}), "emotions"),
    (lambda f: pose(f, emotions={"anger": 1.5}), "emotions['anger']"),
    (lambda f: action_unit_basis(f, ["AU1", "AU99"]), "keys[1]"),
    (lambda f: parse_facs("1+3"), "code"),
    (lambda f: pose(f, head_rotation=[0, 0, 0, 0]), "head_rotation"),
    (lambda f: pose(f, head_rotation=[1e300, 0, 0]), "head_rotation"),
    (lambda f: lip_sync_track([("M", 0.0, np.nan)]), "phonemes[0]"),
])
def test_messages_name_the_public_parameter(face, call, param):
    with pytest.raises(ValueError, match=named(param)):
        call(face)


def test_phoneme_time_messages_say_which_time_and_which_phoneme():
    with pytest.raises(ValueError, match=r"`phonemes\[1\]` must have a finite end time"):
        lip_sync_track([("M", 0.0, 0.2), ("AA", 0.2, np.inf)])
    with pytest.raises(ValueError, match=r"`phonemes\[0\]` must have a real start time"):
        lip_sync_track([("M", 1 + 2j, 0.2)])


def test_phoneme_to_viseme_refuses_non_strings_by_name():
    with pytest.raises(ValueError, match="unknown phoneme 12"):
        phoneme_to_viseme(12)
