"""The joint limits inside the solve through the bindings: the saturation report of a step, its
log line, and the limit options (docs/limits.md)."""

import numpy as np

import wbik


def far_target_step(model, options=None):
    """One step toward a target 1 m away: far more than the speed limits allow in 10 ms (from a
    configuration away from the arm's singularities, so that the step is not damped)."""
    data = wbik.Data(model)
    q = np.array([0.3, 0.5, -0.8, 0.02])
    wbik.forward_kinematics(model, data, q)
    tasks = wbik.TaskSet()
    task = tasks.add_position_task(model, "slider")
    task.set_reference(data.frame_pose[model.frame_index("slider")][:3, 3] + [0.0, 1.0, 0.0])
    solver = wbik.Solver(model, tasks, None, options or wbik.SolverOptions())
    q_before = q.copy()
    status = solver.step(data, q, 0.01)
    return status, (q - q_before) / 0.01


def test_a_step_at_the_speed_limits_reports_its_scale_and_coordinates(arm):
    status, velocity = far_target_step(arm)
    assert status.ok()
    report = status.saturation
    assert report.active() and report.count >= 1
    assert 0.0 <= report.task_scale < 1.0
    assert report.first_scaled_task == 0 and report.task_scales[0] == report.task_scale
    assert report.task_scales[1:] == [1.0] * 15
    for c in report.coordinates:
        assert c.limit in (wbik.LimitKind.POSITION, wbik.LimitKind.VELOCITY)
        assert c.side in (wbik.BoundSide.LOWER, wbik.BoundSide.UPPER)
        # a coordinate held at its velocity limit moves at exactly that speed
        if c.limit == wbik.LimitKind.VELOCITY:
            assert abs(abs(velocity[c.dof]) - arm.velocity_limits[c.dof]) < 1e-9
    assert np.all(np.abs(velocity) <= arm.velocity_limits + 1e-12)
    line = report.describe(arm.velocity_names)
    assert line.startswith("task scale %.3f from task 0 on" % report.task_scale)
    assert arm.velocity_names[report.coordinates[0].dof] in line


def test_a_step_inside_the_limits_reports_nothing(arm):
    data = wbik.Data(arm)
    q = np.zeros(arm.nq)
    wbik.forward_kinematics(arm, data, q)
    tasks = wbik.TaskSet()
    task = tasks.add_position_task(arm, "slider")
    task.set_reference(data.frame_pose[arm.frame_index("slider")][:3, 3] + [0.0, 1e-4, 0.0])
    status = wbik.Solver(arm, tasks).step(data, q, 0.01)
    assert status.ok() and not status.saturation.active()
    assert status.saturation.task_scale == 1.0 and status.saturation.first_scaled_task == -1
    assert status.saturation.describe(arm.velocity_names) == "task scale 1.000, no limit active"


def test_the_limit_options_are_read_and_written(arm):
    options = wbik.SolverOptions()
    assert options.position_margin == 0.0 and options.acceleration_limits.size == 0
    options.acceleration_limits = np.full(arm.nv, 50.0)
    options.position_margin = 0.01
    status, velocity = far_target_step(arm, options)
    assert status.ok()
    # from rest, one step of 10 ms at 50 rad/s^2 reaches 0.5 rad/s at most
    assert np.all(np.abs(velocity) <= 0.5 + 1e-12)
    assert any(c.limit == wbik.LimitKind.ACCELERATION for c in status.saturation.coordinates)
