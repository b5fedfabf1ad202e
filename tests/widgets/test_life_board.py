"""LifeBoard headless: mouse edits, stepping through the core, menus, RLE, messages;
static Life figures; the cloud view's point clouds and opacity tracks."""

import numpy as np
import pytest
from matplotlib.backend_bases import MouseEvent

from sandbox.automata import voxel_points
from sandbox.automata import run
from sandbox.automata import pattern, place
from sandbox.automata import to_rle
from widgets.life_board import CloudView, LifeBoard, board_figure, cloud_points, population_figure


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
