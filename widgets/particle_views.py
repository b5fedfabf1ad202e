"""Views of particle systems: tens of thousands of points in 3D, emitter sliders, a scene menu.

The core (:mod:`sandbox.particles`) runs a scene into a :class:`~sandbox.particles.ParticleClip`
(float32 positions, live masks and colours per frame). This module turns every frame into a
pythreejs ``Points`` cloud of that frame's live particles (12 bytes of position and 3 of
normalised uint8 colour each) and plays them as a flipbook (:mod:`widgets.base.flipbook`): all
frames are shipped once, and a :class:`~widgets.base.playback.ClipPlayer` shows one at a time at
the display's rate, with no kernel round trip per frame. Recompute ships a new set.
Both views are :class:`~widgets.base.lab.Lab` subclasses: controls -> compute -> show ->
message line.

Point size is one value per scene (``PointsMaterial.size``, linked to a slider in the browser
with no kernel); the core's size-over-life keys are not drawn (r97's PointsMaterial has no
per-point size).

Taught in: chapters/15_particles.ipynb
"""

from __future__ import annotations

import warnings
from dataclasses import replace
from typing import Any

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from sandbox.checks import check_rng
from sandbox.particles import (
    ParticleClip,
    ParticleSystem,
    SphereCollider,
    Wind,
    figure_17_29,
    fireworks,
    fountain,
    smoke,
    tunnelled_fraction,
)

from .base.controls import slider
from .base.convert import float32_array
from .base.flipbook import PARKED, Flipbook, flipbook_duration
from .base.lab import Lab
from .base.playback import ClipPlayer
from .base.static_figure import StaticFigure
from .base.style import BRICK, CORNFLOWER, MID_GRAY, NIGHT, PAPER, SMOKE_GRAY
from .base.view_parts import FigureImage, caption
from .base.viewer import Viewer3D, make_mesh

__all__ = ["SCENES", "ParticleLab", "TunnellingDemo", "color_buffer", "frame_geometries",
           "scale_emitters"]

#: Scene menu: builder, camera position, camera target, point size, opacity.
SCENES: dict[str, dict[str, Any]] = {
    "fountain": dict(build=fountain, camera=(4.5, 3.0, 6.0), target=(0.0, 1.8, 0.0),
                     size=0.07, opacity=1.0),
    "fireworks": dict(build=fireworks, camera=(0.0, 9.0, 30.0), target=(0.0, 9.0, 0.0),
                      size=0.14, opacity=1.0),
    "smoke": dict(build=smoke, camera=(10.0, 6.0, 16.0), target=(3.0, 4.5, 0.0),
                  size=0.45, opacity=0.35),
    "Figure 17.29": dict(build=figure_17_29, camera=(1.0, 6.0, 19.0), target=(1.5, 2.0, 0.0),
                         size=0.08, opacity=1.0),
}


def scale_emitters(ps: ParticleSystem, rng: np.random.Generator | int, rate: float = 1.0,
                   speed: float = 1.0, lifetime: float = 1.0,
                   capacity: int | None = None) -> ParticleSystem:
    """A new system like ``ps``, with its top-level emitters' rate, speed and lifetime scaled.

    On-death emitters (fireworks' sparks) keep their own parameters; forces and colliders
    are shared (they are immutable). ``rng`` (a Generator or an integer seed) is the new
    system's; ``capacity`` defaults to that of ``ps``.
    """
    emitters = [replace(em, rate=em.rate * rate, speed=em.speed * speed,
                        speed_sd=em.speed_sd * speed, lifetime=em.lifetime * lifetime,
                        lifetime_sd=em.lifetime_sd * lifetime) for em in ps.emitters]
    return ParticleSystem(emitters, ps.forces, ps.colliders,
                          ps.capacity if capacity is None else capacity, rng)


def color_buffer(colors: np.ndarray) -> np.ndarray:
    """Colours (..., 3) in [0, 1] as uint8 (drawn normalised: 255 is 1.0)."""
    return np.round(np.clip(colors, 0.0, 1.0) * 255).astype(np.uint8)


def frame_geometries(clip: ParticleClip) -> list[p3.BufferGeometry]:
    """One geometry per frame of ``clip``, holding that frame's live particles only.

    Each has a float32 ``position`` (live, 3) and a normalised uint8 ``color`` (live, 3)
    attribute. A frame with no live particle holds one black point at
    :data:`widgets.base.flipbook.PARKED` (never in view).
    """
    if clip.positions is None or clip.alive is None or clip.colors is None:
        raise ValueError("`clip` must record the fields ('positions', 'alive', 'colors')")
    geometries = []
    for k in range(clip.t.shape[0]):
        live = clip.alive[k]
        if live.any():
            position = clip.positions[k][live].astype(np.float32)
            color = color_buffer(clip.colors[k][live])
        else:
            position = np.array([PARKED], np.float32)
            color = np.zeros((1, 3), np.uint8)
        geometries.append(p3.BufferGeometry(attributes={
            "position": p3.BufferAttribute(position),
            "color": p3.BufferAttribute(color, normalized=True)}))
    return geometries


def _box_edges(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])])
    pairs = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5),
             (2, 6), (3, 7)]
    return np.array([corners[i] for pair in pairs for i in pair])


class ParticleLab(Lab):
    """A scene menu, emitter sliders, Recompute with a progress bar, and a player.

    Change the sliders and press **Recompute** (a progress bar follows the core's run), or
    pick another scene (it recomputes at once); then Play. Each scene has its own viewer
    and player, made the first time it is shown; the point size slider is linked to the
    scene's material in the browser and never recomputes.

    Parameters
    ----------
    rng : numpy.random.Generator or int
        The scene's randomness: an integer seed replays the same births on every Recompute
        (only the controls change the run); a Generator draws new ones each time.
    scene : str, optional
        A key of :data:`SCENES`.
    capacity : int, optional
        Slots of the system (at most this many live particles per frame).
    steps : int, optional
        Steps of ``dt`` simulated, each one a frame (default: 4 s).
    dt : float, optional
        Step and frame time (default 1/30 s). Every frame is a geometry the browser uploads
        the first time it draws it, so more frames per second cost the first pass through
        the clip more than they smooth it (figures: docs/design-notes/flocking.md).

    Attributes
    ----------
    clip : ParticleClip
    system : ParticleSystem
        The system the clip was run from (its state at the clip's end).
    frames : list of pythreejs.Points
        The scene's clip as a flipbook: one cloud of live particles per frame.
    state : dict
        What the lab shows: ``scene``, ``clip``, ``system`` and the slider ``scales``.
    viewer, player (the scene's ClipPlayer), message, recompute_button, progress, summary

    Taught in: chapters/15_particles.ipynb
    """

    def __init__(self, rng: np.random.Generator | int, scene: str = "fountain",
                 capacity: int = 20_000, steps: int = 120, dt: float = 1 / 30) -> None:
        super().__init__()
        check_rng("rng", rng)
        if scene not in SCENES:
            raise ValueError(f"`scene` must be one of {list(SCENES)}; got {scene!r}")
        self.rng, self.steps, self.dt = rng, steps, dt
        self._make_controls(scene, capacity)
        self._views: dict[str, tuple[Viewer3D, Flipbook, Any]] = {}
        self._players: dict[str, ClipPlayer] = {}
        self.clip: ParticleClip | None = None
        self.system: ParticleSystem | None = None
        self.frames: list[p3.Points] = []
        self.viewer: Viewer3D | None = None
        self.player: ClipPlayer | None = None
        self.scene.observe(lambda _change: self._on_scene(), names="value")
        self._start(self._scene_widgets,
                    [[self.scene, self.point_size], self.rate, self.speed, self.lifetime,
                     self.capacity], recompute="button", below=[self.summary],
                    css_class="anima-particle-lab")

    def _make_controls(self, scene: str, capacity: int) -> None:
        """The scene menu, the emitter and capacity sliders, the point size and summary."""
        self.scene = ipw.Dropdown(options=list(SCENES), value=scene, description="scene",
                                  style={"description_width": "120px"})
        self.scene.add_class("anima-scene")
        size: dict[str, Any] = dict(width="360px", label_width="120px")
        self.rate = slider("emission rate ×", 1.0, 0.0, 4.0, 0.1, **size, css_class="anima-rate")
        self.speed = slider("speed ×", 1.0, 0.2, 2.0, 0.05, **size, css_class="anima-speed")
        self.lifetime = slider("lifetime ×", 1.0, 0.2, 3.0, 0.1, **size,
                               css_class="anima-lifetime")
        self.capacity = slider("capacity", int(capacity), 500, 60_000, 500, **size,
                               css_class="anima-capacity")
        self.point_size = slider("point size", SCENES[scene]["size"], 0.01, 1.0, 0.01, **size,
                                 css_class="anima-point-size")
        self.summary = ipw.HTML()
        self.summary.add_class("anima-summary")

    def _scene_widgets(self) -> list[ipw.Widget]:
        """The shown scene's viewer and player controls (the lab's first two children)."""
        assert self.viewer is not None and self.player is not None  # set by the first show
        return [self.viewer.widget, self.player.controls]

    def _view(self, name: str) -> tuple[Viewer3D, Flipbook, Any]:
        """The scene's viewer, flipbook and point-size link (made once per scene)."""
        if name in self._views:
            return self._views[name]
        spec = SCENES[name]
        viewer = Viewer3D(720, 400, camera_position=spec["camera"], target=spec["target"],
                          grid_size=24, grid_divisions=24, axes_size=0, antialias=False,
                          background=NIGHT if name == "fireworks" else PAPER)
        viewer.controls.enableKeys = False  # arrow keys move the sliders, not the camera
        self._decorate(viewer, spec["build"](0, capacity=16))
        material = p3.PointsMaterial(size=self.point_size.value, vertexColors="VertexColors",
                                     sizeAttenuation=True, transparent=spec["opacity"] < 1,
                                     opacity=spec["opacity"], depthWrite=spec["opacity"] == 1)
        link = ipw.jslink((self.point_size, "value"), (material, "size"))
        book = Flipbook(viewer, "particles",
                        lambda label, geometry: p3.Points(geometry, material, name=label))
        self._views[name] = (viewer, book, link)
        return self._views[name]

    def _ship(self, name: str, clip: ParticleClip) -> None:
        """Load the clip's frames into the scene's flipbook; the player shows frame 0."""
        viewer, book, _ = self._view(name)
        tracks = book.load(frame_geometries(clip), clip.t)
        duration = flipbook_duration(clip.t)
        if name in self._players:
            self._players[name].set_tracks(tracks, duration)
            self._players[name].seek(0.0)
        else:
            self._players[name] = ClipPlayer(viewer, tracks, duration, interpolation="step",
                                             time_step=self.dt)
        self.viewer, self.player = viewer, self._players[name]
        self.frames = book.frames[:book.shown]

    @staticmethod
    def _decorate(viewer: Viewer3D, ps: ParticleSystem) -> None:
        """Draw the scene's sphere colliders and its wind boxes that fit in the view."""
        for k, c in enumerate(c for c in ps.colliders if isinstance(c, SphereCollider)):
            viewer.add(make_mesh("sphere", f"collider{k}", c.radius, color=SMOKE_GRAY,
                                 position=tuple(c.center), opacity=0.55))
        for k, f in enumerate(f for f in ps.forces if isinstance(f, Wind)):
            lo, hi = f.box_min, f.box_max
            if np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(hi - lo < 25):
                edges = p3.BufferGeometry(attributes={"position": p3.BufferAttribute(
                    float32_array("edges", _box_edges(lo, hi)))})
                viewer.add(p3.LineSegments(edges, p3.LineBasicMaterial(color=CORNFLOWER),
                                           name=f"wind{k}"))

    def _on_scene(self) -> None:
        """Another scene: its point size, then a run (no Recompute press needed)."""
        self.point_size.value = SCENES[self.scene.value]["size"]
        self.update()

    def build_system(self) -> ParticleSystem:
        """The scene's system with the slider values (not yet run)."""
        base = SCENES[self.scene.value]["build"](0, capacity=16)  # its emitters, not its run
        return scale_emitters(base, self.rng, self.rate.value, self.speed.value,
                              self.lifetime.value, int(self.capacity.value))

    def compute(self) -> dict[str, Any]:
        """Run the scene's system with the slider values for :attr:`steps` steps of ``dt``."""
        ps = self.build_system()
        clip = ps.run(self.steps, self.dt, 1, progress=self.progress_callback(self.steps),
                      fields=("positions", "alive", "colors"))
        return dict(scene=self.scene.value, clip=clip, system=ps,
                    scales=(self.rate.value, self.speed.value, self.lifetime.value))

    def show(self, state: dict[str, Any]) -> None:
        """Ship frame 0 of the clip to its scene's player (that scene's view if another one
        showed) and write the summary line."""
        clip, ps = state["clip"], state["system"]
        if self.player is not None:
            self.player.pause()
        shown = self.viewer
        self._ship(state["scene"], clip)
        self.clip, self.system = clip, ps
        rate, speed, lifetime = state["scales"]
        self.summary.value = (
            f"<span style='font-size:13px'>{state['scene']} (rate ×{rate:g}, "
            f"speed ×{speed:g}, lifetime ×{lifetime:g}): up to "
            f"<b>{clip.alive.sum(axis=1).max():,}</b> "
            f"live particles of {ps.capacity:,} slots, {ps.born:,} born, {ps.died:,} died, "
            f"{ps.collisions:,} bounces, {ps.dropped:,} births dropped</span>")
        # then the scene's own viewer and player (the page redraws the lab's children)
        if self.children and self.viewer is not shown:
            self.children = [*self._scene_widgets(), *self.children[2:]]


class TunnellingDemo(Lab):
    """Particles fired at a small ball: the fraction that ends up behind it, against dt.

    The dt slider picks a step; a step longer than the radius R can already tunnel (a
    particle found past the centre is pushed out of the far side), one longer than 2R can
    jump the ball altogether. The plot shows :func:`sandbox.particles.scenes.tunnelled_fraction`
    for discrete and continuous collisions over a range of steps, with the chosen one marked;
    the message line warns when the chosen step can tunnel.

    Parameters
    ----------
    rng : numpy.random.Generator or int
        The beam's randomness (its speeds scatter by 15 %); an integer seed gives every
        point of the plot the same beam.
    speed, radius : float, optional
        The beam's mean speed and the ball's radius.

    Attributes
    ----------
    dt : ipywidgets.SelectionSlider
        The step (s), one of :attr:`DTS`.
    discrete, continuous : list of float
        The tunnelled fraction at each of :attr:`DTS`, without and with swept collisions.
    state : dict
        The chosen ``dt`` and its fractions ``through`` (discrete) and ``caught``
        (continuous).
    figure, readout, message

    Taught in: chapters/15_particles.ipynb
    """

    DTS = (1 / 960, 1 / 480, 1 / 240, 1 / 120, 1 / 60, 1 / 30, 1 / 15)

    def __init__(self, rng: np.random.Generator | int, speed: float = 40.0,
                 radius: float = 0.25) -> None:
        super().__init__()
        check_rng("rng", rng)
        self.rng, self.speed_value, self.radius = rng, speed, radius
        self.dt = ipw.SelectionSlider(options=[(f"1/{round(1 / d)} s", d) for d in self.DTS],
                                      value=1 / 30, description="dt",
                                      layout=ipw.Layout(width="420px"))
        self.dt.add_class("anima-dt")
        self.readout = ipw.HTML()
        self.readout.add_class("anima-tunnel-readout")
        self.discrete = [self.fraction(d, False) for d in self.DTS]
        self.continuous = [self.fraction(d, True) for d in self.DTS]
        self.figure = FigureImage(self._make_figure(), "anima-tunnel-figure")
        self._start([self.figure.widget], [self.dt], below=[self.readout, caption(
            "Every particle aims at the ball and should bounce back.")],
            css_class="anima-tunnel")

    def _make_figure(self) -> StaticFigure:
        """Both fractions against dt (log scale), the R and 2R reaches, the chosen dt."""
        fig = StaticFigure(figsize=(6.4, 2.6), dpi=96)
        ax = fig.subplots()
        ax.semilogx(self.DTS, self.discrete, "o-", label="discrete (inside test)")
        ax.semilogx(self.DTS, self.continuous, "s--", label="continuous (swept path)")
        for reach, label in ((self.radius, "R"), (2 * self.radius, "2R")):
            ax.axvline(reach / self.speed_value, color=MID_GRAY, lw=1)
            ax.text(reach / self.speed_value, 0.95, f" speed·dt = {label}", fontsize=8,
                    va="top")
        self._mark = ax.axvline(self.dt.value, color=BRICK, lw=2)
        ax.set(xlabel="dt (s)", ylabel="fraction through the ball", ylim=(-0.05, 1.05),
               title="tunnelling: particles that pass through a ball")
        ax.legend(fontsize=8, loc="center left")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        return fig

    def fraction(self, dt: float, continuous: bool) -> float:
        """The core's tunnelled fraction for a step dt, with this view's beam and ball."""
        return tunnelled_fraction(self.rng, dt, continuous, self.speed_value, self.radius)

    def compute(self) -> dict[str, float]:
        """Both fractions at the chosen step; a warning when that step can tunnel."""
        d = float(self.dt.value)
        state = dict(dt=d, through=self.fraction(d, False), caught=self.fraction(d, True))
        step = self.speed_value * d
        if step > self.radius:
            # past the centre, the discrete test pushes a particle out of the far side
            warnings.warn(f"dt = {d:.4g} s lets a particle at {self.speed_value:g} jump "
                          f"{step:.3g} per step, more than the ball's radius "
                          f"{self.radius:g}: it can tunnel through", stacklevel=2)
        return state

    def show(self, state: dict[str, float]) -> None:
        """The readout and the mark of the chosen step on the plot."""
        d = state["dt"]
        self.readout.value = (
            f"<span style='font-size:13px'>a step covers {self.speed_value * d:.3f} (the ball "
            f"is {2 * self.radius:.2f} across): <b>{state['through']:.0%}</b> pass through "
            f"with discrete collisions, <b>{state['caught']:.0%}</b> with continuous "
            "ones</span>")
        self._mark.set_xdata([d, d])
        self.figure.refresh()
