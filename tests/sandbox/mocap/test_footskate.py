"""Tests for sandbox.mocap.footskate: contacts found on a hand-built foot signal with known
contact frames and on the walk's planted feet; slides by their closed form (a constant
slide, a zig-zag's path against its net travel); the cleanup plants a skating walk's feet,
leaves every joint off the legs untouched and a clean walk unchanged; bad input names the
parameter."""

import numpy as np
import pytest

from sandbox.mocap import (
    FootSkate,
    Performance,
    clean_foot_skate,
    contact_intervals,
    foot_contacts,
    foot_skate,
    foot_speed,
    walk,
)
from sandbox.mocap import footskate as footskate_module

DT = 0.1


def hand_built_foot():
    """Planted at z = 0 for frames 0-9, a swing of 10 frames at 1 m/s up and forward, then
    planted again at frames 20-29 (y = 0.05 when down)."""
    p = np.zeros((30, 3))
    p[:, 1] = 0.05
    p[10:20, 2] = np.arange(1, 11) * DT  # 1 m/s forward
    p[10:20, 1] += 0.1 * np.sin(np.pi * np.arange(1, 11) / 11)
    p[20:, 2] = p[19, 2]
    return p


def test_contact_intervals():
    assert contact_intervals([True, True, False, True]).tolist() == [[0, 2], [3, 4]]
    assert contact_intervals([False, False]).shape == (0, 2)
    assert contact_intervals(np.ones(5, bool)).tolist() == [[0, 5]]


def test_contacts_of_a_hand_built_foot():
    p = hand_built_foot()
    c = foot_contacts(p, DT, height_tol=0.07, speed_tol=0.15)
    # Central differences: frame 9 sees frame 10 already moving ((0.1 - 0) / 0.2 = 0.5 m/s),
    # frame 20 sees frame 19 still there (its neighbours 19 and 21 are at the same place).
    expected = np.zeros(30, bool)
    expected[:9] = True
    expected[20:] = True
    np.testing.assert_array_equal(c, expected)
    # Too high is not a contact, however still; a raised floor brings it back.
    lifted = p + [0.0, 0.3, 0.0]
    assert not foot_contacts(lifted, DT).any()
    np.testing.assert_array_equal(foot_contacts(lifted, DT, ground=0.3), expected)
    assert foot_contacts(p[:1], DT).tolist() == [True]


def test_slides_closed_form():
    p = hand_built_foot()
    p[:10, 2] = 0.02 * np.arange(10)  # skating at 0.2 m/s in the first stance
    p[:10, 0] = 0.5  # sideways too: a slide is horizontal, x and z
    skate = foot_skate(p, foot_contacts(p, DT, speed_tol=0.3), DT)
    assert isinstance(skate, FootSkate)
    assert skate.intervals.tolist() == [[0, 9], [20, 30]]
    np.testing.assert_allclose(skate.slides, [0.02 * 8, 0.0], atol=1e-12)
    np.testing.assert_allclose(skate.speeds, [0.2, 0.0], atol=1e-12)
    assert skate.total == pytest.approx(0.16) and skate.worst == pytest.approx(0.16)
    # A zig-zag: the path counts, not the net travel; height does not.
    zig = np.zeros((5, 3))
    zig[:, 0] = [0, 0.03, 0, 0.03, 0]
    zig[:, 1] = [0, 0.01, 0, 0.01, 0]
    assert foot_skate(zig, np.ones(5, bool), DT).slides.tolist() == pytest.approx([0.12])
    empty = foot_skate(zig, np.zeros(5, bool), DT)
    assert empty.intervals.shape == (0, 2) and empty.worst == 0.0 and empty.total == 0.0


@pytest.fixture(scope="module")
def walks():
    return walk(n_steps=4), walk(n_steps=4, skate=0.05)


def test_contacts_where_the_walk_plants_its_feet(walks):
    perf, _ = walks
    for side, shift in (("l", 0.0), ("r", 0.5)):
        ankle = perf.joint_positions([f"{side}_ankle"])[:, 0]
        c = foot_contacts(ankle, perf.frame_time)
        truth = (perf.times * 0.9 + shift) % 1.0 < 0.6  # cadence 1.8: 0.9 cycles a second
        # Every detected frame is a stance frame; only a first or last stance frame (whose
        # neighbour is in the air, so its central difference moves) may be missed.
        assert not (c & ~truth).any()
        missed = np.flatnonzero(truth & ~c)
        assert missed.size <= 4
        assert all(not truth[f - 1] or (f + 1 < truth.size and not truth[f + 1]) for f in missed)
        assert foot_skate(ankle, c, perf.frame_time).worst < 1e-12


def test_cleanup_plants_a_skating_walk(walks):
    perf, sliding = walks
    sk = sliding.skeleton
    fixed = clean_foot_skate(sk, sliding.poses, sliding.root_positions, frame_time=1 / 60)
    speed = 1.0 * 1.8 / 2
    for foot in ("l_ankle", "r_ankle"):
        before, after = fixed.before[foot], fixed.after[foot]
        np.testing.assert_array_equal(before.intervals, after.intervals)
        n = before.intervals[:, 1] - before.intervals[:, 0]
        np.testing.assert_allclose(before.slides, 0.05 * speed * (n - 1) / 60, rtol=1e-9)
        # The leg cannot quite reach the planted spot at the end of a long stance (its knee
        # is nearly straight there): a residual slide of well under a millimetre remains.
        assert after.worst < 1e-3 and after.total < 0.02 * before.total
        assert (
            fixed.contacts[foot] == foot_contacts(sliding.joint_positions([foot])[:, 0], 1 / 60)
        ).all()
    before_p = sliding.joint_positions()
    after_p = Performance(sk, fixed.poses, sliding.root_positions, 1 / 60).joint_positions()
    change = np.linalg.norm(after_p - before_p, axis=-1).max(axis=0)
    legs = {sk.index(f"{s}_{j}") for s in "lr" for j in ("knee", "ankle", "toe")}
    for j in range(sk.n_joints):
        if j in legs:
            assert change[j] < 0.06  # a leg bends a little differently
        else:
            assert change[j] == 0.0  # nothing else moves
    # The planted foot keeps its orientation: the toe stays on the floor in contact.
    toe = after_p[:, sk.index("l_toe"), 1]
    np.testing.assert_allclose(toe[fixed.contacts["l_ankle"]], 0.0, atol=1e-3)  # as the reach
    assert (fixed.poses >= sk.lower).all() and (fixed.poses <= sk.upper).all()
    assert fixed.residuals.max() < 1e-3


def test_cleanup_leaves_a_planted_walk_alone(walks):
    perf, _ = walks
    fixed = clean_foot_skate(perf.skeleton, perf.poses, perf.root_positions, plant="first")
    np.testing.assert_array_equal(fixed.poses, perf.poses)
    assert fixed.after["l_ankle"].worst < 1e-12


def test_bad_input_names_the_parameter(walks, monkeypatch):
    perf, _ = walks
    p = hand_built_foot()
    with pytest.raises(ValueError, match="positions"):
        foot_contacts(p[:, :2], DT)
    with pytest.raises(ValueError, match="positions"):
        foot_contacts(p[:0], DT)
    with pytest.raises(ValueError, match="frame_time"):
        foot_contacts(p, 0.0)
    with pytest.raises(ValueError, match="height_tol"):
        foot_contacts(p, DT, height_tol=-1.0)
    with pytest.raises(ValueError, match="speed_tol"):
        foot_contacts(p, DT, speed_tol=np.nan)
    with pytest.raises(ValueError, match="ground"):
        foot_contacts(p, DT, ground="floor")
    with pytest.raises(ValueError, match="contacts"):
        foot_skate(p, np.ones(29, bool), DT)
    with pytest.raises(ValueError, match="contacts"):
        contact_intervals([[True]])
    sk, poses, roots = perf.skeleton, perf.poses[:5], perf.root_positions[:5]
    with pytest.raises(ValueError, match="skeleton"):
        clean_foot_skate(None, poses, roots)
    with pytest.raises(ValueError, match="poses"):
        clean_foot_skate(sk, poses[0], roots)
    with pytest.raises(ValueError, match="root_positions"):
        clean_foot_skate(sk, poses, roots[:4])
    with pytest.raises(ValueError, match="feet"):
        clean_foot_skate(sk, poses, roots, feet=("l_ankle", "l_ankle"))
    with pytest.raises(ValueError, match="feet"):
        clean_foot_skate(sk, poses, roots, feet=("pelvis",))
    with pytest.raises(ValueError, match="feet"):
        clean_foot_skate(sk, poses, roots, feet=("left_foot",))
    for name, value in (
        ("plant", "last"),
        ("blend", -1),
        ("tol", 0.0),
        ("max_iter", 0),
        ("damping", 0.0),
        ("frame_time", -1.0),
    ):
        with pytest.raises(ValueError, match=name):
            clean_foot_skate(sk, poses, roots, **{name: value})
    monkeypatch.setattr(footskate_module, "MAX_CLEAN_FRAMES", 4)
    with pytest.raises(ValueError, match="MAX_CLEAN_FRAMES"):
        clean_foot_skate(sk, poses, roots)


def test_foot_speed_is_the_closed_form_on_a_straight_slide():
    t = np.arange(30) / 60
    moving = np.c_[0.3 * t, 0.1 + 0.2 * t, -0.4 * t]  # constant velocity (0.3, 0.2, -0.4) m/s
    np.testing.assert_allclose(foot_speed(moving, 1 / 60), np.sqrt(0.29), atol=1e-12)
    np.testing.assert_allclose(foot_speed(moving, 1 / 60, horizontal=True), 0.5, atol=1e-12)
    assert foot_speed(moving[:1], 1 / 60).tolist() == [0.0]
    with pytest.raises(ValueError, match="frame_time"):
        foot_speed(moving, 0.0)
