"""The displacement intervals (eq. 10-13) through the bindings, and attaching them to tasks."""

import gc
import math

import numpy as np
import pytest

import wbik

# The unit tests state eq. 10-13 per step: dt = 1 s makes the rate alpha per step, and an infinite
# max_speed switches the default cap off (tested on its own below).
PER_STEP = 1.0


@pytest.fixture()
def hand_task(asimo):
    task = wbik.PositionTask(asimo, "r_hand")
    task.set_reference([0.1, 0.2, 0.3])
    return task


def test_box_interval_moves_and_clips_per_axis(hand_task):
    box = wbik.BoxInterval([0.02, 0.02, 0.04], 0.01, PER_STEP)
    box.max_speed = math.inf
    box.bind(hand_task)
    box.apply([1.0, -1.0, 0.0])  # eq. 10: x_disp += -alpha * gradient
    np.testing.assert_allclose(box.displacement, [-0.01, 0.01, 0.0])
    np.testing.assert_allclose(hand_task.command, [0.09, 0.21, 0.3])
    box.apply([10.0, -1.0, -100.0])  # Fig. 5: each axis stops at its own limit
    np.testing.assert_allclose(box.displacement, [-0.02, 0.02, 0.04])
    box.reset()
    np.testing.assert_array_equal(box.displacement, [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(hand_task.command, hand_task.reference)
    asymmetric = wbik.BoxInterval([-0.01, 0.0, -0.5], [0.03, 0.0, 0.5], 1.0, PER_STEP)
    np.testing.assert_array_equal(asymmetric.lower_limits, [-0.01, 0.0, -0.5])
    np.testing.assert_array_equal(asymmetric.upper_limits, [0.03, 0.0, 0.5])
    box.set_half_sizes([0.01, 0.01, 0.01])
    box.set_limits([-0.01, -0.02, 0.0], [0.0, 0.02, 0.01])
    assert "BoxInterval(lower=[-0.01, -0.02, 0.0]" in repr(box)
    with pytest.raises(ValueError):
        box.set_limits([0.01, 0.0, 0.0], [0.02, 0.0, 0.0])
    with pytest.raises(ValueError, match="3 axes but task"):
        wbik.BoxInterval([0.1, 0.1, 0.1], 1.0, PER_STEP).bind(wbik.JointTask(hand_task_model(), ["r_elbow"]))


def hand_task_model():
    from conftest import ASIMO
    return wbik.load_urdf(ASIMO)


def test_scalar_interval(asimo):
    task = wbik.JointTask(asimo, ["r_elbow"])
    task.set_reference([-1.0])
    interval = wbik.ScalarInterval(-0.1, 0.2, 0.5, PER_STEP)
    interval.max_speed = math.inf
    interval.bind(task)
    interval.apply([-1.0])
    assert interval.offset == pytest.approx(0.2) and task.command[0] == pytest.approx(-0.8)
    interval.set_limits(-0.1, 0.1)  # a narrower interval holds the displacement inside at once
    assert interval.offset == pytest.approx(0.1)
    assert (interval.lower, interval.upper) == (-0.1, 0.1)
    assert repr(interval) == "ScalarInterval(lower=-0.1, upper=0.1, rate=0.5, dt=1.0)"
    with pytest.raises(ValueError):
        wbik.ScalarInterval(0.1, 0.2, 1.0, PER_STEP)


def test_ellipsoid_interval_projects_onto_the_nearest_point(asimo):
    task = wbik.PositionTask(asimo, "r_hand", axes="xy")
    radii = np.array([0.1, 0.2])
    interval = wbik.EllipsoidInterval(radii, 1.0, PER_STEP)
    interval.max_speed = math.inf
    interval.bind(task)
    outside = np.array([0.3, 0.25])
    interval.apply(-outside)
    d = interval.displacement
    assert (d / radii) @ (d / radii) == pytest.approx(1.0, abs=1e-12)
    angles = np.linspace(0.0, 2 * math.pi, 400001)
    boundary = np.stack([radii[0] * np.cos(angles), radii[1] * np.sin(angles)], axis=1)
    nearest = np.min(np.linalg.norm(boundary - outside, axis=1))
    assert np.linalg.norm(d - outside) <= nearest + 1e-9
    np.testing.assert_array_equal(interval.radii, radii)
    interval.set_radii([0.05, 0.05])
    assert np.linalg.norm(interval.displacement) <= 0.05 + 1e-12
    assert "EllipsoidInterval(radii=[0.05, 0.05]" in repr(interval)
    with pytest.raises(ValueError):
        interval.set_radii([-1.0, 1.0])


def test_cone_interval_keeps_the_axis_inside(asimo):
    q = wbik.random_configuration(asimo, seed=3)
    data = wbik.Data(asimo)
    wbik.forward_kinematics(asimo, data, q)
    task = wbik.Attitude2DTask(asimo, "glass_orifice")
    task.update(asimo, data)
    cone = wbik.ConeInterval(0.2, 1.0, PER_STEP)
    cone.max_speed = math.inf
    cone.bind(task)
    for _ in range(5):
        cone.apply([3.0, -2.0])
    assert cone.displacement_angle == pytest.approx(0.2, abs=1e-12)
    np.testing.assert_allclose(np.linalg.norm(cone.command_axis), 1.0, atol=1e-15)
    np.testing.assert_allclose(task.command_axis, cone.command_axis)
    np.testing.assert_allclose(cone.reference_axis, task.reference_axis)
    cone.max_angle = 0.1
    assert cone.max_angle == 0.1 and cone.displacement_angle <= 0.1 + 1e-12
    cone.reset()
    assert cone.displacement_angle == 0.0
    with pytest.raises(ValueError, match="axis task"):
        wbik.BoxInterval([0.1, 0.1], 1.0, PER_STEP).bind(task)
    with pytest.raises(ValueError):
        cone.bind(wbik.PositionTask(asimo, "r_hand"))
    with pytest.raises(ValueError, match="needs 2 entries"):
        cone.apply([1.0])


def test_rates_speeds_and_shaping_are_checked():
    box = wbik.BoxInterval([0.1], 0.5, 0.002)
    assert (box.rate, box.dt, box.step_width) == (0.5, 0.002, 0.5 * 0.002)  # eq. 10: alpha
    # The default cap: the width 0.2 m crossed in DEFAULT_CROSSING_TIME (0.1 s), i.e. 2 m/s.
    assert wbik.DisplacementInterval.DEFAULT_CROSSING_TIME == 0.1
    assert box.max_speed == pytest.approx(2.0) and box.max_step == pytest.approx(0.004)
    box.set_half_sizes([0.05])
    assert box.max_speed == pytest.approx(1.0)  # follows the size
    box.rate = 0.25
    box.dt = 0.001
    box.set_max_speed(0.01)
    box.slow_down_band = 0.3
    assert (box.rate, box.dt, box.max_speed, box.slow_down_band) == (0.25, 0.001, 0.01, 0.3)
    assert box.step_width == 0.25 * 0.001 and box.max_step == pytest.approx(1e-5)
    box.use_default_max_speed()
    assert box.max_speed == pytest.approx(1.0)
    for setter, value in ((box.set_rate, -1.0), (box.set_dt, 0.0), (box.set_max_speed, 0.0),
                          (box.set_slow_down_band, 1.5)):
        with pytest.raises(ValueError):
            setter(value)
    assert (box.rate, box.dt) == (0.25, 0.001)  # kept
    with pytest.raises(ValueError, match="control period"):
        wbik.ConeInterval(0.1, 1.0, 0.0)


def test_the_default_cap_holds_a_large_gradient_to_the_narrowest_width_per_tenth_second(hand_task):
    box = wbik.BoxInterval([0.02, 0.02, 0.0], 0.5, 0.004)
    box.bind(hand_task)
    box.apply([100.0, 0.0, 0.0])  # uncapped: 0.5 * 0.004 * 100 = 0.2 m, five boxes in one step
    np.testing.assert_allclose(box.displacement, [-0.04 * 0.004 / 0.1, 0.0, 0.0])


def test_attach_replace_and_detach_keep_python_objects_valid(asimo):
    tasks = wbik.TaskSet()
    hand = tasks.add_position_task(asimo, "r_hand")
    other = tasks.add_position_task(asimo, "l_hand")
    first = wbik.BoxInterval([0.01, 0.01, 0.01], 1.0, PER_STEP)
    tasks.attach_interval(hand, first)
    assert tasks.interval(hand) is first and tasks.interval(other) is None
    assert tasks.has_intervals()
    with pytest.raises(ValueError, match=r"attached to task 'position\(r_hand\)'"):
        tasks.attach_interval(other, first)
    elsewhere = wbik.TaskSet()
    foreign = elsewhere.add_position_task(asimo, "r_hand")
    with pytest.raises(ValueError, match="detach it first"):
        elsewhere.attach_interval(foreign, first)
    with pytest.raises(ValueError, match="detach it first"):
        first.bind(foreign)
    tasks.attach_interval(hand, first)  # again to its own task: allowed
    second = wbik.EllipsoidInterval([0.02, 0.02, 0.02], 1.0, PER_STEP)
    tasks.attach_interval(hand, second)  # replaces the first, which stays usable
    assert tasks.interval(hand) is second
    first.apply([1.0, 0.0, 0.0])
    np.testing.assert_allclose(first.displacement, [-0.01, 0.0, 0.0])
    tasks.detach_interval(hand)
    assert tasks.interval(hand) is None and not tasks.has_intervals()
    elsewhere.attach_interval(foreign, first)  # the replaced interval is free again
    assert elsewhere.interval(foreign) is first
    elsewhere.attach_interval(foreign, second)  # and so is a detached one
    with pytest.raises(ValueError, match="does not belong"):
        tasks.attach_interval(wbik.PositionTask(asimo, "r_hand"), wbik.BoxInterval([0.1] * 3, 1.0, PER_STEP))
    # The set keeps an attached interval; the interval keeps the set (and its task) alive.
    cone = wbik.ConeInterval(0.1, 1.0, PER_STEP)
    glass = tasks.add_attitude_2d_task(asimo, "glass_orifice")
    tasks.attach_interval(glass, cone)
    del tasks, glass, hand, other
    gc.collect()
    cone.reset()
    with pytest.raises(ValueError, match="needs 3 entries"):
        second.apply([0.0])
