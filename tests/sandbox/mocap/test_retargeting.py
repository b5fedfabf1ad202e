"""Tests for sandbox.mocap.retargeting: retargeting to the same body is the identity (and
enforcement then changes nothing beyond the solver's tolerance on a walk with planted feet);
the root's travel scales by the ratio of leg lengths (closed forms for the scaled humanoid);
after enforcement the feet in contact stay planted at the source's height (checked on the
result's own forward kinematics) and the limits hold; the constraint error grows as the
legs drift from the performer's; bad input names the parameter."""

import numpy as np
import pytest

from sandbox.kinematics import humanoid, joint_positions
from sandbox.mocap import (
    MotionClip,
    leg_length,
    retarget,
    retarget_errors,
    scaled_humanoid,
    walk,
)

FEET = ("l_ankle", "r_ankle")


@pytest.fixture(scope="module")
def performance():
    return walk(n_steps=2, frame_time=1 / 30)


@pytest.fixture(scope="module")
def clip(performance):
    return performance.clip()


def contact_runs(flags):
    edges = np.diff(np.r_[0, flags.astype(int), 0])
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def test_scaled_humanoid_has_the_asked_proportions_and_stands_on_the_ground():
    base = humanoid()
    fig = scaled_humanoid(leg=1.3, arm=0.7, torso=1.1)
    expected = np.ones(base.n_joints)
    for name in base.names:
        tail = name[2:] if name[:2] in ("l_", "r_") else name
        if tail in ("knee", "ankle"):
            expected[base.index(name)] = 1.3
        elif tail in ("elbow", "wrist", "hand"):
            expected[base.index(name)] = 0.7
        elif name in ("spine", "chest", "neck", "head", "head_end", "l_shoulder", "r_shoulder"):
            expected[base.index(name)] = 1.1
    np.testing.assert_allclose(fig.link_lengths[1:], base.link_lengths[1:] * expected[1:],
                               rtol=1e-14)
    rest = joint_positions(fig, np.zeros(fig.n_dof))
    assert rest[:, 1].min() == pytest.approx(0.0, abs=1e-12)  # toes on the ground
    # pelvis to soles: hip drop 0.05, thigh 0.43 and shin 0.42 scaled, ankle height 0.05
    assert leg_length(fig) == pytest.approx(0.05 + 1.3 * 0.85 + 0.05, rel=1e-14)
    assert leg_length(base) == pytest.approx(0.95, rel=1e-14)
    np.testing.assert_array_equal(fig.lower, base.lower)


def test_identical_proportions_without_enforcement_is_the_identity(performance, clip):
    out = retarget(clip, humanoid(), enforce=False)
    assert out.ratio == 1.0
    np.testing.assert_array_equal(out.clip.rotations, clip.rotations)
    np.testing.assert_array_equal(out.clip.root_positions, clip.root_positions)
    np.testing.assert_allclose(out.poses, performance.poses, atol=1e-9)
    assert out.before.foot_height.max() == 0.0 and out.after == out.before


def test_enforcing_on_a_walk_with_planted_feet_changes_nothing(performance, clip):
    out = retarget(clip, humanoid(), tol=1e-7)
    np.testing.assert_allclose(out.clip.world_positions(), clip.world_positions(), atol=1e-7)
    assert out.correction.max() < 1e-6
    # the contacts are the walk's stance phases (stance 0.6 of the cycle, right foot half a
    # cycle later); a frame next to lift-off or touch-down may go either way
    cycle = 2 / 1.8
    phase = (performance.times[:, None] / cycle + [0.0, 0.5]) % 1.0
    stance = phase < 0.6
    edge = np.abs(np.diff(stance.astype(int), axis=0, prepend=stance[:1], append=stance[-1:]))
    near = (edge[:-1] + edge[1:]) > 0
    assert np.array_equal(out.contacts[~near], stance[~near])
    assert out.contacts.any(axis=0).all()


@pytest.mark.parametrize("ground", [0.0, 0.2])
def test_scaling_the_legs_scales_the_root_travel_by_the_ratio(clip, ground):
    out = retarget(clip, scaled_humanoid(leg=1.3), ground=ground, enforce=False)
    ratio = (0.1 + 1.3 * 0.85) / 0.95
    assert out.ratio == pytest.approx(ratio, rel=1e-14)
    src, dst = clip.root_positions, out.clip.root_positions
    np.testing.assert_allclose(dst[:, ::2] - dst[0, ::2], ratio * (src[:, ::2] - src[0, ::2]),
                               atol=1e-12)
    np.testing.assert_allclose(dst[:, 1] - ground, ratio * (src[:, 1] - ground), atol=1e-12)
    np.testing.assert_array_equal(dst[0, ::2], src[0, ::2])
    np.testing.assert_array_equal(out.clip.rotations, clip.rotations)


@pytest.mark.parametrize("leg", [0.8, 1.25])
def test_after_enforcement_feet_in_contact_stay_planted(clip, leg):
    target = scaled_humanoid(leg=leg)
    out = retarget(clip, target, tol=1e-7)
    feet = out.clip.world_positions()[:, [target.index(f) for f in FEET]]
    source = clip.world_positions()[:, [clip.index(f) for f in FEET]]
    for k in range(2):
        runs = contact_runs(out.contacts[:, k])
        assert runs
        for a, b in runs:
            ground_plane = feet[a:b, k, ::2]
            assert np.abs(ground_plane - ground_plane[0]).max() < 1e-6  # no sliding
            # the feet are the same size, so the ankle keeps the source's height
            np.testing.assert_allclose(feet[a:b, k, 1], source[a:b, k, 1], atol=1e-6)
    assert out.after.foot_height.max() < 1e-6 and out.after.foot_slide.max() < 1e-6
    assert out.converged.all()
    assert out.before.foot_height.max() > 1e-4  # there was something to fix
    assert np.all((out.poses >= target.lower) & (out.poses <= target.upper))
    assert out.after.limit_violation.max() == 0.0
    # the result's clip is the result's poses
    np.testing.assert_allclose(out.clip.world_positions(),
                               MotionClip.from_poses(target, out.poses, clip.frame_time,
                                                     out.root_positions).world_positions(),
                               atol=1e-12)


def test_the_error_grows_as_the_proportions_drift(clip):
    for scales in ([1.0, 1.2, 1.45], [1.0, 0.85, 0.7]):
        sweep = retarget_errors(clip, scales, tol=1e-7)
        np.testing.assert_array_equal(sweep.scales, scales)
        assert sweep.before.foot_height[0] == 0.0 and sweep.correction[0] == 0.0
        assert np.all(np.diff(sweep.before.foot_height) > 0)
        assert np.all(np.diff(sweep.before.foot_slide) > 0)
        assert np.all(np.diff(sweep.correction) > 0)
        # enforcement fixes the feet up to the solver's tolerance, less easily far from 1
        assert np.all(sweep.after.foot_height < 1e-5)
        assert np.all(sweep.after.foot_height[1:] < 0.01 * sweep.before.foot_height[1:])


def test_limits_are_measured_before_and_respected_after(performance):
    fig = humanoid()
    poses = performance.poses.copy()
    knee = fig.dofs("l_knee").start
    poses[5:9, knee] = -0.3  # bent backwards, past its limit of 0
    bent = MotionClip.from_poses(fig, poses, performance.frame_time, performance.root_positions)
    out = retarget(bent, fig)
    np.testing.assert_allclose(out.before.limit_violation[5:9], 0.3, atol=1e-9)
    assert out.before.limit_violation[:5].max() == 0.0
    assert out.after.limit_violation.max() == 0.0
    assert np.all((out.poses >= fig.lower) & (out.poses <= fig.upper))


def test_other_names_are_mapped_and_unmapped_joints_stay_at_rest(clip):
    names = list(clip.names)
    names[clip.index("pelvis")] = "Hips"
    names[clip.index("l_ankle")] = "LeftFoot"
    names[clip.index("head")] = "Head"
    renamed = MotionClip(names, clip.parents, clip.offsets, clip.root_positions,
                         clip.rotations, clip.frame_time)
    fig = humanoid()
    out = retarget(renamed, fig, mapping={"pelvis": "Hips", "l_ankle": "LeftFoot"})
    plain = retarget(clip, fig)
    head = fig.index("head")
    keep = [j for j in range(fig.n_joints) if j != head]
    np.testing.assert_array_equal(out.clip.rotations[:, keep], plain.clip.rotations[:, keep])
    np.testing.assert_allclose(out.clip.rotations[:, head], [[1, 0, 0, 0]] * clip.n_frames,
                               atol=1e-15)
    with pytest.raises(ValueError, match="root 'pelvis' must copy"):
        retarget(renamed, fig)


@pytest.mark.parametrize("change, word", [
    ({"clip": "walk"}, "`clip`"),
    ({"target_skeleton": "humanoid"}, "target_skeleton"),
    ({"feet": ("l_ankle", "nose")}, "`feet`"),
    ({"ground": float("nan")}, "ground"),
    ({"enforce": "yes"}, "enforce"),
    ({"contact_height": 0.0}, "contact_height"),
    ({"contact_speed": -1.0}, "contact_speed"),
    ({"tol": 0.0}, "tol"),
    ({"mapping": {"l_knee": "tail"}}, r"mapping\['l_knee'\]"),
    ({"mapping": {"tail": "l_knee"}}, "mapping"),
    ({"mapping": [("l_knee", "l_knee")]}, "mapping"),
])
def test_bad_input_names_the_parameter(clip, change, word):
    args = {"clip": clip.frames(0, 3), "target_skeleton": humanoid()}
    args.update(change)
    with pytest.raises(ValueError, match=word):
        retarget(**args)


def test_bad_scales_are_named(clip):
    with pytest.raises(ValueError, match="leg"):
        scaled_humanoid(leg=0.0)
    with pytest.raises(ValueError, match="torso"):
        scaled_humanoid(torso=float("inf"))
    with pytest.raises(ValueError, match="scales"):
        retarget_errors(clip, [])
    with pytest.raises(ValueError, match="scales"):
        retarget_errors(clip, [1.0, -0.5])
    with pytest.raises(ValueError, match="enforce"):
        retarget_errors(clip, [1.0], enforce=False)
    with pytest.raises(ValueError, match="skeleton"):
        leg_length("humanoid")


def test_too_many_frames_to_enforce_are_refused(clip, monkeypatch):
    import sandbox.mocap.retargeting as retargeting

    monkeypatch.setattr(retargeting, "MAX_IK_FRAMES", 10)
    with pytest.raises(ValueError, match="MAX_IK_FRAMES"):
        retarget(clip, humanoid())
    assert retarget(clip, humanoid(), enforce=False).clip.n_frames == clip.n_frames


# --- retargeting real captures by positions -------------------------------------------------
# Measured on the two files (every 3rd frame of mocapbank.bvh, all of freebvh.bvh): the
# largest IK miss is 0.164 m and 0.075 m, the mean distance of a mapped joint to its target
# 0.052 m and 0.025 m, against 0.24 m and 0.19 m for the humanoid standing at rest on the
# same root. The misses are the proportions: mocapbank's torso is 12 cm shorter than the
# humanoid's once the legs are scaled to match, and its thigh is 1.26 times its shin (the
# humanoid's 1.02). The bounds below leave about 20 % over those figures.

from itertools import pairwise  # noqa: E402
from pathlib import Path  # noqa: E402

from sandbox.mocap import (  # noqa: E402
    MIXAMO_TO_HUMANOID,
    MOCAPBANK_TO_HUMANOID,
    read_bvh,
    retarget_positions,
)

BVH_DIR = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "bvh"
LEGS = (("l_hip", "l_knee", "l_ankle"), ("r_hip", "r_knee", "r_ankle"))
# file, mapping, frames fitted, largest miss, mean miss, ankle-height miss on the ground
CAPTURES = {
    "mocapbank": ("mocapbank.bvh", MOCAPBANK_TO_HUMANOID, slice(None, None, 3), 0.2, 0.065, 0.055),
    "freebvh": ("freebvh.bvh", MIXAMO_TO_HUMANOID, None, 0.09, 0.03, 0.01),
}


def real_bvh(name):
    path = BVH_DIR / name
    if not path.is_file():
        pytest.fail(f"the real capture {name} is missing: expected at {path.resolve()} (the "
                    "shared data folder beside the repository)")
    return read_bvh(path)


@pytest.fixture(scope="module", params=sorted(CAPTURES))
def real(request):
    file, mapping, frames, *bounds = CAPTURES[request.param]
    bvh = real_bvh(file)
    return bvh, mapping, frames, bounds, retarget_positions(bvh, mapping, frames=frames)


def test_the_mappings_name_joints_of_both_skeletons():
    fig = humanoid()
    for file, mapping, *_ in CAPTURES.values():
        bvh = real_bvh(file)
        assert set(mapping) <= set(bvh.joints), set(mapping) - set(bvh.joints)
        assert set(mapping.values()) <= set(fig.names)
        assert len(set(mapping.values())) == len(mapping)
        assert not any("Hand" in k and k.endswith(("1", "2", "3", "4")) for k in mapping)
    with pytest.raises(TypeError):
        MOCAPBANK_TO_HUMANOID["Hips"] = "spine"  # read-only


def test_scale_and_ground_follow_the_first_frame(real):
    bvh, mapping, frames, _, out = real
    world = bvh.world_positions()  # the file's reader, not the clip's
    names = list(mapping.values())
    source = {v: k for k, v in mapping.items()}
    legs = [sum(np.linalg.norm(world[0, bvh.index(source[a])] - world[0, bvh.index(source[b])])
                for a, b in pairwise(chain)) for chain in LEGS]
    assert out.scale == pytest.approx(0.85 / np.mean(legs), rel=1e-12)  # humanoid: 0.43 + 0.42
    picked = np.arange(bvh.n_frames)[frames if frames else slice(None)]
    k = [names.index(n) for n in ("l_ankle", "r_ankle")]
    assert out.source_positions[0, k, 1].min() == pytest.approx(0.05, abs=1e-12)
    j = [bvh.index(source[n]) for n in ("l_ankle", "r_ankle")]
    np.testing.assert_allclose(out.source_positions[:, k], out.scale * world[picked][:, j]
                               + [0, 0.05 - out.scale * world[0, j, 1].min(), 0], atol=1e-9)
    assert out.clip.n_frames == len(picked) == out.residuals.shape[0]
    assert out.clip.frame_time == pytest.approx(bvh.frame_time * (frames.step if frames else 1))


def test_the_fit_follows_the_scaled_capture(real):
    _, mapping, _, (worst, mean, _), out = real
    fig = humanoid()
    joints = [fig.index(n) for n in mapping.values()]
    fitted = out.clip.world_positions()[:, joints]
    miss = np.linalg.norm(fitted - out.source_positions, axis=-1)
    np.testing.assert_allclose(miss.max(axis=1), out.residuals, atol=1e-9)
    assert out.residuals.max() < worst and miss.mean() < mean
    # the humanoid at rest on the same root, for scale: the fit is far closer
    rest = joint_positions(fig, np.zeros(fig.n_dof))[joints]
    standing = rest - rest[0] + out.root_positions[:, None]
    assert miss.mean() < 0.3 * np.linalg.norm(standing - out.source_positions, axis=-1).mean()
    assert np.all((out.poses >= fig.lower) & (out.poses <= fig.upper))


def test_the_feet_stay_on_the_ground_where_the_capture_s_do(real):
    _, mapping, _, (*_, ankle_miss), out = real
    names = list(mapping.values())
    k = [names.index(n) for n in ("l_ankle", "r_ankle")]
    fig = humanoid()
    ankles = out.clip.world_positions()[:, [fig.index("l_ankle"), fig.index("r_ankle")], 1]
    target = out.source_positions[:, k, 1]
    down = target < 0.05 + 0.02  # the capture's ankle within 2 cm of its standing height
    assert down.mean() > 0.5  # both captures stand or walk: most of the time a foot is down
    assert np.abs(ankles - target)[down].max() < ankle_miss
    assert ankles[down].min() > 0.0  # not through the floor


def test_the_humanoid_retargeted_onto_itself_is_recovered():
    clip = walk(n_steps=2, frame_time=1 / 30).clip()
    fig = humanoid()
    out = retarget_positions(clip, {n: n for n in fig.names})
    assert out.scale == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(out.clip.world_positions(), clip.world_positions(), atol=1e-4)
    np.testing.assert_allclose(out.root_positions, clip.root_positions, atol=1e-12)
    assert out.residuals.max() < 1e-4


@pytest.mark.parametrize("change, word", [
    ({"clip": "mocapbank"}, "`clip`"),
    ({"skeleton": "humanoid"}, "skeleton"),
    ({"mapping": [("pelvis", "pelvis")]}, "mapping"),
    ({"mapping": {}}, "mapping"),
    ({"mapping": {"tail": "pelvis"}}, "mapping"),
    ({"mapping": {"pelvis": "tail"}}, r"mapping\['pelvis'\]"),
    ({"mapping": {"pelvis": "pelvis", "l_hip": "pelvis"}}, "repeat"),
    ({"mapping": {"pelvis": "pelvis", "l_hip": "l_hip"}}, "missing: l_knee"),
    ({"frames": [0, 1]}, "frames"),
    ({"frames": slice(5, 5)}, "frames"),
    ({"frames": slice(None, None, -1)}, "frames"),
])
def test_retarget_positions_bad_input_names_the_parameter(clip, change, word):
    args = {"clip": clip.frames(0, 3), "mapping": {n: n for n in clip.names}}
    args.update(change)
    with pytest.raises(ValueError, match=word):
        retarget_positions(**args)


def test_hips_that_coincide_cannot_place_the_root():
    # mocapbank's two collars start at one point: as hips they give the pelvis no frame
    bvh = real_bvh("mocapbank.bvh")
    mapping = {k: v for k, v in MOCAPBANK_TO_HUMANOID.items() if v not in ("l_hip", "r_hip")}
    mapping.update(LeftCollar="l_hip", RightCollar="r_hip")
    with pytest.raises(ValueError, match="coincide"):
        retarget_positions(bvh, mapping, frames=slice(0, 2))
