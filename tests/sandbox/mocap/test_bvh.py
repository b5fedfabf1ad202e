"""Tests for sandbox.mocap.bvh: the two real capture files beside the repository parse with
what their headers state and the facts published with them; their world positions agree with
an independent BVH reader (pybvh, a test extra); read -> write -> read and clip -> BVH -> clip
keep the numbers; rotation orders follow scipy's intrinsic Euler angles; other spellings,
several roots, named End Sites and animated bone lengths read; malformed files give the line
and what was expected there."""

import re
from pathlib import Path

import numpy as np
import pybvh
import pytest
from scipy.spatial.transform import Rotation

import sandbox.mocap.bvh as bvh_module
from sandbox.mocap import BVH, EXAMPLE_BVH, MotionClip, bvh_from_clip, read_bvh, write_bvh
from sandbox.rotations import quat_from_axis_angle

DATA = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "bvh"
FILES = ["mocapbank.bvh", "freebvh.bvh"]


@pytest.fixture(scope="module")
def data():
    if not DATA.is_dir():
        pytest.fail(
            f"the shared BVH files are missing: expected them in {DATA} "
            "(the folder shared/data/bvh beside the repository)"
        )
    return DATA


def columns(bvh, joint):
    """Motion columns of a joint, counted from the channels (an independent count)."""
    j = bvh.index(joint)
    start = sum(len(c) for c in bvh.channels[:j])
    return dict(zip(bvh.channels[j], range(start, start + len(bvh.channels[j])), strict=True))


def pybvh_positions(path, joints):
    ref = pybvh.read_bvh_file(path)
    names = [n.name for n in ref.nodes]
    return ref.node_positions()[:, [names.index(j) for j in joints]]


# -- the real files --------------------------------------------------------------------------
@pytest.mark.parametrize("name", FILES)
def test_real_files_have_what_their_headers_state(data, name):
    text = (data / name).read_text()
    bvh = read_bvh(data / name)
    declared = re.findall(r"^\s*(?:ROOT|JOINT)\s+(\S+)", text, re.MULTILINE)
    assert list(bvh.joints) == declared
    assert bvh.n_frames == int(re.search(r"Frames:\s*(\d+)", text).group(1))
    assert bvh.frame_time == float(re.search(r"Frame Time:\s*(\S+)", text).group(1))
    assert bvh.motion.shape == (bvh.n_frames, 3 * len(declared) + 3)
    assert bvh.parents[0] == -1 and (bvh.parents[1:] >= 0).all()
    assert sum(len(s) for s in bvh.end_sites) == text.count("End Site")


def test_mocapbank_published_facts(data):
    bvh = read_bvh(data / "mocapbank.bvh")
    assert (bvh.n_joints, bvh.n_frames, bvh.frame_time) == (19, 455, 0.033333)
    np.testing.assert_array_equal(bvh.offsets[bvh.index("RightElbow")], [-2.6865, -25.0857, 1.2959])
    assert bvh.channels[0] == (
        "Xposition",
        "Yposition",
        "Zposition",
        "Zrotation",
        "Xrotation",
        "Yrotation",
    )
    assert bvh.motion[22, columns(bvh, "Hips")["Xrotation"]] == -20.98
    assert bvh.motion[22, columns(bvh, "Chest")["Xrotation"]] == 17.65


def test_freebvh_is_the_mixamo_rig(data):
    bvh = read_bvh(data / "freebvh.bvh")
    assert (bvh.n_frames, bvh.frame_time, bvh.joints[0]) == (69, 0.0333333, "mixamorig:Hips")
    assert bvh.channels[1] == ("Zrotation", "Yrotation", "Xrotation")


@pytest.mark.parametrize("name", FILES)
def test_world_positions_agree_with_pybvh(data, name):
    bvh = read_bvh(data / name)
    expected = pybvh_positions(data / name, bvh.joints)
    np.testing.assert_allclose(bvh.world_positions(), expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", FILES)
def test_clip_of_a_file_has_its_world_positions(data, name):
    bvh = read_bvh(data / name)
    clip = bvh.to_clip()
    assert (clip.names, clip.n_frames, clip.frame_time) == (
        bvh.joints,
        bvh.n_frames,
        bvh.frame_time,
    )
    np.testing.assert_allclose(
        clip.world_positions(), pybvh_positions(data / name, bvh.joints), rtol=0, atol=1e-9
    )
    np.testing.assert_array_equal(clip.root_positions, bvh.motion[:, :3])


@pytest.mark.parametrize("name", FILES)
def test_read_write_read_round_trips(data, name, tmp_path):
    bvh = read_bvh(data / name)
    write_bvh(bvh, tmp_path / name)
    again = read_bvh(tmp_path / name)
    assert (again.joints, again.channels, again.frame_time) == (
        bvh.joints,
        bvh.channels,
        bvh.frame_time,
    )
    np.testing.assert_array_equal(again.parents, bvh.parents)
    np.testing.assert_allclose(again.offsets, bvh.offsets, rtol=0, atol=5e-7)
    np.testing.assert_allclose(again.motion, bvh.motion, rtol=0, atol=5e-7)
    for a, b in zip(again.end_sites, bvh.end_sites, strict=True):
        np.testing.assert_allclose(a, b, rtol=0, atol=5e-7)
    assert again.to_text() == bvh.to_text()


@pytest.mark.parametrize("name", FILES)
def test_clip_to_bvh_to_clip_keeps_world_positions(data, name, tmp_path):
    clip = read_bvh(data / name).to_clip()
    for order in ("ZXY", "XYZ", "YZX"):
        write_bvh(bvh_from_clip(clip, order), tmp_path / "out.bvh")
        back = read_bvh(tmp_path / "out.bvh")
        assert back.channels[1] == tuple(a + "rotation" for a in order)
        x = clip.world_positions()
        size = np.ptp(x.reshape(-1, 3), axis=0).max()
        # 6 decimals of a degree move a joint 1 m from its root by about 2e-8 m per joint
        np.testing.assert_allclose(back.to_clip().world_positions(), x, rtol=0, atol=1e-6 * size)
        angles = back.motion[:, 3:]
        assert np.abs(np.diff(angles, axis=0)).max() < 180.0  # unwrapped over frames


# -- conventions and the spellings of the format ---------------------------------------------
def test_rotation_channels_are_intrinsic_turns_in_their_order():
    rng = np.random.default_rng(1)
    for order in ("ZXY", "ZYX", "XYZ", "YXZ", "XZY", "YZX"):
        angles = rng.uniform(-170, 170, (5, 3))
        chans = [a + "rotation" for a in order]
        bvh = BVH(["a"], [-1], [[0, 0, 0]], [chans], 0.1, angles)
        q = bvh.local_motion()[1][:, 0]
        expected = Rotation.from_euler(order, angles, degrees=True).as_quat()  # intrinsic
        expected = np.c_[expected[:, 3], expected[:, :3]]
        np.testing.assert_allclose(np.abs(np.sum(q * expected, axis=1)), 1.0, atol=1e-12)


def test_fewer_rotation_channels_turn_about_those_axes():
    bvh = BVH(
        ["a", "b"],
        [-1, 0],
        np.zeros((2, 3)),
        [["Yrotation"], ["Xrotation", "Zrotation"]],
        0.1,
        [[30.0, 40.0, 50.0]],
    )
    q = bvh.local_motion()[1][0]
    np.testing.assert_allclose(q[0], quat_from_axis_angle([0, 1, 0], np.radians(30)), atol=1e-12)
    expected = Rotation.from_euler("XZ", [40, 50], degrees=True).as_quat()
    np.testing.assert_allclose(q[1], np.r_[expected[3], expected[:3]], atol=1e-12)


def test_example_hip_turn_carries_the_knee():
    # a quarter turn about z takes the knee's offset (0, -0.5, 0) to (0.5, 0, 0)
    x = read_bvh(EXAMPLE_BVH).world_positions()
    np.testing.assert_allclose(x[1], [[1.0, 1.0, 0.0], [1.5, 1.0, 0.0]], atol=1e-12)
    np.testing.assert_allclose(x[0], [[0.0, 1.0, 0.0], [0.0, 0.5, 0.0]], atol=1e-12)


ROTATION_FIRST = """hierarchy
root Pelvis
{
\toffset 1.5 2.0 -3.0
\tchannels 6 ZROTATION xrotation YRotation XPOSITION yposition Zposition
\tjoint Thigh
\t{
\t\tOFFSET 0.2 -1.0 0.1
\t\tCHANNELS 3 Xrotation Zrotation Yrotation
\t\tEnd Site tip
\t\t{
\t\t\tOFFSET 0.0 -1.0 0.3
\t\t}
\t}
}
motion
frames: 3
frame time: 0.05
10 20 30 0.1 0.2 0.3 5 -45 60
-30 80 -10 1.0 2.0 3.0 90 10 -20
0 0 0 0 0 0 0 0 0
"""


def test_other_spellings_rotation_first_root_and_named_end_site_agree_with_pybvh(tmp_path):
    bvh = read_bvh(ROTATION_FIRST)
    assert bvh.channels[0] == (
        "Zrotation",
        "Xrotation",
        "Yrotation",
        "Xposition",
        "Yposition",
        "Zposition",
    )
    np.testing.assert_array_equal(bvh.end_sites[1], [[0.0, -1.0, 0.3]])
    (tmp_path / "a.bvh").write_text(ROTATION_FIRST.replace("End Site tip", "End Site"))
    # pybvh reads upper-case keywords only; the positions are the file's own
    (tmp_path / "b.bvh").write_text(bvh.to_text())
    expected = pybvh_positions(tmp_path / "b.bvh", bvh.joints)
    np.testing.assert_allclose(bvh.world_positions(), expected, rtol=0, atol=1e-12)
    # the root's position channels replace its offset, as pybvh does
    np.testing.assert_allclose(bvh.world_positions()[:, 0], bvh.motion[:, 3:6], atol=0)
    np.testing.assert_allclose(read_bvh(tmp_path / "a.bvh").motion, bvh.motion, atol=0)


def test_several_roots_are_each_their_own_figure():
    one = read_bvh(ROTATION_FIRST)
    second = ROTATION_FIRST.split("motion")[0].replace("Pelvis", "P2").replace("Thigh", "T2")
    head, frames = ROTATION_FIRST.split("motion")
    rows = [line for line in frames.splitlines()[3:] if line]
    doubled = [f"{r} {r}" for r in rows]
    text = (
        head
        + second.replace("hierarchy", "")
        + "motion\nframes: 3\nframe time: 0.05\n"
        + "\n".join(doubled)
        + "\n"
    )
    both = read_bvh(text)
    assert both.roots == [0, 2] and both.parents.tolist() == [-1, 0, -1, 2]
    x = both.world_positions()
    np.testing.assert_allclose(x[:, :2], one.world_positions(), atol=1e-12)
    np.testing.assert_allclose(x[:, 2:], one.world_positions(), atol=1e-12)
    assert read_bvh(both.to_text()).to_text() == both.to_text()
    with pytest.raises(ValueError, match="one root; this BVH has 2"):
        both.to_clip()


def slow_world_positions(bvh):
    """Per frame, per joint, with 4x4 matrices and scipy's Euler angles (the oracle)."""
    out = np.zeros((bvh.n_frames, bvh.n_joints, 3))
    for f in range(bvh.n_frames):
        world = []
        for j in range(bvh.n_joints):
            cols = columns(bvh, bvh.joints[j])
            t = np.array(bvh.offsets[j], dtype=float)
            for k, axis in enumerate("XYZ"):
                if axis + "position" in cols:
                    t[k] = bvh.motion[f, cols[axis + "position"]]
            turns = [c for c in bvh.channels[j] if c.endswith("rotation")]
            M = np.eye(4)
            M[:3, 3] = t
            if turns:
                angles = [bvh.motion[f, cols[c]] for c in turns]
                M[:3, :3] = Rotation.from_euler(
                    "".join(c[0] for c in turns), angles, degrees=True
                ).as_matrix()
            p = bvh.parents[j]
            world.append(M if p < 0 else world[p] @ M)
            out[f, j] = world[j][:3, 3]
    return out


def test_position_channels_on_a_joint_animate_its_bone():
    text = ROTATION_FIRST.replace(
        "CHANNELS 3 Xrotation Zrotation Yrotation",
        "CHANNELS 5 Yposition Xrotation Zrotation Yrotation Xposition",
    )
    rows = [
        "10 20 30 0.1 0.2 0.3 -1.5 5 -45 60 0.7",
        "-30 80 -10 1 2 3 -2 90 10 -20 0.1",
        "0 0 0 0 0 0 -1 0 0 0 0.2",
    ]
    text = text.split("10 20 30")[0] + "\n".join(rows) + "\n"
    bvh = read_bvh(text)
    np.testing.assert_allclose(bvh.world_positions(), slow_world_positions(bvh), atol=1e-12)
    with pytest.raises(ValueError, match="'Thigh' has position channels"):
        bvh.to_clip()


@pytest.mark.parametrize("name", FILES)
def test_fast_forward_kinematics_matches_the_slow_oracle(data, name):
    bvh = read_bvh(data / name)
    short = BVH(
        bvh.joints,
        bvh.parents,
        bvh.offsets,
        bvh.channels,
        bvh.frame_time,
        bvh.motion[::17],
        bvh.end_sites,
    )
    np.testing.assert_allclose(short.world_positions(), slow_world_positions(short), atol=1e-9)


def test_clip_joints_out_of_depth_first_order_are_reordered_for_the_file():
    # hip, then both thighs, then both shins: parents first but not depth first
    names = ["hip", "thigh_l", "thigh_r", "shin_l", "shin_r"]
    parents = [-1, 0, 0, 1, 2]
    offsets = [[0, 1, 0], [0.1, 0, 0], [-0.1, 0, 0], [0, -0.5, 0], [0, -0.5, 0]]
    rng = np.random.default_rng(3)
    q = rng.normal(size=(4, 5, 4))
    clip = MotionClip(names, parents, offsets, rng.normal(size=(4, 3)), q, 0.1)
    bvh = bvh_from_clip(clip)
    assert bvh.joints == ("hip", "thigh_l", "shin_l", "thigh_r", "shin_r")
    back = read_bvh(bvh.to_text(precision=9)).to_clip()
    keep = [names.index(n) for n in back.names]
    np.testing.assert_allclose(back.world_positions(), clip.world_positions()[:, keep], atol=1e-7)


# -- bad input -------------------------------------------------------------------------------
GOOD = read_bvh(EXAMPLE_BVH).to_text(precision=1)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            GOOD.replace("JOINT knee\n\t{", "JOINT knee\n"),
            r"line 8: expected '\{' after JOINT knee; got 'OFFSET'",
        ),
        (
            GOOD.replace("\t}\n}\nMOTION", "\t}\nMOTION"),
            r"line 15: expected JOINT, End Site or '\}' inside joint 'hip' \(opened on line 2\); "
            "got 'MOTION'",
        ),
        (GOOD.replace("End Site", "End Sight"), "line 10: expected 'Site' after 'End'"),
        (GOOD.replace("JOINT", "BONE"), "line 6: expected JOINT, End Site or '}'"),
        (
            GOOD.replace("CHANNELS 4", "CHANNELS 5"),
            "line 6: expected 5 channel names for joint 'hip'.*got 'JOINT'",
        ),
        (GOOD.replace("Zrotation", "Wrotation"), "line 5: expected 4 channel names"),
        (
            GOOD.replace("OFFSET 0.0 1.0 0.0", "OFFSET 0.0 one 0.0"),
            "line 4: expected a number in the OFFSET of joint 'hip'; got 'one'",
        ),
        (
            GOOD.replace("1.0 1.0 0.0 90.0", "1.0 1.0 0.0"),
            r"line 20: expected 4 values in frame 1 \(the channels the hierarchy declares\); got 3",
        ),
        (
            GOOD.replace("1.0 1.0 0.0 90.0", "1.0 1.0 x 90.0"),
            "line 20: expected a finite number for hip Zposition in frame 1; got 'x'",
        ),
        (
            GOOD.replace("1.0 1.0 0.0 90.0", "1.0 nan 0.0 90.0"),
            "hip Yposition in frame 1; got 'nan'",
        ),
        (
            GOOD.replace("Frames: 2", "Frames: 3"),
            r"line 17: the header says Frames: 3 but 2 frame lines follow \(lines 19 to 20\)",
        ),
        (
            GOOD.replace("Frames: 2", "Frames: 1"),
            "line 17: the header says Frames: 1 but 2 frame lines follow",
        ),
        (GOOD.replace("Frames: 2", "Frames: two"), "line 17: expected a whole number of frames"),
        (
            GOOD.replace("Frame Time: 0.1", "Frame Time: -0.1"),
            "line 18: expected a positive Frame Time; got '-0.1'",
        ),
        (
            GOOD.replace("Frame Time: 0.1", "Frametime 0.1"),
            "line 18: expected 'Frame Time: <value>'; got 'Frametime 0.1'",
        ),
        (
            GOOD.replace("MOTION", "MOTON"),
            "expected JOINT, End Site or '}'|expected ROOT or MOTION",
        ),
        (GOOD.split("MOTION")[0], "expected ROOT or MOTION; got the end of the hierarchy"),
        ("ROOT hip\n" + GOOD, "line 1: expected HIERARCHY"),
    ],
)
def test_malformed_files_name_the_line_and_what_was_expected(text, message):
    with pytest.raises(ValueError, match=message):
        read_bvh(text)


def test_limits_give_a_clear_error(monkeypatch):
    monkeypatch.setattr(bvh_module, "MAX_BVH_FRAMES", 1)
    with pytest.raises(ValueError, match="Frames: 2 exceeds MAX_BVH_FRAMES = 1"):
        read_bvh(EXAMPLE_BVH)
    monkeypatch.setattr(bvh_module, "MAX_BVH_FRAMES", 10)
    monkeypatch.setattr(bvh_module, "MAX_BVH_JOINTS", 1)
    with pytest.raises(ValueError, match="line 6: more than MAX_BVH_JOINTS = 1 joints"):
        read_bvh(EXAMPLE_BVH)


def test_bad_arguments_name_the_parameter(tmp_path):
    good = read_bvh(EXAMPLE_BVH)
    args = dict(
        joints=good.joints,
        parents=good.parents,
        offsets=good.offsets,
        channels=good.channels,
        frame_time=0.1,
        motion=good.motion,
    )
    for change, message in [
        (dict(joints=["hip", "hip"]), "`joints` must be unique"),
        (dict(joints=["hip", "left knee"]), "`joints` must be non-empty names without spaces"),
        (dict(parents=[0, -1]), "`parents` must list the joints depth first"),
        (dict(offsets=np.zeros((2, 2))), r"`offsets` must have shape \(2, 3\)"),
        (dict(channels=[["Xposition", "Wobble"], []]), r"`channels\[0\]` must name channels"),
        (dict(channels=[["Xposition", "Xposition"], []]), "repeats a position channel"),
        (
            dict(channels=[["Xrotation", "Xrotation", "Yrotation", "Zrotation"], []]),
            "are not an Euler order",
        ),
        (dict(motion=np.zeros((2, 3))), "`motion` must have 4 columns"),
        (dict(motion=np.full((2, 4), np.nan)), "`motion` must be finite"),
        (dict(frame_time=0), "`frame_time` must be a finite positive number"),
    ]:
        with pytest.raises(ValueError, match=message):
            BVH(**{**args, **change})
    with pytest.raises(ValueError, match="`source` must be a BVH file's path or its text"):
        read_bvh(tmp_path / "missing.bvh")
    with pytest.raises(ValueError, match="`source` must be a path or a BVH text"):
        read_bvh(3)
    with pytest.raises(ValueError, match="`order` must be one of"):
        bvh_from_clip(good.to_clip(), "zxy")
    with pytest.raises(ValueError, match="`clip` must be a MotionClip"):
        bvh_from_clip(good)
    with pytest.raises(ValueError, match="`precision` must be an integer"):
        good.to_text(precision=2.5)
