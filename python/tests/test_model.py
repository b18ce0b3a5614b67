"""Loading, Model queries, ModelSpec/ModelBuilder, Data and errors."""

import gc
import math

import numpy as np
import pytest

import wbik
from conftest import ARM_URDF, ASIMO


def test_load_urdf_from_str_and_path(asimo):
    from_path = wbik.load_urdf(ASIMO)
    from_str = wbik.load_urdf(str(ASIMO))
    assert from_path.nq == from_str.nq == asimo.nq == 21
    assert asimo.nv == asimo.nq
    assert asimo.num_joints == len(asimo.joint_names)
    assert asimo.num_frames == len(asimo.frame_names()) == len(asimo.frames)
    assert asimo.root_name == asimo.frames[0].name
    assert repr(asimo).startswith("Model(name='asimo21', nq=21")


def test_queries_of_a_small_arm(arm):
    assert arm.dof_names == ["shoulder_yaw", "shoulder_pitch", "elbow", "wrist_slide"]
    assert arm.dof_index("elbow") == 2
    assert arm.joint_index("wrist_slide") == 3
    assert arm.has_frame("hand") and not arm.has_frame("foot")
    assert arm.has_dof("elbow") and not arm.has_dof("knee")
    np.testing.assert_array_equal(arm.lower_limits, [-2, -1.5, -2.5, -0.05])
    np.testing.assert_array_equal(arm.upper_limits, [2, 2.5, 0.5, 0.1])
    np.testing.assert_array_equal(arm.velocity_limits, [3, 3, 3, 0.5])
    np.testing.assert_array_equal(arm.zero_points, (arm.lower_limits + arm.upper_limits) / 2)
    assert arm.bounded == [True] * 4
    assert arm.joint_types == [wbik.ElementaryJointType.REVOLUTE] * 3 + [
        wbik.ElementaryJointType.PRISMATIC]
    assert arm.parents == [-1, 0, 1, 2]
    assert arm.joint_dofs == [0, 1, 2, 3]
    assert arm.mimic_multipliers == [1.0] * 4 and arm.mimic_offsets == [0.0] * 4
    assert arm.revolute_joints == [0, 1, 2]
    assert arm.total_mass() == pytest.approx(3.5)
    assert arm.placements.shape == (4, 4, 4) and arm.axes.shape == (4, 3)
    np.testing.assert_allclose(arm.axes[2], np.array([1, 0, 1]) / math.sqrt(2))
    np.testing.assert_allclose(arm.placements[1][:3, 3], [0, 0, 0.4])
    assert not arm.lower_limits.flags.writeable  # the model is immutable
    hand = arm.frame(arm.frame_index("hand"))
    assert hand.name == "hand" and hand.type == wbik.FrameType.BODY and hand.mass == 0.5
    np.testing.assert_allclose(hand.center_of_mass, [0, 0, 0.05])
    assert hand.parent_joint == 2
    assert len(arm.joint_shortcuts) == 4 and arm.joint_shortcuts[0].axis_index == 2
    assert arm.joint_shortcuts[2].axis_index == -1
    assert len(arm.frame_shortcuts) == arm.num_frames
    with pytest.raises(IndexError):
        arm.frame(arm.num_frames)


def test_unknown_names_raise_model_error_with_the_cpp_message(arm):
    with pytest.raises(wbik.ModelError) as error:
        arm.frame_index("hnad")
    assert str(error.value) == wbik.unknown_name_message("frame", "hnad", arm.frame_names())
    assert "did you mean 'hand'" in str(error.value)
    with pytest.raises(wbik.ModelError, match="unknown joint coordinate 'elbo'; did you mean 'elbow'"):
        arm.dof_index("elbo")
    assert issubclass(wbik.ModelError, RuntimeError)
    assert wbik.nearest_names("hamd", ["head", "hand", "foot"])[0] == "hand"


def test_loading_errors_name_the_file(tmp_path):
    missing = tmp_path / "missing.urdf"
    with pytest.raises(wbik.ModelError, match="missing.urdf"):
        wbik.load_urdf(missing)
    with pytest.raises(wbik.ModelError):
        wbik.load_urdf_string("<robot name='x'><link name='a'/><joint/></robot>")


def test_floating_root_and_parse(arm):
    spec = wbik.parse_urdf_string(ARM_URDF, wbik.UrdfOptions(wbik.RootJoint.FLOATING))
    model = wbik.ModelBuilder(spec).build()
    assert model.nq == arm.nq + 7 and model.nv == arm.nv + 6
    assert model.bounded[:7] == [False] * 7
    assert model.dof_names[:7] == ["root_joint_" + c for c in ("x", "y", "z", "qx", "qy", "qz", "qw")]
    assert model.velocity_names[:6] == ["root_joint_" + c for c in ("vx", "vy", "vz", "wx", "wy", "wz")]
    assert model.velocity_index(arm.dof_names[0]) == 6 and model.dof_index(arm.dof_names[0]) == 7
    q = wbik.random_configuration(model, seed=3)
    v = np.linspace(-1.0, 1.0, model.nv)
    q1 = wbik.integrate(model, q, v, 0.5)
    assert abs(np.linalg.norm(q1[3:7]) - 1.0) < 1e-14
    assert np.allclose(wbik.difference(model, q, q1), 0.5 * v, atol=1e-12)
    q1[3:7] *= 3.0
    wbik.normalize(model, q1)
    assert abs(np.linalg.norm(q1[3:7]) - 1.0) < 1e-14
    assert wbik.neutral_configuration(model)[6] == 1.0
    options = wbik.UrdfOptions()
    assert options.root_joint == wbik.RootJoint.NONE and "UrdfOptions(" in repr(options)
    assert wbik.parse_urdf_file(ASIMO).name == "asimo21"


def test_model_builder_by_hand():
    spec = wbik.ModelSpec()
    spec.name = "pendulum"
    spec.links = [wbik.LinkSpec("base"), wbik.LinkSpec("bob", 1.5)]
    joint = wbik.JointSpec()
    joint.name, joint.type, joint.parent, joint.child = "swing", wbik.JointType.REVOLUTE, "base", "bob"
    joint.axis = [0.0, 1.0, 0.0]
    joint.lower, joint.upper = -1.0, 1.0
    origin = np.eye(4)
    origin[2, 3] = -0.5
    joint.origin = origin
    spec.joints = [joint]
    tip = np.eye(4)
    tip[2, 3] = -0.25
    builder = wbik.ModelBuilder(spec).add_frame("tip", "bob", tip).set_zero_point("swing", 0.25)
    model = builder.set_position_limits("swing", -0.5, 0.75).build()
    assert model.frame(model.frame_index("tip")).type == wbik.FrameType.OPERATIONAL
    assert model.zero_points[0] == 0.25
    np.testing.assert_array_equal(model.lower_limits, [-0.5])
    np.testing.assert_array_equal(model.upper_limits, [0.75])
    assert model.spec.joints[0].name == "swing"
    assert "JointSpec(name='swing'" in repr(model.spec.joints[0])
    with pytest.raises(wbik.ModelError):
        wbik.ModelBuilder(model).set_zero_point("swing", 5.0).build()
    with pytest.raises(wbik.ModelError):
        wbik.ModelBuilder(model).add_frame("x", "no_such_link").build()
    mimic = wbik.MimicSpec("swing", 2.0, 0.1)
    assert (mimic.joint, mimic.multiplier, mimic.offset) == ("swing", 2.0, 0.1)
    assert wbik.FrameSpec("f", "bob").parent == "bob"


def test_poses_from_python_must_be_rigid():
    joint = wbik.JointSpec()
    sheared = np.eye(4)
    sheared[0, 1] = 0.5
    with pytest.raises(ValueError, match="rigid transform"):
        joint.origin = sheared
    with pytest.raises(ValueError):
        joint.origin = np.diag([1.0, 1.0, -1.0, 1.0])  # a reflection


def test_data_views_follow_forward_kinematics(arm):
    data = wbik.Data(arm)
    poses = data.frame_pose
    assert poses.shape == (arm.num_frames, 4, 4) and poses.flags.writeable
    assert data.joint_pose.shape == (arm.num_joints, 4, 4)
    assert data.joint_axis.shape == (arm.num_joints, 3)
    q = np.array([0.3, -0.4, 0.2, 0.05])
    wbik.forward_kinematics(arm, data, q)
    np.testing.assert_allclose(data.joint_position, q)
    np.testing.assert_allclose(data.joint_sin[:3], np.sin(q[:3]))
    np.testing.assert_allclose(data.joint_cos[:3], np.cos(q[:3]))
    hand = arm.frame_index("hand")
    before = poses[hand].copy()
    wbik.forward_kinematics(arm, data, np.zeros(4))
    assert not np.allclose(poses[hand], before)  # the view shows the new poses
    del data
    gc.collect()
    np.testing.assert_array_equal(poses[0][3], [0, 0, 0, 1])  # the view keeps Data alive


def test_random_configuration(asimo):
    a = wbik.random_configuration(asimo, seed=7, margin=0.1)
    b = wbik.random_configuration(asimo, seed=7, margin=0.1)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, wbik.random_configuration(asimo, seed=8))
    span = asimo.upper_limits - asimo.lower_limits
    for i, bounded in enumerate(asimo.bounded):
        if bounded:
            assert asimo.lower_limits[i] + 0.1 * span[i] <= a[i] <= asimo.upper_limits[i] - 0.1 * span[i]
        else:
            assert -math.pi <= a[i] <= math.pi


def test_version():
    assert wbik.__version__.count(".") == 2
