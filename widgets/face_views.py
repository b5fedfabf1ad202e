"""Views of facial animation: a code-built face whose action units are three.js morph targets.

:class:`FaceLab` shows :func:`sandbox.face.head_mesh.generic_face` in a :class:`~widgets.base.viewer.Viewer3D`
as one mesh with vertex colours, the eyeballs as two separate meshes, all inside a "head"
group that turns about the neck pivot. Sliders set FACS action units (grouped brows/eyes,
nose/cheeks, mouth/jaw; a left and a right slider where FACS scores the sides separately),
emotion weights ("slightly sad", "angrily surprised"), eye opening, gaze and head rotation,
and the conformational parameters with three preset individuals.

**How a slider reaches the picture (two paths).** The mesh carries the action-unit fields
as morph targets: one target per AU with both halves (``"AU12"``) and one per half of every
sided AU (``"AU12L"``, ``"AU12R"``), 49 in all. A slider change sends only the list
``Mesh.morphTargetInfluences`` (49 numbers); the browser blends on the GPU. three.js r97 morph
targets are *absolute* positions (its shader adds ``(target - position) * influence``), so
each target holds ``neutral + D_k`` with ``D_k`` from :func:`sandbox.face.facs.action_unit_basis`.
A symmetric AU uses its two-sided target, an asymmetric one its two half targets.
three.js r97 blends at most :data:`MAX_INFLUENCES` = 8 targets at once (the largest 8;
the rest are silently dropped), so when more than 8 targets would be non-zero the view
switches to the **blend path**: every influence is set to 0 and the positions from the
core's :func:`sandbox.face.facs.pose` (the same weighted sum, :func:`sandbox.face.facs.blend`)
are written into the position buffer, with normals recomputed. The readout says which path
drew the current frame (:attr:`FaceLab.path`). The head turns as a group about the neck
pivot, placed by the core's :func:`sandbox.face.facs.head_transform`.

:class:`ExpressionKeysView` keys head yaw, eye opening and an emotion weight as
:class:`sandbox.keyframing.track.Track` curves (§17.4.1: expressive parameters are keyframed
like any other), poses the face with :func:`sandbox.face.facs.pose` at every frame and plays
the frames with a :class:`widgets.base.timer_player.TimerPlayer`: each tick sends a few
influences and the head's quaternion.

:class:`LipSyncView` plays a phoneme track (:func:`sandbox.face.visemes.lip_sync_track`) in
3D: the AU intensities of the visemes are sampled at :data:`LIP_SYNC_FPS` as morph
influences and a :class:`~widgets.base.timer_player.TimerPlayer` sends one frame's
influences per tick (morph influences cannot be played from a three.js clip in pythreejs
2.4.2; the evidence is in docs/design-notes/face.md). Visemes use only midline AUs and
symmetric AU10/AU20, and a TCB track with tension 1 mixes two neighbouring visemes at a
time, so at most 6 targets are active: always the morph path.

Conventions: scene units, y up, the face looking along +z, the subject's left +x; angles on
sliders in degrees (a UI quantity); quaternions scalar-first in the core, converted only in
:mod:`widgets.base.convert`.

Taught in: chapters/08_facial_animation.ipynb
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from sandbox.face import (
    ACTION_UNITS,
    CONFORMATION_RANGES,
    EMOTIONS,
    PRESETS,
    Face,
    Pose,
    action_unit_basis,
    conform,
    generic_face,
    head_transform,
    lip_sync_action_units,
    lip_sync_track,
    mix_emotions,
    pose,
)
from sandbox.keyframing import Track
from sandbox.mesh_normals import vertex_normals

from .base.controls import slider
from .base.convert import float32_array, threejs_quat_tuple
from .base.lab import Lab
from .base.style import CLOUD, CREAM, PALE_BLUE
from .base.timer_player import TimerPlayer
from .base.viewer import Viewer3D

__all__ = [
    "AU_GROUPS",
    "DEMO_PHRASE",
    "ExpressionKeysView",
    "FaceLab",
    "FacePose",
    "LIP_SYNC_FPS",
    "LipSyncView",
    "MAX_INFLUENCES",
    "MORPH_KEYS",
    "default_expression_tracks",
    "expression_frames",
    "face_mesh",
    "lip_sync_influences",
    "morph_influences",
]

#: three.js r97 blends at most this many morph targets at once (without morph normals).
MAX_INFLUENCES = 8
#: Morph target keys, in target order: every AU with both halves, then the halves.
MORPH_KEYS = tuple(f"AU{n}" for n in ACTION_UNITS) + tuple(
    f"AU{n}{s}" for n, au in ACTION_UNITS.items() if au.sided for s in "LR")
#: Slider groups of the lab.
AU_GROUPS = {
    "brows and eyes": (1, 2, 4, 5, 7, 43),
    "nose and cheeks": (6, 9),
    "mouth and jaw": (10, 12, 14, 15, 16, 17, 18, 20, 22, 23, 24, 25, 26),
}
#: Samples per second of the lip-sync clip shipped to the browser.
LIP_SYNC_FPS = 30
#: "hello, world" in ARPAbet (CMU dictionary) with hand-set timings (s).
DEMO_PHRASE = (
    ("HH", 0.20, 0.28), ("AH0", 0.28, 0.38), ("L", 0.38, 0.46), ("OW1", 0.46, 0.66),
    ("W", 0.85, 0.95), ("ER1", 0.95, 1.12), ("L", 1.12, 1.20), ("D", 1.20, 1.32),
)
_INDEX = {k: i for i, k in enumerate(MORPH_KEYS)}
_FACE_NAME = "face"
# Front three-quarter view, about 22 degrees to the subject's left and a little above, 4.4
# units from the face centre (between chin and crown, in front of the cheeks): with fov 30 the
# face fills about nine tenths of the view's height.
_TARGET = (0.0, 0.1, 0.35)
_CAMERA = (1.63, 0.56, 4.41)


def morph_influences(weights: Mapping[str, float]) -> tuple[np.ndarray, int]:
    """Morph-target influences for per-half AU weights, and how many are non-zero.

    Parameters
    ----------
    weights : mapping of str to float
        Per-half AU intensities in [0, 1] as :attr:`sandbox.face.facs.Pose.action_units` gives
        them (``"AU12L"``, ``"AU12R"``, ``"AU26"``); missing keys are 0.

    Returns
    -------
    influences : ndarray, shape (len(MORPH_KEYS),)
        A sided AU with equal halves uses its two-sided target, otherwise its half targets.
    active : int
        Number of non-zero influences (more than :data:`MAX_INFLUENCES` needs the blend path).

    Examples
    --------
    >>> infl, active = morph_influences({"AU12L": 1.0, "AU12R": 1.0, "AU26": 0.5})
    >>> active, float(infl[MORPH_KEYS.index("AU12")])
    (2, 1.0)
    """
    infl = np.zeros(len(MORPH_KEYS))
    for n, au in ACTION_UNITS.items():
        if au.sided:
            left, right = float(weights.get(f"AU{n}L", 0.0)), float(weights.get(f"AU{n}R", 0.0))
            if left == right:
                infl[_INDEX[f"AU{n}"]] = left
            else:
                infl[_INDEX[f"AU{n}L"]], infl[_INDEX[f"AU{n}R"]] = left, right
        else:
            infl[_INDEX[f"AU{n}"]] = float(weights.get(f"AU{n}", 0.0))
    return infl, int(np.count_nonzero(infl))


def face_mesh(face: Face, name: str = _FACE_NAME, keys: Sequence[str] = MORPH_KEYS) -> p3.Mesh:
    """The face as one pythreejs mesh with vertex colours and AU morph targets.

    ``geometry.morphAttributes["position"][k]`` holds ``face.vertices + D_k`` (absolute,
    as three.js r97 wants) for ``keys[k]``, float32 of shape (V, 3).
    """
    names, fields = action_unit_basis(face, keys)
    geometry = p3.BufferGeometry(
        attributes={
            "position": p3.BufferAttribute(float32_array("vertices", face.vertices)),
            "normal": p3.BufferAttribute(float32_array("normals", face.normals)),
            "color": p3.BufferAttribute(float32_array("colors", face.colors)),
        },
        morphAttributes={"position": [
            p3.BufferAttribute(float32_array(k, face.vertices + d)) for k, d in zip(names, fields)]},
        index=p3.BufferAttribute(np.ascontiguousarray(face.faces.ravel(), dtype=np.uint32),
                                 normalized=False),
    )
    material = p3.MeshStandardMaterial(vertexColors="VertexColors", morphTargets=True,
                                       roughness=0.7, metalness=0.0)
    return p3.Mesh(geometry, material, name=name, morphTargetInfluences=[0.0] * len(names))


def _eye_mesh(face: Face, name: str, center) -> p3.Mesh:
    eye = face.eye
    geometry = p3.BufferGeometry(attributes={
        "position": p3.BufferAttribute(float32_array("eye", eye.vertices)),
        "normal": p3.BufferAttribute(float32_array("eye normals", eye.normals)),
        "color": p3.BufferAttribute(float32_array("eye colours", eye.colors)),
    }, index=p3.BufferAttribute(np.ascontiguousarray(eye.faces.ravel(), dtype=np.uint32),
                                normalized=False))
    material = p3.MeshStandardMaterial(vertexColors="VertexColors", roughness=0.3, metalness=0.0)
    return p3.Mesh(geometry, material, name=name, position=tuple(map(float, center)))


def _face_viewer(width: int, height: int) -> Viewer3D:
    viewer = Viewer3D(width, height, camera_position=_CAMERA, target=_TARGET, fov=30.0,
                      grid_size=0, axes_size=0, background=CLOUD)
    # a warm key from the upper left and a cool fill from the right, so the forms read
    viewer.scene.add(p3.DirectionalLight(color=CREAM, intensity=0.3, position=(-3.0, 2.0, 4.0),
                                         name="face-key"))
    viewer.scene.add(p3.DirectionalLight(color=PALE_BLUE, intensity=0.15, position=(4.0, 0.5, 2.0),
                                         name="face-fill"))
    return viewer


def _slider(description: str, low: float, high: float, value: float = 0.0, step: float = 0.05,
            css: str | None = None, width: str = "260px",
            label_width: str = "60px") -> ipw.FloatSlider:
    """The face lab's sliders: the kit's slider with the lab's narrow labels."""
    return slider(description, float(value), float(low), float(high), float(step), width=width,
                  label_width=label_width, css_class=css)


class FacePose(NamedTuple):
    """What :class:`FaceLab` shows: the core's pose, the head's turn about the neck pivot
    (``head_quat`` [s, x, y, z], ``head_position`` (3,)) and the AU halves whose requests
    summed past 1 before saturation (``saturated``: key to the raw sum)."""

    result: Pose
    head_quat: np.ndarray
    head_position: np.ndarray
    saturated: dict[str, float]


class FaceLab(Lab):
    """Action-unit, emotion, expressive and conformational sliders on a 3D face.

    Parameters
    ----------
    density : float, optional
        Mesh density for :func:`sandbox.face.head_mesh.generic_face` (0.8: about 4,300 vertices).
    width, height : int, optional
        Size of the 3D view in CSS pixels.

    Attributes
    ----------
    face : Face
        The face shown now (generic or conformed).
    mesh : pythreejs.Mesh
        The face mesh, named ``"face"``; ``morphTargetInfluences`` follows :data:`MORPH_KEYS`.
    eyes : list of pythreejs.Mesh
        Left (+x) and right eyeballs.
    head : pythreejs.Group
        Holds mesh and eyes; its quaternion and position turn the head about the neck pivot.
    au_sliders : dict of str to ipywidgets.FloatSlider
        Keyed ``"AU12L"``, ``"AU12R"`` (sided) or ``"AU26"`` (midline); CSS class
        ``anima-au-<key>`` (lower case).
    symmetric : ipywidgets.Checkbox
        When ticked, moving one side of an AU moves the other.
    emotion_sliders : dict of str to ipywidgets.FloatSlider
        Emotion weights for :func:`sandbox.face.facs.mix_emotions`; CSS ``anima-emotion-<name>``.
    eye_opening, gaze_yaw, gaze_pitch, head_yaw, head_pitch, head_roll : ipywidgets.FloatSlider
    conform_sliders : dict of str to ipywidgets.FloatSlider
    preset : ipywidgets.Dropdown
        ``"generic"`` or one of :data:`sandbox.face.head_mesh.PRESETS`.
    path : str
        ``"morph"`` or ``"blend"``: which way the last update drew the face.
    weights : dict of str to float
        Per-half AU intensities of the last update (after saturation).
    readout : ipywidgets.HTML
    message : MessageLine
    state : FacePose
        What the last update showed.
    """

    def __init__(self, density: float = 0.8, width: int = 440, height: int = 480) -> None:
        super().__init__()
        self._generic = generic_face(density)
        self.face = self._generic
        self.viewer = _face_viewer(width, height)
        self.mesh = face_mesh(self.face)
        self.eyes = [_eye_mesh(self.face, f"eye-{side}", c)
                     for side, c in zip(("left", "right"), self.face.eye_centers)]
        self.head = p3.Group(children=[self.mesh, *self.eyes], name="head")
        self.viewer.add(self.head)
        self._blended = False  # the position buffer holds a blend (not the neutral face)
        self.path = "morph"
        self.weights: dict[str, float] = {}

        self._setting = False  # set while the lab moves its own sliders
        self.readout = ipw.HTML()
        self.readout.add_class("anima-face-readout")
        tabs = ipw.Tab(children=[
            self._au_panel(), self._emotion_panel(), self._eyes_and_head_panel(),
            self._individual_panel(),
        ], titles=("action units", "emotions", "eyes, head", "individual"))
        tabs.layout.width = "400px"
        sliders = [*self.au_sliders.values(), *self.emotion_sliders.values(), self.eye_opening,
                   self.gaze_yaw, self.gaze_pitch, self.head_yaw, self.head_pitch, self.head_roll]
        self._start([ipw.HBox([self.viewer.widget, tabs]), self.readout], [], watch=sliders,
                    throttle=0.0, css_class="anima-face-lab")

    # -- the control panels ---------------------------------------------------------------
    def _au_panel(self) -> ipw.VBox:
        """A left and a right slider per sided AU (one per midline AU), in :data:`AU_GROUPS`."""
        self.symmetric = ipw.Checkbox(value=True, description="move left and right together",
                                      indent=False)
        self.au_sliders: dict[str, ipw.FloatSlider] = {}
        groups = []
        for title, numbers in AU_GROUPS.items():
            rows = [ipw.HTML(f"<b>{title}</b>")]
            for n in numbers:
                au = ACTION_UNITS[n]
                rows.append(ipw.HTML(f"AU{n} {au.name}", layout=ipw.Layout(margin="4px 0 0 0")))
                keys = [f"AU{n}L", f"AU{n}R"] if au.sided else [f"AU{n}"]
                row = []
                for key in keys:
                    label = {"L": "left", "R": "right"}[key[-1]] if au.sided else "intensity"
                    # two to a row inside the tab: narrow labels leave the track its width
                    narrow = dict(width="165px", label_width="34px") if au.sided else dict(
                        width="185px")
                    s = _slider(label, 0.0, 1.0, css=f"anima-au-{key.lower()}", **narrow)
                    s.observe(self._mirror(key), names="value")
                    self.au_sliders[key] = s
                    row.append(s)
                rows.append(ipw.HBox(row))
            groups.append(ipw.VBox(rows))
        return ipw.VBox([self.symmetric, ipw.Accordion(
            children=groups, titles=tuple(AU_GROUPS), selected_index=2)])

    def _emotion_panel(self) -> ipw.VBox:
        """A weight slider per emotion, and a row of moods that set several at once."""
        self.emotion_sliders = {
            name: _slider(name, 0.0, 1.0, css=f"anima-emotion-{name}")
            for name in EMOTIONS if name != "neutral"}
        self.mood = ipw.ToggleButtons(options=["neutral", "slightly sad", "angrily surprised",
                                               "happy"], value=None, style={"button_width": "120px"})
        self.mood.observe(self._on_mood, names="value")
        return ipw.VBox([self.mood, *self.emotion_sliders.values()])

    def _eyes_and_head_panel(self) -> ipw.VBox:
        """Eye opening, gaze, and the head's turn, nod and tilt (degrees on the sliders)."""
        self.eye_opening = _slider("eye opening", -1.0, 1.0, css="anima-eye-opening")
        self.gaze_yaw = _slider("gaze left/right", -0.6, 0.6, step=0.02)
        self.gaze_pitch = _slider("gaze up/down", -0.45, 0.45, step=0.02)
        self.head_yaw = _slider("head turn (°)", -40.0, 40.0, step=1.0, css="anima-head-yaw")
        self.head_pitch = _slider("head nod (°)", -25.0, 25.0, step=1.0)
        self.head_roll = _slider("head tilt (°)", -25.0, 25.0, step=1.0)
        expressive = [self.eye_opening, self.gaze_yaw, self.gaze_pitch,
                      self.head_yaw, self.head_pitch, self.head_roll]
        return ipw.VBox(expressive)

    def _individual_panel(self) -> ipw.VBox:
        """The preset individuals and a slider per conformational parameter."""
        self.preset = ipw.Dropdown(options=["generic", *PRESETS], value="generic",
                                   description="individual")
        self.preset.add_class("anima-face-preset")
        self.preset.observe(self._on_preset, names="value")
        self.conform_sliders = {}
        for name, (low, high) in CONFORMATION_RANGES.items():
            s = _slider(name.replace("_", " "), low, high, value=1.0, step=0.01,
                        css=f"anima-conform-{name}")
            s.continuous_update = False  # a new face re-warps every field: on release only
            s.observe(self._on_conform, names="value")
            self.conform_sliders[name] = s
        return ipw.VBox([self.preset, *self.conform_sliders.values()])

    # -- callbacks ----------------------------------------------------------------------
    def _mirror(self, key: str):
        """A callback moving the other side of a sided AU with this one (when symmetric);
        registered before the base's, so the face updates once, with both sides moved."""
        def callback(change) -> None:
            if self._setting or not (self.symmetric.value and key[-1] in "LR"):
                return
            other = self.au_sliders[key[:-1] + ("R" if key[-1] == "L" else "L")]
            self._setting = True
            try:
                other.value = change["new"]
            finally:
                self._setting = False
        return callback

    def _on_mood(self, change) -> None:
        moods = {"neutral": {}, "slightly sad": {"sadness": 0.35},
                 "angrily surprised": {"surprise": 1.0, "anger": 0.5},
                 "happy": {"happiness": 1.0}}
        if change["new"] is None:
            return
        self.set_emotions(moods[change["new"]])

    def _on_preset(self, change) -> None:
        params = dict.fromkeys(CONFORMATION_RANGES, 1.0)
        if change["new"] in PRESETS:
            params |= dict(PRESETS[change["new"]])
        self._setting = True
        try:
            for name, s in self.conform_sliders.items():
                s.value = params[name]
        finally:
            self._setting = False
        self._on_conform(None)

    def _on_conform(self, _change) -> None:
        if self._setting:
            return
        face = None
        with self.message.catching():
            params = {name: s.value for name, s in self.conform_sliders.items()}
            face = conform(self._generic, **params)
        if face is not None:
            self.set_face(face)  # outside `catching()`, which would clear the update's note

    # -- public ---------------------------------------------------------------------------
    def set_action_units(self, intensities: Mapping[str, float]) -> None:
        """Set AU sliders (keys as in :attr:`au_sliders`, or ``"AU12"`` for both sides); others to 0."""
        self._setting = True
        try:
            for s in self.au_sliders.values():
                s.value = 0.0
            for key, value in intensities.items():
                targets = [key] if key in self.au_sliders else [f"{key}L", f"{key}R"]
                for k in targets:
                    if k not in self.au_sliders:
                        raise ValueError(f"unknown AU slider {key!r}; known: {', '.join(self.au_sliders)}")
                    self.au_sliders[k].value = float(value)
        finally:
            self._setting = False
        self.update()

    def set_emotions(self, weights: Mapping[str, float]) -> None:
        """Set the emotion sliders to ``weights`` (others to 0)."""
        self._setting = True
        try:
            for name, s in self.emotion_sliders.items():
                s.value = float(weights.get(name, 0.0))
        finally:
            self._setting = False
        self.update()

    def set_face(self, face: Face) -> None:
        """Show another individual (same topology): replaces positions and morph targets."""
        names, fields = action_unit_basis(face, MORPH_KEYS)
        geometry = self.mesh.geometry
        with self.mesh.hold_sync():
            for attr, d in zip(geometry.morphAttributes["position"], fields):
                attr.array = float32_array("target", face.vertices + d)
            for eye, c in zip(self.eyes, face.eye_centers, strict=True):
                with eye.hold_sync():
                    eye.position = tuple(map(float, c))
                    eye.scale = (face.eye.radius / self._generic.eye.radius,) * 3
        self.face = face
        self._blended = True  # force the position buffer to be rewritten
        self.update()

    def compute(self) -> FacePose:
        """The core's pose for the sliders: AU intensities, emotions, eyes and head."""
        units = {k: s.value for k, s in self.au_sliders.items() if s.value}
        emotions = {k: s.value for k, s in self.emotion_sliders.items() if s.value}
        raw = dict(units)
        for name, w in emotions.items():
            for comp, a in mix_emotions({name: w}).items():
                raw[comp] = raw.get(comp, 0.0) + a
        result = pose(self.face, units, emotions=emotions, eye_opening=self.eye_opening.value,
                      gaze=(self.gaze_yaw.value, self.gaze_pitch.value))
        q, position = head_transform(self.face, *np.radians(
            [self.head_yaw.value, self.head_pitch.value, self.head_roll.value]))
        over = {k: v for k, v in raw.items() if v > 1.0 + 1e-9}
        return FacePose(result, np.asarray(q), np.asarray(position), over)

    def show(self, state: FacePose) -> None:
        """Morph targets when three.js can blend them, else the core's blended positions."""
        result = state.result
        self.weights = dict(result.action_units)
        influences, active = morph_influences(self.weights)
        geometry = self.mesh.geometry
        if active <= MAX_INFLUENCES:
            self.path = "morph"
            if self._blended:
                geometry.attributes["position"].array = float32_array("vertices", self.face.vertices)
                geometry.attributes["normal"].array = float32_array("normals", self.face.normals)
                self._blended = False
            self.mesh.morphTargetInfluences = [float(x) for x in influences]
        else:
            self.path = "blend"
            self.mesh.morphTargetInfluences = [0.0] * len(MORPH_KEYS)
            geometry.attributes["position"].array = float32_array("blend", result.vertices)
            geometry.attributes["normal"].array = float32_array(
                "normals", vertex_normals(result.vertices, self.face.faces))
            self._blended = True
        for eye, q in zip(self.eyes, result.eye_quats, strict=True):
            eye.quaternion = threejs_quat_tuple(q)
        with self.head.hold_sync():
            self.head.quaternion = threejs_quat_tuple(state.head_quat)
            self.head.position = tuple(map(float, state.head_position))
        shown = ", ".join(f"{k} {v:.2f}" for k, v in sorted(self.weights.items()) if v) or "neutral"
        how = (f"{active} morph targets blended by three.js" if self.path == "morph" else
               f"{active} targets needed, more than three.js r97's {MAX_INFLUENCES}: "
               "positions written from the core's blend")
        self.readout.value = f"<b>{how}</b> · {shown}"

    def update(self) -> None:
        """Pose the face from the sliders (not while the lab moves its own sliders); a note
        follows when AU halves saturate."""
        if self._setting:
            return
        before = self.state
        super().update()
        over = self.state.saturated if self.state is not before else {}
        if over and not self.message.text:  # after the guard, which clears on success
            key, value = max(over.items(), key=lambda kv: kv[1])
            self.message.show(
                f"{len(over)} AU halves sum past 1 (largest {key} at {value:.2f}); "
                "saturated at 1: a muscle contracts at most fully", "info")


def lip_sync_influences(clip, keys: Sequence[str], fps: float = LIP_SYNC_FPS):
    """Sample a lip-sync clip as morph influences: times (m,) and values (m, len(morph_keys)).

    ``keys`` are two-sided or midline :data:`MORPH_KEYS` entries; the visemes are symmetric,
    so each key's intensity is that of its (equal) halves.
    """
    start, end = float(clip.times[0]), float(clip.times[-1])
    t = np.linspace(0.0, end + 0.25, int(np.ceil((end + 0.25) * fps)) + 1)
    a = lip_sync_action_units(clip, np.clip(t, start, end))
    cols = []
    for key in keys:
        half = f"{key}L" if f"{key}L" in a else key
        cols.append(a[half])
    return t, np.stack(cols, axis=1)


class LipSyncView(Lab):
    """A phoneme track played on the face in 3D, with play, pause and a scrubber.

    The clip is sampled once at :data:`LIP_SYNC_FPS` as morph influences (:attr:`influences`);
    :attr:`player` steps through those frames from a kernel timer, sending one short list
    (``Mesh.morphTargetInfluences``, ``len(keys)`` numbers) per frame; the GPU blends.

    Parameters
    ----------
    phonemes : sequence of (str, float, float), optional
        ARPAbet phoneme, start, end (s); :data:`DEMO_PHRASE` ("hello, world") by default.
    density, width, height : as for :class:`FaceLab`.

    Attributes
    ----------
    clip : sandbox.face.visemes.LipSync
    morph_keys : tuple of str
        The morph targets the clip animates.
    times, influences : ndarray
        The frames: (m,) seconds and (m, len(morph_keys)).
    player : widgets.base.timer_player.TimerPlayer
        Play, Pause and the scrubber; ``player.seek(t)`` shows the mouth at ``t`` seconds.
    message : MessageLine
    """

    def __init__(self, phonemes=DEMO_PHRASE, density: float = 0.8, width: int = 620,
                 height: int = 460) -> None:
        super().__init__()
        self.clip = lip_sync_track(phonemes)
        self.face = generic_face(density)
        self.viewer = _face_viewer(width, height)
        self.morph_keys = ("AU10", "AU17", "AU18", "AU20", "AU22", "AU23", "AU24", "AU25", "AU26")
        self.mesh = face_mesh(self.face, keys=self.morph_keys)
        self.viewer.add(self.mesh)
        for s, c in zip(("left", "right"), self.face.eye_centers):
            self.viewer.add(_eye_mesh(self.face, f"eye-{s}", c))
        words = " ".join(p for p, _, _ in phonemes)
        caption = ipw.HTML(f"phonemes: <code>{words}</code> · visemes: {' '.join(self.clip.visemes)}")
        self._start(lambda: [self.viewer.widget, self.player.widget, caption], [],
                    css_class="anima-lipsync")

    def compute(self) -> tuple[np.ndarray, np.ndarray]:
        """The clip's frames: times (m,) and morph influences (m, len(morph_keys))."""
        return lip_sync_influences(self.clip, self.morph_keys)

    def show(self, state: tuple[np.ndarray, np.ndarray]) -> None:
        """A timer player over the frames."""
        self.times, self.influences = state
        self.player = TimerPlayer(self.times, self.show_frame, LIP_SYNC_FPS, message=self.message)

    def show_frame(self, i: int) -> None:
        """Show the mouth of frame ``i`` (at ``times[i]``)."""
        self.mesh.morphTargetInfluences = [float(x) for x in self.influences[i]]

def default_expression_tracks() -> dict[str, Track]:
    """Three keyed expressive parameters over 3.2 s: a glance left and back, a blink, a smile.

    ``"head yaw"`` (radians, TCB with the default tension 0: smooth, it may overshoot a
    little), ``"eye opening"`` in [-1, 1] and ``"happiness"`` in [0, 1] (tension 1: flat
    tangents at every key, so the curve never leaves the range of its keys and
    :func:`sandbox.face.facs.pose` never sees an intensity outside [0, 1]).
    """
    flat = {"interpolation": "tcb", "tension": 1.0}
    return {
        "head yaw": Track([0.0, 0.9, 1.9, 3.2], [0.0, 0.45, -0.15, 0.0]),
        "eye opening": Track([0.0, 0.8, 1.0, 1.2, 2.2, 3.2], [0.0, 0.6, -1.0, 0.6, 0.0, 0.0], **flat),
        "happiness": Track([0.0, 0.6, 1.6, 2.6, 3.2], [0.0, 0.0, 1.0, 1.0, 0.0], **flat),
    }


def _snap(values: np.ndarray, low: float, high: float, tol: float = 1e-9) -> np.ndarray:
    """Round-off just past a bound (a Hermite segment between equal keys) onto the bound."""
    values = np.asarray(values, dtype=float)
    near = ((values < low) & (values > low - tol)) | ((values > high) & (values < high + tol))
    return np.where(near, np.clip(values, low, high), values)


def expression_frames(face: Face, tracks: Mapping[str, Track], fps: float = LIP_SYNC_FPS):
    """Sample keyed expressive parameters and pose the face with the core at every frame.

    Parameters
    ----------
    face : Face
    tracks : mapping of str to sandbox.keyframing.track.Track
        ``"head yaw"`` (radians about +y, optional), ``"eye opening"`` (optional, in
        [-1, 1]) and any emotion names of :data:`sandbox.face.facs.EMOTIONS` (weights in [0, 1]).
    fps : float
        Frames per second.

    Returns
    -------
    times : ndarray, shape (m,)
        From the earliest key to the latest, both included.
    weights : list of dict
        Per-half AU intensities of :func:`sandbox.face.facs.pose` at each frame.
    head : ndarray, shape (m, 7)
        Head quaternion [s, x, y, z] and position (:func:`sandbox.face.facs.head_transform`)
        at each frame.

    Raises
    ------
    ValueError
        An unknown track name, or a sampled value :func:`sandbox.face.facs.pose` refuses (an
        eye opening or emotion weight that overshoots its range between keys).
    """
    emotions = [k for k in tracks if k not in ("head yaw", "eye opening")]
    unknown = [k for k in emotions if k not in EMOTIONS]
    if unknown:
        raise ValueError(f"tracks: unknown names {unknown}; expected 'head yaw', 'eye opening' "
                         f"or emotions {', '.join(EMOTIONS)}")
    if not tracks:
        raise ValueError("tracks: expected at least one Track, received none")
    start = min(tr.start for tr in tracks.values())
    end = max(tr.end for tr in tracks.values())
    times = np.linspace(start, end, int(np.ceil((end - start) * fps)) + 1)
    zero = np.zeros_like(times)
    yaw = tracks["head yaw"](times) if "head yaw" in tracks else zero
    opening = _snap(tracks["eye opening"](times), -1.0, 1.0) if "eye opening" in tracks else zero
    levels = {k: _snap(tracks[k](times), 0.0, 1.0) for k in emotions}
    weights, head = [], np.empty((times.size, 7))
    for i in range(times.size):
        result = pose(face, emotions={k: float(v[i]) for k, v in levels.items()},
                      eye_opening=float(opening[i]))
        weights.append(dict(result.action_units))
        q, position = head_transform(face, float(yaw[i]), 0.0, 0.0)
        head[i, :4], head[i, 4:] = q, position
    return times, weights, head


class ExpressionKeysView(Lab):
    """Expressive parameters keyed like any other parameter (§17.4.1), played on the face.

    Head yaw, eye opening and emotion weights are :class:`sandbox.keyframing.track.Track` objects;
    :func:`expression_frames` samples them at :data:`LIP_SYNC_FPS` and poses the face with
    :func:`sandbox.face.facs.pose` at each frame. :attr:`player` steps the frames from a kernel
    timer (as in :class:`LipSyncView`): each tick sends the morph influences of the few AUs in
    use and the head group's quaternion and position.

    Parameters
    ----------
    tracks : mapping of str to Track, optional
        As for :func:`expression_frames`; :func:`default_expression_tracks` by default.
    density, width, height : as for :class:`FaceLab`.

    Attributes
    ----------
    tracks : dict of str to Track
    morph_keys : tuple of str
        The morph targets used (those some frame needs, in :data:`MORPH_KEYS` order).
    times : ndarray, shape (m,)
    influences : ndarray, shape (m, len(morph_keys))
    head_frames : ndarray, shape (m, 7)
        Head quaternion [s, x, y, z] and position per frame.
    mesh, head : pythreejs.Mesh, pythreejs.Group
    player : widgets.base.timer_player.TimerPlayer
        As for :class:`LipSyncView`.
    message : MessageLine
    """

    def __init__(self, tracks: Mapping[str, Track] | None = None, density: float = 0.8,
                 width: int = 620, height: int = 460) -> None:
        super().__init__()
        self.tracks = dict(default_expression_tracks() if tracks is None else tracks)
        self.face = generic_face(density)
        self.times, weights, self.head_frames = expression_frames(self.face, self.tracks)
        full = np.stack([morph_influences(w)[0] for w in weights])
        used = np.flatnonzero(np.any(full != 0.0, axis=0))
        if used.size == 0:
            used = np.array([_INDEX["AU26"]])
        self.morph_keys = tuple(MORPH_KEYS[i] for i in used)
        self.influences = full[:, used]
        if max(np.count_nonzero(row) for row in self.influences) > MAX_INFLUENCES:
            raise ValueError(f"tracks: a frame needs more than {MAX_INFLUENCES} morph targets; "
                             "key fewer emotions at once")
        self.viewer = _face_viewer(width, height)
        self.mesh = face_mesh(self.face, keys=self.morph_keys)
        eyes = [_eye_mesh(self.face, f"eye-{s}", c)
                for s, c in zip(("left", "right"), self.face.eye_centers)]
        self.head = p3.Group(children=[self.mesh, *eyes], name="head")
        self.viewer.add(self.head)
        names = ", ".join(f"{k} ({tr.keys.times.size} keys)" for k, tr in self.tracks.items())
        caption = ipw.HTML(f"keyed: {names} · morph targets: {' '.join(self.morph_keys)}")
        self._start(lambda: [self.viewer.widget, self.player.widget, caption], [],
                    css_class="anima-expression-keys")

    def compute(self) -> np.ndarray:
        """The frame times (m,) the player steps through (the frames are made once)."""
        return self.times

    def show(self, state: np.ndarray) -> None:
        """A timer player over the frames, showing the first."""
        self.player = TimerPlayer(state, self.show_frame, LIP_SYNC_FPS, message=self.message)
        self.show_frame(0)

    def show_frame(self, i: int) -> None:
        """Show frame ``i`` (at ``times[i]``): its influences and head turn."""
        with self.head.hold_sync():
            self.head.quaternion = threejs_quat_tuple(self.head_frames[i, :4])
            self.head.position = tuple(map(float, self.head_frames[i, 4:]))
        self.mesh.morphTargetInfluences = [float(x) for x in self.influences[i]]
