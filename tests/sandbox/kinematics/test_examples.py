"""Tests for sandbox.kinematics.examples: the serial chain, the planar arm and the humanoid, their
rest poses, conventions of bending, and bad input to the builders."""

import numpy as np
import pytest

from sandbox.kinematics import joint_positions
from sandbox.kinematics import humanoid, planar_chain, serial_chain

TOL = 1e-12


def test_humanoid_rest_pose_and_bending_conventions():
    fig = humanoid()
    P = joint_positions(fig, fig.rest_pose())
    np.testing.assert_allclose(P[fig.index("l_hand")], [0.18, 0.81, 0.0], atol=TOL)
    np.testing.assert_allclose(P[fig.index("r_hand")], [-0.18, 0.81, 0.0], atol=TOL)
    np.testing.assert_allclose(P[[fig.index("l_toe"), fig.index("r_toe")], 1], 0.0, atol=TOL)
    assert P[fig.index("head_end"), 1] == pytest.approx(1.77)
    assert np.all((fig.rest_pose() >= fig.lower) & (fig.rest_pose() <= fig.upper))
    bent = joint_positions(fig, fig.make_pose({"l_elbow": 1.0, "l_knee": 1.0}))
    assert bent[fig.index("l_hand"), 2] > 0.2          # elbow flexion: hand forward (+z)
    assert bent[fig.index("l_ankle"), 2] < -0.2        # knee flexion: foot back (-z)
    assert fig.lower[fig.dofs("l_knee")][0] == 0.0     # the knee bends one way only
    assert len(fig.bones) == fig.n_joints - 1


def test_serial_chain_builders():
    chain = serial_chain([0.5, 0.5, 0.5], "alternate", limits=(-1, 1))
    np.testing.assert_allclose(chain.axes[:3], [[0, 0, 1], [0, 1, 0], [0, 0, 1]])
    np.testing.assert_array_equal(chain.lower, [-1, -1, -1])
    np.testing.assert_allclose(joint_positions(chain, np.zeros(3))[-1], [1.5, 0, 0])
    up = serial_chain([1.0, 2.0], direction=(0, 2, 0))
    np.testing.assert_allclose(joint_positions(up, np.zeros(2))[-1], [0, 3, 0])
    assert planar_chain(4, 0.25).n_dof == 4


def test_planar_chain_tip_in_closed_form():
    arm = planar_chain(2, [1.5, 0.8])
    t1, t2 = 0.4, -1.1
    tip = joint_positions(arm, [t1, t2])[-1]
    np.testing.assert_allclose(tip, [1.5 * np.cos(t1) + 0.8 * np.cos(t1 + t2),
                                     1.5 * np.sin(t1) + 0.8 * np.sin(t1 + t2), 0.0], atol=TOL)
    assert arm.names == ("j0", "j1", "tip") and arm.joint_types[-1] == "fixed"
    limited = planar_chain(3, 0.5, limits=(-1.0, 2.0))
    np.testing.assert_array_equal(limited.lower, [-1.0] * 3)
    np.testing.assert_array_equal(limited.upper, [2.0] * 3)


def test_humanoid_is_one_tree_with_the_documented_joints():
    fig = humanoid()
    assert (fig.n_joints, fig.n_dof) == (22, 43)
    assert fig.names[fig.root] == "pelvis"
    assert all(fig.joint_types[fig.index(n)] == "fixed"
               for n in ("head_end", "l_hand", "r_hand", "l_toe", "r_toe"))
    assert all(fig.joint_types[fig.index(n)] == "revolute"
               for n in ("l_elbow", "r_elbow", "l_knee", "r_knee"))
    left, right = joint_positions(fig, fig.rest_pose())[[fig.index("l_hand"), fig.index("r_hand")]]
    np.testing.assert_allclose(left * [-1, 1, 1], right, atol=TOL)  # mirror images in x


# -- bad input ------------------------------------------------------------------------------

def test_bad_builder_input_is_named():
    with pytest.raises(ValueError, match="`lengths` must be one or more positive"):
        serial_chain([1.0, -1.0])
    with pytest.raises(ValueError, match="`n_links` must be a positive integer"):
        planar_chain(0)
    with pytest.raises(ValueError, match="`direction` must be a non-zero vector"):
        serial_chain([1.0], direction=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match=r"`axes` must have shape \(3,\) or \(2, 3\)"):
        serial_chain([1.0, 1.0], axes=np.ones((3, 3)))
