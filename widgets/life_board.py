"""The Game of Life board a student draws on, static Life figures, and a 3D cloud view.

:class:`LifeBoard` is a :class:`~widgets.base.lab.Lab` around an ipympl figure built without
pyplot (as :mod:`widgets.key_editor`): click or drag on the board to toggle cells;
Play/Pause/Step run the automaton from a kernel timer (one whole-board step per frame
through :func:`sandbox.automata.life.run`, then one blitted image; never a message per
cell); a speed slider, Clear and Random; a rule menu and a typed rule; the boundary; a
pattern menu; an RLE text box to paste a pattern from the web or export the board; and the
population over time under the board. Refused input (a malformed rule or RLE, a pattern that
does not fit) shows as a one-line message and leaves the board as it was.

:func:`board_figure` and :func:`population_figure` are static figures (PNG);
:class:`CloudView` shows frames of :mod:`sandbox.automata.clouds` as point clouds in a
:class:`~widgets.base.viewer.Viewer3D` and plays them with :class:`~widgets.base.playback.ClipPlayer`.
"""

from __future__ import annotations

import asyncio
import math
from dataclasses import dataclass

import ipywidgets as ipw
import numpy as np
import pythreejs as p3
from matplotlib.collections import LineCollection
from matplotlib.colors import ListedColormap

from sandbox.automata import (
    BOUNDARIES,
    PATTERNS,
    RULES,
    Rule,
    check_board,
    parse_rle,
    parse_rule,
    pattern,
    place,
    run,
    to_rle,
    voxel_points,
)
from sandbox.checks import check_choice, check_positive

from .base.blit_canvas import BlitCanvas
from .base.convert import float32_array
from .base.lab import ClipView, Lab
from .base.static_figure import StaticFigure
from .base.style import DARK_TEAL, IVORY, POWDER_BLUE, RUST, STONE
from .base.viewer import Viewer3D

__all__ = ["CloudView", "LifeBoard", "LifeState", "board_figure", "population_figure",
           "show_life"]

DEAD, LIVE = IVORY, DARK_TEAL
CELLS = ListedColormap([DEAD, LIVE])
POP_COLOR = RUST
MAX_FPS = 20.0


def _draw_board(ax, board: np.ndarray, animated: bool = False):
    """The board as an image, with faint cell lines over it where cells are big enough
    to aim at; returns the artists to redraw (image, lines or None)."""
    image = ax.imshow(np.asarray(board, dtype=np.uint8), cmap=CELLS, vmin=0, vmax=1,
                      interpolation="nearest", animated=animated)
    h, w = board.shape
    lines = None
    if max(h, w) <= 96:
        xs, ys = np.arange(w + 1) - 0.5, np.arange(h + 1) - 0.5
        segments = [[(x, -0.5), (x, h - 0.5)] for x in xs] + [[(-0.5, y), (w - 0.5, y)] for y in ys]
        lines = LineCollection(segments, colors=STONE, linewidths=0.4, animated=animated)
        ax.add_collection(lines)
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(h - 0.5, -0.5)
    ax.set_xticks([])
    ax.set_yticks([])
    return image, lines


@dataclass(frozen=True)
class LifeState:
    """What a :class:`LifeBoard` shows: one generation and the populations that led to it.

    Attributes
    ----------
    board : ndarray of bool, shape (h, w)
        The generation shown.
    rule : sandbox.automata.Rule
    boundary : {"dead", "torus"}
    generation : int
        Generations run since the last Clear, Random, pattern or RLE load.
    populations : tuple of int
        Live cells of every one of those generations; the last is ``board``'s.
    """

    board: np.ndarray
    rule: Rule
    boundary: str
    generation: int
    populations: tuple[int, ...]


@dataclass(frozen=True)
class _Edit:
    """What the next compute starts from: a new ``board`` (None: the shown one), kept in
    the history or starting it afresh, and how many ``generations`` to run from it."""

    board: np.ndarray | None = None
    keep_history: bool = True
    generations: int = 0


#: The named rules by rule (the first name of a rule that has several).
_RULE_NAMES = {parse_rule(RULES[name]): name for name in reversed(RULES)}


def _rule_name(rule: Rule) -> str:
    """The name of ``rule`` in :data:`sandbox.automata.RULES`, or ``"custom"``."""
    return _RULE_NAMES.get(rule, "custom")


class LifeBoard(Lab):
    """A Game of Life board in the browser: draw cells with the mouse, then play.

    A :class:`~widgets.base.lab.Lab`: every change (a drawn cell, a Step, a timer tick, a
    placed or loaded pattern, the typed rule, the boundary) goes through :meth:`compute`,
    which parses the typed rule and runs the pending generations with the core, and
    :meth:`show`, which blits the cells and the population line. The rule menu writes its
    rule into the text box; the speed slider only sets the timer's pace.

    Parameters
    ----------
    board : array-like of bool, shape (h, w), optional
        Starting cells (default: a glider on an empty 48 x 72 board).
    rule : str, optional
        B/S notation or a name from :data:`sandbox.automata.life.RULES`.
    boundary : {"dead", "torus"}, optional
    speed : float, optional
        Generations per second while playing.
    seed : int, optional
        Seed of the generator behind the Random button.

    Attributes
    ----------
    state : LifeState
        What the board shows (replaced, never mutated, on every change).
    board : ndarray of bool, shape (h, w)
        The current generation (``state.board``).
    rule : sandbox.automata.Rule
        The rule of the current generation (``state.rule``).
    generation : int
    populations : list of int
        Population of every generation since the last Clear/Random/pattern.
    playing : bool
    message : MessageLine
    canvas : ipympl Canvas
        The board above the population line (CSS class ``anima-life-canvas``).
    status : ipywidgets.HTML
        Generation, population, rule and boundary (``anima-life-status``).
    rule_menu, rule_text, boundary, speed, pattern_menu, rle : ipywidgets controls

    Taught in: chapters/12_cellular_automata.ipynb
    """

    def __init__(self, board=None, rule: str = "B3/S23", boundary: str = "dead", speed: float = 10.0,
                 seed: int = 0, figsize=(7.2, 5.4)) -> None:
        super().__init__()
        if board is None:
            board = place(pattern("glider"), (48, 72), at=(2, 2))
        board = check_board(board)
        self.playing = False
        self._handle: asyncio.TimerHandle | None = None
        self._paint: bool | None = None
        self._last_cell: tuple[int, int] | None = None
        self._rng = np.random.default_rng(seed)
        self._naming_rule = False  # set while show() writes the menu's name of the rule
        self._make_controls(parse_rule(rule), check_choice("boundary", boundary, BOUNDARIES), speed)
        self._connect_controls()
        self._make_figure(board, figsize)
        self._edit = _Edit(board, keep_history=False)  # the first compute starts from it
        self._start([self.canvas, self.status],
                    [[self.play_button, self.pause_button, self.step_button, self.speed,
                      self.clear_button, self.random_button],
                     [self.rule_menu, self.rule_text, self.boundary],
                     [self.pattern_menu, self.place_button],
                     [self.rle, ipw.VBox([self.load_button, self.export_button])]],
                    watch=[self.rule_text, self.boundary], css_class="anima-life-board")
        self._edit = _Edit()

    # -- building the board ----------------------------------------------------------------------
    def _make_controls(self, rule: Rule, boundary: str, speed: float) -> None:
        """Buttons, the speed slider, the rule menu and text, the boundary, patterns and RLE."""
        button = dict(layout=ipw.Layout(width="auto"))
        self.play_button = ipw.Button(description="Play", icon="play", **button)
        self.pause_button = ipw.Button(description="Pause", icon="pause", **button)
        self.step_button = ipw.Button(description="Step", icon="step-forward", **button)
        self.clear_button = ipw.Button(description="Clear", icon="eraser", **button)
        self.random_button = ipw.Button(description="Random", icon="random", **button)
        for w, name in ((self.play_button, "play"), (self.pause_button, "pause"), (self.step_button, "step"),
                        (self.clear_button, "clear"), (self.random_button, "random")):
            w.add_class(f"anima-life-{name}")
        self.speed = ipw.FloatLogSlider(value=speed, base=10, min=0, max=2, step=0.1,
                                        description="gen/s", readout_format=".0f",
                                        layout=ipw.Layout(width="260px"))
        self.rule_menu = ipw.Dropdown(options=[*RULES, "custom"], value=_rule_name(rule),
                                      description="rule", layout=ipw.Layout(width="230px"))
        self.rule_text = ipw.Text(value=str(rule), description="B/S", continuous_update=False,
                                  layout=ipw.Layout(width="190px"))
        self.rule_text.add_class("anima-life-rule")
        self.boundary = ipw.ToggleButtons(options=list(BOUNDARIES), value=boundary,
                                          style={"button_width": "60px"})
        self.pattern_menu = ipw.Dropdown(options=list(PATTERNS), value="glider", description="pattern",
                                         layout=ipw.Layout(width="260px"))
        self.place_button = ipw.Button(description="Place", icon="plus", **button)
        self.rle = ipw.Textarea(placeholder="paste RLE here (x = ..., y = ..., rule = ...\\n...!)",
                                layout=ipw.Layout(width="420px", height="84px"))
        self.rle.add_class("anima-life-rle")
        self.load_button = ipw.Button(description="Load RLE", icon="upload", **button)
        self.export_button = ipw.Button(description="Export RLE", icon="download", **button)
        self.status = ipw.HTML()
        self.status.add_class("anima-life-status")

    def _connect_controls(self) -> None:
        """The buttons and the rule menu; the rule text and the boundary are watched by the
        base (each change recomputes)."""
        self.play_button.on_click(lambda _b: self.play())
        self.pause_button.on_click(lambda _b: self.pause())
        self.step_button.on_click(lambda _b: self.advance(1))
        self.clear_button.on_click(lambda _b: self.clear())
        self.random_button.on_click(lambda _b: self.randomize())
        self.place_button.on_click(lambda _b: self.place_pattern(self.pattern_menu.value))
        self.load_button.on_click(lambda _b: self.load_rle(self.rle.value))
        self.export_button.on_click(lambda _b: self.export_rle())
        self.rule_menu.observe(self._on_rule_menu, "value")

    def _make_figure(self, board: np.ndarray, figsize) -> None:
        """The board above, the population below; the mouse draws on the board."""
        fig = StaticFigure(figsize=figsize, dpi=100)
        self._ax_board, self._ax_pop = fig.subplots(2, 1, gridspec_kw={"height_ratios": [4, 1]})
        self._image, self._cell_lines = _draw_board(self._ax_board, board, animated=True)
        self._pop_line, = self._ax_pop.plot([0], [int(board.sum())], color=POP_COLOR, lw=1.4,
                                            animated=True)
        self._ax_pop.set_xlabel("generation")
        self._ax_pop.set_ylabel("population")
        self._ax_pop.grid(True, alpha=0.3)
        self._ax_board.set_title("click or drag to toggle cells", fontsize=9, color="0.35")
        fig.subplots_adjust(left=0.1, right=0.97, top=0.95, bottom=0.09, hspace=0.18)
        self.figure = fig
        self._frames = BlitCanvas(fig, self._animated)
        self.canvas = self._frames.canvas
        self.canvas.add_class("anima-life-canvas")
        self.canvas.mpl_connect("button_press_event", self._on_press)
        self.canvas.mpl_connect("motion_notify_event", self._on_motion)
        self.canvas.mpl_connect("button_release_event", self._on_release)

    # -- what is shown ---------------------------------------------------------------------------
    @property
    def board(self) -> np.ndarray:
        """The generation shown (``state.board``)."""
        return self.state.board

    @property
    def rule(self) -> Rule:
        """The rule of the generation shown (``state.rule``)."""
        return self.state.rule

    @property
    def generation(self) -> int:
        return self.state.generation

    @property
    def populations(self) -> list[int]:
        """Live cells of every generation since the last Clear/Random/pattern (a copy)."""
        return list(self.state.populations)

    # -- the core call and the view --------------------------------------------------------------
    def compute(self) -> LifeState:
        """Parse the typed rule and run the pending generations (none for an edit or a
        control change) from the board to start from: the shown one, or the one just drawn,
        set, placed or loaded. Raises ValueError on a refused rule."""
        rule = parse_rule(self.rule_text.value)
        boundary = self.boundary.value
        edit, shown = self._edit, self.state
        start = shown.board if edit.board is None else edit.board
        if edit.keep_history:
            generation, earlier = shown.generation, shown.populations[:-1]
        else:
            generation, earlier = 0, ()
        if edit.generations:
            board, counts = run(start, edit.generations, rule, boundary, population=True)
            counted = counts.tolist()
        else:  # an edit or a control change: nothing to step
            board, counted = start, [int(start.sum())]
        return LifeState(board, rule, boundary, generation + edit.generations, (*earlier, *counted))

    def show(self, state: LifeState) -> None:
        """Write the status line and the menu's name of the rule; blit the cells and the
        population line (or redraw the whole figure when the population axes must grow)."""
        self.status.value = (f"generation <b>{state.generation}</b> · population "
                             f"<b>{state.populations[-1]}</b> · rule {state.rule} · boundary "
                             f"{state.boundary}")
        name = _rule_name(state.rule)
        if self.rule_menu.value != name:
            self._naming_rule = True
            try:
                self.rule_menu.value = name
            finally:
                self._naming_rule = False
        self._image.set_data(state.board.astype(np.uint8))
        populations = state.populations
        x = np.arange(len(populations)) + (state.generation - len(populations) + 1)
        self._pop_line.set_data(x, populations)
        top = max(populations)
        xlo, xhi = self._ax_pop.get_xlim()
        _ylo, yhi = self._ax_pop.get_ylim()
        if x[-1] > xhi or x[0] < xlo or top > yhi or not self._frames.has_background:
            self._ax_pop.set_xlim(x[0], max(x[0] + 50, x[0] + 1.5 * (x[-1] - x[0])))
            self._ax_pop.set_ylim(0, max(10, 1.4 * top))
            self._frames.full_redraw()
        else:
            self._frames.update(diff=False)  # whole frames: playback sends one per generation

    def _update_with(self, edit: _Edit) -> None:
        """Compute and show from ``edit`` (a refused one leaves the state and shows why)."""
        self._edit = edit
        try:
            self.update()
        finally:
            self._edit = _Edit()

    def _animated(self):
        return [a for a in (self._image, self._cell_lines, self._pop_line) if a is not None]

    # -- the automaton -------------------------------------------------------------------------
    def advance(self, generations: int = 1) -> None:
        """Run ``generations`` steps with the current rule and boundary, then redraw."""
        self._update_with(_Edit(generations=int(generations)))

    def play(self) -> None:
        """Start the kernel timer (a frame every 1/20 s at most)."""
        if self.playing:
            return
        self.playing = True
        self._schedule()

    def pause(self) -> None:
        self.playing = False
        if self._handle is not None:
            self._handle.cancel()
            self._handle = None

    def frame_plan(self) -> tuple[float, int]:
        """(seconds between frames, generations per frame) for the current speed."""
        rate = float(self.speed.value)
        per_frame = max(1, math.ceil(rate / MAX_FPS))
        return per_frame / rate, per_frame

    def _schedule(self) -> None:
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            try:
                loop = asyncio.get_event_loop()
            except RuntimeError:  # no loop (plain Python): tests call _tick themselves
                return
        self._handle = loop.call_later(self.frame_plan()[0], self._tick)

    def _tick(self) -> None:
        """One frame of play: advance (compute -> show), then the next frame, unless refused."""
        self._handle = None
        if not self.playing:
            return
        self.advance(self.frame_plan()[1])
        if self.message.level == "error":
            self.pause()
            return
        self._schedule()

    # -- edits ----------------------------------------------------------------------------------
    def set_board(self, board, keep_history: bool = False) -> None:
        """Show a new board of the same size (generation 0 unless ``keep_history``)."""
        board = check_board(board)
        if board.shape != self.board.shape:
            raise ValueError(f"the board is {self.board.shape[0]} x {self.board.shape[1]}; got a "
                             f"{board.shape[0]} x {board.shape[1]} one (make a new LifeBoard to change its size)")
        self._update_with(_Edit(board, keep_history=keep_history))

    def toggle(self, row: int, col: int, value: bool | None = None) -> None:
        """Flip cell (row, col), or set it to ``value``."""
        board = self.board.copy()
        board[row, col] = (not board[row, col]) if value is None else bool(value)
        self.set_board(board, keep_history=True)

    def clear(self) -> None:
        self.pause()
        self.set_board(np.zeros_like(self.board))

    def randomize(self, density: float = 0.3) -> None:
        self.set_board(self._rng.random(self.board.shape) < density)

    def place_pattern(self, name: str) -> None:
        """Clear the board and put library pattern ``name`` in the middle."""
        board = None
        with self.message.catching():
            board = place(pattern(name), self.board.shape)
        if board is not None:
            self.set_board(board)

    def load_rle(self, text: str) -> None:
        """Put the pattern of an RLE text in the middle of a cleared board (and its rule)."""
        loaded = None
        with self.message.catching():
            cells, info = parse_rle(text, metadata=True)
            loaded = place(cells, self.board.shape), info["rule"]
        if loaded is not None:
            board, rule = loaded
            if rule is not None:
                self.rule_text.value = str(rule)
            self.set_board(board)

    def export_rle(self) -> str:
        """Write the board as RLE into the text box (and return it)."""
        text = to_rle(self.board, self.rule, comments=[f"generation {self.generation}"])
        self.rle.value = text
        return text

    def _on_rule_menu(self, change) -> None:
        """A name picked from the menu writes its rule into the text box (which recomputes)."""
        if change["new"] != "custom" and not self._naming_rule:
            self.rule_text.value = RULES[change["new"]]

    # -- mouse ------------------------------------------------------------------------------------
    def _cell(self, event) -> tuple[int, int] | None:
        if event.inaxes is not self._ax_board or event.xdata is None:
            return None
        row, col = int(round(event.ydata)), int(round(event.xdata))
        h, w = self.board.shape
        return (row, col) if 0 <= row < h and 0 <= col < w else None

    def _on_press(self, event) -> None:
        cell = self._cell(event)
        if cell is None:
            return
        self._paint = not self.board[cell]
        self._last_cell = cell
        self.toggle(*cell, value=self._paint)

    def _on_motion(self, event) -> None:
        if self._paint is None:
            return
        cell = self._cell(event)
        if cell is None or self._last_cell is None or cell == self._last_cell:
            return
        # paint every cell on the straight line from the last one (mouse events skip cells)
        (r0, c0), (r1, c1) = self._last_cell, cell
        n = max(abs(r1 - r0), abs(c1 - c0))
        rows = np.rint(np.linspace(r0, r1, n + 1)).astype(int)
        cols = np.rint(np.linspace(c0, c1, n + 1)).astype(int)
        self._last_cell = cell
        if (self.board[rows, cols] != self._paint).any():
            board = self.board.copy()
            board[rows, cols] = self._paint
            self.set_board(board, keep_history=True)

    def _on_release(self, _event) -> None:
        self._paint = None


def show_life(board=None, **kwargs) -> LifeBoard:
    """One call: a :class:`LifeBoard` (display it as the cell's last value)."""
    return LifeBoard(board, **kwargs)


# -- static figures -------------------------------------------------------------------------------
def board_figure(boards, titles=None, figsize=None, crop: bool = False) -> StaticFigure:
    """One or several boards side by side (live cells dark); ``crop`` trims empty margins."""
    boards = [boards] if isinstance(boards, np.ndarray) and boards.ndim == 2 else list(boards)
    titles = list(titles) if titles is not None else [""] * len(boards)
    n = len(boards)
    if len(titles) != n:
        raise ValueError(f"`titles` must hold one title per board ({n}); got {len(titles)}")
    fig = StaticFigure(figsize=figsize or (2.6 * n, 2.8), dpi=100)
    axes = fig.subplots(1, n, squeeze=False)[0]
    for ax, b, title in zip(axes, boards, titles, strict=True):
        b = check_board(b)
        if crop and b.any():
            rows, cols = np.flatnonzero(b.any(1)), np.flatnonzero(b.any(0))
            b = b[max(rows[0] - 2, 0):rows[-1] + 3, max(cols[0] - 2, 0):cols[-1] + 3]
        _draw_board(ax, b)
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


def population_figure(population, settled: int | None = None, title: str = "", figsize=(7.2, 2.8)) -> StaticFigure:
    """Population against generation, with the generation where it settled marked."""
    pop = np.asarray(population)
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax = fig.add_subplot()
    ax.plot(np.arange(pop.size), pop, color=POP_COLOR, lw=1.2)
    if settled is not None:
        ax.axvline(settled, color="0.3", ls="--", lw=1)
        ax.annotate(f"settles at {settled}: {int(pop[settled])} cells", (settled, pop[settled]),
                    xytext=(-10, 18), textcoords="offset points", ha="right", fontsize=9)
    ax.set_xlabel("generation")
    ax.set_ylabel("live cells")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


# -- the 3D cloud automaton -----------------------------------------------------------------------
def cloud_points(grid: np.ndarray, name: str, threshold: float = 0.03, spacing: float = 0.1,
                 size: float = 0.16, scale: float | None = None) -> p3.Points:
    """A pythreejs point cloud of the voxels above ``threshold``: white where dense, grey where thin."""
    p, values = voxel_points(grid, threshold, spacing)
    top = scale or max(float(values.max()) if values.size else 1.0, 1e-9)
    shade = np.clip(values / top, 0.0, 1.0)
    colours = np.column_stack([0.55 + 0.45 * shade, 0.6 + 0.4 * shade, 0.68 + 0.32 * shade])
    if p.shape[0] == 0:  # an empty frame: one point of size 0 keeps the geometry valid
        p, colours, size = np.zeros((1, 3)), np.ones((1, 3)), 0.0
    geometry = p3.BufferGeometry(attributes={
        "position": p3.BufferAttribute(float32_array("position", p, ndim=2, last_axis=3)),
        "color": p3.BufferAttribute(float32_array("color", colours, ndim=2, last_axis=3)),
    })
    material = p3.PointsMaterial(size=size, vertexColors="VertexColors", sizeAttenuation=True,
                                 transparent=True, opacity=1.0, depthWrite=False)
    return p3.Points(geometry=geometry, material=material, name=name)


class CloudView(ClipView):
    """Frames of the cloud automaton as point clouds, played as an animation in the browser.

    A :class:`~widgets.base.lab.ClipView` with no controls: :meth:`compute` schedules the
    frames (one opacity track per frame, switching the frames on in turn) and the player
    ships them once.

    Parameters
    ----------
    frames : ndarray, shape (k, nx, ny, nz)
        Cloud density at k moments (:func:`sandbox.automata.clouds.cloud_run`).
    seconds_per_frame : float, optional
    threshold, spacing : float, optional
        Voxels thinner than ``threshold`` are not drawn; ``spacing`` is the voxel size in
        scene units.

    Attributes
    ----------
    viewer : Viewer3D
    clouds : list of pythreejs.Points
        One point cloud per frame, named ``cloud-<i>``.
    player : ClipPlayer
        Plays the opacity tracks with "step" interpolation (a frame shows whole, never
        blended with the next), looping.
    state : dict
        ``t`` (k + 1,) key times (s), ``opacity`` (k, k + 1) each frame's opacity at those
        times, ``duration`` (s).

    Taught in: chapters/12_cellular_automata.ipynb
    """

    def __init__(self, frames: np.ndarray, seconds_per_frame: float = 0.6, threshold: float = 0.03,
                 spacing: float = 0.1, width: int = 680, height: int = 380) -> None:
        frames = np.asarray(frames, dtype=float)
        if frames.ndim != 4 or frames.shape[0] < 2:
            raise ValueError(f"`frames` must have shape (k >= 2, nx, ny, nz); got {frames.shape}")
        seconds_per_frame = check_positive("seconds_per_frame", seconds_per_frame)
        super().__init__()
        self.seconds_per_frame = seconds_per_frame
        _k, nx, ny, nz = frames.shape
        top = float(frames.max()) or 1.0
        viewer = Viewer3D(width, height, camera_position=(nx * spacing * 0.75, ny * spacing * 1.1,
                                                          nz * spacing * 0.95),
                          target=(0.0, ny * spacing * 0.55, 0.0), grid_size=max(nx, nz) * spacing,
                          background=POWDER_BLUE, axes_size=0)
        self.clouds = [viewer.add(cloud_points(f, f"cloud-{i}", threshold, spacing, scale=top))
                       for i, f in enumerate(frames)]
        self._start_clip(viewer, [], interpolation="step", css_class="anima-cloud-view")

    def compute(self) -> dict:
        """Frame i at full opacity from ``t[i]`` to ``t[i + 1]`` and hidden otherwise; the
        last frame holds at the end."""
        k = len(self.clouds)
        t = np.arange(k + 1) * self.seconds_per_frame
        opacity = np.eye(k, k + 1)
        opacity[-1, -1] = 1.0
        return {"t": t, "opacity": opacity, "duration": float(t[-1])}

    def tracks(self, state: dict) -> dict:
        return {cloud: {"opacity": (state["t"], row)}
                for cloud, row in zip(self.clouds, state["opacity"], strict=True)}

