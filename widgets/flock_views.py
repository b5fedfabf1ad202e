"""Views of a flock: boids as small cones in 3D, sliders for the urges, plots of order.

The flock is computed by :mod:`sandbox.flocking` into a :class:`~sandbox.flocking.FlockClip`
(positions and scalar-first heading quaternions per frame); this module only turns the clip
into bone tracks and plays them.

How the motion reaches the browser: the flock is **one** skinned mesh, not a mesh per boid.
Every boid is a five-vertex pyramid (a "cone") bound wholly to a bone of its own, and the
clip's positions and heading quaternions become one position and one quaternion keyframe
track per bone, shipped once and played by a :class:`widgets.base.playback.ClipPlayer`. The
browser's AnimationMixer interpolates the bones at the display's rate and the GPU places the
pyramids (skinning, as in chapter 07, with one bone per boid): one draw call per frame and no
kernel round trip per frame. Why, and the frame rates measured against streaming every frame
from the kernel: docs/design-notes/flocking.md and ``benchmarks/bench_browser_fps.py``.

Conventions: y up, scene units, quaternions scalar-first ``[s, x, y, z]`` from the core;
the cones' local forward axis is +x and their local up +y (pass ``forward=(1, 0, 0),
body_up=(0, 1, 0)`` to :meth:`sandbox.flocking.flock.Flock.run`, as the views here do).

Taught in: chapters/14_flocking.ipynb
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt
import pythreejs as p3

from sandbox.checks import as_finite_array, check_positive, check_rng
from sandbox.flocking import FlockClip, SphereObstacle, obstacle_course, turnback

from .base.controls import slider
from .base.convert import float32_array
from .base.lab import ClipView, Lab
from .base.playback import ClipPlayer
from .base.static_figure import StaticFigure
from .base.style import BRICK, CARAMEL, CHARCOAL, DENIM, WHITE
from .base.view_parts import FigureImage, caption
from .base.viewer import Viewer3D, label_sprite, make_mesh

__all__ = [
    "FORWARD", "BODY_UP", "PRIORITY_PRESETS", "FlockLab", "TurnbackComparison", "cone_geometry",
    "flock_metrics_figure", "flock_tracks", "skinned_flock", "urges_figure",
]

#: The cones' local axes, to pass to Flock.run / quat_from_heading.
FORWARD = (1.0, 0.0, 0.0)
BODY_UP = (0.0, 1.0, 0.0)

#: Priority orders offered by the lab (most important first; unnamed urges follow).
PRIORITY_PRESETS = {
    "avoid, separate, align, cohere, migrate": (
        "avoidance", "separation", "alignment", "cohesion", "migration"),
    "migrate first (reckless)": ("migration", "cohesion", "alignment", "separation", "avoidance"),
    "flock first, avoid last": ("separation", "alignment", "cohesion", "migration", "avoidance"),
}

_WEIGHTED = ("avoidance", "separation", "alignment", "cohesion", "migration")
_CONE_FACES = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1], [1, 3, 2], [1, 4, 3]])


def _cone_local(length: float, radius: float) -> np.ndarray:
    """Vertices (5, 3) of a flattened pyramid: tip along +x, base in the y-z plane."""
    back = -0.4 * length
    return np.array([[0.6 * length, 0.0, 0.0], [back, 0.35 * radius, 0.0],
                     [back, 0.0, radius], [back, -0.35 * radius, 0.0], [back, 0.0, -radius]])


def cone_geometry(n: int, length: float = 0.5, radius: float = 0.15,
                  colors: npt.ArrayLike | None = None) -> p3.BufferGeometry:
    """An indexed geometry of n pyramids (5 vertices, 6 triangles each), each bound to a bone.

    Every pyramid sits in its bone's frame: tip ``0.6 length`` along local +x, a flattened
    base ``0.4 length`` behind the centre. Vertex ``5 i + k`` is vertex k of boid i and
    has ``skinIndex`` (i, 0, 0, 0) and ``skinWeight`` (1, 0, 0, 0): a bone at the boid's
    position, turned by its heading quaternion, places it (rigid skinning).
    ``colors`` (n, 3) in [0, 1] gives each boid a colour (a vertex-colour attribute).
    """
    n = int(check_positive("n", n))
    local = _cone_local(check_positive("length", length), check_positive("radius", radius))
    faces = (_CONE_FACES[None] + 5 * np.arange(n)[:, None, None]).reshape(-1)
    index = faces.astype(np.uint16 if 5 * n < 65536 else np.uint32)
    skin_index = np.zeros((5 * n, 4), np.float32)
    skin_index[:, 0] = np.repeat(np.arange(n), 5)
    skin_weight = np.zeros((5 * n, 4), np.float32)
    skin_weight[:, 0] = 1.0
    attributes = {"position": p3.BufferAttribute(np.tile(local, (n, 1)).astype(np.float32)),
                  "skinIndex": p3.BufferAttribute(skin_index),
                  "skinWeight": p3.BufferAttribute(skin_weight)}
    if colors is not None:
        c = float32_array("colors", colors, ndim=2, last_axis=3)
        if c.shape[0] != n:
            raise ValueError(f"`colors` must have one row per boid ({n}); got {c.shape[0]}")
        attributes["color"] = p3.BufferAttribute(np.repeat(c, 5, axis=0))
    return p3.BufferGeometry(index=p3.BufferAttribute(index), attributes=attributes)


def skinned_flock(name: str, n: int, length: float = 0.5, radius: float = 0.15,
                  color: str = DENIM,
                  colors: npt.ArrayLike | None = None) -> tuple[p3.SkinnedMesh, list[p3.Bone]]:
    """A flock of n pyramids as one skinned mesh, and its n bones (``"<name>-<i>"``).

    The bones start at the origin with no turn, which makes the bind pose the pyramids'
    local frame; add the mesh with :meth:`Viewer3D.add` and the bones with
    :meth:`Viewer3D.add_group`, then animate the bones (:func:`flock_tracks`).
    """
    bones = [p3.Bone(name=f"{name}-{i}") for i in range(int(check_positive("n", n)))]
    material = p3.MeshPhongMaterial(color=WHITE if colors is not None else color,
                                    flatShading=True, side="DoubleSide", shininess=20,
                                    skinning=True,
                                    vertexColors="VertexColors" if colors is not None
                                    else "NoColors")
    # the bones carry the pyramids anywhere: a bounding sphere of the bind pose would cull them
    mesh = p3.SkinnedMesh(cone_geometry(n, length, radius, colors), material, name=name,
                          frustumCulled=False)
    mesh.skeleton = p3.Skeleton(bones=bones)
    return mesh, bones


def flock_tracks(bones: Sequence[p3.Bone], clip: FlockClip,
                 offset: npt.ArrayLike = (0.0, 0.0, 0.0)) -> dict:
    """ClipPlayer tracks moving bone i along boid i of ``clip`` (shifted by ``offset``)."""
    n = clip.positions.shape[1]
    if len(bones) != n:
        raise ValueError(f"`bones` must have one bone per boid of the clip ({n}); "
                         f"got {len(bones)}")
    shift = as_finite_array("offset", offset, ndim=1, last_axis=3)
    return {bone: {"position": (clip.t, clip.positions[:, i] + shift),
                   "quaternion": (clip.t, clip.quaternions[:, i])}
            for i, bone in enumerate(bones)}


def flock_metrics_figure(clips: dict[str, FlockClip], width: float = 7.6) -> StaticFigure:
    """Order parameter and nearest-neighbour distances over time, one line per clip."""
    fig = StaticFigure(figsize=(width, 2.6), dpi=96)
    ax_order, ax_near = fig.subplots(1, 2)
    for label, clip in clips.items():
        line, = ax_order.plot(clip.t, clip.order, label=label)
        ax_near.plot(clip.t, clip.nearest_mean, color=line.get_color(), label=f"{label}: mean")
        ax_near.plot(clip.t, clip.nearest_min, color=line.get_color(), ls="--",
                     label=f"{label}: min")
    ax_order.set(xlabel="t (s)", ylabel="order |mean v̂|", ylim=(0, 1.05),
                 title="alignment (order parameter)")
    ax_near.set(xlabel="t (s)", ylabel="distance", title="nearest neighbour (— mean, -- min)")
    ax_near.set_ylim(bottom=0)
    if len(clips) > 1:
        ax_order.legend(fontsize=8)
    for ax in (ax_order, ax_near):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def urges_figure(p: npt.ArrayLike, desired: dict[str, np.ndarray], v: npt.ArrayLike | None = None,
                 width: float = 7.6) -> StaticFigure:
    """Top view (x right, z down the page) of each urge's desired velocities, one panel each.

    ``desired`` is what :meth:`sandbox.flocking.flock.Flock.desired_velocities` returns; the change
    each urge asks for, desired minus current velocity ``v``, is drawn as an arrow from each
    boid.
    """
    p = as_finite_array("p", p, ndim=2, last_axis=3)
    names = list(desired)
    if not names:
        raise ValueError("`desired` must hold at least one urge; got none")
    cols = min(len(names), 4)
    rows = -(-len(names) // cols)
    fig = StaticFigure(figsize=(width, 2.2 * rows + 0.3), dpi=96)
    axes = np.atleast_1d(fig.subplots(rows, cols, sharex=True, sharey=True)).ravel()
    v0 = np.zeros_like(p) if v is None else as_finite_array("v", v, ndim=2, last_axis=3)
    for ax, name in zip(axes, names, strict=False):  # spare axes are hidden below
        dv = np.asarray(desired[name]) - v0
        ax.scatter(p[:, 0], p[:, 2], s=6, color=CHARCOAL)
        ax.quiver(p[:, 0], p[:, 2], dv[:, 0], dv[:, 2], angles="xy", scale_units="xy",
                  scale=2.0, width=0.006, color=BRICK)
        ax.set_title(name, fontsize=9)
        ax.set_aspect("equal")
        ax.invert_yaxis()
    for ax in axes[len(names):]:
        ax.set_visible(False)
    fig.suptitle("desired minus current velocity, per urge (top view, x across, z down)",
                 fontsize=9)
    fig.tight_layout()
    return fig


def _obstacle_meshes(obstacles: Sequence[Any], prefix: str) -> list[p3.Mesh]:
    return [make_mesh("sphere", f"{prefix}{k}", ob.radius, color=CARAMEL,
                      position=tuple(ob.center), opacity=0.35)
            for k, ob in enumerate(obstacles) if isinstance(ob, SphereObstacle)]


class FlockLab(Lab):
    """The obstacle course of :func:`sandbox.flocking.obstacle_course` with its urges on sliders.

    Change weights, the acceleration budget, the combiner or the priority order, press
    **Recompute** (a progress bar follows the core's run), then Play. Below the scene, the
    order parameter and nearest-neighbour distances of the run.

    Parameters
    ----------
    rng : numpy.random.Generator or int
        The flock's randomness: an integer seed starts every Recompute from the same flock
        (only the controls change the run); a Generator draws a new flock each time.
    n : int, optional
        Boids.
    steps : int, optional
        Simulation steps of ``dt`` seconds; every ``record_every``-th is a frame.
    dt : float, optional
    record_every : int, optional

    Attributes
    ----------
    clip : FlockClip
        What the scene plays (also ``state[0]``).
    cones : pythreejs.SkinnedMesh
        The flock, one bone per boid (:func:`skinned_flock`).
    bones : list of pythreejs.Bone
    viewer, player (a ClipPlayer), message, figure, recompute_button, progress
    """

    #: Cone length and radius (scene units).
    CONE = (0.6, 0.18)

    def __init__(self, rng: np.random.Generator | int, n: int = 300, steps: int = 240,
                 dt: float = 1 / 30, record_every: int = 1) -> None:
        super().__init__()
        check_rng("rng", rng)
        self.rng, self.steps, self.dt, self.record_every = rng, steps, dt, record_every
        self.viewer = Viewer3D(720, 380, camera_position=(-3.0, 12.0, 27.0),
                               target=(-3.0, 2.5, 0.0), grid_size=40, grid_divisions=20,
                               axes_size=0, antialias=False)  # see Viewer3D: dense scene
        self.viewer.controls.enableKeys = False  # arrow keys move the sliders, not the camera
        self._make_controls(n)
        self.cones: p3.SkinnedMesh | None = None
        self.bones: list[p3.Bone] = []
        self._generation = 0
        self.clip: FlockClip | None = None
        self.figure: FigureImage | None = None
        self.player: ClipPlayer | None = None
        obstacles = obstacle_course(0, 1).params.obstacles
        for mesh in _obstacle_meshes(obstacles, "obstacle"):
            self.viewer.add(mesh)
        self._start(lambda: [self.viewer.widget, self.player.controls],
                    [*self.sliders.values(), self.budget, self.count, [self.combine],
                     [self.priority]], recompute="button",
                    below=lambda: [self.summary, self.figure.widget], css_class="anima-flock-lab")

    def _make_controls(self, n: int) -> None:
        """The weight, budget and size sliders, the combiner and priorities."""
        size = dict(width="340px", label_width="90px")
        self.sliders = {}
        defaults = {"avoidance": 1.0, "separation": 1.0, "alignment": 1.0, "cohesion": 0.5,
                    "migration": 0.6}
        for name in _WEIGHTED:
            self.sliders[name] = slider(name, defaults[name], 0.0, 3.0, 0.1, **size,
                                        css_class=f"anima-weight-{name}")
        self.budget = slider("max_accel", 12.0, 0.5, 30.0, 0.5, **size, css_class="anima-budget")
        self.count = slider("boids", int(n), 10, 800, 10, **size, css_class="anima-count")
        self.combine = ipw.ToggleButtons(options=["allocate", "average"], value="allocate",
                                         description="combine", style={"button_width": "80px"})
        self.priority = ipw.Dropdown(options=list(PRIORITY_PRESETS),
                                     description="priorities", layout=ipw.Layout(width="420px"))
        self.summary = ipw.HTML()
        self.summary.add_class("anima-summary")

    # -- the core call -------------------------------------------------------------------------
    def overrides(self) -> dict:
        """FlockParams fields from the controls (passed to ``obstacle_course``)."""
        return dict(weights={k: s.value for k, s in self.sliders.items()},
                    max_accel=self.budget.value,
                    priorities=PRIORITY_PRESETS[self.priority.value])

    def compute(self) -> tuple[FlockClip, Sequence[Any]]:
        """Run the core with the control values: the clip and the course's obstacles."""
        flock = obstacle_course(self.rng, int(self.count.value), self.combine.value,
                                **self.overrides())
        clip = flock.run(self.steps, self.dt, self.record_every,
                         progress=self.progress_callback(self.steps),
                         forward=FORWARD, body_up=BODY_UP)
        return clip, flock.params.obstacles

    def show(self, state: tuple[FlockClip, Sequence[Any]]) -> None:
        """Ship the clip (frame 0), the summary line and the metrics figure."""
        clip, obstacles = state
        n = clip.positions.shape[1]
        if self.player is not None:
            self.player.pause()
        if len(self.bones) != n:
            # new bones need new names: the browser's mixer caches its bindings by track
            # name, and would keep moving the removed bones of the same names
            if self.cones is not None:
                self.viewer.remove(self.cones)
                self.viewer.remove(f"{self.cones.name}-bones")
            self._generation += 1
            name = f"flock{self._generation}"
            self.cones, self.bones = skinned_flock(name, n, *self.CONE)
            self.viewer.add(self.cones)
            self.viewer.add_group(f"{name}-bones", self.bones)
        tracks = flock_tracks(self.bones, clip)
        if self.player is None:
            self.player = ClipPlayer(self.viewer, tracks)
        else:
            self.player.set_tracks(tracks)
        self.clip = clip
        deepest = 0.0
        for ob in obstacles:
            d, _ = ob.signed_distance(clip.positions.reshape(-1, 3))
            deepest = max(deepest, float(-d.min()))
        self.summary.value = (
            f"<span style='font-size:13px'>{n} boids, {self.combine.value}: order at the end "
            f"<b>{clip.order[-1]:.2f}</b>, closest pair ever <b>{np.nanmin(clip.nearest_min):.2f}"
            f"</b>, deepest step into an obstacle <b>{deepest:.2f}</b></span>")
        fig = flock_metrics_figure({self.combine.value: clip})
        if self.figure is None:
            self.figure = FigureImage(fig, "anima-flock-metrics")
        else:
            self.figure.figure = fig
            self.figure.refresh()


class TurnbackComparison(ClipView):
    """Plain averaging beside allocation on :func:`sandbox.flocking.scenes.turnback`.

    The leader (red) turns back; its followers (blue) feel "follow the leader" and "keep
    migrating east" equally. Both runs share one scene, side by side (averaging on the left,
    shifted by :attr:`OFFSETS`), and one ClipPlayer, so they stay in step.

    Parameters
    ----------
    rng : numpy.random.Generator or int
        Where the followers start; both runs start from the same flock (a Generator gives
        one seed for the two).
    steps, dt, n_followers : optional

    Attributes
    ----------
    clips : dict of {"average", "allocate"}: FlockClip
    meshes : dict of the same keys: pythreejs.SkinnedMesh
    viewer, player, message
    """

    #: Where each run is drawn: its positions shifted along x (scene units).
    OFFSETS = {"average": (-10.0, 0.0, 0.0), "allocate": (10.0, 0.0, 0.0)}

    def __init__(self, rng: np.random.Generator | int, steps: int = 180, dt: float = 1 / 30,
                 n_followers: int = 12) -> None:
        super().__init__()
        check_rng("rng", rng)
        # one start for both runs: a Generator gives a seed, a seed is used as it is
        self._seed = int(rng.integers(2**32)) if isinstance(rng, np.random.Generator) else rng
        self._run = (steps, dt, n_followers)
        self.clips: dict[str, FlockClip] = {}
        self.meshes: dict[str, p3.SkinnedMesh] = {}
        self._bones: dict[str, list[p3.Bone]] = {}
        colors = np.tile([0.2, 0.4, 0.8], (n_followers + 1, 1))
        colors[0] = (0.85, 0.15, 0.1)
        labels = {"average": "plain averaging", "allocate": "allocation, leader first"}
        viewer = Viewer3D(720, 300, camera_position=(0.0, 14.0, 17.0),
                          target=(0.0, 4.0, 0.0), grid_size=48, grid_divisions=24,
                          axes_size=0, antialias=False)
        for combine in ("average", "allocate"):
            mesh, bones = skinned_flock(f"turnback-{combine}", n_followers + 1, 0.7, 0.22,
                                        colors=colors)
            self.meshes[combine] = viewer.add(mesh)
            self._bones[combine] = bones
            viewer.add_group(f"turnback-{combine}-bones", bones)
            x = self.OFFSETS[combine][0]
            viewer.add(label_sprite(f"label-{combine}", labels[combine], (x, 8.5, 0.0),
                                    height=0.7))
        self.figure: FigureImage | None = None
        self._start_clip(viewer, [], below=lambda: [caption(
            "Left, plain averaging: the followers hover, moving nowhere. Right, allocation "
            "with the leader first: they turn and follow."), self.figure.widget],
            css_class="anima-turnback")

    def compute(self) -> dict:
        """Run the scene once per combiner from the same start."""
        steps, dt, n_followers = self._run
        clips = {combine: turnback(self._seed, combine, n_followers).run(
                     steps, dt, 1, forward=FORWARD, body_up=BODY_UP)
                 for combine in ("average", "allocate")}
        return {"clips": clips, "duration": float(clips["allocate"].t[-1])}

    def tracks(self, state: dict) -> dict:
        tracks: dict = {}
        for combine, clip in state["clips"].items():
            tracks.update(flock_tracks(self._bones[combine], clip, self.OFFSETS[combine]))
        return tracks

    def redraw(self, state: dict) -> None:
        """The followers' mean speed under each combiner."""
        self.clips = state["clips"]
        fig = StaticFigure(figsize=(7.2, 2.2), dpi=96)
        ax = fig.subplots()
        for k, clip in self.clips.items():
            ax.plot(clip.t, np.linalg.norm(clip.velocities[:, 1:], axis=-1).mean(axis=1), label=k)
        ax.set(xlabel="t (s)", ylabel="mean follower speed", title="followers' speed")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        self.figure = FigureImage(fig, "anima-turnback-speed")
