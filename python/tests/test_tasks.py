"""Every task class against brute-force values and finite-difference Jacobians; the task set."""

import gc
import math

import numpy as np
import pytest

import wbik
from conftest import central_difference, rotation_log


@pytest.fixture(scope="module")
def q(asimo):
    return wbik.random_configuration(asimo, seed=11, margin=0.1)


def evaluate(model, task, q):
    """(value, Jacobian) of a standalone task at q."""
    data = wbik.Data(model)
    wbik.forward_kinematics(model, data, q)
    J = task.update(model, data)
    return task, J, data


def value_at(model, task):
    data = wbik.Data(model)

    def value(x):
        wbik.forward_kinematics(model, data, x)
        task.update(model, data)
        return task.value.copy()

    return value


def check_vector_task(model, task, q, expected_value):
    _, J, _ = evaluate(model, task, q)
    np.testing.assert_allclose(task.value, expected_value, atol=1e-12)
    numeric = central_difference(value_at(model, task), q)
    np.testing.assert_allclose(J[: task.command_size], numeric, atol=1e-7)
    evaluate(model, task, q)
    task.set_reference(task.value + 0.01)
    task.reset_command()
    np.testing.assert_allclose(task.command, task.reference)
    np.testing.assert_allclose(task.error()[: task.command_size], 0.01, atol=1e-12)


def poses(model, q):
    data = wbik.Data(model)
    wbik.forward_kinematics(model, data, q)
    return data.frame_pose.copy()


def test_position_task(asimo, q):
    point = np.array([0.01, 0.02, -0.03])
    task = wbik.PositionTask(asimo, "r_hand", point, "upper_body", "xz")
    assert task.dim == 2 and task.axes == wbik.Axes("xz") and task.command_size == 2
    P = poses(asimo, q)
    hand, body = P[asimo.frame_index("r_hand")], P[asimo.frame_index("upper_body")]
    x = body[:3, :3].T @ (hand[:3, :3] @ point + hand[:3, 3] - body[:3, 3])
    check_vector_task(asimo, task, q, x[[0, 2]])
    assert task.frame == asimo.frame_index("r_hand")
    assert task.reference_frame == asimo.frame_index("upper_body")
    np.testing.assert_array_equal(task.point_in_frame, point)
    assert sorted(task.frames_read()) == sorted([task.frame, task.reference_frame])
    with pytest.raises(ValueError, match="expected 2"):
        task.set_reference([1.0, 2.0, 3.0])
    with pytest.raises(wbik.ModelError):
        wbik.PositionTask(asimo, "r_hnad")


def test_relative_position_task(asimo, q):
    pb, pg = np.array([0.0, 0.01, 0.0]), np.array([0.02, 0.0, 0.0])
    task = wbik.RelativePositionTask(asimo, "bottle_tip", pb, "glass_orifice", pg, "r_hand")
    P = poses(asimo, q)
    b, g, f = (P[asimo.frame_index(n)] for n in ("bottle_tip", "glass_orifice", "r_hand"))
    d = f[:3, :3].T @ ((b[:3, :3] @ pb + b[:3, 3]) - (g[:3, :3] @ pg + g[:3, 3]))
    check_vector_task(asimo, task, q, d)
    origins = wbik.RelativePositionTask(asimo, "bottle_tip", "glass_orifice", axes="xy")
    check_vector_task(asimo, origins, q, (b[:3, 3] - g[:3, 3])[:2])
    assert origins.projection_frame == -1 and origins.frame_b == asimo.frame_index("bottle_tip")
    np.testing.assert_array_equal(task.point_b, pb)
    np.testing.assert_array_equal(task.point_g, pg)
    assert task.frame_g == asimo.frame_index("glass_orifice")


def test_center_of_mass_task(asimo, q):
    task = wbik.CenterOfMassTask(asimo)
    P = poses(asimo, q)
    weighted = sum(fr.mass * (P[i][:3, :3] @ fr.center_of_mass + P[i][:3, 3])
                   for i, fr in enumerate(asimo.frames))
    com = weighted / asimo.total_mass()
    check_vector_task(asimo, task, q, com)
    assert task.total_mass == pytest.approx(asimo.total_mass())
    np.testing.assert_allclose(task.center_of_mass, com, atol=1e-12)
    horizontal = wbik.CenterOfMassTask(asimo, wbik.Axes.horizontal())
    assert horizontal.dim == 2 and horizontal.axes == wbik.Axes("xy")


def test_joint_task(asimo, q):
    task = wbik.JointTask(asimo, ["r_elbow", "l_elbow"])
    dofs = [asimo.dof_index("r_elbow"), asimo.dof_index("l_elbow")]
    assert task.coordinates == dofs
    check_vector_task(asimo, task, q, q[dofs])
    assert task.frames_read() == [] and task.columns_written(asimo) == dofs
    assert wbik.JointTask(asimo).dim == asimo.nq
    with pytest.raises(ValueError):
        wbik.JointTask(asimo, ["r_elbow", "r_elbow"])


def test_orientation_task(asimo, q):
    task = wbik.OrientationTask(asimo, "r_hand", "upper_body")
    _, J, _ = evaluate(asimo, task, q)
    P = poses(asimo, q)
    R = P[asimo.frame_index("upper_body")][:3, :3].T @ P[asimo.frame_index("r_hand")][:3, :3]
    np.testing.assert_allclose(task.value, R, atol=1e-12)
    data = wbik.Data(asimo)

    def relative_rotation(x):
        wbik.forward_kinematics(asimo, data, x)
        task.update(asimo, data)
        return rotation_log(task.value @ R.T)

    np.testing.assert_allclose(J, central_difference(relative_rotation, q), atol=1e-7)
    evaluate(asimo, task, q)
    target = wbik.axis_rotation(np.array([0.0, 0.6, 0.8]), 0.3) @ R
    task.set_reference(target)
    task.reset_command()
    np.testing.assert_allclose(task.error(), rotation_log(target @ R.T), atol=1e-12)
    task.set_reference_quaternion(1.0, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(task.reference, np.eye(3))
    with pytest.raises(ValueError):
        task.set_reference(np.diag([1.0, 2.0, 1.0]))
    task.set_command(np.eye(3))
    np.testing.assert_array_equal(task.command, np.eye(3))


def test_attitude_1d_task(asimo, q):
    options = wbik.Attitude1DOptions()
    options.initial_tilt_axis = wbik.FrameAxis("l_forearm", [0.0, 0.0, -1.0])
    assert "initial_tilt_axis=FrameAxis(frame='l_forearm'" in repr(options)
    task = wbik.Attitude1DTask(asimo, "bottle_tip", [0.0, 0.0, 1.0], wbik.FrameAxis(), options)
    assert task.dim == 2 and task.command_size == 1
    _, J, _ = evaluate(asimo, task, q)
    axis = poses(asimo, q)[asimo.frame_index("bottle_tip")][:3, 2]
    phi = math.atan2(np.linalg.norm(np.cross(axis, [0, 0, 1])), axis[2])
    assert 0.2 < phi < math.pi - 0.2  # away from the poles: row 0 is d phi / dq
    assert task.angle == pytest.approx(phi, abs=1e-12) and task.pole_weight == 0.0
    np.testing.assert_allclose(J[:1], central_difference(value_at(asimo, task), q), atol=1e-7)
    np.testing.assert_allclose(task.current_axis, axis, atol=1e-12)
    np.testing.assert_allclose(task.reference_direction, [0, 0, 1])
    assert task.row_softness()[1] == options.max_softness
    assert task.options.initial_tilt_axis.frame == "l_forearm"
    for name in ("held_axis", "tilt_axis", "body_axis", "in_plane_angle", "out_of_plane_angle",
                 "reference_frame", "frame"):
        getattr(task, name)
    task.reset_held_axis()
    bad = wbik.Attitude1DOptions()
    bad.inner_zone = 1.0
    with pytest.raises(ValueError):
        wbik.Attitude1DTask(asimo, "bottle_tip", options=bad)


def test_attitude_2d_task(asimo, q):
    options = wbik.Attitude2DOptions()
    options.fallback_axis = wbik.FrameAxis("r_forearm")
    task = wbik.Attitude2DTask(asimo, "glass_orifice", [0.0, 0.0, 1.0], options)
    task.set_reference_axis([0.0, 0.0, 2.0])
    np.testing.assert_allclose(task.reference_axis, [0, 0, 1])
    task.reset_command()
    data = wbik.Data(asimo)
    wbik.forward_kinematics(asimo, data, q)
    J = task.update(asimo, data)
    axis = data.frame_pose[asimo.frame_index("glass_orifice")][:3, 2]
    phi = math.atan2(np.linalg.norm(np.cross(axis, [0, 0, 1])), axis[2])
    assert task.angle == pytest.approx(phi, abs=1e-12)
    assert task.alignment == wbik.AxisAlignment.REGULAR
    np.testing.assert_allclose(task.error(), [0.0, phi], atol=1e-12)
    rows = task.auxiliary_rotation[:2] @ wbik.rotation_jacobian(asimo, data, "glass_orifice")
    np.testing.assert_allclose(J, rows, atol=1e-12)
    np.testing.assert_allclose(task.current_axis, axis, atol=1e-12)
    with pytest.raises(ValueError):
        task.set_reference_axis([0.0, 0.0, 0.0])
    task.set_command_axis([1.0, 0.0, 0.0])
    np.testing.assert_array_equal(task.command_axis, [1, 0, 0])
    assert task.options.fallback_axis.frame == "r_forearm" and task.body_axis[2] == 1.0


def test_reference_validity(asimo):
    task = wbik.PositionTask(asimo, "r_hand")
    assert task.reference_is_valid()
    task.set_reference([math.nan, 0.0, 0.0])
    assert not task.reference_is_valid()
    with pytest.raises(ValueError, match="expected 3"):
        task.set_command([0.0])


def test_axes():
    assert wbik.Axes().mask == 7 and wbik.Axes.all() == wbik.Axes()
    assert wbik.Axes("zx").mask == wbik.Axes.X | wbik.Axes.Z
    assert wbik.Axes([wbik.Axis.Y]).indices() == [1]
    assert wbik.Axes.from_mask(6).count() == 2 and str(wbik.Axes.from_mask(6)) == "yz"
    assert wbik.Axes("xy").contains(wbik.Axis.X) and not wbik.Axes("xy").contains(wbik.Axis.Z)
    assert repr(wbik.Axes("y")) == "Axes('y')"
    for bad in ("", "xx", "w"):
        with pytest.raises(ValueError):
            wbik.Axes(bad)
    with pytest.raises(ValueError):
        wbik.Axes.from_mask(8)


def test_task_set_stacks_its_tasks(asimo, q):
    tasks = wbik.TaskSet()
    position = tasks.add_position_task(asimo, "r_hand")
    joint = tasks.add(wbik.JointTask, asimo, ["r_elbow"])
    glass = tasks.add_attitude_2d_task(asimo, "glass_orifice")
    incl = tasks.add_attitude_1d_task(asimo, "bottle_tip")
    relative = tasks.add_relative_position_task(asimo, "bottle_tip", "glass_orifice")
    orientation = tasks.add_orientation_task(asimo, "l_hand")
    com = tasks.add_center_of_mass_task(asimo, "xy")
    everything = tasks.add_joint_task(asimo)
    assert len(tasks) == tasks.num_tasks == 8 and tasks[1] is joint and tasks.task(0) is position
    assert tasks[-1] is everything
    assert tasks.max_dim == 3 + 1 + 2 + 2 + 3 + 3 + 2 + asimo.nq
    assert isinstance(tasks[2], wbik.Attitude2DTask) and glass.dim == 2
    assert "TaskSet(['position(r_hand)'" in repr(tasks)
    data = wbik.Data(asimo)
    wbik.forward_kinematics(asimo, data, q)
    J = tasks.update(asimo, data)
    assert J.shape == (tasks.max_dim, asimo.nv) and tasks.active_dim == tasks.max_dim
    for i, task in enumerate([position, joint, glass, incl, relative, orientation, com, everything]):
        standalone = task.update(asimo, data)
        offset = tasks.row_offset(i)
        np.testing.assert_array_equal(J[offset:offset + task.dim], standalone)
    assert tasks.error().shape == (tasks.active_dim,)
    assert tasks.row_softness().shape == (tasks.active_dim,)
    assert tasks.references_valid() and not tasks.has_intervals()
    assert tasks.frames_read() is None  # the centre of mass reads every frame
    assert tasks.columns_written(asimo) is None
    only_frames = wbik.TaskSet()
    only_frames.add_position_task(asimo, "r_hand")
    only_frames.add_joint_task(asimo, ["l_elbow"])
    assert set(only_frames.frames_read()) - {-1} == {asimo.frame_index("r_hand")}  # -1: world
    hand_path = {asimo.joint_dofs[j.joint] for j in wbik.JointPath(asimo, "r_hand").joints}
    assert set(only_frames.columns_written(asimo)) == hand_path | {asimo.dof_index("l_elbow")}
    joint.active = False
    assert not joint.active
    assert tasks.update(asimo, data).shape[0] == tasks.max_dim - 1
    joint.set_active(True)
    tasks.reset_commands()
    with pytest.raises(TypeError, match="wbik task class"):
        tasks.add(int, asimo)
    with pytest.raises(IndexError):
        tasks.task(8)


def test_tasks_keep_their_set_and_model_alive():
    model = wbik.load_urdf_string(open(__import__("conftest").ASIMO).read())
    task = wbik.TaskSet().add_position_task(model, "r_hand")
    standalone = wbik.PositionTask(model, "l_hand")
    del model
    gc.collect()
    assert task.name == "position(r_hand)" and standalone.dim == 3
    assert repr(task) == "PositionTask('position(r_hand)', dim=3)"
