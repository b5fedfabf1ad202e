"""Tests for sandbox.face.facs: action-unit fields, their linear blend, emotions and poses."""

import doctest

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from face_meshes import flipped_triangles, mirror_map

from sandbox.face import _sculpt as sc
from sandbox.face import facs
from sandbox.face import conform, generic_face
from sandbox.face import (
    action_unit_basis, action_unit_displacements, ACTION_UNITS, blend, canonical_key,
    EMOTION_CODES, EMOTIONS, head_transform, mix_emotions, parse_facs, pose,
)
from sandbox.rotations import matrix_from_quat, quat_from_axis_angle, quat_multiply

REQUIRED = {1: "Inner Brow Raiser", 2: "Outer Brow Raiser", 4: "Brow Lowerer", 5: "Upper Lid Raiser",
            6: "Cheek Raiser", 7: "Lid Tightener", 9: "Nose Wrinkler", 10: "Upper Lip Raiser",
            12: "Lip Corner Puller", 14: "Dimpler", 15: "Lip Corner Depressor",
            16: "Lower Lip Depressor", 17: "Chin Raiser", 20: "Lip Stretcher", 23: "Lip Tightener",
            25: "Lips Part", 26: "Jaw Drop"}


@pytest.fixture(scope="module")
def face():
    return generic_face()


@pytest.fixture(scope="module")
def fields(face):
    return action_unit_displacements(face, sided=True)


def lm(face, verts, name):
    return verts[face.landmarks[name]]


def random_map(rng, n=6):
    keys = rng.choice([f"AU{k}" for k in ACTION_UNITS], size=n, replace=False)
    return {str(k): float(rng.uniform(0, 0.5)) for k in keys}


# -- (a) reference values: the FACS table and the published prototypes -------------------
def test_the_required_action_units_have_their_facs_names():
    for number, name in REQUIRED.items():
        assert ACTION_UNITS[number].name == name
        assert ACTION_UNITS[number].number == number
    assert not ACTION_UNITS[26].sided and ACTION_UNITS[12].sided  # one jaw, two mouth corners


def test_emotion_prototypes_contain_the_published_action_units():
    published = {"happiness": {6, 12}, "sadness": {1, 4, 15}, "surprise": {1, 2, 5, 26},
                 "fear": {1, 2, 4, 5, 7, 20, 26}, "anger": {4, 5, 7, 23}, "disgust": {9, 15, 16}}
    for emotion, aus in published.items():
        assert {canonical_key(k)[0] for k in EMOTIONS[emotion]} == aus, emotion
    assert EMOTION_CODES["surprise"] == "1+2+5B+26"
    assert EMOTIONS["surprise"]["AU5"] == 0.4 and EMOTIONS["surprise"]["AU26"] == 1.0  # B = slight
    assert dict(EMOTIONS["contempt"]) == {"AU12R": 0.2, "AU14R": 0.2}  # unilateral R12A+R14A
    assert dict(EMOTIONS["neutral"]) == {}


def test_parse_facs_reads_sides_and_intensity_letters():
    assert parse_facs("L12C+R15") == {"AU12L": 0.6, "AU15R": 1.0}
    assert parse_facs("4 + 5E + 26A") == {"AU4": 1.0, "AU5": 1.0, "AU26": 0.2}
    assert parse_facs("") == {}


@pytest.mark.parametrize("key, expected", [
    (12, (12, ("L", "R"))), ("12", (12, ("L", "R"))), ("AU12", (12, ("L", "R"))),
    ("au12l", (12, ("L",))), ("L12", (12, ("L",))), ("AU12R", (12, ("R",))), (26, (26, ("",))),
])
def test_au_keys_in_every_spelling(key, expected):
    assert canonical_key(key) == expected


# -- the acceptance list of the issue ------------------------------------------------
def test_neutral_leaves_the_mesh_unchanged(face):
    np.testing.assert_array_equal(blend(face, {}), face.vertices)
    np.testing.assert_array_equal(blend(face, {k: 0.0 for k in ACTION_UNITS}), face.vertices)
    np.testing.assert_array_equal(blend(face, mix_emotions({"neutral": 1.0})), face.vertices)


def test_blending_is_linear(face):
    rng = np.random.default_rng(10)
    p0 = face.vertices
    for _ in range(10):
        a, b = random_map(rng), random_map(rng)
        both = {k: a.get(k, 0) + b.get(k, 0) for k in a.keys() | b.keys()}
        np.testing.assert_allclose(blend(face, both) - p0,
                                   (blend(face, a) - p0) + (blend(face, b) - p0), atol=1e-12)
        half = {k: 0.5 * v for k, v in a.items()}
        np.testing.assert_allclose(blend(face, half) - p0, 0.5 * (blend(face, a) - p0), atol=1e-12)


@pytest.mark.parametrize("number", sorted(ACTION_UNITS))
def test_each_action_unit_moves_only_its_region(face, fields, number):
    au = ACTION_UNITS[number]
    for side in (("left", "L"), ("right", "R")) if au.sided else (("", ""),):
        names = [f"{r}_{side[0]}" if f"{r}_{side[0]}" in face.regions else r for r in au.regions]
        region = np.max([face.regions[n] for n in names], axis=0)
        d = np.linalg.norm(fields[f"AU{number}{side[1]}"], axis=1)
        assert d[region == 0].max(initial=0.0) <= 1e-9, (number, side)
        assert d.max() > 0.01, f"AU{number}{side[1]} hardly moves"  # it does something visible
        share = 0.45 if number == 26 else 0.2  # the jaw carries the whole lower face
        assert np.count_nonzero(d > 1e-9) < share * face.n_vertices  # and stays local


def test_sided_units_stay_on_their_side(face, fields):
    x = face.vertices[:, 0]
    for number in [n for n, au in ACTION_UNITS.items() if au.sided]:
        left = np.linalg.norm(fields[f"AU{number}L"], axis=1)
        # the skin is one sheet: a half may drag the midline a little, never the far side
        assert left[x < -0.13].max(initial=0.0) == 0.0, number
        assert left[x > 0].max() > 3 * left[x < 0].max(initial=0.0), number
    both = action_unit_displacements(face)
    np.testing.assert_allclose(both["AU12"], fields["AU12L"] + fields["AU12R"], atol=0)


def test_left_and_right_halves_mirror_each_other(face, fields):
    m = mirror_map(face)
    for number in (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 16, 20, 43):
        left, right = fields[f"AU{number}L"], fields[f"AU{number}R"]
        np.testing.assert_allclose(right[m] * (-1, 1, 1), left, atol=2e-6, err_msg=str(number))
    for number in (17, 18, 22, 23, 24, 25, 26):
        d = fields[f"AU{number}"]
        np.testing.assert_allclose(d[m] * (-1, 1, 1), d, atol=2e-6, err_msg=str(number))


def test_au12_raises_the_lip_corners_and_au15_lowers_them(face):
    for side in ("left", "right"):
        rest = lm(face, face.vertices, f"lip_corner_{side}")[1]
        assert lm(face, blend(face, {12: 1}), f"lip_corner_{side}")[1] > rest + 0.03
        assert lm(face, blend(face, {15: 1}), f"lip_corner_{side}")[1] < rest - 0.03
        sign = 1 if side == "left" else -1
        widened = lm(face, blend(face, {20: 1}), f"lip_corner_{side}")[0]
        assert sign * (widened - lm(face, face.vertices, f"lip_corner_{side}")[0]) > 0.02


def lip_gap(face, verts):
    return float(np.linalg.norm(lm(face, verts, "upper_lip_center") - lm(face, verts, "lower_lip_center")))


def test_au26_opens_the_jaw_and_au25_parts_the_lips(face):
    assert lip_gap(face, face.vertices) == 0.0
    opened = blend(face, {26: 1})
    assert lip_gap(face, opened) > 0.15
    assert lm(face, opened, "chin")[1] < lm(face, face.vertices, "chin")[1] - 0.15
    np.testing.assert_array_equal(lm(face, opened, "nose_tip"), lm(face, face.vertices, "nose_tip"))
    parted = blend(face, {25: 1})
    assert 0.02 < lip_gap(face, parted) < lip_gap(face, opened)
    gaps = [lip_gap(face, blend(face, {26: a})) for a in (0.25, 0.5, 0.75, 1.0)]
    assert np.all(np.diff(gaps) > 0)  # the jaw keeps opening with intensity


def test_jaw_drop_turns_the_lower_face_about_the_hinge(face, fields):
    """Slow oracle: where the jaw weight is 1, AU26 is exactly a rotation about the hinge."""
    full = face.regions["jaw"] == 1
    R = Rotation.from_rotvec([0.2, 0, 0]).as_matrix()
    pivot = face.anchors["jaw_pivot"]
    for i in np.flatnonzero(full)[::25]:
        expected = R @ (face.vertices[i] - pivot) + pivot - face.vertices[i]
        np.testing.assert_allclose(fields["AU26"][i], expected, atol=1e-12)


def test_brow_units_move_their_part_of_the_brow(face):
    rest = face.vertices
    inner, outer = face.landmarks["brow_inner_left"], face.landmarks["brow_outer_left"]
    au1, au2, au4 = (blend(face, {k: 1}) for k in (1, 2, 4))
    assert au1[inner, 1] - rest[inner, 1] > au1[outer, 1] - rest[outer, 1] + 0.02
    assert au2[outer, 1] - rest[outer, 1] > au2[inner, 1] - rest[inner, 1] + 0.02
    assert au4[inner, 1] < rest[inner, 1] - 0.02
    width = rest[inner, 0] - rest[face.landmarks["brow_inner_right"], 0]
    assert au4[inner, 0] - au4[face.landmarks["brow_inner_right"], 0] < width - 0.02  # knit


def lid_gap(face, verts, side="left"):
    return float(lm(face, verts, f"upper_lid_{side}")[1] - lm(face, verts, f"lower_lid_{side}")[1])


def test_lid_units_open_tighten_and_close_the_eye(face):
    rest = lid_gap(face, face.vertices)
    assert lid_gap(face, blend(face, {5: 1})) > rest + 0.02
    assert lid_gap(face, blend(face, {7: 1})) < rest - 0.02
    assert lid_gap(face, blend(face, {6: 1})) < rest - 0.01
    closed = blend(face, {43: 1})
    assert abs(lid_gap(face, closed)) < 1e-9  # the lids meet
    assert lid_gap(face, blend(face, {"AU43R": 1}), "left") == pytest.approx(rest)  # a wink


@pytest.mark.parametrize("preset", [None, "child", "long_face", "broad_face"])
def test_the_eyeballs_never_poke_through_the_skin(face, preset):
    person = face if preset is None else conform(face, preset=preset)
    skin = person.generic.kind == sc.SURFACE
    for au in ({}, {5: 1}, {43: 1}, {7: 1}, {6: 1}, {4: 1}, {1: 1, 2: 1}):
        moved = blend(person, au)
        for center in person.eye_centers:
            dist = np.linalg.norm(moved[skin] - center, axis=1)
            assert dist.min() > person.eye.radius, (preset, au)


def test_lids_slide_over_the_eyeball(face, fields):
    g = face.generic
    rims = np.unique(g.rim[g.kind == sc.EYE_LEFT])
    for key in ("AU5L", "AU7L", "AU43L"):
        moved = face.vertices[rims] + fields[key][rims]
        dist = np.linalg.norm(moved - face.eye_centers[0], axis=1)
        assert dist.min() > face.eye.radius, key  # the eyeball never pokes through


@pytest.mark.parametrize("number, landmark, axis, sign", [
    (9, "nose_tip", 1, 1), (10, "upper_lip_center", 1, 1), (16, "lower_lip_center", 1, -1),
    (17, "chin", 1, 1), (6, "cheek_left", 1, 1), (18, "upper_lip_center", 2, 1),
])
def test_landmarks_move_the_way_the_facs_descriptions_say(face, number, landmark, axis, sign):
    moved = blend(face, {number: 1})
    assert sign * (lm(face, moved, landmark)[axis] - lm(face, face.vertices, landmark)[axis]) > 0.005


def test_lip_units_narrow_or_thin_the_mouth(face):
    def width(v):
        return lm(face, v, "lip_corner_left")[0] - lm(face, v, "lip_corner_right")[0]

    def vermilion(v):
        return lm(face, v, "upper_lip_top")[1] - lm(face, v, "lower_lip_bottom")[1]
    rest = face.vertices
    assert width(blend(face, {18: 1})) < width(rest) - 0.05   # pucker
    assert width(blend(face, {20: 1})) > width(rest) + 0.04   # stretch
    for number in (23, 24):
        assert vermilion(blend(face, {number: 1})) < vermilion(rest) - 0.02


def test_no_unit_emotion_or_pair_folds_the_skin(face):
    skin = np.all(face.generic.kind[face.faces] == sc.SURFACE, axis=1)
    tri = face.faces[skin]
    for number in ACTION_UNITS:
        assert flipped_triangles(blend(face, {number: 1}), face.vertices, tri) == 0, number
    for emotion in EMOTIONS:
        moved = blend(face, mix_emotions({emotion: 1}))
        assert flipped_triangles(moved, face.vertices, tri) == 0, emotion
    # any two AUs together at 0.6 (at full intensity a few pairs, 12+20 and 26 with 10, 23
    # or 24, crease a few skin triangles by the mouth corners: both pull that skin further
    # than this mesh can stretch it)
    numbers = sorted(ACTION_UNITS)
    for i, a in enumerate(numbers):
        for b in numbers[i + 1:]:
            moved = blend(face, {a: 0.6, b: 0.6})
            assert flipped_triangles(moved, face.vertices, tri) == 0, (a, b)


# -- (c) finite differences: the blend's derivative is the field --------------------------
def test_derivative_of_the_blend_is_the_displacement_field(face, fields):
    base = {"AU6": 0.3, "AU12": 0.4, "AU26": 0.2}
    h = 1e-3
    for comp in ("AU12L", "AU26", "AU6R"):
        a = facs.component_weights(base)
        b = dict(a)
        b[comp] = a.get(comp, 0.0) + h
        fd = (blend(face, b) - blend(face, a)) / h
        np.testing.assert_allclose(fd, fields[comp], atol=1e-9)


def test_displacement_fields_are_smooth_along_the_skin(face, fields):
    """Across every skin edge the field changes by less than three edge lengths: a
    field moving one vertex alone (a spike or a tear) would jump by its whole amount,
    5 to 10 edge lengths. Lids and jaw stretch their skin most (up to about 2)."""
    g = face.generic
    e = np.concatenate([face.faces[:, [0, 1]], face.faces[:, [1, 2]], face.faces[:, [2, 0]]])
    corners = [face.landmarks["lip_corner_left"], face.landmarks["lip_corner_right"]]
    # skin edges, but not the ones at the mouth corners, where the slit ends and the jaw
    # opens the lips from a point (the commissure is a singular point of the field)
    e = e[np.all(g.kind[e] == sc.SURFACE, axis=1) & ~np.isin(e, corners).any(axis=1)]
    length = np.linalg.norm(face.vertices[e[:, 0]] - face.vertices[e[:, 1]], axis=1)
    for key, d in fields.items():
        jump = np.linalg.norm(d[e[:, 0]] - d[e[:, 1]], axis=1)
        assert np.max(jump / length) < 3.0, key


# -- (d) a slow obvious oracle -----------------------------------------------------------
def test_blend_matches_a_per_vertex_loop(face, fields):
    rng = np.random.default_rng(11)
    weights = facs.component_weights(random_map(rng, 8))
    slow = np.array(face.vertices)
    for i in range(face.n_vertices):
        for key, a in weights.items():
            slow[i] = slow[i] + a * fields[key][i]
    np.testing.assert_allclose(blend(face, weights), slow, atol=1e-12)


def test_fields_are_carried_to_individuals_by_the_warp(face):
    big = conform(face, scale=1.5)
    np.testing.assert_allclose(action_unit_displacements(big)["AU12"],
                               1.5 * action_unit_displacements(face)["AU12"], atol=1e-12)
    child = conform(face, preset="child")
    d = action_unit_displacements(child, sided=True)
    assert np.linalg.norm(d["AU26"], axis=1).max() < np.linalg.norm(
        action_unit_displacements(face)["AU26"], axis=1).max()  # a smaller jaw moves less
    assert lip_gap(child, blend(child, {26: 1})) > 0.1
    smile = blend(child, {12: 1})
    assert lm(child, smile, "lip_corner_left")[1] > lm(child, child.vertices, "lip_corner_left")[1]


def test_basis_for_morph_targets(face, fields):
    names, stack = action_unit_basis(face, ["AU1", "AU12L", 26])
    assert names == ("AU1", "AU12L", "AU26") and stack.shape == (3, face.n_vertices, 3)
    np.testing.assert_array_equal(stack[1], fields["AU12L"])
    names, stack = action_unit_basis(face)
    assert len(names) == len(ACTION_UNITS)
    copy = action_unit_displacements(face)
    copy["AU1"][:] = 99  # callers get copies
    assert np.abs(action_unit_displacements(face)["AU1"]).max() < 1


# -- emotions ------------------------------------------------------------------------
def test_mixing_emotions_is_linear_until_it_saturates():
    assert mix_emotions({"sadness": 0.3}) == pytest.approx(
        {k: 0.3 * v for k, v in facs.component_weights(EMOTIONS["sadness"]).items()})
    angry_surprise = mix_emotions({"surprise": 1.0, "anger": 0.5})
    assert angry_surprise["AU5L"] == pytest.approx(0.4 + 0.5)
    assert angry_surprise["AU4R"] == pytest.approx(0.5) and angry_surprise["AU26"] == 1.0
    assert mix_emotions({"surprise": 1.0, "fear": 1.0})["AU1L"] == 1.0  # saturated, not 2


def test_emotions_move_the_landmarks_that_define_them(face):
    smile = blend(face, mix_emotions({"happiness": 1}))
    sad = blend(face, mix_emotions({"sadness": 1}))
    corner = face.landmarks["lip_corner_left"]
    assert smile[corner, 1] > face.vertices[corner, 1] > sad[corner, 1]
    surprised = blend(face, mix_emotions({"surprise": 1}))
    assert lip_gap(face, surprised) > 0.1 and lid_gap(face, surprised) > lid_gap(face, face.vertices)


# -- pose: expressive parameters ------------------------------------------------------
def test_pose_without_parameters_is_the_neutral_face(face):
    p = pose(face)
    np.testing.assert_allclose(p.vertices, face.vertices, atol=1e-12)
    np.testing.assert_allclose(p.eye_vertices[0], face.eye.vertices + face.eye_centers[0], atol=1e-12)


def test_head_rotation_turns_head_and_eyes_about_the_neck(face):
    q = quat_from_axis_angle([0.2, 1.0, 0.1], 0.5)
    p = pose(face, {12: 0.5}, head_rotation=q)
    R = Rotation.from_quat(q, scalar_first=True).as_matrix()
    pivot = face.anchors["neck_pivot"]
    expected = (blend(face, {12: 0.5}) - pivot) @ R.T + pivot
    np.testing.assert_allclose(p.vertices, expected, atol=1e-12)
    np.testing.assert_allclose(p.eye_centers, (face.eye_centers - pivot) @ R.T + pivot, atol=1e-12)


def test_head_transform_is_scipys_intrinsic_yxz_rotation_about_the_neck(face):
    rng = np.random.default_rng(8)
    pivot = np.array(face.anchors["neck_pivot"])  # a writable copy: scipy refuses read-only
    for yaw, pitch, roll in rng.uniform(-np.pi, np.pi, (50, 3)):
        q, t = head_transform(face, yaw, pitch, roll)
        expected = Rotation.from_euler("YXZ", [yaw, pitch, roll])  # upper case: intrinsic
        np.testing.assert_allclose(matrix_from_quat(q), expected.as_matrix(), atol=1e-12)
        sign = np.sign(q @ expected.as_quat(scalar_first=True))  # q and -q: the same turn
        np.testing.assert_allclose(sign * q, expected.as_quat(scalar_first=True), atol=1e-12)
        np.testing.assert_allclose(t, pivot - expected.apply(pivot), atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(q), 1.0, atol=1e-15)


def test_head_transform_composes_yaw_then_pitch_then_roll_and_moves_like_pose(face):
    yaw, pitch, roll = 0.4, -0.25, 0.15
    q, t = head_transform(face, yaw, pitch, roll)
    by_hand = quat_multiply(quat_from_axis_angle([0, 1, 0], yaw), quat_multiply(
        quat_from_axis_angle([1, 0, 0], pitch), quat_from_axis_angle([0, 0, 1], roll)))
    np.testing.assert_allclose(q, by_hand, atol=1e-15)
    group = face.vertices @ matrix_from_quat(q).T + t  # what a view's head group draws
    np.testing.assert_allclose(group, pose(face, head_rotation=q).vertices, atol=1e-12)


def test_head_transform_directions(face):
    pivot = face.anchors["neck_pivot"]
    nose = face.vertices[face.landmarks["nose_tip"]]
    crown = pivot + (0.0, 2.0, 0.0)

    def moved(point, *angles):
        q, t = head_transform(face, *angles)
        return matrix_from_quat(q) @ point + t

    assert moved(nose, 0.3)[0] > nose[0] + 0.1  # yaw > 0: the face turns to the subject's left
    assert moved(nose, 0.0, 0.3)[1] < nose[1] - 0.1  # pitch > 0: it nods down
    assert moved(crown, 0.0, 0.0, 0.3)[0] < -0.1  # roll > 0: the head tilts to the right (-x)
    np.testing.assert_allclose(moved(pivot, 0.7, -0.3, 0.2), pivot, atol=1e-12)
    q0, t0 = head_transform(face, 0.0)
    np.testing.assert_array_equal(q0, [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(t0, 0.0, atol=1e-15)


@pytest.mark.parametrize("args, words", [
    (("face", 0.1), "`face` must be a Face"),
    ((None, np.nan), "`yaw` must be finite"),
    ((None, 0.0, np.inf), "`pitch` must be finite"),
    ((None, 0.0, 0.0, [1.0, 2.0]), "`roll` must have 0 dimension"),
    ((None, "0.1"), "`yaw` must be numeric"),
    ((None, 1j), "`yaw` must be real"),
])
def test_head_transform_refuses_bad_input_naming_it(face, args, words):
    args = (face if args[0] is None else args[0], *args[1:])
    with pytest.raises(ValueError, match=words):
        head_transform(*args)


def test_eye_opening_uses_au5_and_au43(face):
    np.testing.assert_allclose(pose(face, eye_opening=-1).vertices, blend(face, {43: 1}), atol=1e-12)
    np.testing.assert_allclose(pose(face, eye_opening=(0.5, 0)).vertices, blend(face, {"AU5L": 0.5}),
                               atol=1e-12)
    assert pose(face, {"AU5L": 0.8}, eye_opening=0.5).action_units["AU5L"] == 1.0  # saturates


def test_gaze_turns_the_pupils(face):
    p = pose(face, gaze=(0.3, 0.2))
    front = p.eye_vertices[0][0] - p.eye_centers[0]  # vertex 0 is the cornea's apex
    direction = front / np.linalg.norm(front)
    assert direction[0] > 0.2 and direction[1] > 0.1  # towards the subject's left and up
    assert np.allclose(np.linalg.norm(p.eye_vertices[0] - p.eye_centers[0], axis=1),
                       np.linalg.norm(face.eye.vertices, axis=1))


def test_feature_moves_carry_the_point_and_fade_out(face):
    move = np.array([0.0, 0.03, 0.01])
    p = pose(face, feature_moves={"lip_corner_left": move})
    corner = face.landmarks["lip_corner_left"]
    np.testing.assert_allclose(p.vertices[corner] - face.vertices[corner], move, atol=1e-12)
    far = np.linalg.norm(face.reference - face.reference[corner], axis=1) >= facs.FEATURE_RADIUS
    np.testing.assert_array_equal(p.vertices[far], face.vertices[far])
    skin = np.all(face.generic.kind[face.faces] == sc.SURFACE, axis=1)
    biggest = move / np.linalg.norm(move) * 0.5 * facs.FEATURE_RADIUS
    for name in ("lip_corner_left", "nose_tip", "brow_mid_left", "chin"):
        moved = pose(face, feature_moves={name: biggest}).vertices
        assert flipped_triangles(moved, face.vertices, face.faces[skin]) == 0, name


# -- bad input --------------------------------------------------------------------------
def test_bad_action_unit_input_is_refused(face):
    with pytest.raises(ValueError, match="unknown action unit 3"):
        blend(face, {3: 0.5})
    with pytest.raises(ValueError, match="AU26 .*midline"):
        blend(face, {"AU26L": 0.5})
    with pytest.raises(ValueError, match=r"must lie in \[0, 1\]; got 1.2"):
        blend(face, {12: 1.2})
    with pytest.raises(ValueError, match=r"must lie in \[0, 1\]; got -0.1"):
        blend(face, {"AU12L": -0.1})
    with pytest.raises(ValueError, match="total intensity of 1.4"):
        blend(face, {"AU12": 0.7, "L12": 0.7})
    with pytest.raises(ValueError, match="finite"):
        blend(face, {12: float("nan")})
    with pytest.raises(ValueError, match="must be a mapping"):
        blend(face, [12])
    with pytest.raises(ValueError, match="AU key"):
        blend(face, {"smile": 1})
    with pytest.raises(ValueError, match="must be a Face"):
        blend("face", {})
    with pytest.raises(ValueError, match="cannot read"):
        parse_facs("1+2+xyz")
    with pytest.raises(ValueError, match="names a side twice"):
        canonical_key("L12R")
    blend(face, {1: 0.5, 12: 0.5})  # warm the key cache, then make sure it is not fooled
    for key in (True, 12.0):
        with pytest.raises(ValueError, match="AU key"):
            blend(face, {key: 0.5})


def test_bad_emotion_and_pose_input_is_refused(face):
    with pytest.raises(ValueError, match="unknown emotion 'joy'"):
        mix_emotions({"joy": 1})
    with pytest.raises(ValueError, match=r"weights\['anger'\]` must lie in \[0, 1\]"):
        mix_emotions({"anger": 2})
    with pytest.raises(ValueError, match=r"`eye_opening` must lie in \[-1, 1\]"):
        pose(face, eye_opening=1.5)
    with pytest.raises(ValueError, match="`gaze` must have"):
        pose(face, gaze=(1.0, 0.0))
    with pytest.raises(ValueError, match="head_rotation"):
        pose(face, head_rotation=[0, 0, 0, 0])
    with pytest.raises(ValueError, match="unknown landmark 'ear'"):
        pose(face, feature_moves={"ear": (0, 0, 0.01)})
    with pytest.raises(ValueError, match="must be at most 0.075 long"):
        pose(face, feature_moves={"chin": (0, -0.2, 0)})
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        pose(face, feature_moves={"chin": (0, -0.02)})


def test_docstring_examples_run():
    result = doctest.testmod(facs)
    assert result.failed == 0 and result.attempted >= 6
