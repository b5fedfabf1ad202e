"""Views of L-systems: each derivation step drawn in 2D, and a plant lab in 3D.

:func:`derivation_figure` draws the strings of a derivation side by side with the turtle
(:func:`sandbox.lsystems.interpretation.turtle`), the non-terminals written where they will grow, as in
Figure 17.27 of the chapter. :func:`plant_objects` turns a 3D turtle drawing into pythreejs
objects: the branches as one ``LineSegments`` coloured from trunk to twig, the leaves as
one mesh of small leaf-shaped quads oriented by the turtle's frame. :class:`PlantLab` is the
editor: axiom, productions, angle, steps and seed typed in, the plant redrawn, a malformed
grammar explained in one line; every derivation step becomes a younger plant, and growth
plays in the browser through :class:`~widgets.base.playback.ClipPlayer` (scale tracks: each
step appears, swells and hands over to the next).
"""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import pythreejs as p3
from matplotlib.collections import LineCollection

from sandbox.lsystems import EXAMPLES, LSystem, TurtleDrawing, parse_stages, turtle

from .base.controls import slider
from .base.convert import float32_array
from .base.lab import Lab
from .base.playback import ClipPlayer
from .base.static_figure import StaticFigure
from .base.style import BARK_BROWN, LEAF_GREEN, MINT, MIST, RUST
from .base.viewer import Viewer3D

__all__ = ["PlantLab", "derivation_figure", "plant_objects", "show_plant"]

TRUNK, TWIG, LEAF, MARK = np.array([0.42, 0.26, 0.15]), np.array([0.36, 0.56, 0.2]), LEAF_GREEN, RUST
MAX_SEGMENTS = 150_000  # what the 3D view takes comfortably (all steps together)
HIDDEN = 1e-4  # the scale of a plant that is not shown


# -- 2D: the derivation, step by step ------------------------------------------------------------
def derivation_figure(strings, angle: float, labels: bool = True, draw: str = "Ff", titles=None,
                      figsize=None) -> StaticFigure:
    """One panel per string, drawn by a 2D turtle at ``angle`` degrees, on one common scale.

    Non-terminals (symbols the turtle ignores) are written in red where they sit; leaves
    ``@`` are green circles. Each panel's title is ``titles[i]``, or by default "step i"
    and the string (shortened to fit).
    """
    strings = list(strings)
    drawings = [turtle(s, angle, degrees=True, dims=2, draw=draw, marks=labels) for s in strings]
    points = [np.zeros((1, 2))]
    for d in drawings:
        points += [d.segments.reshape(-1, 2), d.leaves, d.marks]
    allp = np.concatenate(points)
    lo, hi = allp.min(axis=0) - 0.6, allp.max(axis=0) + 0.6
    n = len(strings)
    figsize = figsize or (min(2.3 * n, 14), 3.4)
    fig = StaticFigure(figsize=figsize, dpi=100)
    axes = fig.subplots(1, n, squeeze=False)[0]
    max_title = max(8, int(figsize[0] / n * 13))  # characters of monospace that fit a panel
    width = 1.6 if max(d.segments.shape[0] for d in drawings) < 300 else 0.7
    for i, (ax, s, d) in enumerate(zip(axes, strings, drawings)):
        ax.add_collection(LineCollection(d.segments, colors=BARK_BROWN, linewidths=width))
        if len(d.leaves):
            ax.plot(d.leaves[:, 0], d.leaves[:, 1], "o", ms=7, mfc=MINT, mec=LEAF, mew=1.4)
        for (x, y), sym in zip(d.marks, d.mark_symbols):
            ax.text(x, y, sym, color=MARK, fontsize=10, fontweight="bold", ha="center", va="center")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        if titles is not None:
            ax.set_title(titles[i], fontsize=9)
        else:
            shown = s if len(s) <= max_title else s[:max_title - 1] + "\u2026"
            ax.set_title(f"step {i}\n{shown}", fontsize=8, family="monospace")
    fig.tight_layout()
    return fig


# -- 3D: pythreejs objects of a drawing --------------------------------------------------------------
def _leaf_triangles(d: TurtleDrawing, scale: float, leaf_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Two triangles per leaf, a diamond in the turtle's H-L plane: positions and normals (6k, 3)."""
    if d.leaves.shape[0] == 0:
        return np.zeros((0, 3)), np.zeros((0, 3))
    p = np.zeros((d.leaves.shape[0], 3))
    p[:, :d.leaves.shape[1]] = d.leaves
    H, L, U = d.leaf_frames[:, :, 0], d.leaf_frames[:, :, 1], d.leaf_frames[:, :, 2]
    s = (d.leaf_size * leaf_length)[:, None]
    corners = [p, p + s * (0.45 * H + 0.22 * L), p + s * H, p + s * (0.45 * H - 0.22 * L)]
    tri = np.stack([corners[0], corners[1], corners[2], corners[0], corners[2], corners[3]], axis=1)
    normals = np.repeat(U[:, None, :], 6, axis=1)
    return tri.reshape(-1, 3) * scale, normals.reshape(-1, 3)


def plant_objects(d: TurtleDrawing, name: str, scale: float = 1.0, leaf_length: float = 0.7,
                  opacity: float = 1.0) -> tuple[p3.LineSegments, p3.Mesh]:
    """Branches (``LineSegments``, vertex colours by depth) and leaves (one ``Mesh``) of a 3D drawing.

    ``scale`` multiplies all coordinates (scene units, y up); ``leaf_length`` is the leaf
    length per unit of ``@`` size.
    """
    seg = np.zeros((d.segments.shape[0], 2, 3))
    seg[..., :d.segments.shape[2]] = d.segments
    seg = seg.reshape(-1, 3) * scale
    if seg.shape[0] == 0:
        seg = np.zeros((2, 3))
        depth = np.zeros(2)
    else:
        depth = np.repeat(d.depth, 2).astype(float)
    share = depth / max(float(depth.max()), 1.0)
    colours = TRUNK + (TWIG - TRUNK) * share[:, None]
    transparent = opacity < 1.0
    branches = p3.LineSegments(
        geometry=p3.BufferGeometry(attributes={
            "position": p3.BufferAttribute(float32_array("position", seg, ndim=2, last_axis=3)),
            "color": p3.BufferAttribute(float32_array("color", colours, ndim=2, last_axis=3)),
        }),
        material=p3.LineBasicMaterial(vertexColors="VertexColors", transparent=transparent, opacity=opacity),
        name=f"{name}-branches",
    )
    tri, normals = _leaf_triangles(d, scale, leaf_length)
    if tri.shape[0] == 0:  # keep a (degenerate) mesh so every step has the same two objects
        tri, normals = np.zeros((3, 3)), np.tile([0.0, 0.0, 1.0], (3, 1))
    leaves = p3.Mesh(
        geometry=p3.BufferGeometry(attributes={
            "position": p3.BufferAttribute(float32_array("position", tri, ndim=2, last_axis=3)),
            "normal": p3.BufferAttribute(float32_array("normal", normals, ndim=2, last_axis=3)),
        }),
        material=p3.MeshStandardMaterial(color=LEAF, roughness=0.7, side="DoubleSide",
                                         transparent=transparent, opacity=opacity),
        name=f"{name}-leaves",
    )
    return branches, leaves


# -- the lab ------------------------------------------------------------------------------------
class PlantLab(Lab):
    """Type a grammar, see the plant in 3D, and play its growth step by step.

    Parameters
    ----------
    example : str, optional
        A key of :data:`sandbox.lsystems.examples.EXAMPLES` to start from.
    seed : int, optional
        Seed for stochastic grammars (the *seed* box).
    seconds_per_step : float, optional
        Duration of one derivation step in the growth animation.

    Attributes
    ----------
    axiom, productions : ipywidgets.Text, ipywidgets.Textarea
        The grammar (the notation of :mod:`sandbox.lsystems.lsystem`, one production per line, and
        ``from step k:`` lines for productions that change with age); edited text applies
        when the box loses focus.
    angle : ipywidgets.FloatSlider
        Turn angle in degrees.
    steps : ipywidgets.IntSlider
    seed : ipywidgets.IntText
    strings : list of str
        The derivation shown (axiom to step ``steps``).
    drawings : list of TurtleDrawing
    viewer : Viewer3D
    player : ClipPlayer
    message : MessageLine

    Taught in: chapters/13_lsystems.ipynb
    """

    def __init__(self, example: str = "3D bush", seed: int = 1, seconds_per_step: float = 1.0,
                 width: int = 680, height: int = 430) -> None:
        if example not in EXAMPLES:
            raise ValueError(f"`example` must be one of {', '.join(map(repr, EXAMPLES))}; got {example!r}")
        super().__init__()
        self.seconds_per_step = float(seconds_per_step)
        self._version = 0
        self._holding = False
        self.strings: list[str] = []
        self.drawings: list[TurtleDrawing] = []
        self._objects: list = []
        self.player: ClipPlayer | None = None
        self.examples = ipw.Dropdown(options=list(EXAMPLES), value=example, description="example",
                                     layout=ipw.Layout(width="300px"))
        self.axiom = ipw.Text(description="axiom", continuous_update=False, layout=ipw.Layout(width="300px"))
        self.productions = ipw.Textarea(description="rules", continuous_update=False,
                                        layout=ipw.Layout(width="640px", height="96px"))
        self.angle = slider("angle (°)", 0.0, 0.0, 180.0, 0.5, continuous=False, width="330px",
                            label_width="")
        self.steps = slider("steps", 0, 0, 10, 1, continuous=False, width="280px", label_width="")
        self.seed = ipw.IntText(value=int(seed), description="seed", layout=ipw.Layout(width="160px"))
        self.info = ipw.HTML()
        for w, cls in ((self.axiom, "axiom"), (self.productions, "rules"), (self.angle, "angle"),
                       (self.steps, "steps"), (self.seed, "seed"), (self.info, "info")):
            w.add_class(f"anima-plant-{cls}")

        self.viewer = Viewer3D(width, height, camera_position=(2.6, 1.9, 3.0), target=(0.0, 1.05, 0.0),
                               grid_size=4.0, grid_divisions=8, axes_size=0.0, background=MIST)
        self._load_example(example, rebuild=False)
        self.examples.observe(lambda c: self._load_example(c["new"]), "value")
        self._start(lambda: [self.player.widget, self.info],
                    [[self.examples, self.axiom], [self.productions],
                     [self.angle, self.steps, self.seed]],
                    watch=[self.axiom, self.productions, self.angle, self.steps, self.seed],
                    throttle=0.0, css_class="anima-plant-lab")

    # -- editing -------------------------------------------------------------------------------
    def _load_example(self, name: str, rebuild: bool = True) -> None:
        spec = EXAMPLES[name]
        def lines(productions):
            if isinstance(productions, dict):
                return [f"{k} -> {v}" for k, v in productions.items()]
            return list(productions)

        text = lines(spec["productions"])
        for step, later in sorted((spec.get("stages") or {}).items()):
            text += [f"from step {step}:"] + lines(later)
        self._holding = True
        try:
            self.axiom.value = spec["axiom"]
            self.productions.value = "\n".join(text)
            self.angle.value = float(spec["angle"])
            self.steps.value = int(spec["steps"])
        finally:
            self._holding = False
        if rebuild:
            self.update()

    def lsystem(self) -> LSystem:
        """The grammar in the text boxes (raises ValueError on a malformed one)."""
        base, stages = parse_stages(self.productions.value)
        return LSystem(self.axiom.value, base, stages=stages, max_length=2_000_000)

    def compute(self) -> tuple[list[str], list[TurtleDrawing]]:
        """Derive the grammar in the boxes and draw every step (raises ValueError on bad
        input or a plant too big for the view); returns ``(strings, drawings)``."""
        system = self.lsystem()
        rng = np.random.default_rng(int(self.seed.value))
        strings = system.derivation(int(self.steps.value), rng=rng)
        drawings = [turtle(s, self.angle.value, degrees=True, dims=3) for s in strings]
        total = sum(d.segments.shape[0] for d in drawings)
        if total > MAX_SEGMENTS:
            raise ValueError(f"{len(strings) - 1} steps draw {total:,} segments, more than the 3D view's "
                             f"{MAX_SEGMENTS:,}; lower `steps`")
        return strings, drawings

    def show(self, state: tuple[list[str], list[TurtleDrawing]]) -> None:
        """Put the plants of every step in the scene and play their growth (grown plant first)."""
        strings, drawings = state
        final = drawings[-1]
        extent = np.concatenate([final.segments.reshape(-1, 3), final.leaves, np.zeros((1, 3))])
        size = float(np.max(extent.max(axis=0) - extent.min(axis=0)))
        scale = 2.2 / size if size > 0 else 1.0
        self._version += 1
        objects = []
        for k, d in enumerate(drawings):
            pair = plant_objects(d, f"plant{self._version}-step{k}", scale)
            if k < len(drawings) - 1:  # until the clip runs, only the grown plant shows
                for obj in pair:
                    obj.scale = (HIDDEN,) * 3
            objects.append(pair)
        for pair in self._objects:
            for obj in pair:
                self.viewer.remove(obj)
        for pair in objects:
            for obj in pair:
                self.viewer.add(obj)
        self._objects = objects
        self.strings, self.drawings = strings, drawings
        self.info.value = (f"{len(strings) - 1} steps · {len(strings[-1]):,} symbols · "
                           f"{final.segments.shape[0]:,} branches · {final.leaves.shape[0]:,} leaves")
        if self.player is None:
            self.player = ClipPlayer(self.viewer, self._tracks(), loop=True)
        else:
            self.player.set_tracks(self._tracks())
        self.player.seek(self.player.duration * 0.999)  # show the grown plant first

    def update(self) -> None:
        """Rebuild from the boxes; a malformed grammar becomes a message and the plant stays."""
        if not self._holding:
            super().update()

    def _tracks(self) -> dict:
        """Scale keys per object: step k shows during [k T, (k + 1) T) (the last one to the end),
        growing from 88 % to full size meanwhile, and is shrunk to nothing otherwise (hiding
        by scale keeps the materials opaque, so hidden plants cannot mask the visible one in
        the depth buffer). T = ``seconds_per_step``; steps that draw nothing are skipped."""
        shown = [k for k, d in enumerate(self.drawings) if d.segments.shape[0] or d.leaves.shape[0]]
        shown = shown or [len(self.drawings) - 1]
        T = self.seconds_per_step
        eps = 0.02 * T
        duration = len(shown) * T
        out = {}
        for k, pair in enumerate(self._objects):
            if k not in shown:
                times, size = np.array([0.0, duration]), np.full(2, HIDDEN)
            else:
                slot = shown.index(k)
                start, end = slot * T, (slot + 1) * T
                last = slot == len(shown) - 1
                times = np.array(sorted({0.0, max(start - eps, 0.0), start, end - eps, end, duration}))
                grow = np.clip((times - start) / (end - eps - start), 0.0, 1.0)
                visible = (times >= start) & ((times <= end - eps) | last)
                size = np.where(visible, 0.88 + 0.12 * grow, HIDDEN)
            for obj in pair:
                out[obj] = {"scale": (times, np.repeat(size[:, None], 3, axis=1))}
        return out

def show_plant(example: str = "3D bush", **kwargs) -> PlantLab:
    """One call: a :class:`PlantLab` (display it as the cell's last value)."""
    return PlantLab(example, **kwargs)
