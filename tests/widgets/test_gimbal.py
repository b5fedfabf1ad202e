"""Tests for widgets.gimbal: what the rings show is the core's rotation, and the lock is reported.

Headless: the state of the pythreejs objects and widgets, compared with the core. The browser
test (tests/browser/test_chapter_04.py) looks at the picture.
"""

import itertools

import numpy as np
import pytest

from sandbox.rotations import (
    EULER_ORDERS,
    euler_rates_jacobian,
    matrix_from_quat,
    quat_angle_between,
    quat_from_euler,
)
from widgets.base.convert import quat_from_threejs_quat, threejs_quat_tuple
from widgets.gimbal import (
    AXIS_COLORS,
    NEAR_LOCK_SIGMA,
    GimbalLab,
    GimbalState,
    make_airplane,
    orders_gallery,
    ring_quaternions,
)

CONVENTIONS = list(itertools.product(EULER_ORDERS, (True, False)))
TOL = 1e-9


def lock_angle(order):
    return 0.0 if order[0] == order[2] else 90.0


def world_axis_of_ring(lab, k):
    """The world direction of ring k's axle: ring quaternion after its aligning quaternion,
    applied to local +z (the torus normal), read back from the three.js traits."""
    ring = quat_from_threejs_quat(lab.rings[k].quaternion)
    align = quat_from_threejs_quat(lab._aligners[k].quaternion)
    return matrix_from_quat(ring) @ matrix_from_quat(align) @ np.array([0.0, 0.0, 1.0])


def torus_radius(lab, k):
    return lab._aligners[k].children[0].geometry.radius


@pytest.fixture(scope="module")
def lab():
    return GimbalLab(angles=(30, 50, 20), order="XYZ")


def reset(lab, order="XYZ", intrinsic=True, angles=(30, 50, 20)):
    lab.order.value = order
    lab.frame.value = intrinsic
    lab.set_angles(*angles)
    return lab


# -- the rings and the airplane are the core's rotations ----------------------------------------
@pytest.mark.parametrize("order, intrinsic", CONVENTIONS)
def test_sliders_set_ring_quaternions_to_the_core_conversion(lab, order, intrinsic):
    reset(lab, order, intrinsic, (35, -40, 125))
    theta = np.deg2rad([35.0, -40.0, 125.0])
    expected = ring_quaternions(theta, order, intrinsic)
    for ring, q in zip(lab.rings, expected, strict=True):
        assert tuple(ring.quaternion) == threejs_quat_tuple(q)
    full = quat_from_euler(theta, order, intrinsic)
    assert tuple(lab.airplane.quaternion) == threejs_quat_tuple(full)
    assert quat_angle_between(lab.quaternion, full) < TOL
    # the ring carrying the airplane has the full orientation; the outermost only its own angle
    inner, outer = (2, 0) if intrinsic else (0, 2)
    assert quat_angle_between(expected[inner], full) < TOL
    own = np.zeros(3)
    own[outer] = theta[outer]
    assert quat_angle_between(expected[outer], quat_from_euler(own, order, intrinsic)) < TOL


@pytest.mark.parametrize("order, intrinsic", CONVENTIONS)
def test_each_ring_axle_is_the_jacobian_column_of_its_angle(lab, order, intrinsic):
    reset(lab, order, intrinsic, (-70, 25, 160))
    J = euler_rates_jacobian([-70, 25, 160], order, intrinsic, degrees=True)
    for k in range(3):
        np.testing.assert_allclose(world_axis_of_ring(lab, k), J[:, k], atol=1e-6)  # float32-free


def test_moving_one_slider_moves_the_expected_rings(lab):
    reset(lab, "XYZ", True, (30, 50, 20))
    before = [tuple(r.quaternion) for r in lab.rings]
    lab.sliders[2].value = 80.0  # θ3 turns only the innermost ring (and the airplane)
    after = [tuple(r.quaternion) for r in lab.rings]
    assert after[:2] == before[:2] and after[2] != before[2]
    lab.sliders[0].value = -10.0  # θ1 turns everything
    assert all(tuple(r.quaternion) != a for r, a in zip(lab.rings, after, strict=True))


def test_nesting_and_colours_follow_the_convention(lab):
    reset(lab, "ZXZ", True)
    assert [torus_radius(lab, k) for k in range(3)] == sorted(GimbalLab.RADII, reverse=True)
    colours = [m.color for m in lab._materials]
    assert colours == [AXIS_COLORS["Z"][0], AXIS_COLORS["X"][0], AXIS_COLORS["Z"][1]]
    assert lab.sliders[0].description.startswith("θ1 · body Z")
    reset(lab, "ZXZ", False)  # fixed angles: the ring of θ3 is outermost
    assert [torus_radius(lab, k) for k in range(3)] == sorted(GimbalLab.RADII)
    assert lab.sliders[2].description.startswith("θ3 · world Z")


# -- the lock: seen, said, and plotted -------------------------------------------------------
def test_lock_message_at_90_degrees_for_xyz(lab):
    reset(lab, "XYZ", True, (30, 60, 20))
    assert lab.lock_state == "free"
    assert "3 degrees of freedom" in lab.status.value
    assert lab.message.text == "" and not lab.lost_axis.visible
    lab.sliders[1].value = 90.0
    assert lab.lock_state == "locked"
    status = lab.status.value
    assert "Gimbal lock: one degree of freedom is lost" in status
    assert "Rings 1 (X) and 3 (Z)" in status and "only θ1 + θ3 matters" in status
    assert lab.lost_axis.visible
    # the core's GimbalLockWarning is shown as an amber line (not raised)
    assert lab.message.level == "warning" and "gimbal lock" in lab.message.text
    assert "50.0°, 90.0°, 0.0°" in lab.readback.value  # the angles read back reproduce it
    np.testing.assert_allclose(world_axis_of_ring(lab, 0), world_axis_of_ring(lab, 2), atol=1e-9)


def test_near_the_lock_the_widget_warns_before_it_locks(lab):
    reset(lab, "XYZ", True, (30, 85, 20))
    assert lab.lock_state == "near" and "Close to gimbal lock" in lab.status.value
    assert lab.lost_axis.visible and lab.message.text == ""
    lab.sliders[1].value = 79.0
    assert lab.lock_state == "free"
    assert float(lab.singular_values[-1]) > NEAR_LOCK_SIGMA


@pytest.mark.parametrize("order, intrinsic", CONVENTIONS)
def test_lost_direction_is_what_the_jacobian_cannot_reach(lab, order, intrinsic):
    other_lock = lock_angle(order) + (180.0 if order[0] == order[2] else -180.0)
    for middle in (lock_angle(order), other_lock):
        reset(lab, order, intrinsic, (40, middle, -25))
        assert lab.lock_state == "locked"
        J = euler_rates_jacobian(lab.angles, order, intrinsic)
        d = lab.lost_direction()
        assert np.linalg.norm(d) == pytest.approx(1.0)
        np.testing.assert_allclose(d @ J, 0.0, atol=1e-9)  # no angle rates give ω along d
        # the amber rod drawn in the middle ring points along d
        rod = matrix_from_quat(quat_from_threejs_quat(lab.rings[1].quaternion)) @ \
            matrix_from_quat(quat_from_threejs_quat(lab.lost_axis.quaternion)) @ [0.0, 0.0, 1.0]
        np.testing.assert_allclose(rod, d, atol=1e-6)


@pytest.mark.parametrize("order, intrinsic", CONVENTIONS)
def test_the_combination_named_at_the_lock_is_the_one_that_matters(lab, order, intrinsic):
    middle = lock_angle(order)
    reset(lab, order, intrinsic, (40, middle, -25))
    summed = "only θ1 + θ3 matters" in lab.status.value
    assert summed or "only θ1 − θ3 matters" in lab.status.value
    other = (40 - 25, middle, 0) if summed else (40 + 25, middle, 0)
    q_other = quat_from_euler(other, order, intrinsic, degrees=True)
    assert quat_angle_between(lab.quaternion, q_other) < 1e-9


EXTREMES = [(-180, -180, -180), (180, 180, 180), (180, 0, -180), (-180, 90, 180), (0, -90, 0),
            (0, 180, 0), (90, -180, 90)]


@pytest.mark.parametrize("order", EULER_ORDERS)
def test_sliders_at_their_extremes_never_raise(lab, order):
    for intrinsic in (True, False):
        for angles in EXTREMES:
            reset(lab, order, intrinsic, angles)
            assert lab.message.level in ("", "warning")  # never an error
            assert lab.lock_state in ("free", "near", "locked")
            assert all(np.isfinite(r.quaternion).all() for r in lab.rings)


def test_plot_marker_sits_at_the_middle_angle_on_the_core_curve(lab):
    reset(lab, "YXZ", True, (10, 40, 5))
    x, y = lab.marker_position()
    assert x == 40.0
    J = euler_rates_jacobian([10, 40, 5], "YXZ", degrees=True)
    assert y == pytest.approx(np.linalg.svd(J, compute_uv=False)[-1])
    assert lab._marker.get_xdata()[0] == 40.0 and lab._marker.get_ydata()[0] == pytest.approx(y)
    png = lab.plot.value
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    lab.sliders[0].value = 70.0  # θ1 does not move the marker: no redraw
    assert lab.plot.value is png
    lab.sliders[1].value = 41.0
    assert lab.plot.value != png


@pytest.mark.parametrize("order", ["XYZ", "ZXZ"])
def test_swept_singular_value_has_the_closed_form(lab, order):
    reset(lab, order, True, (10, 0, 5))
    x, sigma = lab.sweep()
    theta2 = np.deg2rad(x)
    closed = np.sqrt(1 - np.abs(np.sin(theta2) if order[0] != order[2] else np.cos(theta2)))
    np.testing.assert_allclose(sigma[:, -1], closed, atol=1e-7)
    assert sigma[np.argmin(np.abs(x - lock_angle(order))), -1] < 1e-7


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="`order` must be one of"):
        GimbalLab(order="xyz")
    with pytest.raises(ValueError, match=r"`angles` must have shape"):
        GimbalLab(angles=(1, 2))


# -- the gallery of orders, and the airplane ------------------------------------------------
def test_orders_gallery_same_numbers_give_different_orientations():
    angles = [30.0, 45.0, 60.0]
    view = orders_gallery(angles)
    Q = view.gallery_quaternions
    assert list(Q) == list(EULER_ORDERS)
    for order, q in Q.items():
        assert quat_angle_between(q, quat_from_euler(angles, order, degrees=True)) < TOL
        assert tuple(view[f"gallery-{order}"].quaternion) == threejs_quat_tuple(q)
    for a, b in itertools.combinations(Q.values(), 2):
        assert quat_angle_between(a, b) > 1e-3
    fixed = orders_gallery(angles[::-1], intrinsic=False).gallery_quaternions
    assert quat_angle_between(Q["XYZ"], fixed["ZYX"]) < TOL  # Euler XYZ = fixed ZYX, reversed


def test_airplane_parts_are_named_after_it():
    plane = make_airplane("jet", size=2.0)
    assert plane.name == "jet" and all(c.name.startswith("jet-") for c in plane.children)
    with pytest.raises(ValueError, match="object `name`"):
        make_airplane("bad.name")


# -- the lab contract: compute -> show, the state kept on a refusal --------------------------
def test_the_state_is_the_core_result_and_the_layout_comes_from_the_lab_base():
    lab = GimbalLab(angles=(15, -35, 70), order="ZYX", intrinsic=False)
    state = lab.state
    theta = np.deg2rad([15.0, -35.0, 70.0])
    assert isinstance(state, GimbalState) and (state.order, state.intrinsic) == ("ZYX", False)
    np.testing.assert_array_equal(state.angles_deg, [15.0, -35.0, 70.0])
    assert quat_angle_between(state.quaternion, quat_from_euler(theta, "ZYX", False)) < TOL
    J = euler_rates_jacobian(theta, "ZYX", False)
    np.testing.assert_allclose(state.jacobian, J, atol=1e-12)
    np.testing.assert_allclose(state.singular_values, np.linalg.svd(J, compute_uv=False))
    np.testing.assert_allclose(state.lost_direction, lab.lost_direction(), atol=1e-12)
    assert state.lock == lab.lock_state == "free"
    x, sigma = lab.sweep()
    np.testing.assert_allclose(state.sweep, sigma, atol=1e-12)  # θ1, θ3 do not change it
    np.testing.assert_allclose(state.sweep[:, -1], np.sqrt(1 - np.abs(np.sin(np.deg2rad(x)))),
                               atol=1e-7)
    # the view, the order row and one row per slider, the message, then the readouts
    view, *rows, message, status, readback, plot = lab.children
    assert view is lab.viewer.widget and (status, readback, plot) == (lab.status, lab.readback,
                                                                      lab.plot)
    assert [list(row.children) for row in rows] == [[lab.order, lab.frame],
                                                     *[[s] for s in lab.sliders]]
    assert message is lab.message.widget and "anima-gimbal" in lab._dom_classes


def test_every_control_recomputes_and_set_angles_computes_once(monkeypatch):
    lab = GimbalLab(angles=(10, 20, 30), order="XYZ")
    calls = []
    compute = lab.compute
    monkeypatch.setattr(lab, "compute", lambda: calls.append(1) or compute())
    for k, w in enumerate(lab.sliders):
        w.value = 40.0 + k
        assert lab.state.angles_deg[k] == 40.0 + k
    lab.order.value = "ZXZ"
    assert lab.state.order == "ZXZ"
    lab.frame.value = False
    assert lab.state.intrinsic is False
    assert len(calls) == 5
    lab.set_angles(-20, None, 65)
    assert len(calls) == 6
    np.testing.assert_array_equal(lab.state.angles_deg, [-20.0, 41.0, 65.0])


def test_a_refused_setting_keeps_what_is_shown_and_names_the_parameter(monkeypatch):
    import widgets.gimbal as gimbal

    lab = GimbalLab(angles=(30, 50, 20), order="XYZ")
    state, shown = lab.state, [tuple(r.quaternion) for r in lab.rings]
    status, png = lab.status.value, lab.plot.value

    def refuse(*args, **kwargs):
        raise ValueError("`angles` must be finite; got nan")

    monkeypatch.setattr(gimbal, "ring_quaternions", refuse)
    lab.sliders[1].value = 90.0
    assert lab.message.level == "error" and "`angles`" in lab.message.text
    assert lab.state is state and [tuple(r.quaternion) for r in lab.rings] == shown
    assert lab.status.value == status and lab.plot.value is png
    monkeypatch.undo()
    lab.sliders[1].value = 60.0
    assert lab.message.text == "" and lab.state.angles_deg[1] == 60.0


def test_the_convention_is_redrawn_only_when_it_changes():
    lab = GimbalLab(angles=(30, 50, 20), order="XYZ")
    geometries = [align.children[0].geometry for align in lab._aligners]
    background = lab._background
    lab.sliders[0].value = 75.0  # an angle: rings turn, nothing is rebuilt
    assert [align.children[0].geometry for align in lab._aligners] == geometries
    assert lab._background is background
    lab.order.value = "ZXZ"  # same nesting: new colours and curves, same ring geometry
    assert [align.children[0].geometry for align in lab._aligners] == geometries
    assert lab._background is not background
    closed = np.sqrt(1 - np.abs(np.cos(np.deg2rad(lab.sweep()[0]))))
    np.testing.assert_allclose(lab._sigma_lines[2].get_ydata(), closed, atol=1e-7)
    lab.frame.value = False  # fixed angles: the outer and inner rings swap sizes
    assert [torus_radius(lab, k) for k in range(3)] == sorted(GimbalLab.RADII)
    assert lab._aligners[0].children[2].position == (GimbalLab.RADII[2], 0.0, 0.0)
