"""The Python examples: pouring.py writes the C++ binary's --summary-json; reachability.py on a
Dask LocalCluster gives the cells of a serial run."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import SOURCE_DIR
from test_threads import load_example

POURING_BINARY = os.environ.get("WBIK_POURING_BINARY")


def assert_same_summary(cpp, python):
    assert len(cpp["cases"]) == len(python["cases"]) == 4
    for a, b in zip(cpp["cases"], python["cases"]):
        assert a.keys() == b.keys()
        for key in a:
            x, y = a[key], b[key]
            if isinstance(x, str):
                assert x == y, (a["case"], key)
                continue
            assert np.shape(x) == np.shape(y), (a["case"], key)
            for u, v in zip(np.atleast_1d(x), np.atleast_1d(y)):
                assert math.isclose(u, v, rel_tol=1e-9, abs_tol=1e-9), (a["case"], key)


def test_pouring_py_writes_the_summary_of_the_cpp_binary(tmp_path):
    # ctest leaves this test out when the examples are not built (WBIK_BUILD_EXAMPLES=OFF).
    assert POURING_BINARY, "WBIK_POURING_BINARY must name the C++ pouring binary"
    cpp_json, py_json = tmp_path / "cpp.json", tmp_path / "py.json"
    cpp_run = subprocess.run([POURING_BINARY, "--summary-json", str(cpp_json)], check=True,
                             capture_output=True, text=True, timeout=300)
    run = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "pouring.py"),
                          "--summary-json", str(py_json)], check=True, capture_output=True,
                         text=True, timeout=600)
    cpp, python = json.loads(cpp_json.read_text()), json.loads(py_json.read_text())
    assert_same_summary(cpp, python)
    peaks = [c["peak_cost"] for c in python["cases"]]
    np.testing.assert_allclose(peaks, [1.2626, 0.8067, 0.7927, 0.6945], atol=5e-5)
    assert "peak cost" in run.stdout and run.stdout == cpp_run.stdout  # the same table


def test_pouring_py_rejects_bad_options():
    run = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "pouring.py"),
                          "--case", "2", "--xy-mm", "3"], capture_output=True, text=True)
    assert run.returncode == 2 and "exclude each other" in run.stderr


def test_reachability_on_a_local_cluster_equals_a_serial_run(tmp_path):
    from dask.distributed import Client, LocalCluster

    reachability = load_example("reachability")
    settings = reachability.Settings(cells=(3, 3, 2), lower=(0.0, -0.5, 0.3),
                                     upper=(0.5, 0.0, 0.9), max_steps=300)
    serial = reachability.compute_serial(settings, chunk=4)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster, Client(cluster, timeout=60) as client:
        parallel = reachability.compute_on(client, settings, chunk=4, timeout=120)
    for key in ("reachable", "distance", "angle", "steps", "configuration"):
        assert parallel[key].shape[:3] == (3, 3, 2)
        np.testing.assert_array_equal(parallel[key], serial[key], err_msg=key)
    reached = serial["reachable"]
    assert reached.any() and not reached.all()  # the grid spans the edge of the workspace
    assert np.all(serial["distance"][reached] < settings.position_tolerance)
    assert np.all(serial["angle"][reached] < settings.angle_tolerance)
    assert np.all((serial["distance"][~reached] >= settings.position_tolerance)
                  | (serial["angle"][~reached] >= settings.angle_tolerance))
    out, picture = tmp_path / "map.npz", tmp_path / "map.png"
    reachability.save(out, settings, serial)
    reachability.plot(picture, settings, serial)
    stored = np.load(out)
    np.testing.assert_array_equal(stored["steps"], serial["steps"])
    stored_settings = json.loads(str(stored["settings"]))
    assert stored_settings["cells"] == [3, 3, 2] and stored_settings["max_steps"] == 300
    assert picture.stat().st_size > 1000


def test_reached_cells_are_where_the_hand_ends_up():
    """Independent of the map's bookkeeping: forward kinematics at each cell's final posture."""
    import wbik

    reachability = load_example("reachability")
    settings = reachability.Settings(cells=(2, 2, 2), lower=(0.1, -0.4, 0.7),
                                     upper=(0.3, -0.2, 0.9))
    result = reachability.compute_serial(settings)
    assert result["reachable"].sum() >= 4
    model = wbik.load_urdf(settings.model)
    data = wbik.Data(model)
    frame = model.frame_index(settings.frame)
    targets = settings.targets().reshape(2, 2, 2, 3)
    for index in np.ndindex(2, 2, 2):
        q = result["configuration"][index]
        assert np.all(q >= model.lower_limits) and np.all(q <= model.upper_limits)
        wbik.forward_kinematics(model, data, q)
        position = data.frame_pose[frame][:3, 3]
        axis = data.frame_pose[frame][:3, 2]
        tilt = math.atan2(np.linalg.norm(np.cross(axis, [0, 0, 1])), axis[2])
        reached = (np.linalg.norm(position - targets[index]) < settings.position_tolerance
                   and tilt < settings.angle_tolerance)
        assert reached == result["reachable"][index]
        assert result["distance"][index] == pytest.approx(np.linalg.norm(position - targets[index]),
                                                          abs=1e-12)
