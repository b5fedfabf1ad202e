"""Tests for sandbox.face.head_mesh: the generated head mesh, its regions and landmarks, conformation."""

import doctest

import numpy as np
import pytest

from sandbox.face import _sculpt as sc
from sandbox.face import head_mesh as face_module
from face_meshes import flipped_triangles, mirror_map

from sandbox.face import (
    conform, CONFORMATION_RANGES, Face, generic_face, mesh_report, PRESETS,
)


@pytest.fixture(scope="module")
def face():
    return generic_face()


# -- (a) reference values: a closed, consistently wound mesh -----------------------
def test_head_mesh_is_closed_consistent_and_outward(face):
    report = mesh_report(face.vertices, face.faces)
    assert report["boundary_edges"] == 0
    assert report["nonmanifold_edges"] == 0
    assert report["misoriented_edges"] == 0
    assert report["euler"] == 2          # a closed surface without handles
    assert report["degenerate"] == 0
    assert report["volume"] > 1.0        # outward normals enclose the head (about 4 units^3)


def test_eyeball_mesh_is_closed_and_outward(face):
    report = mesh_report(face.eye.vertices, face.eye.faces)
    assert (report["boundary_edges"], report["misoriented_edges"], report["euler"]) == (0, 0, 2)
    r = face.eye.radius
    assert report["volume"] == pytest.approx(4 / 3 * np.pi * r**3, rel=0.06)  # a slight cornea


def test_vertex_count_is_a_few_thousand_and_grows_with_density(face):
    assert 4_000 <= face.n_vertices <= 8_000
    coarse = generic_face(density=0.5)
    assert coarse.n_vertices < face.n_vertices / 3  # quadratic in the density
    assert mesh_report(coarse.vertices, coarse.faces)["boundary_edges"] == 0


def test_mesh_report_counts_holes_and_flips():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    closed = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    assert mesh_report(v, closed[:3])["boundary_edges"] == 3
    flipped = closed.copy()
    flipped[0] = flipped[0, ::-1]
    assert mesh_report(v, flipped)["misoriented_edges"] == 3
    assert mesh_report(v, closed)["volume"] == pytest.approx(1 / 6)
    assert mesh_report(v, closed[:, ::-1])["volume"] == pytest.approx(-1 / 6)


def test_face_is_mirror_symmetric(face):
    m = mirror_map(face)
    np.testing.assert_allclose(face.vertices[m], face.vertices * (-1, 1, 1), atol=1e-9)
    for name in ("brow", "eye", "cheek", "eyebrow"):
        np.testing.assert_allclose(face.regions[f"{name}_left"][m], face.regions[f"{name}_right"], atol=1e-9)
    assert np.array_equal(m[m], np.arange(face.n_vertices))


def test_landmarks_sit_where_a_face_has_them(face):
    p = {name: face.vertices[i] for name, i in face.landmarks.items()}
    skin_z = np.where(face.generic.kind == 0, face.vertices[:, 2], -9)
    assert face.landmarks["nose_tip"] == int(np.argmax(skin_z))
    assert p["nose_tip"][1] < p["nose_root"][1] < p["brow_mid_left"][1] < p["forehead"][1]
    assert p["chin"][1] < p["lower_lip_center"][1] <= p["upper_lip_center"][1] < p["nose_tip"][1]
    for side, sign in (("left", 1), ("right", -1)):
        assert sign * p[f"lip_corner_{side}"][0] > 0.2
        assert sign * p[f"eye_outer_corner_{side}"][0] > sign * p[f"eye_inner_corner_{side}"][0]
        assert sign * p[f"brow_outer_{side}"][0] > sign * p[f"brow_inner_{side}"][0]
        assert p[f"upper_lid_{side}"][1] > p[f"lower_lid_{side}"][1] + 0.05  # eyes open
        assert p[f"brow_inner_{side}"][1] > p[f"upper_lid_{side}"][1]
    np.testing.assert_allclose(p["lip_corner_left"], p["lip_corner_right"] * (-1, 1, 1), atol=1e-12)


def test_mouth_is_closed_at_rest_but_its_two_sides_are_separate_vertices(face):
    up, low = face.landmarks["upper_lip_center"], face.landmarks["lower_lip_center"]
    assert up != low
    np.testing.assert_allclose(face.vertices[up], face.vertices[low], atol=1e-12)


def test_eyeballs_sit_inside_the_lids(face):
    g = face.generic
    for k, kind in enumerate((sc.EYE_LEFT, sc.EYE_RIGHT)):
        rims = np.unique(g.rim[g.kind == kind])  # the lid margin
        dist = np.linalg.norm(face.vertices[rims] - face.eye_centers[k], axis=1)
        assert dist.min() > face.eye.radius
        assert dist.max() < face.eye.radius * 1.15


def test_regions_are_soft_masks_with_compact_support(face):
    for name, mask in face.regions.items():
        assert mask.shape == (face.n_vertices,)
        assert mask.min() >= 0.0 and mask.max() <= 1.0, name
        assert 0 < np.count_nonzero(mask) < 0.5 * face.n_vertices, name
    corner = face.landmarks["lip_corner_left"]
    assert face.regions["mouth"][corner] == 1.0
    assert face.regions["jaw"][face.landmarks["chin"]] == 1.0
    assert face.regions["jaw"][face.landmarks["upper_lip_center"]] == 0.0
    assert face.regions["jaw"][face.landmarks["lower_lip_center"]] == 1.0
    assert face.regions["brow_left"][face.landmarks["brow_mid_left"]] == 1.0
    assert face.regions["brow_left"][face.landmarks["lip_corner_left"]] == 0.0


def test_face_arrays_are_read_only(face):
    for arr in (face.vertices, face.faces, face.normals, face.colors, face.reference,
                face.regions["mouth"], face.eye.vertices):
        with pytest.raises(ValueError):
            arr[0] = 0


def test_colours_are_rgb_in_range_and_lips_are_redder_than_skin(face):
    c = face.colors
    assert c.shape == (face.n_vertices, 3) and c.min() >= 0 and c.max() <= 1
    lips = face.regions["lips"] == 1
    skin = face.generic.kind == 0
    assert c[lips, 0].mean() - c[lips, 1].mean() > c[skin & ~lips, 0].mean() - c[skin & ~lips, 1].mean()


# -- (c) smoothness: the masks and warps are C1 ----------------------------------
@pytest.mark.parametrize("fn", [
    lambda x: sc.ramp(x, -0.3, 0.5),
    lambda x: sc.bump(np.stack([x, 0 * x, 0 * x], -1), (0.1, 0, 0), (0.6, 1, 1)),
    lambda x: sc.plateau(np.stack([x, 0 * x, 0 * x], -1), (0.0, 0, 0), (0.7, 1, 1), 0.4),
    lambda x: sc._soft_plus(x, 0.2),
])
def test_masks_have_continuous_slopes(fn):
    x = np.linspace(-1, 1, 200_001)
    h = x[1] - x[0]
    slope = np.gradient(fn(x), h)
    # a kink would jump the slope by O(1) between neighbours; a C1 mask by |f''| h < 0.01
    assert np.max(np.abs(np.diff(slope))) < 1e-2


def test_conformation_warp_has_a_continuous_jacobian(face):
    params = dict(PRESETS["broad_face"])
    rng = np.random.default_rng(5)
    p = face.reference[rng.choice(face.n_vertices, 300, replace=False)]
    h = 1e-5
    for axis in range(3):
        e = np.zeros(3)
        e[axis] = h
        d1 = (sc.conform_warp(p + e, params) - sc.conform_warp(p - e, params)) / (2 * h)
        d2 = (sc.conform_warp(p + 2 * e, params) - sc.conform_warp(p, params)) / (2 * h)
        assert np.max(np.abs(d1 - d2)) < 1e-2  # the slope does not jump between neighbours


# -- conformation ---------------------------------------------------------------
def test_generic_parameters_are_the_identity(face):
    same = conform(face, **{name: 1.0 for name in CONFORMATION_RANGES})
    np.testing.assert_array_equal(same.vertices, face.vertices)


def test_scale_scales_everything(face):
    big = conform(face, scale=1.5)
    np.testing.assert_allclose(big.vertices, 1.5 * face.vertices, rtol=1e-12)
    np.testing.assert_allclose(big.eye_centers, 1.5 * face.eye_centers, rtol=1e-12)
    assert big.eye.radius == pytest.approx(1.5 * face.eye.radius)


def _dist(f, a, b):
    return float(np.linalg.norm(f.vertices[f.landmarks[a]] - f.vertices[f.landmarks[b]]))


@pytest.mark.parametrize("name, measure", [
    ("nose_length", lambda f: _dist(f, "nose_tip", "nose_root")),
    ("jaw_width", lambda f: _dist(f, "jaw_angle_left", "jaw_angle_right")),
    ("eye_spacing", lambda f: float(np.linalg.norm(f.eye_centers[0] - f.eye_centers[1]))),
    ("eye_size", lambda f: f.eye.radius),
    ("eye_to_forehead", lambda f: f.vertices[f.landmarks["forehead"], 1]),
    ("chin_length", lambda f: -f.vertices[f.landmarks["chin"], 1]),
    ("mouth_width", lambda f: _dist(f, "lip_corner_left", "lip_corner_right")),
    ("lip_fullness", lambda f: f.vertices[f.landmarks["lower_lip_bottom"], 2]),
    ("face_width", lambda f: _dist(f, "cheek_left", "cheek_right")),
    ("nose_width", lambda f: float(np.ptp(f.vertices[f.regions["nose"] == 1, 0]))),
])
def test_each_parameter_grows_its_feature(face, name, measure):
    low, high = CONFORMATION_RANGES[name]
    values = [measure(conform(face, **{name: s})) for s in (low, 1.0, high)]
    assert values[0] < values[1] < values[2], (name, values)


def test_eye_to_forehead_leaves_the_lower_face(face):
    tall = conform(face, eye_to_forehead=1.25)
    below = face.reference[:, 1] < 0.2
    np.testing.assert_array_equal(tall.vertices[below], face.vertices[below])


def test_eyes_keep_their_shape_when_the_face_widens(face):
    wide = conform(face, face_width=1.1, eye_spacing=1.1, eye_size=1.15)
    g = face.generic
    for k, kind in enumerate((sc.EYE_LEFT, sc.EYE_RIGHT)):
        rims = np.unique(g.rim[g.kind == kind])
        before = np.linalg.norm(face.vertices[rims] - face.eye_centers[k], axis=1) / face.eye.radius
        after = np.linalg.norm(wide.vertices[rims] - wide.eye_centers[k], axis=1) / wide.eye.radius
        np.testing.assert_allclose(after, before, rtol=1e-9)


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_presets_are_valid_individuals(face, preset):
    person = conform(face, preset=preset)
    assert person.params == {**{k: 1.0 for k in CONFORMATION_RANGES}, **PRESETS[preset]}
    assert flipped_triangles(person.vertices, face.vertices, face.faces) == 0
    assert np.max(np.abs(person.vertices - face.vertices)) > 0.05
    assert person.landmarks == face.landmarks and person.faces is face.faces


def test_range_corners_never_fold_the_mesh(face):
    rng = np.random.default_rng(6)
    for _ in range(6):
        params = {k: float(rng.choice(v)) for k, v in CONFORMATION_RANGES.items()}
        person = conform(face, **params)
        assert flipped_triangles(person.vertices, face.vertices, face.faces) == 0, params


def test_conform_reads_missing_parameters_from_the_face(face):
    twice = conform(conform(face, nose_length=1.2), jaw_width=1.1)
    once = conform(face, nose_length=1.2, jaw_width=1.1)
    np.testing.assert_array_equal(twice.vertices, once.vertices)


# -- bad input ----------------------------------------------------------------
def test_bad_conformation_input_is_refused(face):
    with pytest.raises(ValueError, match="unknown conformational parameter 'nose'"):
        conform(face, nose=1.2)
    with pytest.raises(ValueError, match=r"`jaw_width` must lie in \[0.8, 1.25\]; got 2"):
        conform(face, jaw_width=2)
    with pytest.raises(ValueError, match="`preset` must be one of"):
        conform(face, preset="elf")
    with pytest.raises(ValueError, match="must be a Face"):
        conform("face")
    with pytest.raises(ValueError, match="finite"):
        conform(face, scale=float("nan"))
    with pytest.raises(ValueError, match=r"`density` must lie in \[0.5, 2.5\]"):
        generic_face(density=4)
    with pytest.raises(ValueError, match="`faces` must index vertices"):
        mesh_report(np.zeros((3, 3)), [[0, 1, 3]])


def test_docstring_examples_run():
    for module in (face_module, sc):
        result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
        assert result.failed == 0
    assert doctest.testmod(face_module).attempted >= 5
    assert isinstance(generic_face(), Face)
