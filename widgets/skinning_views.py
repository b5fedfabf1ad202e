"""Views of skinning: a tube arm skinned rigidly and smoothly, side by side, as the elbow bends.

:class:`SkinningLab` shows the same tube arm (:func:`sandbox.kinematics.skinning.tube_arm`) twice in one 3D
view: on the left every vertex rides with its nearest bone (:func:`sandbox.kinematics.skinning.rigid_skin`),
on the right the joints' transforms are blended with weights from distance falloff
(:func:`sandbox.kinematics.skinning.linear_blend_skin`). The weights are painted as vertex colours (blue
upper arm, orange forearm, green hand; mixtures in the blend zones). Sliders bend the elbow and
twist the wrist (degrees, a UI quantity) and set the falloff width; a toggle applies the core's
:func:`sandbox.kinematics.skinning.corrective_bulge` at the elbow. Each change replaces the meshes' position
buffers in place; a readout gives how thick the elbow and the wrist stay.

Static figures plot the weights along the arm and the thickness at the elbow and the wrist
against the bend and twist angles.

Every vertex position is computed by the core; this module only converts and draws.
Conventions: y up, metres, the arm along +x at rest, the elbow bending about +z (the forearm
lifts towards +y), the wrist twisting about the bone (x).

Taught in: chapters/07_skinning.ipynb
"""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import numpy.typing as npt
import pythreejs as p3

from sandbox.checks import check_in_range, check_positive
from sandbox.kinematics import (
    TubeArm,
    bone_distances,
    corrective_bulge,
    dense_weights,
    distance_weights,
    forward_kinematics_vectorized,
    linear_blend_skin,
    nearest_joint,
    rigid_skin,
    tube_arm,
)

from .base.controls import slider
from .base.convert import float32_array
from .base.lab import Lab
from .base.static_figure import StaticFigure
from .base.style import (
    AMBER,
    BRIGHT_BLUE,
    CHARCOAL_GRAY,
    DARK_GRAY,
    GRAPHITE,
    GRAY,
    GREEN,
    SILVER_GRAY,
)
from .base.view_parts import label_sprite
from .base.viewer import Viewer3D

__all__ = ["JOINT_COLOURS", "SkinningLab", "arm_pose", "show_skinning", "skin_thickness",
           "thickness_figure", "weight_colours", "weights_figure"]

#: Colour of each bone's weight (by the joint that owns the bone: shoulder, elbow, wrist).
JOINT_COLOURS = {"shoulder": BRIGHT_BLUE, "elbow": AMBER, "wrist": GREEN, "hand": SILVER_GRAY}
_BULGE_RADIUS = 0.11   # m: reach of the corrective around the elbow (about twice the radius)


def _rgb(colour: str) -> np.ndarray:
    return np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)]) / 255.0


def weight_colours(weights: npt.ArrayLike, indices: npt.ArrayLike, names) -> np.ndarray:
    """Vertex colours (V, 3) in [0, 1]: each joint's colour times its weight, summed."""
    palette = np.array([_rgb(JOINT_COLOURS.get(n, GRAY)) for n in names])
    return dense_weights(weights, indices, len(names)) @ palette


def arm_pose(arm: TubeArm, elbow: float = 0.0, twist: float = 0.0, degrees: bool = True) -> np.ndarray:
    """The tube arm's pose with the elbow bent by ``elbow`` and the wrist twisted by ``twist``
    about the bone (degrees by default); clamped to the joint limits."""
    return arm.skeleton.clamp(arm.skeleton.make_pose({"elbow": elbow, "wrist": [twist, 0.0, 0.0]},
                                                     degrees=degrees))


def _near(arm: TubeArm, joint: str, reach: float) -> tuple[np.ndarray, np.ndarray]:
    j = arm.skeleton.index(joint)
    centre = arm.rest_transforms[j, :3, 3]
    near = np.linalg.norm(arm.rest_vertices - centre, axis=1) < reach
    return near, np.linalg.norm(arm.rest_vertices[near] - centre, axis=1)


def skin_thickness(arm: TubeArm, vertices: npt.ArrayLike, pose: npt.ArrayLike,
                   joint: str = "elbow") -> float:
    """How thick the skin stays at a joint: the smallest distance of the skin near the joint
    (within 1.1 tube radii at rest) from the joint's centre now, over the same at rest (1 for
    the rest pose; 0 when the skin collapses onto the joint)."""
    radius = float(np.abs(arm.rest_vertices[:, 1:]).max())
    near, r0 = _near(arm, joint, 1.1 * radius)
    centre = forward_kinematics_vectorized(arm.skeleton, pose)[arm.skeleton.index(joint), :3, 3]
    r = np.linalg.norm(np.asarray(vertices)[near] - centre, axis=1)
    return float(r.min() / r0.min())


class SkinningLab(Lab):
    """A tube arm skinned rigidly (left) and smoothly (right), bent and twisted by sliders.

    A :class:`~widgets.base.lab.Lab`: a change of any control (throttled) asks the core for
    the pose, the smooth weights (only when the blend zone moved) and both skins, then
    replaces the meshes' buffers in place and rewrites the readout.

    Parameters
    ----------
    arm : TubeArm, optional
        Default :func:`sandbox.kinematics.skinning.tube_arm`.
    elbow, twist : float
        Starting elbow bend (0 to 150°) and wrist twist (±180°), degrees.
    falloff : float
        Width of the blend zone of :func:`sandbox.kinematics.skinning.distance_weights` (m).
    bulge : bool
        Start with the corrective bulge on.

    Attributes
    ----------
    viewer : Viewer3D
    rigid_mesh, smooth_mesh : pythreejs.Mesh
        Their ``geometry.attributes["position"].array`` is what the core computed (float32).
    elbow_slider, twist_slider, falloff_slider : ipywidgets.FloatSlider
        CSS classes ``anima-skin-elbow``, ``anima-skin-twist``, ``anima-skin-falloff``.
    bulge_toggle : ipywidgets.Checkbox
    readout : ipywidgets.HTML
    message : MessageLine
    state : dict
        What is shown: ``"pose"`` (radians), ``"falloff"`` (m), ``"bulge"`` (bool),
        ``"weights"`` and ``"indices"`` (V, K), the vertices ``"rigid"``, ``"smooth"`` and
        ``"smooth_raw"`` (V, 3; the smooth skin before the bulge) and the ``"joints"``
        (J, 3) the bones are drawn between.
    weights, indices : ndarray, shape (V, K)
        Smooth-skinning weights and their joints (from ``state``); ``rigid_joints`` (V,)
        the nearest bone.

    Taught in: chapters/07_skinning.ipynb
    """

    def __init__(self, arm: TubeArm | None = None, elbow: float = 90.0, twist: float = 0.0,
                 falloff: float = 0.06, bulge: bool = False, width: int = 760,
                 height: int = 400) -> None:
        super().__init__()
        self.arm = tube_arm() if arm is None else arm
        self.distances = bone_distances(self.arm.skeleton, self.arm.rest_vertices)
        self.rigid_joints = nearest_joint(self.distances)
        self._build_controls(elbow, twist, falloff, bulge)
        self._build_scene(width, height)
        self._start([self.viewer.widget], [self.elbow_slider, self.twist_slider,
                                           self.falloff_slider, self.bulge_toggle],
                    throttle=0.04, below=[self.legend, self.readout], css_class="anima-skinning")

    def _build_scene(self, width: int, height: int) -> None:
        """The viewer with both arms side by side, their bones and labels."""
        sk = self.arm.skeleton
        length = float(self.arm.rest_vertices[:, 0].max())
        gap, lift = 0.28 * length, 0.2 * length  # arms side by side, above the floor grid
        self.offsets = {"rigid": np.array([-length - 0.5 * gap, lift, 0.0]),
                        "smooth": np.array([0.5 * gap, lift, 0.0])}
        centre = np.array([0.0, lift + 0.22 * length, 0.0])
        self.viewer = Viewer3D(width=width, height=height, target=centre,
                               camera_position=centre + np.array([0.0, 0.4, 1.7]) * length,
                               grid_size=4 * length, grid_divisions=16, axes_size=0.0)
        faces = self.arm.faces.ravel()
        index_type = np.uint16 if self.arm.rest_vertices.shape[0] < 65_536 else np.uint32
        self._index = faces.astype(index_type)
        rigid_w = np.ones((self.rigid_joints.size, 1))
        self.rigid_mesh = self.viewer.add(self._mesh(
            "skin-rigid", weight_colours(rigid_w, self.rigid_joints[:, None], sk.names)))
        # the smooth skin's colours are its weights: the first show paints them
        self.smooth_mesh = self.viewer.add(self._mesh(
            "skin-smooth", np.zeros_like(self.arm.rest_vertices)))
        self.bones = {}
        for side in ("rigid", "smooth"):
            geometry = p3.BufferGeometry(attributes={"position": p3.BufferAttribute(
                np.zeros((2 * len(sk.bones), 3), dtype=np.float32))})
            self.bones[side] = self.viewer.add(p3.LineSegments(
                geometry, p3.LineBasicMaterial(color=GRAPHITE, depthTest=False, linewidth=2),
                name=f"skin-{side}-bones", position=tuple(self.offsets[side])))
            label = "rigid: nearest bone" if side == "rigid" else "smooth: linear blend"
            self.viewer.add(label_sprite(f"skin-{side}-label", label,
                                         self.offsets[side] + [0.5 * length, -0.17 * length, 0.1 * length],
                                         CHARCOAL_GRAY, height=0.075 * length))

    def _build_controls(self, elbow: float, twist: float, falloff: float, bulge: bool) -> None:
        """Sliders, the bulge toggle, the legend and the readout."""
        def bounded(description, value, low, high, step, css):
            value = float(check_in_range(description, value, low, high))
            return slider(description, value, low, high, step, width="340px", css_class=css,
                          readout_format=".0f" if step >= 1 else ".3f")

        self.elbow_slider = bounded("elbow bend (°)", elbow, 0.0, 150.0, 1.0, "anima-skin-elbow")
        self.twist_slider = bounded("wrist twist (°)", twist, -180.0, 180.0, 1.0, "anima-skin-twist")
        self.falloff_slider = bounded("blend zone (m)", check_positive("falloff", falloff, strict=False),
                                     0.0, 0.2, 0.005, "anima-skin-falloff")
        self.bulge_toggle = ipw.Checkbox(value=bool(bulge), description="corrective bulge at the elbow",
                                         indent=False)
        self.bulge_toggle.add_class("anima-skin-bulge")
        self.readout = ipw.HTML()
        self.readout.add_class("anima-skin-readout")
        legend = " ".join(f"<span style='color:{JOINT_COLOURS[n]}'>■</span> {w}" for n, w in
                          (("shoulder", "upper arm"), ("elbow", "forearm"), ("wrist", "hand")))
        self.legend = ipw.HTML(f"<div style='font-size:12px'>weights: {legend}</div>")

    def _mesh(self, name: str, colours: np.ndarray) -> p3.Mesh:
        geometry = p3.BufferGeometry(
            attributes={
                "position": p3.BufferAttribute(float32_array("rest", self.arm.rest_vertices)),
                "color": p3.BufferAttribute(float32_array("colours", colours)),
            },
            index=p3.BufferAttribute(self._index, normalized=False))
        material = p3.MeshStandardMaterial(vertexColors="VertexColors", flatShading=True,
                                           roughness=0.6, metalness=0.0, side="DoubleSide")
        side = "rigid" if "rigid" in name else "smooth"
        return p3.Mesh(geometry, material, name=name, position=tuple(self.offsets[side]))

    # -- state ---------------------------------------------------------------------------------
    @property
    def weights(self) -> np.ndarray:
        """Smooth-skinning weights (V, K) shown now (``state["weights"]``)."""
        return self.state["weights"]

    @property
    def indices(self) -> np.ndarray:
        """The joints (V, K) of :attr:`weights` (``state["indices"]``)."""
        return self.state["indices"]

    def pose(self) -> np.ndarray:
        """The arm's pose for the sliders (radians, from the core's skeleton)."""
        return arm_pose(self.arm, self.elbow_slider.value, self.twist_slider.value)

    def deform(self) -> dict[str, np.ndarray]:
        """``{"rigid", "smooth", "smooth_raw"}`` vertices (V, 3) for the current controls."""
        state = self.compute()
        return {k: state[k] for k in ("rigid", "smooth", "smooth_raw")}

    def set_falloff(self, falloff: float) -> None:
        """Set the blend zone (m, within the slider's range; 0 gives rigid skinning): new
        smooth weights, shown at once."""
        s = self.falloff_slider
        s.value = float(check_in_range("falloff", falloff, s.min, s.max))

    # -- the core call and the view ------------------------------------------------------------
    def compute(self) -> dict:
        """Both skins from the core for the controls (see :attr:`state` for the keys); the
        weights are those shown unless the blend zone moved."""
        a = self.arm
        falloff = float(self.falloff_slider.value)
        shown = self.state
        if shown is not None and shown["falloff"] == falloff:
            weights, indices = shown["weights"], shown["indices"]
        else:
            weights, indices = distance_weights(self.distances, falloff)
        pose = self.pose()
        P = forward_kinematics_vectorized(a.skeleton, pose)
        rigid = rigid_skin(a.rest_vertices, self.rigid_joints, a.rest_transforms, P)
        smooth = linear_blend_skin(a.rest_vertices, weights, indices, a.rest_transforms, P)
        bulge = bool(self.bulge_toggle.value)
        fixed = smooth
        if bulge:
            e = a.skeleton.index("elbow")
            fixed = corrective_bulge(smooth, a.rest_vertices, a.rest_transforms[e, :3, 3],
                                     P[e, :3, 3], radius=_BULGE_RADIUS)
        return {"pose": pose, "falloff": falloff, "bulge": bulge, "weights": weights,
                "indices": indices, "rigid": rigid, "smooth": fixed, "smooth_raw": smooth,
                "joints": P[:, :3, 3]}

    def show(self, state: dict) -> None:
        """Replace the position buffers in place (and the colours when the weights are new),
        move the bones and rewrite the readout."""
        shown = self.state
        if shown is None or state["weights"] is not shown["weights"]:
            self.smooth_mesh.geometry.attributes["color"].array = float32_array(
                "colours", weight_colours(state["weights"], state["indices"],
                                          self.arm.skeleton.names))
        for side, mesh in (("rigid", self.rigid_mesh), ("smooth", self.smooth_mesh)):
            mesh.geometry.attributes["position"].array = float32_array(side, state[side])
        segments = float32_array("bones", state["joints"][self.arm.skeleton.bones.ravel()])
        for side in ("rigid", "smooth"):
            self.bones[side].geometry.attributes["position"].array = segments
        self.readout.value = self._readout(state)

    def _readout(self, state: dict) -> str:
        pose = state["pose"]
        elbow = {k: skin_thickness(self.arm, state[k], pose, "elbow")
                 for k in ("rigid", "smooth", "smooth_raw")}
        wrist = skin_thickness(self.arm, state["smooth"], pose, "wrist")
        bulge = (f", with the bulge {elbow['smooth']:.0%}" if state["bulge"] else "")
        warn = ""
        if elbow["smooth_raw"] < 0.7:
            warn += " <b style='color:#c92a2a'>collapsing elbow</b>"
        if wrist < 0.5:
            warn += " <b style='color:#c92a2a'>candy wrapper at the wrist</b>"
        return (f"<div style='font-size:12px'>elbow thickness (of rest): rigid {elbow['rigid']:.0%}, "
                f"smooth {elbow['smooth_raw']:.0%}{bulge}; smooth wrist {wrist:.0%}.{warn}</div>")


def show_skinning(**options) -> SkinningLab:
    """One call: a :class:`SkinningLab` (see its parameters)."""
    return SkinningLab(**options)


# -- static figures ------------------------------------------------------------------------------

def weights_figure(arm: TubeArm | None = None, falloffs=(0.0, 0.03, 0.06, 0.12),
                   figsize=(8.4, 2.8)) -> StaticFigure:
    """Each bone's weight along the arm (by the vertices' rest x) for several falloff widths."""
    arm = tube_arm() if arm is None else arm
    D = bone_distances(arm.skeleton, arm.rest_vertices)
    order = np.argsort(arm.axial, kind="stable")
    fig = StaticFigure(figsize=figsize, dpi=100)
    axes = fig.subplots(1, len(falloffs), sharey=True)
    joints = arm.rest_transforms[:, 0, 3]
    for ax, falloff in zip(np.atleast_1d(axes), falloffs, strict=True):
        w, j = distance_weights(D, falloff)
        dense = dense_weights(w, j, arm.skeleton.n_joints)
        for k, name in enumerate(arm.skeleton.names[:-1]):
            ax.plot(arm.axial[order], dense[order, k], color=JOINT_COLOURS[name], lw=1.8,
                    label={"shoulder": "upper arm", "elbow": "forearm", "wrist": "hand"}[name])
        for x in joints[1:3]:
            ax.axvline(x, color="0.6", ls=":", lw=0.9)
        ax.set_title(f"falloff {falloff:g} m" + (" (rigid)" if falloff == 0 else ""), fontsize=9)
        ax.set_xlabel("x along the arm (m)")
        ax.grid(True, alpha=0.25)
    np.atleast_1d(axes)[0].set_ylabel("weight")
    np.atleast_1d(axes)[0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def thickness_figure(arm: TubeArm | None = None, falloff: float = 0.06,
                     figsize=(8.4, 3.0)) -> StaticFigure:
    """Left: elbow thickness against the bend for rigid, linear blend and linear blend with
    the corrective bulge. Right: the smooth skin's wrist thickness against the twist (the
    candy wrapper)."""
    arm = tube_arm() if arm is None else arm
    D = bone_distances(arm.skeleton, arm.rest_vertices)
    w, j = distance_weights(D, falloff)
    rigid_j = nearest_joint(D)
    e = arm.skeleton.index("elbow")
    bends = np.linspace(0.0, 150.0, 31)
    rows = []
    for b in bends:
        pose = arm_pose(arm, b)
        P = forward_kinematics_vectorized(arm.skeleton, pose)
        lbs = linear_blend_skin(arm.rest_vertices, w, j, arm.rest_transforms, P)
        fixed = corrective_bulge(lbs, arm.rest_vertices, arm.rest_transforms[e, :3, 3],
                                 P[e, :3, 3], radius=_BULGE_RADIUS)
        rigid = rigid_skin(arm.rest_vertices, rigid_j, arm.rest_transforms, P)
        rows.append([skin_thickness(arm, v, pose) for v in (rigid, lbs, fixed)])
    rows = np.array(rows)
    twists = np.linspace(0.0, 180.0, 37)
    wrist = []
    for t in twists:
        pose = arm_pose(arm, 0.0, t)
        P = forward_kinematics_vectorized(arm.skeleton, pose)
        wrist.append(skin_thickness(arm, linear_blend_skin(arm.rest_vertices, w, j,
                                                           arm.rest_transforms, P), pose, "wrist"))
    fig = StaticFigure(figsize=figsize, dpi=100)
    ax1, ax2 = fig.subplots(1, 2)
    for k, (label, colour) in enumerate((("rigid", DARK_GRAY), ("linear blend", AMBER),
                                         ("linear blend + bulge", BRIGHT_BLUE))):
        ax1.plot(bends, 100 * rows[:, k], color=colour, lw=2, label=label)
    ax1.set_xlabel("elbow bend (°)")
    ax1.set_ylabel("elbow thickness (% of rest)")
    ax1.legend(fontsize=8)
    ax2.plot(twists, 100 * np.array(wrist), color=AMBER, lw=2, label="linear blend")
    ax2.plot(twists, 100 * np.abs(np.cos(np.deg2rad(twists) / 2)), "k:", lw=1,
             label="|cos(twist / 2)|")
    ax2.set_xlabel("wrist twist (°)")
    ax2.set_ylabel("wrist thickness (% of rest)")
    ax2.legend(fontsize=8)
    for ax in (ax1, ax2):
        ax.set_ylim(0, 110)
        ax.grid(True, alpha=0.25)
    fig.tight_layout()
    return fig
