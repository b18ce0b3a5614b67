"""The solver through the bindings: convergence, in-place q, status values, options, held-out
coordinates, the lower-level solve (against eq. 2 in numpy), costs, lifetimes, trajectories."""

import gc
import math

import numpy as np
import pytest

import wbik
from conftest import ARM_URDF, central_difference


def reaching_set_up(model, target):
    tasks = wbik.TaskSet()
    task = tasks.add_position_task(model, "slider")
    task.set_reference(target)
    cost = wbik.JointLimitCost(model)
    return tasks, task, cost, wbik.Solver(model, tasks, cost)


def test_reaches_a_reachable_target_in_place(arm):
    data = wbik.Data(arm)
    q_goal = np.array([0.4, 0.6, -0.8, 0.03])
    wbik.forward_kinematics(arm, data, q_goal)
    target = data.frame_pose[arm.frame_index("slider")][:3, 3].copy()
    tasks, task, cost, solver = reaching_set_up(arm, target)
    q = np.zeros(arm.nq)
    address = q.ctypes.data
    for _ in range(300):
        status = solver.step(data, q, 0.01)
        assert status.ok() and status
    assert q.ctypes.data == address  # written in place
    wbik.forward_kinematics(arm, data, q)
    np.testing.assert_allclose(data.frame_pose[arm.frame_index("slider")][:3, 3], target, atol=1e-6)
    assert np.all(q >= arm.lower_limits) and np.all(q <= arm.upper_limits)
    assert repr(status).startswith("SolverStatus(code=StepCode.OK, task_rows=3, min_singular_value=")
    assert solver.jacobian.shape == (3, arm.nv) and not solver.jacobian.flags.writeable
    assert solver.joint_velocity.shape == (arm.nv,) and solver.task_error.shape == (3,)
    assert solver.task_gradient.shape == (3,)
    assert solver.kinematic_subset.frames == [arm.frame_index("slider")]
    assert solver.model.nq == arm.nq


def test_data_after_step_is_the_returned_q_only_with_the_option(arm):
    q_start = np.array([0.3, 0.5, -0.8, 0.02])
    slider = arm.frame_index("slider")
    runs = {}
    for update in (False, True):
        tasks, task, cost, solver = reaching_set_up(arm, [0.2, 0.1, 0.6])
        options = solver.options
        options.update_data_after_step = update
        solver.options = options
        assert f"update_data_after_step={update}" in repr(solver.options)
        data, fresh, q = wbik.Data(arm), wbik.Data(arm), q_start.copy()
        for _ in range(5):
            assert solver.step(data, q, 0.01).ok()
            wbik.forward_kinematics(arm, fresh, q)
            gap = np.abs(data.frame_pose[slider] - fresh.frame_pose[slider]).max()
            assert (gap == 0.0) if update else (gap > 1e-6)
        runs[update] = q
    np.testing.assert_array_equal(runs[False], runs[True])  # the motion is the same


def test_a_task_gain_removes_its_fraction_of_the_error(arm):
    q = np.array([0.3, 0.5, -0.8, 0.02])
    data = wbik.Data(arm)
    slider = arm.frame_index("slider")
    wbik.forward_kinematics(arm, data, q)
    target = data.frame_pose[slider][:3, 3] + [1e-4, -1e-4, 5e-5]
    tasks = wbik.TaskSet()
    task = tasks.add_position_task(arm, "slider")
    task.set_reference(target)
    assert task.gain == 0.0 and task.set_gain(0.25) is task and task.gain == 0.25
    with pytest.raises(ValueError, match=r"task 'position\(slider\)': gain must be in \(0, 1\]"):
        task.set_gain(1.5)
    assert task.gain == 0.25
    solver = wbik.Solver(arm, tasks)
    before = np.linalg.norm(target - data.frame_pose[slider][:3, 3])
    assert solver.step(data, q, 0.01).ok()
    wbik.forward_kinematics(arm, data, q)
    after = np.linalg.norm(target - data.frame_pose[slider][:3, 3])
    assert after / before == pytest.approx(0.75, abs=1e-3)
    task.clear_gain()
    assert task.gain == 0.0


def test_conflicting_weighted_tasks_settle_at_the_weighted_mean(arm):
    q = np.array([0.3, 0.5, -0.8, 0.02])
    data = wbik.Data(arm)
    slider = arm.frame_index("slider")
    wbik.forward_kinematics(arm, data, q)
    a = data.frame_pose[slider][:3, 3] + [0.02, -0.01, 0.01]
    b = data.frame_pose[slider][:3, 3] + [-0.01, 0.02, -0.01]
    tasks = wbik.TaskSet()
    toward_a = tasks.add_position_task(arm, "slider")
    toward_b = tasks.add_position_task(arm, "slider")
    toward_a.set_reference(a)
    toward_b.set_reference(b)
    assert toward_a.weight == 1.0 and toward_a.set_weight(3.0) is toward_a
    with pytest.raises(ValueError, match=r"task 'position\(slider\)': weight must be in"):
        toward_b.set_weight(0.0)
    assert toward_b.weight == 1.0
    options = wbik.SolverOptions()
    options.gain = 0.05  # slow enough to stay inside the velocity limits
    solver = wbik.Solver(arm, tasks, None, options)
    for _ in range(2000):
        status = solver.step(data, q, 0.01)
        assert status.ok() and status.damped and status.saturation.count == 0
    wbik.forward_kinematics(arm, data, q)
    np.testing.assert_allclose(data.frame_pose[slider][:3, 3], (3.0 * a + b) / 4.0, atol=1e-9)


def test_a_lower_level_never_disturbs_a_higher_one(arm):
    """Level 0 holds the slider where it is; level 1 pulls it away: it stays (to the second order
    of the step), while on one level the pull drags it halfway."""
    def run(level):
        q = np.array([0.3, 0.5, -0.8, 0.02])
        data = wbik.Data(arm)
        slider = arm.frame_index("slider")
        wbik.forward_kinematics(arm, data, q)
        hold = data.frame_pose[slider][:3, 3].copy()
        tasks = wbik.TaskSet()
        tasks.add_position_task(arm, "slider").set_reference(hold)
        pull = tasks.add_position_task(arm, "slider")
        assert pull.level == 0 and pull.set_level(level) is pull
        pull.set_reference(hold + [0.02, 0.0, 0.0])
        options = wbik.SolverOptions()
        options.gain = 0.05
        solver = wbik.Solver(arm, tasks, None, options)
        for _ in range(500):
            assert solver.step(data, q, 0.01)
        wbik.forward_kinematics(arm, data, q)
        return np.linalg.norm(data.frame_pose[slider][:3, 3] - hold)

    assert run(1) < 1e-9
    assert run(0) == pytest.approx(0.01, abs=1e-4)
    with pytest.raises(ValueError, match="level must be in"):
        wbik.TaskSet().add_position_task(arm, "slider").set_level(16)


def test_q_must_be_a_writable_contiguous_float64_array(arm):
    tasks, task, cost, solver = reaching_set_up(arm, [0.1, 0.1, 0.5])
    data = wbik.Data(arm)
    for bad, message in ((np.zeros(arm.nq, dtype=np.float32), "dtype float64"),
                         ([0.0] * arm.nq, "numpy.ndarray"),
                         (np.zeros((arm.nq, 1)), "1-dimensional"),
                         (np.zeros(2 * arm.nq)[::2], "contiguous")):
        with pytest.raises(TypeError, match=message):
            solver.step(data, bad, 0.01)
    frozen = np.zeros(arm.nq)
    frozen.flags.writeable = False
    with pytest.raises(TypeError, match="writeable"):
        solver.step(data, frozen, 0.01)


def test_rejected_steps_report_and_leave_q_unchanged(arm):
    tasks, task, cost, solver = reaching_set_up(arm, [0.1, 0.1, 0.5])
    data = wbik.Data(arm)
    q = np.full(arm.nq, 0.01)
    cases = [(np.zeros(3), 0.01, wbik.StepCode.INVALID_CONFIGURATION),
             (np.array([math.nan, 0, 0, 0]), 0.01, wbik.StepCode.INVALID_CONFIGURATION),
             (q, 0.0, wbik.StepCode.INVALID_TIME_STEP),
             (q, math.inf, wbik.StepCode.INVALID_TIME_STEP)]
    for x, dt, code in cases:
        before = x.copy()
        status = solver.step(data, x, dt)
        assert status.code == code and not status.ok() and not status
        np.testing.assert_array_equal(x, before)
    status = solver.step(data, q, 0.01, np.full(arm.nq, math.nan))
    assert status.code == wbik.StepCode.INVALID_VELOCITY
    task.set_reference([math.nan, 0.0, 0.0])
    assert solver.step(data, q, 0.01).code == wbik.StepCode.INVALID_REFERENCE
    assert "non-finite" in wbik.to_string(wbik.StepCode.INVALID_REFERENCE)
    task.set_reference([0.1, 0.1, 0.5])
    tasks.add_joint_task(arm, ["elbow"])  # more rows than the solver was built for
    assert solver.step(data, q, 0.01).code == wbik.StepCode.TASK_SET_CHANGED
    with pytest.raises(ValueError, match="another model"):
        solver.step(wbik.Data(wbik.load_urdf_string(ARM_URDF.replace(
            '<link name="slider"/>', '<link name="slider"/><link name="extra"/>').replace(
            "</robot>", '<joint name="fix" type="fixed"><parent link="slider"/>'
                        '<child link="extra"/></joint></robot>'))), q, 0.01)


def test_options_are_copies_and_checked(arm):
    tasks, task, cost, solver = reaching_set_up(arm, [0.1, 0.1, 0.5])
    options = solver.options
    assert options.gain == 1.0 and "SolverOptions(gain=1.0, null_space_step=1.0" in repr(options)
    options.gain = 0.5
    assert solver.options.gain == 1.0  # a copy
    solver.options = options
    assert solver.options.gain == 0.5
    options.gain = 2.0
    with pytest.raises(ValueError, match="gain"):
        solver.set_options(options)
    assert solver.options.gain == 0.5
    bad = wbik.SolverOptions()
    bad.max_damping = -1.0
    with pytest.raises(ValueError):
        wbik.Solver(arm, tasks, cost, bad)
    for name in ("null_space_step", "singular_threshold", "unbounded_revolute_range",
                 "unbounded_prismatic_range", "clamp_velocity", "clamp_position"):
        setattr(options, name, getattr(options, name))


def test_held_out_coordinates_follow_their_velocity(arm):
    tasks, task, cost, solver = reaching_set_up(arm, [0.1, 0.1, 0.5])
    solver.set_held_out(["shoulder_yaw"])
    assert solver.held_out(0) and not solver.held_out(1)
    data = wbik.Data(arm)
    q = np.zeros(arm.nq)
    solver.step(data, q, 0.01)
    assert q[0] == 0.0
    solver.step(data, q, 0.01, np.array([0.5, 0.0, 0.0, 0.0]))
    assert q[0] == pytest.approx(0.005)
    with pytest.raises(wbik.ModelError, match="did you mean 'shoulder_yaw'"):
        solver.set_held_out(["shoulder_yw"])
    with pytest.raises(IndexError):
        solver.held_out(arm.nv)


def test_solve_is_equation_2(arm):
    tasks, task, cost, solver = reaching_set_up(arm, [0.1, 0.1, 0.5])
    np.testing.assert_allclose(solver.inverse_weights, arm.upper_limits - arm.lower_limits)
    weights = np.array([1.0, 2.0, 0.5, 0.2])
    solver.set_inverse_weights(weights)
    with pytest.raises(ValueError):
        solver.set_inverse_weights(np.zeros(arm.nv))
    rng = np.random.default_rng(1)
    J, xdot, gradient = rng.normal(size=(2, arm.nv)), rng.normal(size=2), rng.normal(size=arm.nv)
    status, qdot = solver.solve(J, xdot, gradient)
    assert status.ok() and not status.damped
    W = np.diag(weights)
    pseudo_inverse = W @ J.T @ np.linalg.inv(J @ W @ J.T)
    null_space = np.eye(arm.nv) - pseudo_inverse @ J
    expected = pseudo_inverse @ xdot - solver.options.null_space_step * null_space @ W @ gradient
    np.testing.assert_allclose(qdot, expected, atol=1e-12)
    status, _ = solver.solve(np.zeros((5, arm.nv)), np.zeros(5), gradient)
    assert status.code == wbik.StepCode.SIZE_MISMATCH


def test_joint_limit_cost_is_equation_4(arm):
    cost = wbik.JointLimitCost(arm)
    q = np.array([1.0, -1.0, 0.2, 0.08])
    zero, lower, upper = arm.zero_points, arm.lower_limits, arm.upper_limits
    span = np.where(q >= zero, upper - zero, zero - lower)
    assert cost.value(q) == pytest.approx(0.5 * np.sum(((q - zero) / span) ** 2), rel=1e-14)
    np.testing.assert_allclose(cost.gradient(q), central_difference(cost.value, q), atol=1e-8)
    data = wbik.Data(arm)
    assert cost.value(arm, data, q) == cost.value(q)
    np.testing.assert_array_equal(cost.gradient(arm, data, q), cost.gradient(q))
    assert cost.frames_read() == []
    cost.set_weights([0.0, 1.0, 1.0, 2.0])
    np.testing.assert_array_equal(cost.weights, [0.0, 1.0, 1.0, 2.0])
    with pytest.raises(ValueError):
        cost.set_weights([-1.0, 1.0, 1.0, 1.0])
    with pytest.raises(ValueError):
        cost.value(np.zeros(2))


def test_solver_keeps_model_tasks_and_cost_alive():
    model = wbik.load_urdf_string(ARM_URDF)
    tasks = wbik.TaskSet()
    tasks.add_position_task(model, "slider").set_reference([0.1, 0.1, 0.5])
    solver = wbik.Solver(model, tasks, wbik.JointLimitCost(model))
    data = wbik.Data(model)
    del model, tasks
    gc.collect()
    q = np.zeros(4)
    assert solver.step(data, q, 0.01).ok() and np.any(q != 0.0)
    no_cost = wbik.Solver(wbik.load_urdf_string(ARM_URDF), wbik.TaskSet())
    # The temporary model lives on in the solver; a Data of another model (the same file loaded
    # again is another model) is refused, not indexed.
    assert no_cost.step(data, q, 0.01).code == wbik.StepCode.FOREIGN_DATA


def test_status_fields():
    status = wbik.SolverStatus()
    assert status.code == wbik.StepCode.OK and status.task_rows == 0
    status.code = wbik.StepCode.NUMERICAL_FAILURE
    assert not status.ok() and "NUMERICAL_FAILURE" in repr(status)
    for name in ("min_singular_value", "damping", "damped", "velocity_clamped", "position_clamped"):
        getattr(status, name)


def test_low_pass_trajectory_closed_forms():
    T, dt = 0.1, 0.05
    first = wbik.LowPassTrajectory(T, math.inf, 0.0, order=1)
    second = wbik.LowPassTrajectory(T, math.inf, 0.0, order=2)
    assert first.order == 1 and second.order == 2 and wbik.LowPassTrajectory(T, 1.0).order == 3
    h = dt / T
    assert first.step(1.0, dt) == pytest.approx(1 - math.exp(-h), rel=1e-14)
    assert second.step(1.0, dt) == pytest.approx(1 - (1 + h) * math.exp(-h), rel=1e-14)
    assert second.target == 1.0 and len(second.stages) == 2
    assert second.velocity == pytest.approx(h / T * math.exp(-h), rel=1e-12)
    limited = wbik.LowPassTrajectory(0.12, 1.2, 0.0)
    speeds = []
    for _ in range(5000):
        limited.step(math.pi, 0.002)
        speeds.append(limited.velocity)
        assert abs(limited.acceleration) <= 2 * 1.2 / 0.12 + 1e-9
    assert max(speeds) <= 1.2 + 1e-12 and limited.settled(1e-6)
    assert limited.value == pytest.approx(math.pi, abs=1e-6)
    assert (limited.time_constant, limited.max_speed) == (0.12, 1.2)
    limited.reset(0.5)
    assert limited.value == 0.5 and limited.stages == [0.5] * 3
    with pytest.raises(ValueError, match="order"):
        wbik.LowPassTrajectory(T, 1.0, order=9)
    with pytest.raises(ValueError):
        wbik.LowPassTrajectory(0.0, 1.0)


def test_parts_of_another_model_are_refused(arm, asimo):
    tasks = wbik.TaskSet()
    tasks.add_position_task(asimo, "glass_orifice")  # frame 26: the arm has 5
    with pytest.raises(ValueError, match="another model"):
        wbik.Solver(arm, tasks)
    with pytest.raises(ValueError, match="another model"):
        tasks.update(arm, wbik.Data(arm))
    with pytest.raises(ValueError, match="another model"):
        wbik.JointTask(asimo, ["r_wrist"]).update(arm, wbik.Data(arm))
    own = wbik.TaskSet()
    own.add_position_task(arm, "slider")
    with pytest.raises(ValueError, match="joint-limit cost was made for a model with 21"):
        wbik.Solver(arm, own, wbik.JointLimitCost(asimo))
