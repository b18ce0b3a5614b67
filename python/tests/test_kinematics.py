"""Forward kinematics against an independent composition of the model's transforms, Jacobians
against central differences, subsets, joint paths and argument checks."""

import math

import numpy as np
import pytest

import wbik
from conftest import central_difference, rotation_log


def rodrigues(axis, angle):
    axis = np.asarray(axis, dtype=float)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def brute_force_poses(model, q):
    """World poses of every joint and frame, composed directly from the model's description."""
    joints = []
    for j in range(model.num_joints):
        position = model.mimic_multipliers[j] * q[model.joint_dofs[j]] + model.mimic_offsets[j]
        motion = np.eye(4)
        if model.joint_types[j] == wbik.ElementaryJointType.REVOLUTE:
            motion[:3, :3] = rodrigues(model.axes[j], position)
        else:
            motion[:3, 3] = position * model.axes[j]
        parent = np.eye(4) if model.parents[j] < 0 else joints[model.parents[j]]
        joints.append(parent @ model.placements[j] @ motion)
    frames = []
    for frame in model.frames:
        parent = np.eye(4) if frame.parent_joint < 0 else joints[frame.parent_joint]
        frames.append(parent @ frame.placement)
    return np.array(joints), np.array(frames)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_forward_kinematics_matches_brute_force(asimo, seed):
    q = wbik.random_configuration(asimo, seed=seed)
    data = wbik.Data(asimo)
    wbik.forward_kinematics(asimo, data, q)
    joints, frames = brute_force_poses(asimo, q)
    np.testing.assert_allclose(data.joint_pose, joints, atol=1e-12)
    np.testing.assert_allclose(data.frame_pose, frames, atol=1e-12)


def test_subset_updates_only_its_frames(asimo):
    q = wbik.random_configuration(asimo, seed=4)
    hand = asimo.frame_index("r_hand")
    subset = wbik.KinematicSubset(asimo, [hand])
    assert hand in subset.frames and len(subset.frames) == 1
    assert set(subset.revolute_joints) <= set(subset.joints)
    assert len(wbik.KinematicSubset(asimo).frames) == asimo.num_frames
    data = wbik.Data(asimo)
    wbik.forward_kinematics(asimo, data, q, subset)
    _, frames = brute_force_poses(asimo, q)
    np.testing.assert_allclose(data.frame_pose[hand], frames[hand], atol=1e-12)
    head = asimo.frame_index("head")
    np.testing.assert_array_equal(data.frame_pose[head], np.eye(4))  # not updated


@pytest.mark.parametrize("frame", ["r_hand", "bottle_tip", "head_camera"])
def test_jacobians_match_central_differences(asimo, frame):
    q = wbik.random_configuration(asimo, seed=5)
    data = wbik.Data(asimo)
    f = asimo.frame_index(frame)
    point = np.array([0.03, -0.02, 0.05])

    def pose(x):
        wbik.forward_kinematics(asimo, data, x)
        return data.frame_pose[f].copy()

    wbik.forward_kinematics(asimo, data, q)
    J_point = wbik.point_jacobian(asimo, data, f, point)
    J_rotation = wbik.rotation_jacobian(asimo, data, frame)
    J_frame = wbik.frame_jacobian(asimo, data, frame)
    assert J_point.shape == (3, asimo.nv) and J_frame.shape == (6, asimo.nv)
    R0 = pose(q)[:3, :3]
    numeric_point = central_difference(lambda x: pose(x)[:3, :3] @ point + pose(x)[:3, 3], q)
    numeric_rotation = central_difference(lambda x: rotation_log(pose(x)[:3, :3] @ R0.T), q)
    np.testing.assert_allclose(J_point, numeric_point, atol=1e-8)
    np.testing.assert_allclose(J_rotation, numeric_rotation, atol=1e-8)
    np.testing.assert_allclose(J_frame[3:], numeric_rotation, atol=1e-8)
    np.testing.assert_allclose(J_frame[:3], central_difference(lambda x: pose(x)[:3, 3], q),
                               atol=1e-8)
    wbik.forward_kinematics(asimo, data, q)
    np.testing.assert_allclose(wbik.frame_point(asimo, data, frame, point),
                               R0 @ point + data.frame_pose[f][:3, 3], atol=1e-15)
    R = data.frame_pose[f][:3, :3]
    np.testing.assert_allclose(wbik.express_in_frame(R, J_point), R.T @ J_point, atol=1e-15)


def test_axis_rotation_is_rodrigues():
    axis = np.array([1.0, 2.0, 2.0]) / 3.0
    np.testing.assert_allclose(wbik.axis_rotation(axis, 0.7), rodrigues(axis, 0.7), atol=1e-15)


def test_joint_paths(asimo):
    hand = asimo.frame_index("r_hand")
    path = wbik.JointPath(asimo, hand)
    joints = [j.joint for j in path.joints]
    expected, j = [], asimo.frames[hand].parent_joint
    while j >= 0:
        expected.append(j)
        j = asimo.parents[j]
    assert joints == expected and not path.empty()
    assert all(p.dof == asimo.joint_dofs[p.joint] for p in path.joints)
    assert wbik.JointPath().empty()
    assert [j.joint for j in wbik.JointPath(asimo, [0, 2]).joints] == [0, 2]
    split = wbik.split_paths(asimo, "r_hand", "l_hand")
    on_r = {j.joint for j in split.first.joints} | {j.joint for j in split.shared.joints}
    assert on_r == set(expected)
    assert not {j.joint for j in split.first.joints} & {j.joint for j in split.second.joints}
    with pytest.raises(IndexError):
        wbik.JointPath(asimo, [asimo.num_joints])


def test_bad_arguments_raise_instead_of_reading_out_of_bounds(asimo, arm):
    data = wbik.Data(asimo)
    with pytest.raises(ValueError, match="nq = 21"):
        wbik.forward_kinematics(asimo, data, np.zeros(3))
    with pytest.raises(ValueError, match="another model"):
        wbik.forward_kinematics(arm, data, np.zeros(arm.nq))
    with pytest.raises(IndexError):
        wbik.point_jacobian(asimo, data, asimo.num_frames)
    with pytest.raises(wbik.ModelError, match="did you mean"):
        wbik.frame_jacobian(asimo, data, "r_hnd")
    with pytest.raises(ValueError, match="another model"):
        wbik.forward_kinematics(arm, wbik.Data(arm), np.zeros(arm.nq), wbik.KinematicSubset(asimo))
    # Lists convert (a copy); the float64 array is read in place.
    wbik.forward_kinematics(asimo, data, [0.0] * asimo.nq)
