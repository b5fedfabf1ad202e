"""The 3D preview every chapter uses: a pythreejs scene with grid, axes, lights and orbit camera.

Conventions (the project's, and three.js'): right-handed, y up, metres-free "scene units",
the ground grid in the x-z plane, axes drawn red = x, green = y, blue = z. Objects are
addressed by their ``name``, which is also how keyframe tracks find them
(``widgets.base.playback.ClipPlayer``); names are unique within a viewer.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable, Sequence

import numpy as np
import numpy.typing as npt
import pythreejs as p3

from sandbox.checks import as_finite_array, check_choice, check_in_range, check_positive
from sandbox.rotations import quat_look_at

from .convert import float32_array, threejs_quat_tuple, vector_tuple
from .style import MID_GRAY, NEAR_BLACK, PAPER, SAFFRON, SILVER, STEEL_BLUE, VERMILION, WHITE

__all__ = ["MESH_KINDS", "Viewer3D", "label_sprite", "make_mesh", "points_geometry", "show_scene"]

MESH_KINDS = ("sphere", "box", "arrow")
_DEFAULT_COLOURS = {"sphere": VERMILION, "box": STEEL_BLUE, "arrow": SAFFRON}
# Characters three.js' PropertyBinding reserves in track names ("ball.position").
_RESERVED = re.compile(r"[\[\]\.:/]")
_HELPER_PREFIX = "viewer-"


def check_object_name(name: object) -> str:
    """Raise unless ``name`` can address an object in a keyframe track; return it."""
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"object `name` must be a non-empty string; got {name!r}")
    bad = _RESERVED.search(name)
    if bad:
        raise ValueError(
            f"object `name` must not contain any of [ ] . : / (three.js track syntax); "
            f"got {name!r} with {bad.group()!r}"
        )
    return name


class Viewer3D:
    """A 3D preview: renderer, perspective camera with orbit controls, lights, grid and axes.

    Parameters
    ----------
    width, height : int, optional
        Canvas size in CSS pixels (680 x 400 fits a JupyterLab notebook column).
    camera_position : array-like, shape (3,), optional
        Where the camera starts, in scene units (y up).
    target : array-like, shape (3,), optional
        The point the camera looks at and orbits around (the origin by default).
    fov : float, optional
        Vertical field of view in degrees (a UI quantity, hence degrees).
    grid_size : float, optional
        Side of the square ground grid in the x-z plane (drawn 4 mm under y = 0 so the
        axes stay visible); 0 hides it.
    grid_divisions : int, optional
        Cells per side of the grid.
    axes_size : float, optional
        Length of the axes (red x, green y, blue z); 0 hides them.
    background : str, optional
        Canvas colour (CSS colour string).
    antialias : bool, optional
        Ask WebGL for antialiasing (multisampling). Turn it off for dense animated scenes
        (a flock, tens of thousands of particles): in software WebGL (SwiftShader, as in
        headless Chromium here) it halved their frame rate.

    Attributes
    ----------
    scene : pythreejs.Scene
    camera : pythreejs.PerspectiveCamera
    controls : pythreejs.OrbitControls
    renderer : pythreejs.Renderer
        The canvas widget. Its ``_view_count`` is tracked (starts at 0), so code can wait
        for the browser to show it (``widgets.base.playback`` does, before starting playback).
    widget : ipywidgets.DOMWidget
        What to put in a layout (the renderer).

    Examples
    --------
    >>> viewer = Viewer3D(width=480, height=320)
    >>> ball = viewer.add(make_mesh("sphere", "ball", position=(0, 0.25, 0)))
    >>> viewer["ball"] is ball
    True
    >>> viewer.names
    ('ball',)
    """

    def __init__(
        self,
        width: int = 680,
        height: int = 400,
        *,
        camera_position: npt.ArrayLike = (2.8, 2.0, 3.6),
        target: npt.ArrayLike = (0.0, 0.0, 0.0),
        fov: float = 45.0,
        grid_size: float = 6.0,
        grid_divisions: int = 12,
        axes_size: float = 1.0,
        background: str = PAPER,
        antialias: bool = True,
    ) -> None:
        width = int(check_positive("width", width))
        height = int(check_positive("height", height))
        fov = float(check_in_range("fov", fov, 1.0, 179.0))
        grid_size = check_positive("grid_size", grid_size, strict=False)
        axes_size = check_positive("axes_size", axes_size, strict=False)
        grid_divisions = int(check_positive("grid_divisions", grid_divisions))
        cam = vector_tuple("camera_position", camera_position)
        look = vector_tuple("target", target)
        if np.allclose(cam, look):
            raise ValueError(
                f"`camera_position` must differ from `target`; both are {cam}"
            )

        self.camera = p3.PerspectiveCamera(
            fov=fov, aspect=width / height, near=0.05, far=500.0, position=cam, up=(0, 1, 0),
            # the kernel's copy of the camera's orientation (three.js' lookAt convention:
            # cameras look down their local -z); in the browser OrbitControls sets it too
            quaternion=threejs_quat_tuple(quat_look_at(cam, look)),
        )
        self.controls = p3.OrbitControls(controlling=self.camera, target=look)
        if any(look):
            # three.js' OrbitControls aims the camera at its *initial* target (the origin)
            # when the browser builds it, and at `target` only on the first drag; one
            # update() makes the first view and the orbit agree (best effort: a message).
            self.controls.exec_three_obj_method("update")
        helpers: list[p3.Object3D] = [
            p3.AmbientLight(color=WHITE, intensity=0.55, name=_HELPER_PREFIX + "ambient"),
            p3.DirectionalLight(
                color=WHITE, intensity=0.75, position=(4.0, 8.0, 5.0),
                name=_HELPER_PREFIX + "sun",
            ),
        ]
        if grid_size > 0:
            helpers.append(
                p3.GridHelper(
                    size=grid_size, divisions=grid_divisions, colorCenterLine=MID_GRAY,
                    colorGrid=SILVER, name=_HELPER_PREFIX + "grid",
                    # a hair below y = 0, so the axes on the floor win the depth test
                    position=(0.0, -0.004, 0.0),
                )
            )
        if axes_size > 0:
            # three.js AxesHelper colours its axes red = x, green = y, blue = z.
            helpers.append(p3.AxesHelper(size=axes_size, name=_HELPER_PREFIX + "axes"))
        self.scene = p3.Scene(children=helpers, background=background)
        self.renderer = p3.Renderer(
            scene=self.scene,
            camera=self.camera,
            controls=[self.controls],
            width=width,
            height=height,
            antialias=antialias,
            background=background,
        )
        self.renderer._view_count = 0  # count browser views (see widgets.base.playback)
        self._objects: dict[str, p3.Object3D] = {}
        self._groups: dict[str, list[str]] = {}  # group name -> member names (add_group)

    # -- objects ---------------------------------------------------------------------------
    @property
    def widget(self) -> p3.Renderer:
        """The widget to place in a layout (the renderer canvas)."""
        return self.renderer

    @property
    def names(self) -> tuple[str, ...]:
        """Names of the objects added with :meth:`add`, in order."""
        return tuple(self._objects)

    def add(self, obj: p3.Object3D, name: str | None = None) -> p3.Object3D:
        """Add an object to the scene and return it.

        Parameters
        ----------
        obj : pythreejs.Object3D
            A mesh, group, line, helper...
        name : str, optional
            Sets ``obj.name``. Either way the object needs a name that is unique in this
            viewer and free of the characters ``[ ] . : /`` (three.js track syntax).

        Raises
        ------
        ValueError
            If ``obj`` is not a pythreejs object, has no usable name, or the name is taken.
        """
        if not isinstance(obj, p3.Object3D):
            raise ValueError(f"`obj` must be a pythreejs Object3D; got {type(obj).__name__}")
        label = check_object_name(obj.name if name is None else name)
        if label.startswith(_HELPER_PREFIX):
            raise ValueError(f"object names starting with {_HELPER_PREFIX!r} are reserved; got {label!r}")
        current = self._objects.get(label)
        if current is obj:
            return obj
        if current is not None:
            raise ValueError(
                f"an object named {label!r} is already in the viewer; choose another `name`"
            )
        if obj in self._objects.values():
            raise ValueError(f"this object is already in the viewer as {obj.name!r}")
        obj.name = label
        self._objects[label] = obj
        self.scene.add(obj)
        return obj

    def add_group(self, name: str, members: Sequence[p3.Object3D]) -> p3.Group:
        """Add many objects at once, as the children of one group, and return the group.

        Each member stays addressable by its own name (keyframe tracks, :meth:`get`), as
        if added with :meth:`add`, but the scene receives one child: adding hundreds of
        objects one by one would resend the scene's child list hundreds of times.
        :meth:`remove` of the group removes its members too.

        Raises
        ------
        ValueError
            If a name is unusable or taken, or a member is not a pythreejs object.
        """
        members = list(members)
        labels = [check_object_name(name)]
        for obj in members:
            if not isinstance(obj, p3.Object3D):
                raise ValueError(f"`members` must be pythreejs Object3D; got {type(obj).__name__}")
            labels.append(check_object_name(obj.name))
        repeated = {x for x, count in Counter(labels).items() if count > 1}
        taken = sorted(repeated | {x for x in labels if x in self._objects})
        if taken:
            raise ValueError(f"object names must be unique in the viewer; {taken[:5]} are taken")
        group = p3.Group(name=name, children=tuple(members))
        self._objects[name] = group
        self._objects.update((obj.name, obj) for obj in members)
        self._groups[name] = [obj.name for obj in members]
        self.scene.add(group)
        return group

    def remove(self, obj_or_name: p3.Object3D | str) -> p3.Object3D:
        """Remove an object (given itself or by name) from the scene and return it."""
        obj = self.get(obj_or_name) if isinstance(obj_or_name, str) else obj_or_name
        label = next((k for k, v in self._objects.items() if v is obj), None)
        if label is None:
            raise ValueError(f"`obj_or_name` is not in this viewer; got {obj_or_name!r}")
        del self._objects[label]
        for member in self._groups.pop(label, ()):
            del self._objects[member]
        self.scene.remove(obj)
        return obj

    def get(self, name: str) -> p3.Object3D:
        """The object called ``name``."""
        try:
            return self._objects[name]
        except KeyError:
            known = ", ".join(map(repr, self._objects)) or "none"
            raise ValueError(f"no object named {name!r} in the viewer; known: {known}") from None

    __getitem__ = get

    def __contains__(self, obj_or_name: object) -> bool:
        if isinstance(obj_or_name, str):
            return obj_or_name in self._objects
        return any(v is obj_or_name for v in self._objects.values())

    def _repr_mimebundle_(self, **kwargs):  # displayed as its renderer
        return self.renderer._repr_mimebundle_(**kwargs)

    def __repr__(self) -> str:
        return (
            f"Viewer3D({self.renderer.width}x{self.renderer.height}, "
            f"objects={list(self._objects)})"
        )


def make_mesh(
    kind: str,
    name: str,
    size: float | Sequence[float] | None = None,
    *,
    color: str | None = None,
    position: npt.ArrayLike = (0.0, 0.0, 0.0),
    opacity: float = 1.0,
) -> p3.Object3D:
    """A simple named object: a sphere, a box or an arrow.

    Parameters
    ----------
    kind : {"sphere", "box", "arrow"}
        What to make. The arrow points along +y from its origin (rotate it with a
        quaternion to aim it).
    name : str
        Unique name; keyframe tracks address the object by it.
    size : float or array-like of 3 floats, optional
        Sphere radius (default 0.2); box edge or ``(width, height, depth)`` (default 0.4);
        arrow length (default 1.0).
    color : str, optional
        CSS colour.
    position : array-like, shape (3,), optional
        Initial position (y up).
    opacity : float, optional
        In [0, 1]; below 1 makes the material transparent. A keyframed opacity also needs
        a transparent material, which ``ClipPlayer`` switches on.

    Returns
    -------
    pythreejs.Mesh or pythreejs.Group
        A ``Mesh`` for sphere and box; a ``Group`` (shaft and head meshes) for the arrow.

    Examples
    --------
    >>> make_mesh("box", "crate", (0.5, 0.2, 0.3)).name
    'crate'
    """
    check_choice("kind", kind, MESH_KINDS)
    check_object_name(name)
    opacity = float(check_in_range("opacity", opacity, 0.0, 1.0))
    colour = color or _DEFAULT_COLOURS[kind]
    pos = vector_tuple("position", position)

    def material() -> p3.MeshStandardMaterial:
        return p3.MeshStandardMaterial(
            color=colour, roughness=0.55, metalness=0.05,
            opacity=opacity, transparent=opacity < 1.0,
        )

    if kind == "sphere":
        radius = check_positive("size", 0.2 if size is None else size)
        geometry = p3.SphereBufferGeometry(radius=radius, widthSegments=32, heightSegments=16)
        return p3.Mesh(geometry, material(), name=name, position=pos)
    if kind == "box":
        dims = as_finite_array("size", 0.4 if size is None else size, ndim=(0, 1))
        dims = np.broadcast_to(dims, (3,)) if dims.ndim == 0 else dims
        if dims.shape != (3,) or np.any(dims <= 0):
            raise ValueError(
                f"`size` of a box must be a positive edge or 3 positive sides; got {dims.tolist()}"
            )
        geometry = p3.BoxBufferGeometry(width=dims[0], height=dims[1], depth=dims[2])
        return p3.Mesh(geometry, material(), name=name, position=pos)
    length = check_positive("size", 1.0 if size is None else size)
    shaft = p3.Mesh(
        p3.CylinderBufferGeometry(
            radiusTop=0.025 * length, radiusBottom=0.025 * length, height=0.78 * length,
            radialSegments=16,
        ),
        material(),
        name=f"{name}-shaft",
        position=(0.0, 0.39 * length, 0.0),
    )
    head = p3.Mesh(
        p3.ConeGeometry(radius=0.07 * length, height=0.22 * length, radialSegments=24),
        material(),
        name=f"{name}-head",
        position=(0.0, 0.89 * length, 0.0),
    )
    return p3.Group(children=[shaft, head], name=name, position=pos)


def show_scene(objects: Iterable[p3.Object3D] = (), **viewer_options) -> Viewer3D:
    """One call: a :class:`Viewer3D` holding ``objects``, displayed as the cell's value.

    Parameters
    ----------
    objects : iterable of pythreejs.Object3D, optional
        Named objects to add (see :func:`make_mesh`).
    **viewer_options
        Passed to :class:`Viewer3D` (``width``, ``height``, ``camera_position`` ...).

    Returns
    -------
    Viewer3D
        Shows itself when it is the last expression of a cell.

    Examples
    --------
    >>> viewer = show_scene([make_mesh("sphere", "ball", position=(0, 0.2, 0))])
    >>> viewer.names
    ('ball',)
    """
    viewer = Viewer3D(**viewer_options)
    for obj in objects:
        viewer.add(obj)
    return viewer


def points_geometry(p: npt.ArrayLike) -> p3.BufferGeometry:
    """Geometry holding the points ``p`` of shape (m, 3), for a Line, LineSegments or Points.

    Replace ``geometry.attributes["position"].array`` with an array of the same shape to
    move the points without a new geometry.
    """
    return p3.BufferGeometry(attributes={
        "position": p3.BufferAttribute(float32_array("p", p, ndim=2, last_axis=3))})


def label_sprite(name: str, text: str, position: npt.ArrayLike, color: str = NEAR_BLACK,
                 height: float = 0.18) -> p3.Sprite:
    """A text label that always faces the camera (a sprite with a canvas-drawn texture)."""
    texture = p3.TextTexture(string=text, color=color, size=64, squareTexture=False)
    width = 0.55 * height * max(len(text), 4)
    return p3.Sprite(p3.SpriteMaterial(map=texture, transparent=True, depthTest=False),
                     name=name, position=vector_tuple("position", position),
                     scale=(width, height, 1.0))
