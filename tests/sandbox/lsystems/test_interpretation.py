"""Tests for sandbox.lsystems.interpretation: hand-computed curves, a scipy-Rotation oracle, properties, errors."""

import math
import re
import warnings

import numpy as np
import pytest
from hypothesis import example as hypothesis_example
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import sandbox.lsystems.interpretation as turtle_module
from sandbox.lsystems import LSystem
from sandbox.lsystems import CHAPTER_CHOICES, example
from sandbox.lsystems import turtle

AXIS = {"+": (2, 1), "-": (2, -1), "&": (1, 1), "^": (1, -1), "\\": (0, 1), "/": (0, -1)}


def oracle_turtle(string, angle_deg, step=1.0):
    """The turtle as composed rotations: the frame R has columns H, L, U; a turn about the
    turtle's own k-th axis is R <- R * Rot(e_k, angle) (scipy, intrinsic)."""
    R = Rotation.from_matrix(np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]))
    p = np.zeros(3)
    stack, segments, leaves = [], [], []
    for ch in string:
        if ch in "Ff":
            q = p + step * R.as_matrix()[:, 0]
            segments.append((p, q))
            p = q
        elif ch in AXIS:
            k, sign = AXIS[ch]
            rotvec = np.zeros(3)
            rotvec[k] = sign * math.radians(angle_deg)
            R = R * Rotation.from_rotvec(rotvec)
        elif ch == "|":
            R = R * Rotation.from_rotvec([0, 0, math.pi])
        elif ch == "[":
            stack.append((p.copy(), R))
        elif ch == "]":
            p, R = stack.pop()
        elif ch == "@":
            leaves.append(p.copy())
    return np.array(segments).reshape(-1, 2, 3), np.array(leaves).reshape(-1, 3)


# -- (a) hand-computed curves ----------------------------------------------------------------------
def test_koch_generator_endpoints_by_hand():
    d = turtle("F-F++F-F", 60, degrees=True, dims=2)
    r = math.sqrt(3) / 2
    expected = [[(0, 0), (0, 1)], [(0, 1), (r, 1.5)], [(r, 1.5), (0, 2)], [(0, 2), (0, 3)]]
    np.testing.assert_allclose(d.segments, expected, atol=1e-12)
    assert d.segments.shape == (4, 2, 2) and d.depth.tolist() == [0, 0, 0, 0]


def test_square_and_turn_conventions():
    square = turtle("F+F+F+F", math.pi / 2, dims=2)  # radians by default
    np.testing.assert_allclose(square.segments[:, 0], [(0, 0), (0, 1), (-1, 1), (-1, 0)], atol=1e-12)
    np.testing.assert_allclose(square.segments[-1, 1], (0, 0), atol=1e-12)
    d = turtle("F&F", 90, degrees=True)  # pitch down: the nose goes away from U = +z
    np.testing.assert_allclose(d.segments[1], [(0, 1, 0), (0, 1, -1)], atol=1e-12)
    d = turtle("\\+F", 90, degrees=True)  # roll: U becomes the old -L = +x, so + turns H toward +z
    np.testing.assert_allclose(d.segments[0, 1], (0, 0, 1), atol=1e-12)
    d = turtle("F|F", 90, degrees=True)
    np.testing.assert_allclose(d.segments[1, 1], (0, 0, 0), atol=1e-12)


def test_branches_leaves_marks_and_depth():
    d = turtle("F[+F@]F[-F[+F]]@A", 90, degrees=True, dims=2, marks=True)
    np.testing.assert_allclose(d.segments[:, 1], [(0, 1), (-1, 1), (0, 2), (1, 2), (1, 3)], atol=1e-12)
    assert d.depth.tolist() == [0, 1, 0, 1, 2]
    np.testing.assert_allclose(d.leaves, [(-1, 1), (0, 2)], atol=1e-12)
    assert d.mark_symbols == ("A",)
    np.testing.assert_allclose(d.marks, [(0, 2)], atol=1e-12)
    np.testing.assert_allclose(d.leaf_frames[1], np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]]), atol=1e-12)
    assert d.leaf_size.tolist() == [1.0, 1.0]


def test_chapter_string_drawn():
    """[+ff@]f[+ff@]ff@ at 60 degrees: two side branches two steps long, and the stem."""
    s = example("chapter 17.6").derive(choices=CHAPTER_CHOICES)
    d = turtle(s, 60, degrees=True, dims=2)
    assert d.segments.shape == (7, 2, 2) and d.leaves.shape == (3, 2)
    r = math.sqrt(3) / 2
    np.testing.assert_allclose(d.leaves, [(-2 * r, 1.0), (-2 * r, 2.0), (0.0, 3.0)], atol=1e-12)


def test_parametric_moves_turns_and_leaves():
    d = turtle("F(2)+(90)F(0.5)@(0.3)g(1)F", 45, degrees=True, dims=2, move="g")
    np.testing.assert_allclose(d.segments, [[(0, 0), (0, 2)], [(0, 2), (-0.5, 2)], [(-1.5, 2), (-2.5, 2)]],
                               atol=1e-12)
    np.testing.assert_allclose(d.leaf_size, [0.3])
    abop = turtle("F+F", 90, degrees=True, dims=2, draw="F", move="f")
    assert abop.segments.shape == (2, 2, 2)
    assert turtle("f+f", 90, degrees=True, dims=2, draw="F", move="f").segments.shape == (0, 2, 2)


# -- (d) oracle, (b) properties --------------------------------------------------------------------
def test_matches_the_rotation_oracle_on_random_3d_strings():
    rng = np.random.default_rng(0)
    for case in range(40):
        s = ""
        depth = 0
        for _ in range(int(rng.integers(5, 80))):
            ch = rng.choice(list("FF+-&^\\/|[]@A"))
            if ch == "]" and depth == 0:
                continue
            depth += (ch == "[") - (ch == "]")
            s += ch
        angle = float(rng.uniform(5, 120))
        got = turtle(s, angle, step=0.7, degrees=True)
        segments, leaves = oracle_turtle(s, angle, step=0.7)
        np.testing.assert_allclose(got.segments, segments, atol=1e-9, err_msg=s)
        np.testing.assert_allclose(got.leaves, leaves, atol=1e-9, err_msg=s)


def test_frames_stay_orthonormal_and_right_handed():
    s = example("3D bush").derive(4)
    d = turtle(s, 22.5, degrees=True)
    F = d.leaf_frames
    np.testing.assert_allclose(np.einsum("kij,kil->kjl", F, F), np.broadcast_to(np.eye(3), F.shape), atol=1e-9)
    np.testing.assert_allclose(np.linalg.det(F), 1.0, atol=1e-9)
    lengths = np.linalg.norm(d.segments[:, 1] - d.segments[:, 0], axis=1)
    np.testing.assert_allclose(lengths, 1.0, atol=1e-9)


def test_a_branch_does_not_disturb_what_follows_it():
    rng = np.random.default_rng(1)
    for _ in range(20):
        base = "".join(rng.choice(list("F+-&^"), 12))
        branch = "[" + "".join(rng.choice(list("F+-&^\\/"), 10)) + "]"
        cut = int(rng.integers(0, 12))
        plain = turtle(base, 30, degrees=True)
        with_branch = turtle(base[:cut] + branch + base[cut:], 30, degrees=True)
        n_before = base[:cut].count("F")
        n_branch = branch.count("F")
        np.testing.assert_allclose(with_branch.segments[n_before + n_branch:], plain.segments[n_before:], atol=1e-9)


def test_koch_island_closes_at_every_step():
    island = LSystem("F+F+F+F", {"F": "F+F-F-FF+F+F-F"})
    for s in island.derivation(3):
        d = turtle(s, 90, degrees=True, dims=2)
        np.testing.assert_allclose(d.segments[-1, 1], (0, 0), atol=1e-8)
        np.testing.assert_allclose(d.segments[1:, 0], d.segments[:-1, 1], atol=1e-9)  # one unbroken line


# -- bad input ------------------------------------------------------------------------------------
def test_bad_input(monkeypatch):
    with pytest.raises(ValueError, match=r"unmatched '\]' at position 2"):
        turtle("F]]", 30, degrees=True)
    with pytest.raises(ValueError, match="'&' at position 2 turns out of the plane; use dims=3"):
        turtle("F&F", 30, degrees=True, dims=2)
    with pytest.raises(ValueError, match="`dims` must be 2 or 3"):
        turtle("F", 30, dims=4)
    with pytest.raises(ValueError, match="`step` must be a positive number"):
        turtle("F", 30, step=0)
    with pytest.raises(ValueError, match="parameter of 'F' must be a number; got 'x'"):
        turtle("F(x)", 30)
    with pytest.raises(ValueError, match="max_symbols = 10; pass max_symbols=11"):
        turtle("F" * 11, 30, max_symbols=10)
    monkeypatch.setattr(turtle_module, "MAX_SYMBOLS", 5)
    with pytest.raises(ValueError, match="more than max_symbols = 5"):
        turtle("FFFFFF", 30)


# -- no silent infinities ---------------------------------------------------------------------------
@pytest.mark.parametrize("string, step, marks", [
    ("FFFF", 1e308, False),
    ("F(1e308)F(1e308)", 1.0, False),
    ("[F(1e308)F(1e308)]F", 1.0, False),  # the branch is drawn, even if the trunk is not
    ("g(1e308)g(1e308)@", 1.0, False),
    ("g(1e308)g(1e308)A", 1.0, True),
])
def test_a_drawing_beyond_the_float_range_is_an_error_not_infinite_points(string, step, marks):
    with pytest.raises(ValueError, match="leaves the floating-point range"):
        turtle(string, 30, step=step, degrees=True, marks=marks)


@given(k=st.integers(0, 1023), seed=st.integers(0, 2**16))
@hypothesis_example(k=1019, seed=0)
@hypothesis_example(k=1023, seed=0)
def test_scaling_the_step_by_a_power_of_two_scales_the_drawing_exactly(k, seed):
    """Positions are sums of step-long moves along unit vectors: a step of 2^k gives the unit
    drawing times 2^k, exactly, or a ValueError when that leaves the floating-point range."""
    rng = np.random.default_rng(seed)
    string = "".join(rng.choice(list("FF+-&^[]@"), 12)).replace("]", "")
    unit = turtle(string, 40, degrees=True)
    with np.errstate(over="ignore"):
        scaled = unit.segments * 2.0**k, unit.leaves * 2.0**k
    if np.isfinite(scaled[0]).all() and np.isfinite(scaled[1]).all():
        big = turtle(string, 40, step=2.0**k, degrees=True)
        np.testing.assert_array_equal(big.segments, scaled[0])
        np.testing.assert_array_equal(big.leaves, scaled[1])
    else:
        with pytest.raises(ValueError, match="floating-point range"):
            turtle(string, 40, step=2.0**k, degrees=True)


def test_huge_angles_and_tiny_steps_are_fine():
    d = turtle("+F&F/F", 1e308, step=1e-300)
    assert np.isfinite(d.segments).all() and d.segments.max() < 1e-299
    moves = (d.segments[:, 1] - d.segments[:, 0]) / 1e-300  # scaled before the norm squares them
    np.testing.assert_allclose(np.linalg.norm(moves, axis=1), 1.0)


# -- arguments checked at the public entry ---------------------------------------------------------
@pytest.mark.parametrize("kwargs, name", [
    (dict(dims=2.0), "dims"),
    (dict(dims=True), "dims"),
    (dict(dims=np.float64(3)), "dims"),
    (dict(angle=1j), "angle"),
    (dict(angle=np.complex128(30)), "angle"),
    (dict(angle=True), "angle"),
    (dict(angle="30"), "angle"),
    (dict(angle=float("nan")), "angle"),
    (dict(angle=10**400), "angle"),
    (dict(step=2 + 0j), "step"),
    (dict(step=np.complex64(1)), "step"),
    (dict(step=True), "step"),
    (dict(step=float("inf")), "step"),
    (dict(step=-1.0), "step"),
    (dict(step=np.array([1.0])), "step"),
    (dict(degrees="yes"), "degrees"),
    (dict(marks=1), "marks"),
    (dict(draw=5), "draw"),
    (dict(move=None), "move"),
    (dict(max_symbols=float("nan")), "max_symbols"),
    (dict(max_symbols=float("inf")), "max_symbols"),
    (dict(max_symbols=2.5), "max_symbols"),
    (dict(max_symbols=-1), "max_symbols"),
])
def test_bad_arguments_are_refused_naming_the_parameter(kwargs, name):
    args = dict(string="F+F", angle=30, degrees=True)
    args.update(kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ComplexWarning would mean the real part was taken
        with pytest.raises(ValueError, match=re.escape(f"`{name}`")):
            turtle(**args)


def test_numpy_scalars_are_accepted():
    plain = turtle("F+F&F", 30, degrees=True)
    same = turtle("F+F&F", np.float32(30), step=np.int64(1), dims=np.int64(3), degrees=np.True_)
    np.testing.assert_allclose(same.segments, plain.segments, atol=1e-6)
    assert turtle("F+F", 30, dims=np.int64(2), degrees=True).segments.shape == (2, 2, 2)
