"""Tests for widgets.ik_views: the drawing is the core's FK, the menu picks the core's solver,
the replay ships the recorded iterations, and no slider value makes the widget raise.

Headless; tests/browser/test_chapter_06.py moves the target and plays the replay in a browser.
"""

import numpy as np
import pytest

from sandbox.kinematics import (
    METHODS,
    forward_kinematics,
    humanoid,
    joint_positions,
    planar_chain,
    solve,
    two_link_ik,
)
from sandbox.rotations import matrix_from_quat
from widgets.base.convert import quat_from_threejs_quat
from widgets.base.static_figure import StaticFigure
from widgets.ik_views import (
    FKStackView,
    IKLab,
    bone_frames,
    elbow_solutions_figure,
    fk_trace_html,
    residuals_figure,
    skeleton_figure,
    solver_comparison,
    status_html,
)


@pytest.fixture(scope="module")
def lab():
    return IKLab()


def drawn_positions(drawing):
    return np.array([m.position for m in drawing.joints])


# -- the drawing is the core's forward kinematics ------------------------------------------------
def test_drawn_joints_equal_the_core_fk_of_the_solved_pose(lab):
    lab.set_target(0.3, 1.15, 0.35)
    world = forward_kinematics(lab.skeleton, lab.pose)
    np.testing.assert_allclose(drawn_positions(lab.drawing), world[:, :3, 3], atol=1e-12)
    hand = lab.skeleton.index("l_hand")
    assert lab.report.converged
    assert np.linalg.norm(world[hand, :3, 3] - [0.3, 1.15, 0.35]) <= lab.tol
    np.testing.assert_allclose(lab.target_mesh.position, [0.3, 1.15, 0.35])


def test_bones_span_their_joints(lab):
    """A unit cylinder along +y, turned by the bone's quaternion, scaled by its length and
    centred at its midpoint, runs exactly from the parent joint to the child joint."""
    P = drawn_positions(lab.drawing)
    for mesh, (a, b) in zip(lab.drawing.bones, lab.skeleton.bones, strict=True):
        R = matrix_from_quat(quat_from_threejs_quat(mesh.quaternion))
        half = R @ np.array([0.0, 0.5 * mesh.scale[1], 0.0])
        np.testing.assert_allclose(np.array(mesh.position) - half, P[a], atol=1e-9)
        np.testing.assert_allclose(np.array(mesh.position) + half, P[b], atol=1e-9)


def test_bone_frames_handle_bones_pointing_straight_down_and_up():
    P = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [1.0, 1.0, 0.0]])
    mids, Q, lengths = bone_frames(P, [[0, 1], [0, 2], [0, 3]])
    for q, (a, b) in zip(Q, [[0, 1], [0, 2], [0, 3]], strict=True):
        d = P[b] - P[a]
        np.testing.assert_allclose(matrix_from_quat(q) @ [0, 1, 0], d / np.linalg.norm(d), atol=1e-12)
    np.testing.assert_allclose(lengths, [1.0, 1.0, 1.0])
    np.testing.assert_allclose(mids[0], [0.0, 0.5, 0.0])


# -- the menu and the sliders drive the core -------------------------------------------------------
@pytest.mark.parametrize("method", METHODS)
def test_solver_menu_changes_the_method_passed_to_the_core(lab, method, monkeypatch):
    import widgets.ik_views as views
    seen = []

    def spy(*args, **kwargs):
        seen.append(kwargs["method"])
        return solve(*args, **kwargs)

    monkeypatch.setattr(views, "solve", spy)
    lab.method_menu.value = "dls" if method != "dls" else "pinv"
    lab.method_menu.value = method
    assert seen[-1] == method
    assert lab.report.method == method
    assert lab.damping_slider.disabled == (method != "dls")
    expected, _ = solve(lab.skeleton, lab.start, lab.goals(), method=method, tol=lab.tol,
                        max_iter=lab.max_iter, damping=lab.damping_slider.value)
    np.testing.assert_array_equal(lab.pose, expected)
    lab.method_menu.value = "dls"


def test_damping_reaches_the_core(lab, monkeypatch):
    import widgets.ik_views as views
    seen = []
    monkeypatch.setattr(views, "solve", lambda *a, **k: (seen.append(k["damping"]), solve(*a, **k))[1])
    lab.damping_slider.value = 0.5
    assert seen and abs(seen[-1] - 0.5) < 1e-12
    lab.damping_slider.value = 0.1


def test_residual_plot_and_status_follow_the_report(lab):
    lab.set_target(0.3, 1.2, 0.3)
    x, y = lab._line.get_data()
    np.testing.assert_array_equal(x, np.arange(lab.report.residuals.size))
    np.testing.assert_allclose(y, np.maximum(lab.report.residuals, 1e-12))
    assert "converged" in lab.status.value
    assert lab.message.text == ""


def test_extreme_slider_values_show_a_message_and_never_raise(lab):
    for s in lab.sliders:
        for value in (s.min, s.max):
            s.value = value
    lab.set_target(lab.sliders[0].max, lab.sliders[1].max, lab.sliders[2].max)
    assert not lab.report.converged
    assert "did not reach" in lab.status.value
    assert "out of reach" in lab.message.text and lab.message.level == "warning"
    np.testing.assert_allclose(drawn_positions(lab.drawing), joint_positions(lab.skeleton, lab.pose))
    assert np.all(lab.pose >= lab.skeleton.lower) and np.all(lab.pose <= lab.skeleton.upper)
    lab.set_target(1e9, -1e9, 1e9)  # clamped by the sliders
    assert all(s.min <= s.value <= s.max for s in lab.sliders)
    lab.set_target(0.3, 1.2, 0.3)
    assert lab.message.text == ""


def test_a_core_error_becomes_a_message_and_the_last_solve_stays_shown(lab, monkeypatch):
    import widgets.ik_views as views

    lab.set_target(0.3, 1.2, 0.3)
    shown, drawn, tracks = lab.state, drawn_positions(lab.drawing), lab.player.tracks

    def broken(*args, **kwargs):
        raise ValueError("`tol` must be positive; got 0")

    monkeypatch.setattr(views, "solve", broken)
    lab.sliders[0].value = lab.sliders[0].value + lab.sliders[0].step
    assert lab.message.level == "error" and "`tol`" in lab.message.text
    assert lab.state is shown and lab.pose is shown[0] and lab.report is shown[1]
    np.testing.assert_array_equal(drawn_positions(lab.drawing), drawn)
    assert lab.player.tracks == tracks
    monkeypatch.undo()
    lab.set_target(0.3, 1.2, 0.3)
    assert lab.message.text == "" and lab.state is not shown


def count_solves(monkeypatch):
    import widgets.ik_views as views
    calls = []

    def counting(*args, **kwargs):
        calls.append(kwargs["method"])
        return solve(*args, **kwargs)

    monkeypatch.setattr(views, "solve", counting)
    return calls


def test_watched_controls_solve_and_the_ghost_toggle_does_not(lab, monkeypatch):
    calls = count_solves(monkeypatch)
    lab.iterations_toggle.value = False
    lab.iterations_toggle.value = True
    assert calls == []
    lab.sliders[2].value = lab.sliders[2].value - lab.sliders[2].step
    lab.damping_slider.value = 0.2
    lab.method_menu.value = "pinv"
    assert calls == ["dls", "dls", "pinv"]
    lab.method_menu.value = "dls"
    lab.damping_slider.value = 0.1


def test_set_target_moves_three_sliders_and_solves_once(lab, monkeypatch):
    calls = count_solves(monkeypatch)
    lab.set_target(0.28, 1.18, 0.33)
    assert len(calls) == 1
    np.testing.assert_allclose(lab.report.poses[0], lab.start)
    hand = joint_positions(lab.skeleton, lab.pose)[lab.skeleton.index("l_hand")]
    assert np.linalg.norm(hand - [0.28, 1.18, 0.33]) <= lab.tol


def test_the_lab_layout_is_the_base_one(lab):
    assert lab.children[0] is lab.player.widget      # the scene and its Play bar first
    assert lab.message.widget in lab.children
    below = lab.children[-1]
    assert lab.status in below.children and lab.plot.widget in below.children
    rows = [c for c in lab.children if c not in (lab.player.widget, lab.message.widget, below)]
    placed = [w for row in rows for w in row.children]
    assert placed == [lab.method_menu, lab.damping_slider, *lab.sliders, lab.iterations_toggle]
    assert "anima-ik" in lab._dom_classes and "anima-ik-player" in lab.player.widget._dom_classes


# -- the replay ----------------------------------------------------------------------------------
def test_replay_ships_the_recorded_iterations_as_joint_tracks(lab):
    lab.method_menu.value = "transpose"  # many iterations: the clip is subsampled
    lab.set_target(0.25, 1.1, 0.35)
    poses = lab.report.poses
    tracks = {t.name: t for t in lab.player.tracks}
    hand = tracks["ghost-l_hand.position"]
    values = np.asarray(hand.values).reshape(-1, 3)
    P = joint_positions(lab.skeleton, poses)[:, lab.skeleton.index("l_hand")]
    np.testing.assert_allclose(values[0], P[0], atol=1e-6)      # starts at the start pose
    np.testing.assert_allclose(values[-1], P[-1], atol=1e-6)    # ends on the solution
    assert values.shape[0] == min(poses.shape[0], 60)
    assert lab.player.interpolation == "step" and not lab.player.loop
    assert "ghost-bone-l_elbow.quaternion" in tracks
    lab.method_menu.value = "dls"


def test_show_iterations_toggles_the_ghost(lab):
    lab.iterations_toggle.value = False
    assert not any(m.visible for m in lab.ghost.objects)
    lab.iterations_toggle.value = True
    assert all(m.visible for m in lab.ghost.objects)


def test_double_click_pick_moves_the_target_in_its_plane(lab):
    z = lab.target[2]
    lab.picker.point = (0.2, 1.25, z)
    np.testing.assert_allclose(lab.target, [0.2, 1.25, z], atol=0.01)
    lab.picker.point = (0.2, 1.25, z)  # same point: nothing happens, nothing raises


# -- several goals on sub-chains -----------------------------------------------------------------
def test_two_feet_stay_planted_while_a_hand_reaches():
    stand = humanoid()
    feet = joint_positions(stand, stand.rest_pose())
    fig = stand.with_root([0.0, 0.8, 0.08])
    planted = {f"{s}_ankle": (f"{s}_hip", feet[stand.index(f"{s}_ankle")]) for s in "lr"}
    lab = IKLab(skeleton=fig, effector="r_hand", root="spine", target=(-0.3, 0.7, 0.45),
                planted=planted)
    assert lab.report.reached == (True, True, True), lab.report.summary()
    P = drawn_positions(lab.drawing)
    for name, (_, where) in planted.items():
        assert np.linalg.norm(P[fig.index(name)] - where) <= lab.tol
    assert len(lab.goals()) == 3 and lab.goals()[1].root == "l_hip"


def test_a_planar_chain_works_and_bad_chains_are_refused():
    arm = planar_chain(3, 1.0)
    lab = IKLab(skeleton=arm, effector="tip", root=None, target=(1.5, 1.5, 0.0))
    assert lab.report.converged
    np.testing.assert_allclose(drawn_positions(lab.drawing)[-1], [1.5, 1.5, 0.0], atol=1e-4)
    with pytest.raises(ValueError, match="ancestor"):
        IKLab(skeleton=humanoid(), effector="l_hand", root="r_hip")
    with pytest.raises(ValueError, match="method"):
        IKLab(skeleton=arm, effector="tip", root=None, method="newton")


# -- the stack, step by step -----------------------------------------------------------------------
def test_fk_stack_view_walks_the_core_trace():
    fig = humanoid()
    pose = fig.make_pose({"l_elbow": 0.7, "r_knee": 0.4})
    view = FKStackView(fig, pose)
    world, steps = forward_kinematics(fig, pose, trace=True)
    assert len(view.steps) == len(steps) == 2 * fig.n_joints
    for k in range(len(steps) + 1):
        view.slider.value = k
        stack, seen = view.stack_after(k)
        assert len(stack) == (steps[k - 1].depth if k else 0)
    assert stack == [] and seen == set(fig.names)
    np.testing.assert_allclose(drawn_positions(view.drawing), world[:, :3, 3])
    view.slider.value = 1
    assert "pelvis" in view.readout.value and "push" in view.readout.value
    assert (view.state["step"], view.state["stack"], view.state["seen"]) == (
        1, ["pelvis"], {"pelvis"})
    np.testing.assert_array_equal(view.state["current"].matrix, steps[0].matrix)
    table = fk_trace_html(fig, pose, upto=6)
    assert table.count("<tr>") == 7 and "spine" in table


def test_fk_stack_view_colours_the_joints_of_the_step():
    """After k steps the joints pushed so far are blue, the one just pushed red, the one
    just popped grey, the rest light grey; the readout sits beside the scene."""
    from widgets.base.style import BRIGHT_BLUE, GRAY, LIGHT_GRAY, RED

    fig = humanoid()
    view = FKStackView(fig, fig.rest_pose(), step=0)
    _, steps = forward_kinematics(fig, fig.rest_pose(), trace=True)
    assert view.state["current"] is None and "identity" in view.readout.value
    colours = dict(zip(fig.names, (m.material.color for m in view.drawing.joints), strict=True))
    assert set(colours.values()) == {LIGHT_GRAY}
    pop = next(k for k, st in enumerate(steps, start=1) if st.action == "pop")
    view.slider.value = pop
    colours = dict(zip(fig.names, (m.material.color for m in view.drawing.joints), strict=True))
    seen = {st.joint for st in steps[:pop] if st.action == "push"}
    for name, colour in colours.items():
        if name == steps[pop - 1].joint:
            assert colour == GRAY
        else:
            assert colour == (BRIGHT_BLUE if name in seen else LIGHT_GRAY)
    view.slider.value = pop - 1  # the step before the first pop pushed a leaf: red
    assert view.drawing.joints[fig.index(steps[pop - 2].joint)].material.color == RED
    assert view.children[0].children == (view.viewer.widget, view.readout)
    assert view.message.widget in view.children and "anima-fk" in view._dom_classes


# -- static figures ------------------------------------------------------------------------------
def test_figures_build():
    arm = planar_chain(2, 1.0)
    results = solver_comparison(arm, [0.3, 0.3], {"tip": [1.2, 0.9, 0.0]}, tol=1e-6)
    assert set(results) == set(METHODS)
    assert all(r.converged for _, r in results.values())
    for fig in (residuals_figure(results, tol=1e-6), elbow_solutions_figure(),
                skeleton_figure(humanoid(), {"rest": humanoid().rest_pose()})):
        assert isinstance(fig, StaticFigure) and fig.axes
        assert fig._repr_png_()[:4] == b"\x89PNG"
    sol = two_link_ik([1.2, 0.9], 1.0, 1.0)
    assert sol.reachable


def test_status_line_for_both_outcomes():
    arm = planar_chain(2, 1.0)
    _, ok = solve(arm, [0.3, 0.3], {"tip": [1.2, 0.9, 0.0]})
    _, far = solve(arm, [0.3, 0.3], {"tip": [3.0, 0.0, 0.0]})
    assert "converged" in status_html(ok) and "did not reach" in status_html(far)
    assert "reach 2" in status_html(far)
