"""The lab contract: controls -> recompute -> view -> message line, the state kept on error,
Recompute with its progress bar, and the layout of the controls."""

from __future__ import annotations

import warnings

import ipywidgets as ipw
import numpy as np
import pytest

from widgets.base.controls import slider
from widgets.base.lab import PROGRESS_UPDATES, ClipView, Lab, control_rows
from widgets.base.viewer import Viewer3D, make_mesh


class SquareLab(Lab):
    """Shows the square root of a slider's value; a negative value is the core's error."""

    def __init__(self, recompute: str = "change") -> None:
        super().__init__()
        self.x = slider("x", 4.0, -1.0, 9.0, 0.5)
        self.note = ipw.Checkbox(value=False, description="warn")
        self.readout = ipw.HTML()
        self.shown: list[float] = []
        self._start([self.readout], [self.x, self.note], recompute=recompute, css_class="sq")

    def compute(self) -> float:
        if self.x.value < 0:
            raise ValueError(f"`x` must be >= 0; got {self.x.value}")
        if self.note.value:
            warnings.warn("a note from the core", stacklevel=2)
        return float(np.sqrt(self.x.value))

    def show(self, state: float) -> None:
        self.shown.append(state)
        self.readout.value = f"{state:.3f}"


def test_the_defaults_are_computed_and_shown_before_the_layout():
    lab = SquareLab()
    assert lab.state == pytest.approx(2.0)
    assert lab.readout.value == "2.000"
    assert lab.children[0] is lab.readout
    assert lab.children[-1] is lab.message.widget
    assert "sq" in lab._dom_classes
    assert lab.recompute_button is None and lab.progress is None


def test_a_control_change_recomputes_and_a_bad_value_keeps_the_last_state():
    lab = SquareLab()
    lab.x.value = 9.0
    assert lab.state == pytest.approx(3.0) and lab.message.text == ""
    lab.x.value = -1.0
    assert "`x` must be >= 0" in lab.message.text and lab.message.level == "error"
    assert lab.state == pytest.approx(3.0) and lab.readout.value == "3.000"
    lab.x.value = 1.0
    assert lab.message.text == "" and lab.state == pytest.approx(1.0)


def test_a_warning_from_the_core_shows_and_the_state_still_changes():
    lab = SquareLab()
    lab.note.value = True
    assert lab.message.level == "warning" and "a note" in lab.message.text
    assert lab.state == pytest.approx(2.0)


def test_a_button_lab_waits_for_recompute_and_moves_its_progress_bar():
    lab = SquareLab(recompute="button")
    lab.x.value = 9.0
    assert lab.state == pytest.approx(2.0)  # nothing until the button
    lab.recompute_button.click()
    assert lab.state == pytest.approx(3.0)
    report = lab.progress_callback(400)
    assert (lab.progress.max, lab.progress.value) == (400, 0)
    moves = []
    lab.progress.observe(lambda change: moves.append(change["new"]), names="value")
    for done in range(1, 401):
        report(done, 400)
    assert moves[-1] == 400 and len(moves) <= PROGRESS_UPDATES + 1


def test_the_defaults_must_be_valid():
    class Broken(SquareLab):
        def compute(self):
            raise ValueError("bad default")

    with pytest.raises(ValueError, match="bad default"):
        Broken()


def test_recompute_must_be_change_or_button():
    with pytest.raises(ValueError, match="`recompute` must be 'change' or 'button'; got 'often'"):
        SquareLab(recompute="often")


def test_control_rows_pairs_single_controls_and_keeps_given_rows():
    a, b, c, d, e = (ipw.IntSlider() for _ in range(5))
    rows = control_rows([a, b, c, [d, e], a], columns=2)
    assert [list(r.children) for r in rows] == [[a, b], [c], [d, e], [a]]


class LineClip(ClipView):
    """A point moving along x for `length` seconds."""

    def __init__(self) -> None:
        super().__init__()
        self.length = slider("length", 1.0, 0.0, 3.0, 0.5)
        viewer = Viewer3D(120, 90)
        self.dot = viewer.add(make_mesh("sphere", "dot", 0.1))
        self._start_clip(viewer, [self.length])

    def compute(self) -> dict:
        if self.length.value <= 0:
            raise ValueError("`length` must be > 0; got 0.0")
        t = np.linspace(0.0, self.length.value, 5)
        return {"duration": float(t[-1]), "t": t}

    def tracks(self, state: dict) -> dict:
        t = state["t"]
        return {self.dot: {"position": (t, np.c_[t, 0 * t, 0 * t])}}


def test_a_clip_view_ships_its_clip_and_keeps_it_on_error():
    view = LineClip()
    assert view.children[0] is view.player.widget
    assert view.player.duration == pytest.approx(1.0)
    view.length.value = 3.0
    assert view.player.duration == pytest.approx(3.0)
    view.length.value = 0.0
    assert "`length` must be > 0" in view.message.text
    assert view.player.duration == pytest.approx(3.0) and view.state["duration"] == 3.0
