"""Threads with one shared Model and their own Data and solvers: the results equal a serial run,
and the GIL is released inside step, forward kinematics and the Jacobians."""

import importlib.util
import threading
import time

import numpy as np

import wbik
from conftest import SOURCE_DIR


def load_example(name):
    spec = importlib.util.spec_from_file_location(name, SOURCE_DIR / "examples" / (name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


pouring = load_example("pouring")


def run_pouring(model, case, steps):
    scenario = pouring.Scenario(model, pouring.PAPER_CASES[case], pouring.Settings())
    for _ in range(steps):
        assert scenario.step().ok()
    return scenario.q.copy()


def test_parallel_pouring_runs_equal_serial_ones():
    model = pouring.make_model(pouring.default_model())
    steps = 1500
    serial = [run_pouring(model, case, steps) for case in (1, 3)]
    parallel = [None, None]

    def work(slot, case):
        parallel[slot] = run_pouring(model, case, steps)

    threads = [threading.Thread(target=work, args=(0, 1)), threading.Thread(target=work, args=(1, 3))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(serial, parallel):
        np.testing.assert_array_equal(a, b)


def chain_urdf(joints):
    links = "".join('<link name="l%d"/>' % i for i in range(joints + 1))
    chain = "".join(
        '<joint name="j%d" type="revolute"><parent link="l%d"/><child link="l%d"/>'
        '<origin xyz="0 0 0.01" rpy="0.01 0 0"/><axis xyz="%d %d 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="10"/></joint>' % (i, i, i + 1, i % 2, 1 - i % 2)
        for i in range(joints))
    return '<robot name="chain">%s%s</robot>' % (links, chain)


def main_thread_runs_during(call, repeats):
    """How many of `repeats` calls of `call` (in a second thread) had the main thread executing
    Python in the first half of the call. With the GIL held during the call this is 0: the main
    thread can only run once the call has returned (then, before the worker reads the clock
    again, hence only the first half of each window counts)."""
    windows, ticks, done = [], [], threading.Event()

    def worker():
        for _ in range(repeats):
            start = time.perf_counter()
            call()
            windows.append((start, time.perf_counter()))
        done.set()

    thread = threading.Thread(target=worker)
    thread.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
    thread.join()
    ticks = np.array(ticks)
    return sum(int(np.any((ticks > a) & (ticks < a + 0.5 * (b - a)))) for a, b in windows)


def test_the_gil_is_released_in_the_heavy_calls():
    # A step with 400 task rows takes milliseconds; so does the kinematics of a long chain.
    short = wbik.load_urdf_string(chain_urdf(400))
    short_data = wbik.Data(short)
    tasks = wbik.TaskSet()
    tasks.add_joint_task(short).set_reference(np.zeros(short.nq))
    solver = wbik.Solver(short, tasks)
    short_q = np.full(short.nq, 0.1)
    model = wbik.load_urdf_string(chain_urdf(20000))
    data = wbik.Data(model)
    q = np.full(model.nq, 0.1)
    tip = model.frame_index("l20000")
    wbik.forward_kinematics(model, data, q)
    calls = {
        "step": (lambda: solver.step(short_data, short_q, 0.01), 20),
        "forward_kinematics": (lambda: wbik.forward_kinematics(model, data, q), 200),
        "point_jacobian": (lambda: wbik.point_jacobian(model, data, tip), 200),
        "frame_jacobian": (lambda: wbik.frame_jacobian(model, data, tip), 200),
    }
    for name, (call, repeats) in calls.items():
        assert main_thread_runs_during(call, repeats) > 0, name
    # The control: loading a model holds the GIL, and the measure sees it.
    xml = chain_urdf(20000)
    assert main_thread_runs_during(lambda: wbik.load_urdf_string(xml), 3) == 0
