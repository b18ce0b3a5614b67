"""TrajectoryRecorder from Python: the file it writes parsed back and compared value by value
with what was recorded, the limits of its room, and its argument checks."""

import json

import numpy as np
import pytest

import wbik
from conftest import ASIMO


def quaternion_to_matrix(x, y, z, w):
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotation_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_recorded_samples_come_back_from_the_file(asimo, tmp_path):
    recorder = wbik.TrajectoryRecorder(asimo, "case x")
    recorder.set_urdf_path("asimo21.urdf")
    recorder.set_description("recorded from Python")
    recorder.set_precision(17)
    hand = recorder.add_frame("l_hand_ref")
    cost = recorder.add_cost("joint_limits")
    box = recorder.add_box("bottle_box")
    cone = recorder.add_cone("glass_cone")
    extra = recorder.add_status_value("task_scale")
    recorder.reserve(3)
    limits = wbik.JointLimitCost(asimo)
    data = wbik.Data(asimo)
    poses, qs = [], []
    for k in range(3):
        q = wbik.random_configuration(asimo, seed=10 + k)
        wbik.forward_kinematics(asimo, data, q)
        status = wbik.SolverStatus()
        assert recorder.record(0.01 * k, q, data, status)
        assert recorder.set_cost(cost, limits.value(q))
        assert recorder.set_box(
            box, [0.1, 0.2, 0.3], [0.02, 0.02, 0.04], rotation_z(0.3 * k), [0.11, 0.2, 0.3],
            [0.1, 0.21, 0.3]
        )
        assert recorder.set_cone(cone, [0, 0, 1], [0, 0, 1], 0.26, [0, 0.1, 0.995], [0, 0, 1])
        assert recorder.set_status_value(extra, 0.5 + k)
        poses.append(data.frame_pose[asimo.frame_index("l_hand_ref")].copy())
        qs.append(q.copy())
    assert recorder.size == 3 and recorder.capacity == 3
    assert recorder.time(2) == pytest.approx(0.02)
    np.testing.assert_array_equal(recorder.q(1), qs[1])

    path = tmp_path / "trajectory.json"
    recorder.write_file(str(path))
    document = json.loads(path.read_text())
    assert document == json.loads(recorder.to_json())
    assert document["format"] == "wbik-trajectory"
    assert document["version"] == wbik.TrajectoryRecorder.FORMAT_VERSION
    assert document["model"]["urdf_path"] == "asimo21.urdf"
    assert document["coordinates"]["names"] == list(asimo.dof_names)
    (trajectory,) = document["trajectories"]
    assert trajectory["name"] == "case x"
    assert trajectory["description"] == "recorded from Python"
    assert trajectory["dropped_samples"] == 0
    for k, sample in enumerate(trajectory["samples"]):
        np.testing.assert_allclose(sample["q"], qs[k], rtol=0, atol=1e-15)
        frame = sample["frames"]["l_hand_ref"]
        np.testing.assert_allclose(frame["position"], poses[k][:3, 3], atol=1e-15)
        np.testing.assert_allclose(quaternion_to_matrix(*frame["orientation"]), poses[k][:3, :3],
                                   atol=1e-12)
        assert sample["costs"]["joint_limits"] == pytest.approx(limits.value(qs[k]), rel=1e-15)
        recorded_box = sample["boxes"]["bottle_box"]
        np.testing.assert_allclose(
            quaternion_to_matrix(*recorded_box["orientation"]), rotation_z(0.3 * k), atol=1e-12
        )
        np.testing.assert_allclose(recorded_box["half_sizes"], [0.02, 0.02, 0.04])
        assert sample["cones"]["glass_cone"]["half_angle"] == pytest.approx(0.26)
        assert sample["status"]["code"] == "ok"
        assert sample["status"]["task_scale"] == pytest.approx(0.5 + k)


def test_a_full_recorder_refuses_and_counts(asimo):
    recorder = wbik.TrajectoryRecorder(asimo)
    data = wbik.Data(asimo)
    q = np.zeros(asimo.nq)
    assert not recorder.record(0.0, q, data)  # not reserved yet
    recorder.reserve(1)
    assert recorder.record(0.0, q, data)
    assert not recorder.record(0.01, q, data)
    assert not recorder.record(0.02, q, data)
    assert recorder.dropped_samples == 2 and recorder.size == 1
    assert not recorder.record(0.0, np.zeros(asimo.nq + 1), data)
    assert not recorder.set_cost(0, 1.0)  # no such channel
    recorder.clear()
    assert recorder.size == 0 and recorder.dropped_samples == 0
    assert json.loads(recorder.to_json())["trajectories"][0]["samples"] == []


def test_several_recorders_in_one_file(asimo, tmp_path):
    first, second = wbik.TrajectoryRecorder(asimo, "a"), wbik.TrajectoryRecorder(asimo, "b")
    data = wbik.Data(asimo)
    for r in (first, second):
        r.reserve(1)
        assert r.record(0.0, np.zeros(asimo.nq), data)
    path = tmp_path / "both.json"
    wbik.TrajectoryRecorder.write_file_many(str(path), [first, second])
    names = [t["name"] for t in json.loads(path.read_text())["trajectories"]]
    assert names == ["a", "b"]


def test_bad_arguments_raise(asimo):
    recorder = wbik.TrajectoryRecorder(asimo)
    with pytest.raises(wbik.ModelError, match="l_hand"):
        recorder.add_frame("l_hnd_ref")
    box = recorder.add_box("b")
    recorder.reserve(1)
    with pytest.raises(Exception):
        recorder.add_cost("late")  # channels are fixed by reserve()
    assert recorder.record(0.0, np.zeros(asimo.nq), wbik.Data(asimo))
    sheared = np.eye(3)
    sheared[0, 1] = 0.5
    with pytest.raises(ValueError, match="rotation"):
        recorder.set_box(box, [0, 0, 0], [1, 1, 1], sheared, [0, 0, 0], [0, 0, 0])
    with pytest.raises(IndexError):
        recorder.time(5)
    with pytest.raises(IndexError):
        recorder.q(-1)
    with pytest.raises(RuntimeError, match="cannot write"):
        recorder.write_file("/nonexistent-dir/x.json")
    assert "TrajectoryRecorder(name='trajectory', size=1" in repr(recorder)


def test_the_recorder_keeps_its_model_alive():
    recorder = wbik.TrajectoryRecorder(wbik.load_urdf(ASIMO))
    recorder.reserve(1)
    model = wbik.load_urdf(ASIMO)  # a second model; the first lives on in the recorder
    assert recorder.record(0.0, np.zeros(model.nq), wbik.Data(model))
    assert len(json.loads(recorder.to_json())["coordinates"]["names"]) == model.nq
