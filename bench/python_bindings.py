#!/usr/bin/env python3
"""The cost of the Python bindings: per pouring step, the time of solver.step() called from a
Python loop against the same steps run by a C++ loop in the module (wbik._time_steps); the same
for a step whose cost is a WeightedCostSum of JointLimitCost and CollisionCost (a 5-link chain
beside a ball); and the speed-up of two threads with one shared Model and their own Data and
solvers, for the pouring step and for a step whose C++ part dominates (200 task rows).

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_bindings.py

The figures are the minimum over --repeats blocks of --steps steps each (the least disturbed
block on a shared machine). docs/python.md lists them with the machine they were taken on, and
the instruction counts of `--only python` and `--only cpp` under callgrind, which do not depend
on the machine's load.
"""

import argparse
import importlib.util
import sys
import threading
import time
from pathlib import Path

import numpy as np

import wbik

ROOT = Path(__file__).resolve().parent.parent


def load_example(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / (name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


pouring = load_example("pouring")


def pouring_set_up(model):
    """Case 4 after the settle phase and into the pour: the set-up of BM_PouringStep."""
    scenario = pouring.Scenario(model, pouring.PAPER_CASES[3], pouring.Settings())
    for _ in range(700):
        scenario.step()
    return scenario


def python_loop(solver, data, q, dt, steps):
    step = solver.step
    start = time.perf_counter()
    for _ in range(steps):
        step(data, q, dt)
    return time.perf_counter() - start


def overhead(model, steps, repeats):
    s = pouring_set_up(model)
    q0 = s.q.copy()
    best_python = best_cpp = float("inf")
    for _ in range(repeats):
        s.q[:] = q0
        best_cpp = min(best_cpp, wbik._time_steps(s.solver, s.data, s.q, s.settings.dt, steps))
        s.q[:] = q0
        best_python = min(best_python, python_loop(s.solver, s.data, s.q, s.settings.dt, steps))
    return best_python / steps, best_cpp / steps


def collision_set_up(links=5, length=0.25):
    """A planar chain of capsules whose tip holds its place beside a ball inside the safety
    distance: the solver's cost is a WeightedCostSum of JointLimitCost and CollisionCost."""
    import wbik.collision as wc
    joints = "".join(
        '<link name="l%d"/><joint name="j%d" type="revolute"><parent link="%s"/>'
        '<child link="l%d"/><origin xyz="%g 0 0"/><axis xyz="0 0 1"/>'
        '<limit lower="-2.6" upper="2.6" effort="1" velocity="2"/></joint>'
        % (i, i, "base" if i == 0 else "l%d" % (i - 1), i, 0.0 if i == 0 else length)
        for i in range(links))
    tip = ('<link name="tip"/><joint name="tip_joint" type="fixed"><parent link="l%d"/>'
           '<child link="tip"/><origin xyz="%g 0 0"/></joint>' % (links - 1, length))
    model = wbik.load_urdf_string('<robot name="chain"><link name="base"/>%s%s</robot>'
                                  % (joints, tip))
    shapes = wc.CollisionModel(model)
    along_x = np.eye(4)
    along_x[:3, :3] = wbik.axis_rotation([0.0, 1.0, 0.0], np.pi / 2)
    along_x[0, 3] = length / 2
    for i in range(links):
        shapes.add_shape("link%d" % i, "l%d" % i, wc.Shape.capsule(0.03, length), along_x)
    q = np.array([0.5] + [-0.25] * (links - 1))
    data = wbik.Data(model)
    wbik.forward_kinematics(model, data, q)
    mid = 0.5 * (data.frame_pose[model.frame_index("l2")][:3, 3] +
                 data.frame_pose[model.frame_index("l3")][:3, 3])
    ball = np.eye(4)
    ball[:3, 3] = mid + 0.15 * np.array([-mid[1], mid[0], 0.0]) / np.linalg.norm(mid[:2])
    shapes.add_obstacle("ball", wc.Shape.sphere(0.08), ball)
    tasks = wbik.TaskSet()
    tasks.add_position_task(model, "tip", axes="xy").set_reference(
        data.frame_pose[model.frame_index("tip")][:2, 3])
    terms = [wbik.JointLimitCost(model), wbik.CollisionCost(model, shapes, 0.1, 1.0)]
    cost = wbik.WeightedCostSum(model).add(terms[0], 1.0).add(terms[1], 50.0)
    return wbik.Solver(model, tasks, cost), data, q, cost


def collision_overhead(steps, repeats):
    solver, data, q0, _ = collision_set_up()
    q = q0.copy()
    best_python = best_cpp = float("inf")
    for _ in range(repeats):
        q[:] = q0
        best_cpp = min(best_cpp, wbik._time_steps(solver, data, q, 0.01, steps))
        q[:] = q0
        best_python = min(best_python, python_loop(solver, data, q, 0.01, steps))
    return best_python / steps, best_cpp / steps


def threads(model, steps, repeats):
    """Seconds for two pouring loops run one after the other and in two threads."""
    set_ups = [pouring_set_up(model), pouring_set_up(model)]
    starts = [s.q.copy() for s in set_ups]

    def loop(k):
        s = set_ups[k]
        python_loop(s.solver, s.data, s.q, s.settings.dt, steps)

    best_serial = best_parallel = float("inf")
    for _ in range(repeats):
        for s, q0 in zip(set_ups, starts):
            s.q[:] = q0
        start = time.perf_counter()
        loop(0)
        loop(1)
        best_serial = min(best_serial, time.perf_counter() - start)
        for s, q0 in zip(set_ups, starts):
            s.q[:] = q0
        workers = [threading.Thread(target=loop, args=(k,)) for k in range(2)]
        start = time.perf_counter()
        for w in workers:
            w.start()
        for w in workers:
            w.join()
        best_parallel = min(best_parallel, time.perf_counter() - start)
    return best_serial, best_parallel


def chain_urdf(joints):
    links = "".join('<link name="l%d"/>' % i for i in range(joints + 1))
    chain = "".join(
        '<joint name="j%d" type="revolute"><parent link="l%d"/><child link="l%d"/>'
        '<origin xyz="0 0 0.01" rpy="0.01 0 0"/><axis xyz="%d %d 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="10"/></joint>'
        % (i, i, i + 1, i % 2, 1 - i % 2) for i in range(joints))
    return '<robot name="chain">%s%s</robot>' % (links, chain)


def heavy_threads(steps, repeats, joints=200):
    """As threads(), for a step whose C++ part dominates: a joint task on every coordinate of a
    `joints`-joint chain (as many task rows)."""
    model = wbik.load_urdf_string(chain_urdf(joints))
    set_ups = []
    for _ in range(2):
        tasks = wbik.TaskSet()
        tasks.add_joint_task(model).set_reference([0.0] * model.nq)
        set_ups.append((wbik.Data(model), tasks, wbik.Solver(model, tasks)))

    def loop(k):
        data, _, solver = set_ups[k]
        q = np.full(model.nq, 0.5)
        python_loop(solver, data, q, 0.01, steps)

    best_serial = best_parallel = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        loop(0)
        loop(1)
        best_serial = min(best_serial, time.perf_counter() - start)
        workers = [threading.Thread(target=loop, args=(k,)) for k in range(2)]
        start = time.perf_counter()
        for w in workers:
            w.start()
        for w in workers:
            w.join()
        best_parallel = min(best_parallel, time.perf_counter() - start)
    return best_serial, best_parallel


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--only", choices=["python", "cpp"],
                   help="run one loop of --steps steps and print nothing: for instruction counts "
                   "under valgrind --tool=callgrind (docs/python.md)")
    p.add_argument("--case", choices=["pouring", "collision"], default="pouring",
                   help="the set-up --only runs")
    a = p.parse_args(argv)
    model = pouring.make_model(pouring.default_model())
    if a.only:
        if a.case == "pouring":
            s = pouring_set_up(model)
            solver, data, q, dt = s.solver, s.data, s.q, s.settings.dt
        else:
            solver, data, q, _ = collision_set_up()
            dt = 0.01
        if a.only == "python":
            python_loop(solver, data, q, dt, a.steps)
        else:
            wbik._time_steps(solver, data, q, dt, a.steps)
        return 0
    python_step, cpp_step = overhead(model, a.steps, a.repeats)
    print("pouring step, C++ loop:     %.3f us" % (1e6 * cpp_step))
    print("pouring step, Python loop:  %.3f us" % (1e6 * python_step))
    print("binding overhead per step:  %.3f us" % (1e6 * (python_step - cpp_step)))
    python_step, cpp_step = collision_overhead(a.steps, a.repeats)
    print("collision step, C++ loop:    %.3f us" % (1e6 * cpp_step))
    print("collision step, Python loop: %.3f us" % (1e6 * python_step))
    print("binding overhead per step:  %.3f us" % (1e6 * (python_step - cpp_step)))
    serial, parallel = threads(model, a.steps, a.repeats)
    print("two pouring loops: serial %.3f s, two threads %.3f s, speed-up %.2fx" % (
        serial, parallel, serial / parallel))
    serial, parallel = heavy_threads(max(1, a.steps // 200), a.repeats)
    print("two 200-row loops: serial %.3f s, two threads %.3f s, speed-up %.2fx" % (
        serial, parallel, serial / parallel))
    return 0


if __name__ == "__main__":
    sys.exit(main())
