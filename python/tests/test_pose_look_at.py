"""PoseTask and LookAtTask against values computed in numpy from the frame poses, their Jacobians
against central differences, and closed-loop solves that reach a pose and a gaze target."""

import gc
import math

import numpy as np
import pytest

import wbik
from conftest import ASIMO, central_difference, rotation_log

ARM_JOINTS = ["r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow", "r_wrist"]
BASE = ["heel_x", "heel_y", "heel_rz", "ub_x", "ub_y"]


@pytest.fixture(scope="module")
def q(asimo):
    return wbik.random_configuration(asimo, seed=23, margin=0.1)


def poses_at(model, x):
    data = wbik.Data(model)
    wbik.forward_kinematics(model, data, x)
    return data.frame_pose.copy()


def body_angular_velocity_columns(rotation_of, q):
    """Columns w_i with dR/dq_i = R [w_i]x, by central differences of R(q)."""
    R = rotation_of(q)
    dR = central_difference(lambda x: rotation_of(x).reshape(9), q).reshape(3, 3, q.size)
    columns = []
    for i in range(q.size):
        W = R.T @ dR[:, :, i]
        columns.append([W[2, 1], W[0, 2], W[1, 0]])
    return np.array(columns).T


def test_pose_task_value_error_and_jacobian(asimo, q):
    point = np.array([0.02, -0.01, 0.05])
    task = wbik.PoseTask(asimo, "r_hand", point, "upper_body")
    assert task.dim == 6 and task.command_size == 3 and task.position_rows == 3
    assert task.frame == asimo.frame_index("r_hand")
    assert task.reference_frame == asimo.frame_index("upper_body")
    assert task.position_axes == wbik.Axes() and task.rotation_axes == wbik.Axes()
    np.testing.assert_array_equal(task.point_in_frame, point)
    data = wbik.Data(asimo)
    wbik.forward_kinematics(asimo, data, q)
    J = task.update(asimo, data)

    hand_i, body_i = asimo.frame_index("r_hand"), asimo.frame_index("upper_body")

    def relative(x):
        P = poses_at(asimo, x)
        hand, body = P[hand_i], P[body_i]
        p = body[:3, :3].T @ (hand[:3, :3] @ point + hand[:3, 3] - body[:3, 3])
        return p, body[:3, :3].T @ hand[:3, :3]

    p, R = relative(q)
    np.testing.assert_allclose(task.value, p, atol=1e-12)
    np.testing.assert_allclose(task.position, p, atol=1e-12)
    np.testing.assert_allclose(task.rotation, R, atol=1e-12)
    np.testing.assert_allclose(J[:3], central_difference(lambda x: relative(x)[0], q), atol=1e-7)
    np.testing.assert_allclose(
        J[3:], body_angular_velocity_columns(lambda x: relative(x)[1], q), atol=1e-7)

    # A reference pose of the hand frame in upper_body's coordinates.
    R_ref = wbik.axis_rotation(np.array([0.6, 0.0, 0.8]), 0.4) @ R
    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = R_ref, [0.3, -0.2, 0.1]
    task.set_reference(pose)
    task.reset_command()
    np.testing.assert_allclose(task.reference, R_ref @ point + pose[:3, 3], atol=1e-12)
    np.testing.assert_allclose(task.rotation_reference, R_ref, atol=1e-12)
    np.testing.assert_allclose(task.rotation_command, R_ref, atol=1e-12)
    e = task.error()
    np.testing.assert_allclose(e[:3], R_ref @ point + pose[:3, 3] - p, atol=1e-12)
    np.testing.assert_allclose(e[3:], rotation_log(R.T @ R_ref), atol=1e-12)

    # The position part alone (VectorTask.set_reference stays reachable) and the quaternion.
    task.set_reference([0.1, 0.2, 0.3])
    np.testing.assert_array_equal(task.reference, [0.1, 0.2, 0.3])
    task.set_rotation_reference_quaternion(math.cos(0.25), 0.0, 0.0, math.sin(0.25))
    np.testing.assert_allclose(task.rotation_reference, wbik.axis_rotation([0, 0, 1], 0.5),
                               atol=1e-12)
    task.set_rotation_reference(np.eye(3))
    np.testing.assert_array_equal(task.rotation_reference, np.eye(3))
    task.set_rotation_command(R)
    np.testing.assert_array_equal(task.rotation_command, R)
    assert sorted(task.frames_read()) == sorted([hand_i, body_i])


def test_pose_task_axis_subsets(asimo, q):
    task = wbik.PoseTask(asimo, "l_hand", position_axes="xz", rotation_axes="y")
    assert task.dim == 3 and task.command_size == 2 and task.position_rows == 2
    assert "position xz, rotation y" in task.name
    data = wbik.Data(asimo)
    wbik.forward_kinematics(asimo, data, q)
    J = task.update(asimo, data)
    full = wbik.PoseTask(asimo, "l_hand").update(asimo, data)
    np.testing.assert_array_equal(J, full[[0, 2, 4]])
    hand = data.frame_pose[asimo.frame_index("l_hand")]
    np.testing.assert_allclose(task.value, hand[[0, 2], 3], atol=1e-12)
    target = hand.copy()
    target[:3, :3] = hand[:3, :3] @ wbik.axis_rotation([0.0, 1.0, 0.0], 0.2)
    target[:3, 3] += [0.01, 0.02, 0.03]
    task.set_reference(target)
    task.reset_command()
    np.testing.assert_allclose(task.error(), [0.01, 0.03, 0.2], atol=1e-12)


def test_pose_task_bad_input(asimo):
    with pytest.raises(wbik.ModelError, match="r_hnad"):
        wbik.PoseTask(asimo, "r_hnad")
    with pytest.raises(ValueError, match="own frame"):
        wbik.PoseTask(asimo, "r_hand", expressed_in="r_hand")
    with pytest.raises(ValueError, match="finite"):
        wbik.PoseTask(asimo, "r_hand", [math.nan, 0.0, 0.0])
    task = wbik.PoseTask(asimo, "r_hand")
    with pytest.raises(ValueError, match="not a rotation"):
        task.set_rotation_reference(np.diag([1.0, 2.0, 1.0]))
    with pytest.raises(ValueError, match="rigid"):
        task.set_reference(np.diag([1.0, 1.0, 2.0, 1.0]))
    with pytest.raises(ValueError, match="zero"):
        task.set_rotation_reference_quaternion(0.0, 0.0, 0.0, 0.0)
    task.set_rotation_reference(np.full((3, 3), math.nan))
    assert not task.reference_is_valid()


def solve(model, tasks, steps, dt=0.01):
    solver = wbik.Solver(model, tasks, wbik.JointLimitCost(model))
    solver.set_held_out(BASE)
    data = wbik.Data(model)
    x = np.zeros(model.nq)
    for _ in range(steps):
        status = solver.step(data, x, dt)
        assert status, status
    wbik.forward_kinematics(model, data, x)
    return x, data


def test_solver_reaches_a_pose_target(asimo):
    # A pose the right hand has at another posture of its arm: reachable.
    goal = np.zeros(asimo.nq)
    for name, value in zip(ARM_JOINTS, [-0.5, -0.3, 0.4, -0.9, 0.3]):
        goal[asimo.dof_index(name)] = value
    target = poses_at(asimo, goal)[asimo.frame_index("r_hand")]
    tasks = wbik.TaskSet()
    task = tasks.add(wbik.PoseTask, asimo, "r_hand", [0.0, 0.0, -0.05])
    assert isinstance(task, wbik.PoseTask) and tasks[0] is task
    task.set_reference(target)
    x, data = solve(asimo, tasks, 1500)
    reached = data.frame_pose[asimo.frame_index("r_hand")]
    np.testing.assert_allclose(reached[:3, :3] @ [0, 0, -0.05] + reached[:3, 3],
                               target[:3, :3] @ [0, 0, -0.05] + target[:3, 3], atol=1e-6)
    assert np.linalg.norm(rotation_log(reached[:3, :3].T @ target[:3, :3])) < 1e-6
    assert np.abs(x - np.zeros(asimo.nq)).max() > 0.1  # it did move


def test_look_at_task_angle_error_and_jacobian(asimo, q):
    options = wbik.LookAtOptions()
    options.fallback_axis = wbik.FrameAxis("head_pan_link", [0.0, 0.0, 1.0])
    assert "fallback_axis=FrameAxis(frame='head_pan_link'" in repr(options)
    eye = np.array([0.0, 0.0, 0.02])
    offset = np.array([0.05, -0.02, 0.1])
    targets = ["l_hand", wbik.FramePoint("r_hand", [0.0, 0.0, 0.03])]
    task = wbik.LookAtTask(asimo, "head_camera", [0.0, 0.0, 1.0], eye, targets, options)
    assert task.dim == 2 and task.frame == asimo.frame_index("head_camera")
    task.set_reference(offset)
    task.reset_command()
    np.testing.assert_array_equal(task.command, offset)
    data = wbik.Data(asimo)
    wbik.forward_kinematics(asimo, data, q)
    J = task.update(asimo, data)

    cam_i, l_i, r_i = (asimo.frame_index(n) for n in ("head_camera", "l_hand", "r_hand"))

    def geometry(x):
        """Eye, body axis and target in the world, from the frame poses."""
        P = poses_at(asimo, x)
        cam = P[cam_i]
        target = 0.5 * (P[l_i][:3, 3] + P[r_i][:3, :3] @ [0, 0, 0.03] + P[r_i][:3, 3]) + offset
        return cam[:3, :3] @ eye + cam[:3, 3], cam[:3, 2], target

    e, a, t = geometry(q)
    d = (t - e) / np.linalg.norm(t - e)
    phi = math.acos(np.clip(a @ d, -1.0, 1.0))
    assert 0.1 < phi < math.pi - 0.1
    assert task.angle == pytest.approx(phi, abs=1e-12)
    assert task.alignment == wbik.GazeAlignment.REGULAR
    np.testing.assert_allclose(task.error(), [0.0, phi], atol=1e-12)
    np.testing.assert_allclose(task.eye_position, e, atol=1e-12)
    np.testing.assert_allclose(task.target_position, t, atol=1e-12)
    np.testing.assert_allclose(task.current_axis, a, atol=1e-12)
    np.testing.assert_allclose(task.line_of_sight, d, atol=1e-12)
    y = np.cross(a, d) / np.linalg.norm(np.cross(a, d))
    x_axis = np.cross(y, a)
    np.testing.assert_allclose(task.auxiliary_rotation, np.array([x_axis, y, a]), atol=1e-12)

    # Row y: -d phi / dq. Row x: the rotation of a relative to the line of sight about x,
    # -y . (da/dq - w_d x a) with w_d = d x d(t - e)/dq / rho.
    angle = central_difference(
        lambda x: (lambda g: math.acos(np.clip(g[1] @ (g[2] - g[0]) / np.linalg.norm(
            g[2] - g[0]), -1.0, 1.0)))(geometry(x)), q)
    np.testing.assert_allclose(J[1], -angle, atol=1e-7)
    da = central_difference(lambda x: geometry(x)[1], q)
    dr = central_difference(lambda x: geometry(x)[2] - geometry(x)[0], q)
    w_d = np.cross(d, dr.T).T / np.linalg.norm(t - e)
    relative = da - np.cross(w_d.T, a).T
    np.testing.assert_allclose(J[0], -y @ relative, atol=1e-7)
    np.testing.assert_allclose(J[1], x_axis @ relative, atol=1e-7)

    np.testing.assert_array_equal(task.body_axis, [0, 0, 1])
    np.testing.assert_array_equal(task.eye_in_frame, eye)
    assert set(task.frames_read()) >= {cam_i, l_i, r_i}


def test_look_at_task_special_cases_and_bad_input(asimo, q):
    task = wbik.LookAtTask(asimo, "head_camera", [0.0, 0.0, 2.0])
    np.testing.assert_array_equal(task.body_axis, [0, 0, 1])  # normalised
    data = wbik.Data(asimo)
    wbik.forward_kinematics(asimo, data, q)
    camera = data.frame_pose[asimo.frame_index("head_camera")]
    task.set_reference(camera[:3, 3])  # the target at the eye
    task.reset_command()
    task.update(asimo, data)
    assert task.alignment == wbik.GazeAlignment.TARGET_AT_EYE
    np.testing.assert_array_equal(task.error(), [0.0, 0.0])
    task.set_reference(camera[:3, 3] + 2.0 * camera[:3, 2])  # straight ahead
    task.reset_command()
    task.update(asimo, data)
    assert task.alignment == wbik.GazeAlignment.ALIGNED and task.angle < 1e-9
    task.set_reference([math.nan, 0.0, 0.0])
    assert not task.reference_is_valid()
    with pytest.raises(ValueError, match="body axis"):
        wbik.LookAtTask(asimo, "head_camera", [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="world"):
        wbik.LookAtTask(asimo, "", [0.0, 0.0, 1.0])
    with pytest.raises(wbik.ModelError, match="l_hnad"):
        wbik.LookAtTask(asimo, "head_camera", [0.0, 0.0, 1.0], targets=["l_hnad"])
    bad = wbik.LookAtOptions()
    bad.singular_angle = 0.5
    with pytest.raises(ValueError, match="singular_angle"):
        wbik.LookAtTask(asimo, "head_camera", [0.0, 0.0, 1.0], options=bad)
    assert repr(wbik.FramePoint("l_hand")) == "FramePoint(frame='l_hand', point=[0.0, 0.0, 0.0])"


def test_solver_turns_the_head_to_a_target(asimo):
    tasks = wbik.TaskSet()
    gaze = tasks.add_look_at_task(asimo, "head_camera", [0.0, 0.0, 1.0])
    target = np.array([1.0, 0.6, 1.6])
    gaze.set_reference(target)
    x, data = solve(asimo, tasks, 800)
    camera = data.frame_pose[asimo.frame_index("head_camera")]
    sight = (target - camera[:3, 3]) / np.linalg.norm(target - camera[:3, 3])
    assert math.acos(min(1.0, camera[:3, 2] @ sight)) < 1e-5
    initial = poses_at(asimo, np.zeros(asimo.nq))[asimo.frame_index("head_camera")]
    start = (target - initial[:3, 3]) / np.linalg.norm(target - initial[:3, 3])
    assert math.acos(initial[:3, 2] @ start) > 0.3  # it had to turn


def test_new_tasks_in_a_task_set_and_lifetimes():
    model = wbik.load_urdf(ASIMO)
    tasks = wbik.TaskSet()
    pose = tasks.add_pose_task(model, "l_hand", rotation_axes="z")
    gaze = tasks.add(wbik.LookAtTask, model, "head_camera", [0.0, 0.0, 1.0], targets=["l_hand"])
    standalone = wbik.PoseTask(model, "r_hand")
    assert tasks.max_dim == 4 + 2 and tasks[1] is gaze
    data = wbik.Data(model)
    q = wbik.random_configuration(model, seed=5, margin=0.1)
    wbik.forward_kinematics(model, data, q)
    J = tasks.update(model, data)
    np.testing.assert_array_equal(J[:4], pose.update(model, data))
    np.testing.assert_array_equal(J[4:], gaze.update(model, data))
    tasks.attach_interval(pose, wbik.BoxInterval([0.01, 0.01, 0.01], 0.01, 0.001))
    del model, tasks
    gc.collect()
    assert pose.name == "pose(l_hand, position xyz, rotation z)" and standalone.dim == 6
    assert repr(gaze) == "LookAtTask('look_at(head_camera)', dim=2)"
