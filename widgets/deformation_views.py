"""Views of global deformations: a bar, a cylinder or an arm tapered, twisted and bent, and a
keyed twist.

:class:`GlobalDeformLab` deforms a solid (:func:`sandbox.deformation.shapes.bar_mesh`,
:func:`sandbox.deformation.shapes.cylinder_mesh`, or the character part
:func:`sandbox.deformation.shapes.arm_mesh`, chapter 07's arm stood up) with Barr's taper,
twist and bend (:mod:`sandbox.deformation.global_deform`, each bound to its slider by
:func:`sandbox.deformation.deformer`), one after another in the order the menu names,
through :func:`sandbox.deformation.compose`. Sliders set the three parameters and a menu the
axis they act along; a faint wireframe keeps the undeformed shape in view, and a readout says
how far the same deformers applied in the reverse order would put the vertices (order
matters). Each change replaces the mesh's position buffer in place.

:class:`KeyedTwistView` keys the twist angle in time with chapter 02's
:class:`sandbox.keyframing.Track` (0 at t = 0, then three keys a student sets, over 3 s),
samples it, twists the solid at every frame with :func:`sandbox.deformation.twist` and plays
the frames in the browser as a :class:`~widgets.base.flipbook.Flipbook` (three.js tracks move
objects, not the contents of their buffers).

Every vertex position is computed by the core; this module only builds the parameter
functions from the sliders, converts and draws. Conventions: y up, the solids standing on the
floor along +y; angles in degrees on the sliders (a UI quantity), radians in the core.

Taught in: chapters/05_deformations.ipynb
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from functools import partial

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from sandbox.checks import check_choice, check_in_range
from sandbox.deformation import (
    AXES,
    SolidMesh,
    arm_mesh,
    bar_mesh,
    compose,
    cylinder_mesh,
    deformer,
    twist,
)
from sandbox.keyframing import TRACK_INTERPOLATIONS, Track, frame_times

from .base.controls import slider
from .base.convert import float32_array
from .base.flipbook import Flipbook, flipbook_duration
from .base.lab import ClipView, Lab
from .base.style import GRAY, STEEL_BLUE, TERRACOTTA
from .base.viewer import Viewer3D

__all__ = [
    "DEFORMERS",
    "KEY_TIMES",
    "ORDERS",
    "SOLIDS",
    "GlobalDeformLab",
    "KeyedTwistView",
    "order_label",
    "show_global_deform",
    "show_keyed_twist",
    "solid",
    "taper_profile",
]

#: The solids a student picks from, built by the core.
SOLIDS: dict[str, Callable[[], SolidMesh]] = {
    "bar": partial(bar_mesh, (0.4, 1.6, 0.4), (4, 16, 4)),
    "cylinder": partial(cylinder_mesh, 0.22, 1.6, 28, 16),
    "arm": arm_mesh,
}
#: The deformers of the lab, in their default order.
DEFORMERS = ("taper", "twist", "bend")
#: Every order of the three deformers (the first applied first).
ORDERS = tuple(itertools.permutations(DEFORMERS))
#: Times (s) of the twist keys after the one at t = 0 (the keyed angle there is 0).
KEY_TIMES = (1.0, 2.0, 3.0)
_FPS = 20.0


def order_label(order: Sequence[str]) -> str:
    """The menu's label of an order: ``"taper, twist, bend"`` (the first applied first)."""
    return ", ".join(order)


def solid(name: str) -> SolidMesh:
    """The solid ``name`` of :data:`SOLIDS` (a new mesh from the core)."""
    return SOLIDS[check_choice("mesh", name, tuple(SOLIDS))]()


def taper_profile(rate: float) -> Callable[[np.ndarray], np.ndarray]:
    """The lab's taper profile r(c) = 1 + rate · c (a linear taper; r(0) = 1 at the floor)."""
    return lambda c: 1.0 + rate * c


def _index(faces: np.ndarray) -> p3.BufferAttribute:
    flat = faces.ravel()
    kind = np.uint16 if flat.max() < 65_536 else np.uint32
    return p3.BufferAttribute(flat.astype(kind), normalized=False)


def _geometry(vertices: np.ndarray, index: p3.BufferAttribute) -> p3.BufferGeometry:
    return p3.BufferGeometry(
        attributes={"position": p3.BufferAttribute(float32_array("vertices", vertices))},
        index=index,
    )


def _solid_material(colour: str) -> p3.MeshStandardMaterial:
    return p3.MeshStandardMaterial(color=colour, roughness=0.55, metalness=0.05,
                                   flatShading=True, side="DoubleSide")


def _ghost(name: str, mesh: SolidMesh, index: p3.BufferAttribute) -> p3.Mesh:
    """A faint wireframe of the undeformed solid."""
    material = p3.MeshBasicMaterial(color=GRAY, wireframe=True, transparent=True, opacity=0.3,
                                    depthWrite=False)
    return p3.Mesh(_geometry(mesh.vertices, index), material, name=name)


def _viewer(width: int, height: int) -> Viewer3D:
    viewer = Viewer3D(width=width, height=height, camera_position=(2.4, 1.9, 2.9),
                      target=(0.0, 0.75, 0.0), grid_size=4.0, grid_divisions=16, axes_size=0.6)
    viewer.controls.enableKeys = False  # arrow keys move the sliders, not the camera
    return viewer


def _menu(description: str, options, value, css_class: str) -> ipw.Dropdown:
    menu = ipw.Dropdown(options=options, value=value, description=description,
                        style={"description_width": "initial"},
                        layout=ipw.Layout(width="260px"))
    menu.add_class(css_class)
    return menu


def _degrees_slider(description: str, value: float, bound: float, step: float,
                    css_class: str) -> ipw.FloatSlider:
    value = float(check_in_range(description, value, -bound, bound))
    return slider(description, value, -bound, bound, step, css_class, readout_format=".0f",
                  width="360px")


class GlobalDeformLab(Lab):
    """A bar, a cylinder or an arm tapered, twisted and bent by sliders, in an order from a menu.

    A :class:`~widgets.base.lab.Lab`: a change of any control (throttled) builds the three
    deformers from the sliders, composes them in the chosen order
    (:func:`sandbox.deformation.compose`), deforms the solid's rest vertices and writes them
    into the shown mesh's position buffer.

    Parameters
    ----------
    mesh : {"bar", "cylinder", "arm"}
        The solid shown first (:data:`SOLIDS`; all three stand 1.6 tall along y, so the
        slider ranges suit each).
    taper, twist, bend : float
        Starting taper rate k (1/unit; the profile is r(c) = 1 + k c, c the axis
        coordinate, in [-0.6, 0.6]), twist rate (degrees per unit length, within ±180) and
        bending rate (degrees per unit length, within ±90).
    axis : {"x", "y", "z"}
        The axis the three deformers act along (the solids stand along y).
    order : sequence of str
        The order of ``"taper"``, ``"twist"`` and ``"bend"``, the first applied first.
    width, height : int
        Size of the 3D view (CSS pixels).

    Attributes
    ----------
    viewer : Viewer3D
    solids : dict of str to SolidMesh
        The rest shapes from the core.
    meshes, ghosts : dict of str to pythreejs.Mesh
        The deformed solids (only the chosen one visible; its
        ``geometry.attributes["position"].array`` holds the core's vertices in float32) and
        their undeformed wireframes.
    mesh_menu, axis_menu, order_menu : ipywidgets.Dropdown
        CSS classes ``anima-deform-mesh``, ``anima-deform-axis``, ``anima-deform-order``.
    taper_slider, twist_slider, bend_slider : ipywidgets.FloatSlider
        CSS classes ``anima-deform-taper``, ``anima-deform-twist``, ``anima-deform-bend``.
    readout : ipywidgets.HTML
        CSS class ``anima-deform-readout``.
    message : MessageLine
    state : dict
        What is shown: ``"mesh"``, ``"axis"``, ``"order"`` (tuple of names), ``"taper"``
        (1/unit), ``"twist"`` and ``"bend"`` (radians per unit length), ``"vertices"`` (n, 3)
        and ``"reversed"`` (n, 3, the same deformers in the reverse order), ``"gap"`` (the
        largest distance between the two).

    Taught in: chapters/05_deformations.ipynb
    """

    def __init__(self, mesh: str = "bar", taper: float = -0.3, twist: float = 60.0,
                 bend: float = 35.0, axis: str = "y", order: Sequence[str] = DEFORMERS,
                 width: int = 680, height: int = 420) -> None:
        super().__init__()
        check_choice("mesh", mesh, tuple(SOLIDS))
        check_choice("axis", axis, AXES)
        if tuple(order) not in ORDERS:
            raise ValueError(f"`order` must be an order of {DEFORMERS}; got {order!r}")
        self.solids = {name: solid(name) for name in SOLIDS}
        self.viewer = _viewer(width, height)
        self.meshes: dict[str, p3.Mesh] = {}
        self.ghosts: dict[str, p3.Mesh] = {}
        for name, rest in self.solids.items():
            index = _index(rest.faces)
            self.ghosts[name] = self.viewer.add(_ghost(f"deform-{name}-rest", rest, index))
            self.meshes[name] = self.viewer.add(p3.Mesh(
                _geometry(rest.vertices, index), _solid_material(STEEL_BLUE),
                name=f"deform-{name}", frustumCulled=False))
        self.mesh_menu = _menu("mesh", list(SOLIDS), mesh, "anima-deform-mesh")
        self.axis_menu = _menu("axis", list(AXES), axis, "anima-deform-axis")
        self.order_menu = _menu("order", [(order_label(o), o) for o in ORDERS], tuple(order),
                                "anima-deform-order")
        self.taper_slider = slider("taper k (1/unit)", float(check_in_range("taper", taper,
                                                                            -0.6, 0.6)),
                                   -0.6, 0.6, 0.01, "anima-deform-taper", width="360px")
        self.twist_slider = _degrees_slider("twist (°/unit)", twist, 180.0, 1.0,
                                            "anima-deform-twist")
        self.bend_slider = _degrees_slider("bend (°/unit)", bend, 90.0, 1.0, "anima-deform-bend")
        self.readout = ipw.HTML()
        self.readout.add_class("anima-deform-readout")
        self._start([self.viewer.widget],
                    [[self.mesh_menu, self.axis_menu, self.order_menu], self.taper_slider,
                     self.twist_slider, self.bend_slider],
                    columns=1, below=[self.readout], css_class="anima-global-deform")

    def deformers(self, order: Sequence[str]) -> list[Callable[[np.ndarray], np.ndarray]]:
        """The slider values bound as deformers of points (n, 3)
        (:func:`sandbox.deformation.deformer`), in ``order``."""
        axis = self.axis_menu.value
        made = {
            "taper": deformer("taper", scale=taper_profile(float(self.taper_slider.value)),
                              axis=axis),
            "twist": deformer("twist", angle=float(np.deg2rad(self.twist_slider.value)),
                              axis=axis),
            "bend": deformer("bend", rate=float(np.deg2rad(self.bend_slider.value)), axis=axis),
        }
        return [made[name] for name in order]

    def compute(self) -> dict:
        """The solid deformed in the chosen order and in the reverse order (see :attr:`state`)."""
        name, order = self.mesh_menu.value, tuple(self.order_menu.value)
        rest = self.solids[name].vertices
        p = compose(self.deformers(order))(rest)
        other = compose(self.deformers(order[::-1]))(rest)
        return {"mesh": name, "axis": self.axis_menu.value, "order": order,
                "taper": float(self.taper_slider.value),
                "twist": float(np.deg2rad(self.twist_slider.value)),
                "bend": float(np.deg2rad(self.bend_slider.value)),
                "vertices": p, "reversed": other,
                "gap": float(np.linalg.norm(p - other, axis=1).max())}

    def show(self, state: dict) -> None:
        """Write the vertices into the chosen solid's buffer, show only it and its ghost, and
        rewrite the readout."""
        name = state["mesh"]
        self.meshes[name].geometry.attributes["position"].array = float32_array(
            "vertices", state["vertices"])
        for other in SOLIDS:
            for obj in (self.meshes[other], self.ghosts[other]):
                obj.visible = other == name
        self.readout.value = (
            f"<div style='font-size:12px'>{order_label(state['order'])} along "
            f"{state['axis']}: the reverse order ({order_label(state['order'][::-1])}) would "
            f"move a vertex up to <b>{state['gap']:.3f}</b> units elsewhere.</div>")


class KeyedTwistView(ClipView):
    """A twist angle keyed in time (chapter 02's Track), played on a bar, a cylinder or an arm.

    The angle θ(t) the top of the solid turns by is a :class:`sandbox.keyframing.Track`
    through 0 at t = 0 and the three keys of the sliders at :data:`KEY_TIMES`; sampled at
    20 frames per second, each frame is the solid twisted about y at the rate θ(t) / h (h its
    height, so the base stays put and the top turns by θ). The frames play in the browser as
    a flipbook: Play, Pause, Loop and the time scrubber are the player's.

    Parameters
    ----------
    mesh : {"bar", "cylinder", "arm"}
    angles : sequence of 3 float
        The keyed angles at 1, 2 and 3 s (degrees, within ±360).
    interpolation : str
        One of :data:`sandbox.keyframing.TRACK_INTERPOLATIONS`.
    autoplay : bool
        Play as soon as the browser shows the view.
    width, height : int
        Size of the 3D view (CSS pixels).

    Attributes
    ----------
    viewer : Viewer3D
    player : ClipPlayer
        Play, pause, loop and scrubber (CSS ``anima-play``, ``anima-pause``, ``anima-loop``,
        ``anima-scrubber``).
    flipbook : Flipbook
        Frame k is the mesh ``"twist-frame-<k>"``, its position buffer the core's vertices.
    ghosts : dict of str to pythreejs.Mesh
        The undeformed wireframes.
    mesh_menu, interpolation_menu : ipywidgets.Dropdown
        CSS classes ``anima-twist-mesh``, ``anima-twist-interpolation``.
    key_sliders : list of ipywidgets.FloatSlider
        CSS classes ``anima-twist-key1``, ``anima-twist-key2``, ``anima-twist-key3``.
    state : dict
        ``"mesh"``, ``"track"`` (the Track, radians), ``"t"`` (m,) frame times (s),
        ``"angle"`` (m,) θ(t) (radians), ``"frames"`` list of (n, 3) vertices, ``"duration"``.

    Taught in: chapters/05_deformations.ipynb
    """

    def __init__(self, mesh: str = "bar", angles: Sequence[float] = (120.0, -120.0, 0.0),
                 interpolation: str = "catmull-rom", autoplay: bool = False,
                 width: int = 680, height: int = 420) -> None:
        super().__init__()
        check_choice("mesh", mesh, tuple(SOLIDS))
        check_choice("interpolation", interpolation, TRACK_INTERPOLATIONS)
        if len(angles) != len(KEY_TIMES):
            raise ValueError(f"`angles` must hold {len(KEY_TIMES)} angles; got {angles!r}")
        self.solids = {name: solid(name) for name in SOLIDS}
        self._indices = {name: _index(rest.faces) for name, rest in self.solids.items()}
        viewer = _viewer(width, height)
        self.ghosts = {name: viewer.add(_ghost(f"twist-{name}-rest", rest, self._indices[name]))
                       for name, rest in self.solids.items()}
        material = _solid_material(TERRACOTTA)
        self.flipbook = Flipbook(viewer, "twist-frame",
                                 lambda label, geometry: p3.Mesh(geometry, material, name=label))
        self.mesh_menu = _menu("mesh", list(SOLIDS), mesh, "anima-twist-mesh")
        self.interpolation_menu = _menu("interpolation", list(TRACK_INTERPOLATIONS),
                                        interpolation, "anima-twist-interpolation")
        self.key_sliders = [
            _degrees_slider(f"θ at {t:g} s (°)", a, 360.0, 5.0, f"anima-twist-key{k + 1}")
            for k, (t, a) in enumerate(zip(KEY_TIMES, angles, strict=True))]
        self._start_clip(viewer, [[self.mesh_menu, self.interpolation_menu], *self.key_sliders],
                         autoplay=autoplay, interpolation="step", css_class="anima-keyed-twist")

    def track(self) -> Track:
        """The keyed twist angle θ(t) (radians) for the sliders and the interpolation menu."""
        angles = np.deg2rad([0.0, *(s.value for s in self.key_sliders)])
        return Track([0.0, *KEY_TIMES], angles, interpolation=self.interpolation_menu.value)

    def compute(self) -> dict:
        """Sample the track and twist the solid at every frame (see :attr:`state`)."""
        name = self.mesh_menu.value
        rest = self.solids[name].vertices
        keyed = self.track()
        t = frame_times(0.0, KEY_TIMES[-1], _FPS)
        angle = keyed(t)
        length = float(rest[:, 1].max())
        frames = [twist(rest, float(a) / length, axis="y") for a in angle]
        return {"mesh": name, "track": keyed, "t": t, "angle": angle, "frames": frames,
                "duration": flipbook_duration(t)}

    def tracks(self, state: dict) -> dict:
        """Load the frames into the flipbook; its step tracks for the player."""
        index = self._indices[state["mesh"]]
        return self.flipbook.load([_geometry(p, index) for p in state["frames"]], state["t"])

    def redraw(self, state: dict) -> None:
        """Show only the chosen solid's ghost."""
        for name, ghost in self.ghosts.items():
            ghost.visible = name == state["mesh"]


def show_global_deform(**options) -> GlobalDeformLab:
    """One call: a :class:`GlobalDeformLab` (see its parameters)."""
    return GlobalDeformLab(**options)


def show_keyed_twist(**options) -> KeyedTwistView:
    """One call: a :class:`KeyedTwistView` (see its parameters)."""
    return KeyedTwistView(**options)
