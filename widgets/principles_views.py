"""3D views of the principles of animation (§17.1): timing, squash and stretch, anticipation
with follow-through and exaggeration, and overlapping action in a spring-chain ponytail.

Each view is a :class:`widgets.base.view_parts.ClipView`: its sliders go to one core computation
(:mod:`sandbox.principles.easing`, :mod:`sandbox.motion.distance_time`, the modules of
:mod:`sandbox.principles`), whose frames are shipped once to the browser and played there by a :class:`~widgets.base.playback.ClipPlayer`.
Sliders are bounded to values the core accepts; a combination it refuses shows a sentence.

Conventions: y up, scene units (metres in the captions), seconds, quaternions scalar-first
``[s, x, y, z]`` (three.js order is made in :mod:`widgets.base.convert`).

Taught in: chapters/01_principles.ipynb
"""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from sandbox.motion import ConstantAcceleration
from sandbox.principles import (
    bouncing_ball,
    ease,
    exaggerate,
    quat_aligning_y,
    spring_chain,
    spring_chain_max_dt,
    squash_stretch,
    three_phase_motion,
)
from sandbox.rotations import quat_from_axis_angle, quat_multiply, quat_rotate

from .base.controls import slider
from .base.lab import ClipView
from .base.static_figure import StaticFigure
from .base.style import BLUE, BROWN, GREEN, PALE_SILVER, SAFFRON, SILVER_GRAY, SLATE, VERMILION
from .base.view_parts import (
    FigureImage,
    caption,
    colored_mesh,
    head_group,
    label_sprite,
    polyline_object,
    sample_times,
    set_points,
)
from .base.viewer import Viewer3D

__all__ = [
    "AnticipationView", "FollowThroughView", "SquashStretchView", "TimingView",
    "playback_stretch_rotations",
]

FPS = 60.0
Y_AXIS = np.array([0.0, 1.0, 0.0])
Z_AXIS = np.array([0.0, 0.0, 1.0])


# -- timing -----------------------------------------------------------------------------------
class TimingView(ClipView):
    """One action at three durations, and the same push on a light and a heavy box.

    Top row: three heads make the same turn (left to right and back, eased) in 0.25 s, in a
    duration of your choice, and in 2.4 s: a flinch, a glance, a slow search (§17.1.1).
    Bottom: a force F pushes each box for ``PUSH_TIME`` s, then friction stops it. With
    a = F / m the heavy box starts slowly and soon stops; the light one shoots off: we read
    weight from acceleration. Each push and each slide is a
    :class:`sandbox.motion.distance_time.ConstantAcceleration`.

    Attributes
    ----------
    duration_slider, mass_slider : ipywidgets.FloatSlider
    heads : list of pythreejs.Group
    boxes : dict
        ``"light"`` and ``"heavy"`` box meshes.
    state : dict
        ``t`` (m,), ``angles`` (3, m) head yaw (rad), ``x`` {"light", "heavy"} (m,) box
        positions along the floor, ``durations`` (3,), ``masses`` (2,), ``duration``.

    Taught in: chapters/01_principles.ipynb
    """

    FAST, SLOW = 0.25, 2.4          # s, the two fixed head turns
    TURN = np.deg2rad(55.0)         # each head turns from -TURN to +TURN
    EASING = "sine_in_out"
    FORCE, PUSH_TIME, FRICTION = 6.0, 0.4, 2.0   # N, s, m/s^2 of deceleration
    LIGHT_MASS = 1.0                # kg
    START, HOLD, PAUSE = 0.4, 0.5, 0.8   # s before the action, at the end, between turn and return

    def __init__(self, duration: float = 0.8, heavy_mass: float = 5.0, autoplay: bool = False,
                 width: int = 720, height: int = 400) -> None:
        super().__init__()
        self.duration_slider = slider("middle head: turn time (s)", duration, 0.1, 3.0, 0.05,
                                            "anima-timing-duration")
        self.mass_slider = slider("heavy box: mass (kg)", heavy_mass, 1.0, 12.0, 0.5,
                                        "anima-timing-mass", readout_format=".1f")
        viewer = Viewer3D(width, height, camera_position=(0.0, 2.0, 5.0), target=(0.0, 1.05, 0.2),
                          grid_size=7.0, grid_divisions=14, axes_size=0.0)
        self.heads = [viewer.add(head_group(f"timing-head-{i}", (x, 1.85, -0.5), radius=0.42))
                      for i, x in enumerate((-1.6, 0.0, 1.6))]
        self.head_labels = [viewer.add(label_sprite(f"timing-head-label-{i}", "0.00 s",
                                                    (x, 1.22, -0.5), height=0.2))
                            for i, x in enumerate((-1.6, 0.0, 1.6))]
        self.boxes, self.box_labels = {}, {}
        self._lanes = {"light": 0.95, "heavy": 0.1}
        for name, color in (("light", SAFFRON), ("heavy", SLATE)):
            z = self._lanes[name]
            self.boxes[name] = viewer.add(colored_mesh("box", f"timing-{name}", (1, 1, 1), color))
            self.box_labels[name] = viewer.add(label_sprite(f"timing-{name}-label", "00.0 kg",
                                                            (-2.3, 0.2, z), color, height=0.17))
        self._start_clip(viewer, [self.duration_slider, self.mass_slider], autoplay=autoplay,
                    css_class="anima-timing-view", below=[caption(
                        "Heads, left to right: a turn in 0.25 s (a flinch), in the time you set, "
                        "and in 2.4 s (a slow search). Boxes: the same force pushes each for "
                        f"{self.PUSH_TIME:g} s; the heavy one accelerates less (a = F/m).")])

    def box_motion(self, mass: float, t: np.ndarray) -> np.ndarray:
        """Distance (m) a box of ``mass`` kg has slid at times ``t``: pushed, then braked."""
        push = ConstantAcceleration(0.0, self.FORCE / mass, self.PUSH_TIME, start=self.START)
        v1 = float(push.derivative(push.end))
        # brakes to rest; a hair shorter than v1 / friction, so rounding never turns it back
        slide = ConstantAcceleration(v1, -self.FRICTION, v1 / self.FRICTION * (1 - 1e-9),
                                     s0=float(push(push.end)), start=push.end)
        return np.where(t <= push.end, push(t), slide(t))

    def compute(self) -> dict:
        durations = np.array([self.FAST, self.duration_slider.value, self.SLOW])
        total = self.START + 2 * durations.max() + self.PAUSE + self.HOLD
        t = sample_times(total, FPS)
        back = self.START + durations.max() + self.PAUSE  # all heads turn back together
        angles = np.stack([
            -self.TURN + 2 * self.TURN * (ease(self.EASING, (t - self.START) / d)
                                          - ease(self.EASING, (t - back) / d))
            for d in durations])
        masses = np.array([self.LIGHT_MASS, self.mass_slider.value])
        x = {name: self.box_motion(m, t) for name, m in zip(("light", "heavy"), masses)}
        return {"t": t, "angles": angles, "x": x, "durations": durations, "masses": masses,
                "duration": total}

    def _box_side(self, mass: float) -> float:
        return 0.32 * mass ** (1 / 3)  # same density: side grows as the cube root of the mass

    def tracks(self, state: dict) -> dict:
        t = state["t"]
        tracks = {head: {"quaternion": (t, quat_from_axis_angle(Y_AXIS, angle))}
                  for head, angle in zip(self.heads, state["angles"])}
        for name, mass in zip(("light", "heavy"), state["masses"]):
            side = self._box_side(mass)
            p = np.stack([-1.55 + state["x"][name], np.full_like(t, side / 2),
                          np.full_like(t, self._lanes[name])], axis=-1)
            tracks[self.boxes[name]] = {"position": (t, p),
                                        "scale": (t[[0, -1]], np.full((2, 3), side))}
        return tracks

    def redraw(self, state: dict) -> None:
        for label, d in zip(self.head_labels, state["durations"]):
            label.material.map.string = f"{d:.2f} s"
        for name, mass in zip(("light", "heavy"), state["masses"]):
            self.box_labels[name].material.map.string = f"{mass:g} kg"


# -- squash and stretch -----------------------------------------------------------------------
def playback_stretch_rotations(Q: np.ndarray) -> np.ndarray:
    """Rotations (m, 4) giving the same shapes as ``Q`` but never a half turn apart in a row.

    A squash-and-stretch frame ``diag(s) `` with s_x = s_z is symmetric about its axis and
    under reversing it, so ``Q``, ``Q * [0, 1, 0, 0]`` and ``Q * [0, 0, 0, 1]`` (half turns
    about the local x and z axes) deform an object identically. The core picks the
    shortest arc from y onto the velocity, which jumps by nearly a half turn when a falling
    ball squashes on the ground; three.js would slerp through that jump between two frames
    and spin the ball. Frame by frame, this keeps the equivalent rotation nearest the
    previous one. It changes no shape (a display choice, like picking q or -q).
    """
    Q = np.asarray(Q, dtype=float)
    halves = (np.array([0.0, 1.0, 0.0, 0.0]), np.array([0.0, 0.0, 0.0, 1.0]))
    candidates = np.stack([Q] + [quat_multiply(Q, h) for h in halves], axis=1)  # (m, 3, 4)
    out = np.empty_like(Q)
    out[0] = Q[0]
    for k in range(1, Q.shape[0]):
        out[k] = candidates[k, np.argmax(np.abs(candidates[k] @ out[k - 1]))]
    return out


class SquashStretchView(ClipView):
    """A bouncing ball that stretches along its velocity and squashes on contact (§17.1.3).

    The trajectory is :func:`sandbox.principles.bounce.bouncing_ball` (exact parabolas, one
    contact frame per impact); the scales and rotations are
    :func:`sandbox.principles.squash_and_stretch.squash_stretch`
    of its velocities. The volume s_x s_y s_z stays 1 on every frame (the readout shows the
    largest deviation); "rigid" keeps the ball round. The clip opens paused just before the
    first impact, the fastest frame, so the stretch shows before Play.

    Attributes
    ----------
    gain, max_stretch, restitution : ipywidgets.FloatSlider
    rigid : ipywidgets.Checkbox
    ball : pythreejs.Mesh
    readout : ipywidgets.HTML
    state : dict
        ``ball`` (BallTrajectory), ``scales`` (m, 3), ``Q`` (m, 4) as the core gave them,
        ``duration``.

    Taught in: chapters/01_principles.ipynb
    """

    RADIUS, HEIGHT, DURATION, SPEED_X = 0.2, 1.4, 3.0, 0.8
    X0 = -1.2

    def __init__(self, gain: float = 0.15, max_stretch: float = 2.0, restitution: float = 0.7,
                 rigid: bool = False, autoplay: bool = False, width: int = 720,
                 height: int = 380) -> None:
        super().__init__()
        self.gain = slider("stretch gain (s/m)", gain, 0.0, 0.6, 0.01, "anima-squash-gain")
        self.max_stretch = slider("largest stretch", max_stretch, 1.0, 3.0, 0.05,
                                        "anima-squash-max")
        self.restitution = slider("restitution e", restitution, 0.3, 0.95, 0.01,
                                        "anima-squash-restitution")
        self.rigid = ipw.Checkbox(value=bool(rigid), description="rigid (no squash and stretch)",
                                  indent=False)
        self.rigid.add_class("anima-squash-rigid")
        viewer = Viewer3D(width, height, camera_position=(0.0, 1.0, 3.5), target=(0.0, 0.75, 0.0),
                          grid_size=6.0, grid_divisions=12, axes_size=0.0)
        self.ball = viewer.add(colored_mesh("sphere", "squash-ball", self.RADIUS, VERMILION,
                                            segments=40))
        self.path = viewer.add(polyline_object("squash-path", np.zeros((2, 3)), PALE_SILVER))
        self.readout = ipw.HTML()
        self.readout.add_class("anima-squash-readout")
        self._start_clip(viewer, [self.gain, self.max_stretch, self.restitution, self.rigid],
                    autoplay=autoplay, css_class="anima-squash-view", below=[self.readout])
        self.player.seek(max(float(self.state["ball"].impact_times[0]) - 2.5 / FPS, 0.0))

    def compute(self) -> dict:
        ball = bouncing_ball(self.HEIGHT, self.DURATION, 1 / FPS,
                             restitution=self.restitution.value, radius=self.RADIUS,
                             horizontal_speed=self.SPEED_X)
        scales, Q = squash_stretch(ball.v, ball.contact, gain=self.gain.value,
                                   max_stretch=self.max_stretch.value, rigid=self.rigid.value)
        return {"ball": ball, "scales": scales, "Q": Q, "duration": self.DURATION}

    def tracks(self, state: dict) -> dict:
        ball = state["ball"]
        p = ball.p + np.array([self.X0, 0.0, 0.0])
        # on the ground the squashed ball must still touch it: lower the centre to s_y r
        low = ball.contact
        p[low, 1] = self.RADIUS * state["scales"][low, 1]
        return {self.ball: {"position": (ball.t, p), "scale": (ball.t, state["scales"]),
                            "quaternion": (ball.t, playback_stretch_rotations(state["Q"]))}}

    def redraw(self, state: dict) -> None:
        set_points(self.path, state["ball"].p + np.array([self.X0, 0.0, -0.25]))  # behind the ball
        s = state["scales"]
        speed = np.linalg.norm(state["ball"].v, axis=1)
        volume = np.abs(s.prod(axis=1) - 1.0).max()
        flight = ~state["ball"].contact
        stretch = s[flight, 1].max()
        squash = s[state["ball"].contact, 1].min() if state["ball"].contact.any() else 1.0
        self.readout.value = (
            f"<span style='font-size:13px'>largest stretch s<sub>y</sub> = {stretch:.3f} "
            f"(top speed {speed.max():.2f} m/s); deepest squash s<sub>y</sub> = {squash:.3f}; "
            f"volume: |s<sub>x</sub>s<sub>y</sub>s<sub>z</sub> &minus; 1| &le; {volume:.1e} over "
            f"{s.shape[0]} frames</span>")


# -- anticipation, action, follow-through, exaggeration ---------------------------------------
class AnticipationView(ClipView):
    """An arm swing without and with anticipation and follow-through, and an exaggeration gain.

    Left arm: the plain swing, eased from the start pose to the target in the action time.
    Right arm: :func:`sandbox.principles.anticipation.three_phase_motion` (wind up, swing past
    the target, settle), then :func:`sandbox.principles.exaggeration.exaggerate` about the
    plain swing with the gain
    (0 gives the plain swing back, above 1 exaggerates the wind-up and the overshoot).
    The plot shows both angles and the three phases.

    Attributes
    ----------
    sliders : dict of ipywidgets.FloatSlider
        ``anticipation``, ``anticipation_time``, ``action_time``, ``overshoot``,
        ``settle_time``, ``gain``.
    arms : dict of pythreejs.Group
        ``"plain"`` and ``"phased"``, each pivoting about its shoulder.
    plot : FigureImage
    state : dict
        ``t`` (m,), ``plain`` and ``phased`` angles (m,) in radians, ``phase`` (m,),
        ``duration``.

    Taught in: chapters/01_principles.ipynb
    """

    START, TARGET = 0.0, np.deg2rad(-110.0)   # arm up, then swung forward (toward +x)
    LEAD, TAIL = 0.4, 0.8                     # s of stillness before and after
    LENGTH = 1.1

    def __init__(self, anticipation: float = 0.2, anticipation_time: float = 0.45,
                 action_time: float = 0.18, overshoot: float = 0.12, settle_time: float = 0.5,
                 gain: float = 1.0, autoplay: bool = False, width: int = 720,
                 height: int = 360) -> None:
        super().__init__()
        spec = {  # name: (label, value, low, high, step)
            "anticipation": ("wind-up (fraction of the swing)", anticipation, 0.0, 0.4, 0.01),
            "anticipation_time": ("wind-up time (s)", anticipation_time, 0.1, 1.0, 0.01),
            "action_time": ("action time (s)", action_time, 0.05, 0.8, 0.01),
            "overshoot": ("overshoot (fraction)", overshoot, 0.0, 0.4, 0.01),
            "settle_time": ("settle time (s)", settle_time, 0.1, 1.2, 0.01),
            "gain": ("exaggeration gain", gain, 0.0, 3.0, 0.05),
        }
        self.sliders = {name: slider(label, v, lo, hi, st, f"anima-anticipation-{name}")
                        for name, (label, v, lo, hi, st) in spec.items()}
        viewer = Viewer3D(width, height, camera_position=(0.0, 1.15, 4.1), target=(0.0, 0.95, 0.0),
                          grid_size=7.0, grid_divisions=14, axes_size=0.0)
        self.arms = {}
        for name, x, color, text in (("plain", -1.35, SLATE, "plain swing"),
                                     ("phased", 1.35, VERMILION, "anticipation + follow-through")):
            arm = colored_mesh("box", f"arm-{name}-bar", (0.12, self.LENGTH, 0.12), color,
                               position=(0.0, self.LENGTH / 2, 0.0))
            hand = colored_mesh("sphere", f"arm-{name}-hand", 0.11, color,
                                position=(0.0, self.LENGTH, 0.0))
            self.arms[name] = viewer.add(p3.Group(children=[arm, hand], name=f"arm-{name}",
                                                  position=(x, 0.3, 0.0)))
            viewer.add(colored_mesh("box", f"arm-{name}-base", (0.4, 0.3, 0.4), SILVER_GRAY,
                                    position=(x, 0.15, 0.0)))
            viewer.add(label_sprite(f"arm-{name}-label", text, (x, 2.0, 0.0), color, height=0.16))
        self.plot = FigureImage(self._make_figure(), "anima-anticipation-plot")
        self._start_clip(viewer, list(self.sliders.values()), autoplay=autoplay,
                    css_class="anima-anticipation-view", below=[self.plot.widget])

    def _times(self) -> tuple[float, float]:
        v = {k: s.value for k, s in self.sliders.items()}
        phases = v["anticipation_time"] + v["action_time"] + v["settle_time"]
        total = self.LEAD + phases + self.TAIL
        return total, self.LEAD + v["anticipation_time"]

    def compute(self) -> dict:
        v = {k: s.value for k, s in self.sliders.items()}
        total, action_start = self._times()
        t = sample_times(total, FPS)
        motion = three_phase_motion(t - self.LEAD, self.START, self.TARGET,
                                    anticipation_time=v["anticipation_time"],
                                    action_time=v["action_time"], settle_time=v["settle_time"],
                                    anticipation=v["anticipation"], overshoot=v["overshoot"])
        plain = self.START + (self.TARGET - self.START) * ease("sine_in_out", (t - action_start)
                                                               / v["action_time"])
        phased = exaggerate(motion.value, plain, v["gain"])
        return {"t": t, "plain": plain, "phased": phased, "phase": motion.phase,
                "action_start": action_start, "duration": total}

    def tracks(self, state: dict) -> dict:
        t = state["t"]
        return {self.arms[name]: {"quaternion": (t, quat_from_axis_angle(Z_AXIS, state[name]))}
                for name in ("plain", "phased")}

    def _make_figure(self) -> StaticFigure:
        fig = StaticFigure(figsize=(7.2, 2.6), dpi=100)
        ax = fig.add_subplot()
        phased_label = "anticipation, action, follow-through (× gain)"
        self._lines = {"plain": ax.plot([], [], color=SLATE, lw=2, label="plain swing")[0],
                       "phased": ax.plot([], [], color=VERMILION, lw=2, label=phased_label)[0]}
        self._spans = [ax.axvspan(0, 0, color=c, alpha=0.12, lw=0) for c in (BLUE, VERMILION,
                                                                            GREEN)]
        self._span_labels = [ax.text(0, 0, name, fontsize=8, color="0.3", ha="center", va="bottom")
                             for name in ("anticipation", "action", "follow-through")]
        ax.axhline(np.rad2deg(self.TARGET), color="0.6", lw=0.8, ls=":")
        ax.set_xlabel("time t (s)")
        ax.set_ylabel("arm angle (deg)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="lower left")
        fig.subplots_adjust(left=0.1, right=0.98, bottom=0.18, top=0.96)
        self._ax = ax
        return fig

    def redraw(self, state: dict) -> None:
        t = state["t"]
        for name, line in self._lines.items():
            line.set_data(t, np.rad2deg(state[name]))
        v = {k: s.value for k, s in self.sliders.items()}
        edges = np.cumsum([self.LEAD, v["anticipation_time"], v["action_time"], v["settle_time"]])
        degrees = np.rad2deg(np.concatenate([state["plain"], state["phased"]]))
        low, high = degrees.min(), degrees.max()
        pad = 0.12 * (high - low) + 1.0
        self._ax.set_xlim(0.0, state["duration"])
        self._ax.set_ylim(low - pad, high + 2.2 * pad)
        for span, label, a, b in zip(self._spans, self._span_labels, edges[:-1], edges[1:]):
            span.set_x(a)
            span.set_width(b - a)
            label.set_position(((a + b) / 2, high + 0.4 * pad))
        self.plot.refresh()


# -- overlapping action: a ponytail on a spring chain ------------------------------------------
class FollowThroughView(ClipView):
    """Two heads turn and stop; on the left the ponytail is rigid, on the right it is a damped
    spring chain (:func:`sandbox.principles.follow_through.spring_chain`) dragged by the back of
    the head.

    The spring hair lags behind the turn and keeps swinging after the head has stopped
    (follow-through and overlapping action, §17.1.2); the rigid one stops dead with it. The
    chain is integrated with a step below half of :func:`spring_chain_max_dt` for the chosen
    stiffness, so every slider value is stable, then sampled at 60 frames per second.

    Attributes
    ----------
    sliders : dict of ipywidgets.FloatSlider
        ``angle`` (deg), ``turn_time`` (s), ``stiffness`` (N/m), ``damping`` (N s/m).
    heads : dict of pythreejs.Group
        ``"rigid"`` and ``"spring"``.
    state : dict
        ``t`` (m,), ``yaw`` (m,), ``chains`` {"rigid", "spring"}: (m, N + 1, 3) positions
        with the anchor at index 0, ``sim_dt``, ``duration``.

    Taught in: chapters/01_principles.ipynb
    """

    MASSES, REST, MASS, DRAG = 10, 0.075, 0.02, 0.02
    HEAD_Y, RADIUS = 1.45, 0.36
    ANCHOR = np.array([0.0, 0.08, -0.37])     # on the back of the head, in the head's frame
    START, HOLD = 0.3, 2.2                     # s before the turn; s of stillness after each turn
    CENTRES = {"rigid": np.array([-0.95, 1.45, 0.0]), "spring": np.array([0.95, 1.45, 0.0])}

    def __init__(self, angle: float = 110.0, turn_time: float = 0.5, stiffness: float = 60.0,
                 damping: float = 0.05, autoplay: bool = False, width: int = 720,
                 height: int = 400) -> None:
        super().__init__()
        spec = {"angle": ("head turn (deg)", angle, 20.0, 160.0, 5.0),
                "turn_time": ("turn time (s)", turn_time, 0.15, 1.5, 0.05),
                "stiffness": ("hair stiffness k (N/m)", stiffness, 10.0, 400.0, 5.0),
                "damping": ("hair damping c (N s/m)", damping, 0.0, 0.5, 0.01)}
        self.sliders = {name: slider(label, v, lo, hi, st, f"anima-hair-{name}")
                        for name, (label, v, lo, hi, st) in spec.items()}
        viewer = Viewer3D(width, height, camera_position=(0.5, 2.1, 3.4), target=(0.0, 1.0, 0.0),
                          grid_size=5.0, grid_divisions=10, axes_size=0.0)
        self.heads, self.hair = {}, {}
        radii = np.linspace(0.06, 0.025, self.MASSES)
        for name, text in (("rigid", "rigid hair"), ("spring", "spring-chain hair")):
            self.heads[name] = viewer.add(head_group(f"hair-head-{name}", self.CENTRES[name],
                                                     self.RADIUS))
            segments = [viewer.add(colored_mesh("cylinder", f"hair-{name}-seg{j}", (r, 1.0),
                                                BROWN)) for j, r in enumerate(radii)]
            knots = [viewer.add(colored_mesh("sphere", f"hair-{name}-knot{j}", r, BROWN,
                                             segments=10)) for j, r in enumerate(radii)]
            self.hair[name] = (segments, knots)
            viewer.add(label_sprite(f"hair-{name}-label", text, self.CENTRES[name] + [0, 0.62, 0],
                                    height=0.15))
        self._start_clip(viewer, list(self.sliders.values()), autoplay=autoplay,
                    css_class="anima-hair-view", below=[caption(
                        "Both heads make the same turn and stop. The spring hair lags behind "
                        "and swings on after the stop; the rigid hair stops with the head.")])

    def _head_angle(self, t: np.ndarray) -> np.ndarray:
        """Yaw of both heads (rad) at times ``t``: a turn, a hold, the turn back."""
        a, d = np.deg2rad(self.sliders["angle"].value), self.sliders["turn_time"].value
        back = self.START + d + self.HOLD
        start = -0.5 * a  # turn from -a/2 to +a/2 and back
        return start + a * (ease("sine_in_out", (t - self.START) / d)
                            - ease("sine_in_out", (t - back) / d))

    def compute(self) -> dict:
        d = self.sliders["turn_time"].value
        total = self.START + 2 * (d + self.HOLD)
        k, c = self.sliders["stiffness"].value, self.sliders["damping"].value
        limit = spring_chain_max_dt(self.MASSES, k, c, self.MASS, self.DRAG)
        substeps = int(np.ceil((1 / FPS) / (0.5 * limit)))
        sim_dt = 1 / FPS / substeps
        frames = sample_times(total, FPS)
        t_sim = np.arange((frames.shape[0] - 1) * substeps + 1) * sim_dt
        Q_sim = quat_from_axis_angle(Y_AXIS, self._head_angle(t_sim))
        centre = self.CENTRES["spring"]
        lead = centre + quat_rotate(Q_sim, self.ANCHOR)
        spring = spring_chain(lead, sim_dt, n_masses=self.MASSES, rest_length=self.REST,
                              stiffness=k, damping=c, mass=self.MASS, drag=self.DRAG)[::substeps]
        # the rigid hair: the first (hanging) pose carried round by the head's rotation
        Q = Q_sim[::substeps]
        Q0 = Q[0] * np.array([1.0, -1.0, -1.0, -1.0])  # inverse of the first (unit) rotation
        rest = spring[0] - centre
        rigid = self.CENTRES["rigid"] + quat_rotate(quat_multiply(Q, Q0)[:, None, :], rest)
        return {"t": frames, "yaw": Q, "chains": {"rigid": rigid, "spring": spring},
                "sim_dt": sim_dt, "duration": total}

    def tracks(self, state: dict) -> dict:
        t = state["t"]
        tracks = {self.heads[name]: {"quaternion": (t, state["yaw"])} for name in self.heads}
        for name, chain in state["chains"].items():
            segments, knots = self.hair[name]
            d = chain[:, :-1] - chain[:, 1:]          # from each mass up to the one before it
            length = np.linalg.norm(d, axis=-1)
            mid = 0.5 * (chain[:, :-1] + chain[:, 1:])
            Q = quat_aligning_y(d)                    # hanging hair: near the identity
            for j, (segment, knot) in enumerate(zip(segments, knots)):
                scale = np.stack([np.ones_like(t), length[:, j], np.ones_like(t)], axis=-1)
                tracks[segment] = {"position": (t, mid[:, j]), "quaternion": (t, Q[:, j]),
                                   "scale": (t, scale)}
                tracks[knot] = {"position": (t, chain[:, j + 1])}
        return tracks
