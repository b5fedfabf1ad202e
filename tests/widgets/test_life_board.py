"""LifeBoard headless: mouse edits, stepping through the core, menus, RLE, messages, the
lab's compute -> show path; static Life figures; the cloud view's point clouds and opacity
tracks."""

import numpy as np
import pytest
from matplotlib.backend_bases import MouseEvent

from sandbox.automata import pattern, place, run, to_rle, voxel_points
from widgets.base.lab import ClipView, Lab
from widgets.life_board import (
    CloudView,
    LifeBoard,
    LifeState,
    board_figure,
    cloud_points,
    population_figure,
)


@pytest.fixture
def board():
    b = LifeBoard(np.zeros((20, 30), bool), seed=3)
    b.canvas.draw()
    return b


def _mouse(b, name, row, col):
    x, y = b._ax_board.transData.transform((col, row))
    b.canvas.callbacks.process(name, MouseEvent(name, b.canvas, x, y, button=1))


def test_click_toggles_and_drag_paints(board):
    _mouse(board, "button_press_event", 4, 7)
    _mouse(board, "button_release_event", 4, 7)
    assert board.board[4, 7] and board.board.sum() == 1
    assert board._image.get_array()[4, 7] == 1  # the picture follows
    _mouse(board, "button_press_event", 4, 7)  # clicking again kills it
    _mouse(board, "button_release_event", 4, 7)
    assert board.board.sum() == 0
    _mouse(board, "button_press_event", 10, 2)
    for col in (4, 7):  # the mouse skips cells: the line between is painted
        _mouse(board, "motion_notify_event", 10, col)
    _mouse(board, "button_release_event", 10, 8)
    assert board.board[10, 2:8].all() and board.board.sum() == 6
    _mouse(board, "motion_notify_event", 12, 12)  # no button held: nothing happens
    assert board.board.sum() == 6


def test_step_and_timer_advance_through_the_core(board):
    start = place(pattern("glider"), (20, 30), at=(1, 1))
    board.set_board(start)
    board.step_button.click()
    assert board.generation == 1
    np.testing.assert_array_equal(board.board, run(start, 1))
    board.speed.value = 60.0
    assert board.frame_plan() == (pytest.approx(3 / 60), 3)  # at most 20 frames per second
    board.play_button.click()
    assert board.playing
    board._tick()  # the timer's callback (no event loop in tests)
    assert board.generation == 4
    np.testing.assert_array_equal(board.board, run(start, 4))
    assert board.populations == [5] * 5
    board.pause_button.click()
    assert not board.playing
    board._tick()
    assert board.generation == 4
    assert "generation <b>4</b>" in board.status.value


def test_rule_menu_text_and_boundary(board):
    board.rule_menu.value = "HighLife"
    assert board.rule_text.value == "B36/S23" and str(board.rule) == "B36/S23"
    board.rule_text.value = "B2/S"
    assert board.rule_menu.value == "Seeds"
    board.rule_text.value = "B3/S239"
    assert "9 is not a neighbour count" in board.message.text and str(board.rule) == "B2/S"
    board.rule_text.value = "B36/S125"
    assert board.rule_menu.value == "2x2" and board.message.text == ""
    board.rule_text.value = "B1/S1"
    assert board.rule_menu.value == "custom"
    glider = place(pattern("glider"), (20, 30), at=(16, 26))
    board.rule_text.value = "B3/S23"
    board.boundary.value = "torus"
    board.set_board(glider)
    board.advance(8)
    np.testing.assert_array_equal(board.board, run(glider, 8, boundary="torus"))


def test_patterns_rle_and_messages(board):
    board.place_pattern("pulsar")
    assert board.board.sum() == 48 and board.generation == 0
    board.place_pattern("gosper glider gun")  # 36 wide: does not fit 30 columns
    assert "does not fit" in board.message.text and board.board.sum() == 48
    text = board.export_rle()
    assert board.rle.value == text and text.splitlines()[1].startswith("x = 30, y = 20, rule = B3/S23")
    board.clear()
    board.load_rle("x = 5, y = 4, rule = B36/S23\nbo2bo$o4b$o3bo$4o!")
    assert board.board.sum() == 9 and str(board.rule) == "B36/S23" and board.message.text == ""
    board.load_rle("x = 3, y = 3\nbo$2bq$3o!")
    assert "line 2, column 6" in board.message.text and board.board.sum() == 9
    board.load_rle(to_rle(pattern("glider")))
    assert board.board.sum() == 5


def test_random_is_seeded_and_clear_resets(board):
    board.randomize()
    first = board.board.copy()
    assert 0.2 < first.mean() < 0.4
    other = LifeBoard(np.zeros((20, 30), bool), seed=3)
    other.randomize()
    np.testing.assert_array_equal(other.board, first)
    board.advance(3)
    board.clear()
    assert board.board.sum() == 0 and board.generation == 0 and board.populations == [0]


def test_population_line_and_redraws(board):
    board.set_board(place(pattern("r-pentomino"), (20, 30)))
    board.advance(30)
    x, y = board._pop_line.get_data()
    assert len(x) == 31 and x[-1] == 30 and list(y) == board.populations
    assert board._ax_pop.get_xlim()[1] >= 30


def test_static_figures():
    fig = board_figure([np.eye(5, dtype=bool), np.ones((3, 4), bool)], ["a", "b"])
    assert len(fig.axes) == 2 and fig.axes[0].get_title() == "a"
    assert fig._repr_png_()[:4] == b"\x89PNG"
    pop = population_figure([5, 6, 7, 7, 7], settled=2)
    assert len(pop.axes[0].lines) == 2


def test_cloud_view_points_and_tracks():
    rng = np.random.default_rng(0)
    frames = rng.random((3, 6, 5, 4)) * np.array([0.0, 1.0, 1.0])[:, None, None, None]
    view = CloudView(frames, seconds_per_frame=0.5, threshold=0.5)
    assert len(view.clouds) == 3 and view.player.duration == pytest.approx(1.5)
    assert view.clouds[0].material.size == 0.0  # an empty frame
    positions = view.clouds[1].geometry.attributes["position"].array
    expected, _ = voxel_points(frames[1], 0.5, 0.1)
    np.testing.assert_allclose(positions, expected, rtol=1e-6)
    values = {t.name: t.values for t in view.player.tracks}
    np.testing.assert_array_equal(values["cloud-1.material.opacity"], [0, 1, 0, 0])
    np.testing.assert_array_equal(values["cloud-2.material.opacity"], [0, 0, 1, 1])
    colours = cloud_points(frames[2], "c", 0.5).geometry.attributes["color"].array
    assert colours.min() >= 0.55 - 1e-6 and colours.max() <= 1.0 + 1e-6
    with pytest.raises(ValueError, match="k >= 2"):
        CloudView(frames[:1])


def test_the_board_is_a_lab_laid_out_by_the_base(board):
    assert isinstance(board, Lab) and isinstance(board.state, LifeState)
    assert board.children[:2] == (board.canvas, board.status)
    assert board.message.widget in board.children
    assert "anima-life-board" in board._dom_classes
    shown = (board.canvas, board.status, board.message.widget)
    rows = [c for c in board.children if c not in shown]
    assert [len(r.children) for r in rows] == [6, 3, 2, 2]
    assert rows[0].children[0] is board.play_button and rows[1].children[1] is board.rule_text


def test_every_change_replaces_the_state(board):
    start = place(pattern("r-pentomino"), (20, 30))
    board.set_board(start)
    first = board.state
    board.toggle(0, 0)
    assert board.state is not first and not first.board[0, 0] and board.board[0, 0]
    assert board.generation == 0 and board.populations == [6]  # an edit keeps the history
    board.set_board(start)
    board.advance(12)
    # the slow obvious oracle: count the cells of every generation stepped one at a time
    expected = [int(run(start, g).sum()) for g in range(13)]
    assert board.populations == expected and board.generation == 12
    assert board.state.populations == tuple(expected)
    board.toggle(5, 5)
    assert board.generation == 12 and board.populations[:-1] == expected[:-1]
    assert board.populations[-1] == int(board.board.sum())


def test_a_refused_rule_keeps_the_state_and_names_the_rule(board):
    board.set_board(place(pattern("glider"), (20, 30), at=(2, 2)))
    shown = board.state
    board.rule_text.value = "B3/S2x"
    assert "`rule`" in board.message.text and "'x'" in board.message.text
    assert board.state is shown and str(board.rule) == "B3/S23"
    board.advance(3)  # no step while the typed rule is refused
    assert board.state is shown and "`rule`" in board.message.text
    board.play_button.click()
    board._tick()
    assert not board.playing and board.generation == 0  # the timer stops on the refusal
    board.rule_text.value = "B3/S23"
    assert board.message.text == "" and board.state is not shown
    board.advance(3)
    assert board.generation == 3


def test_watched_controls_recompute_and_the_others_do_not(board):
    shown = board.state
    board.speed.value = 40.0  # the pace of the timer, not the state
    board.pattern_menu.value = "pulsar"  # chosen, not placed until Place
    assert board.state is shown
    board.boundary.value = "torus"
    assert board.state is not shown and board.state.boundary == "torus"
    assert "boundary torus" in board.status.value
    board.rule_text.value = "b36/s23"  # any spelling; the menu names it, the text stays
    assert board.rule_menu.value == "HighLife" and board.rule_text.value == "b36/s23"
    board.rule_menu.value = "custom"  # picking "custom" changes nothing
    assert board.rule_text.value == "b36/s23" and str(board.rule) == "B36/S23"
    board.place_button.click()
    assert board.board.sum() == 48


def test_bad_arguments_raise_naming_them(board):
    with pytest.raises(ValueError, match="the board is 20 x 30; got a 5 x 5 one"):
        board.set_board(np.zeros((5, 5), bool))
    with pytest.raises(ValueError, match="`boundary`"):
        LifeBoard(np.zeros((5, 5), bool), boundary="klein")
    with pytest.raises(ValueError, match="`rule`"):
        LifeBoard(np.zeros((5, 5), bool), rule="B9/S23")
    with pytest.raises(ValueError, match="`titles` must hold one title per board"):
        board_figure([np.eye(3, dtype=bool)] * 2, ["only one"])


def test_cloud_view_is_a_clip_view_without_controls():
    frames = np.random.default_rng(1).random((4, 5, 5, 5))
    view = CloudView(frames, seconds_per_frame=0.25)
    assert isinstance(view, ClipView) and not hasattr(view, "widget")
    assert view.children[0] is view.player.widget and "anima-cloud-view" in view._dom_classes
    assert view.player.interpolation == "step" and view.player.loop
    np.testing.assert_allclose(view.state["t"], [0.0, 0.25, 0.5, 0.75, 1.0])
    opacity = view.state["opacity"]
    assert opacity.shape == (4, 5) and view.state["duration"] == pytest.approx(1.0)
    for j in range(4):  # exactly one frame on at every key time
        assert opacity[:, j].tolist() == [1.0 if i == j else 0.0 for i in range(4)]
    assert opacity[:, 4].tolist() == [0.0, 0.0, 0.0, 1.0]  # the last frame holds
    with pytest.raises(ValueError, match="`seconds_per_frame`"):
        CloudView(frames, seconds_per_frame=0.0)
