#!/usr/bin/env python3
"""A reachability map of a hand over a 3-D grid of targets, computed in parallel with Dask.

For every cell centre of the grid, wbik's solver drives the hand frame (by default the orifice of
the glass in ASIMO's right hand) from the standing posture towards the cell with the orientation
constraint (by default: the glass upright) and records whether it got there, how close it came
and in how many steps. Cells are solved in chunks on a dask.distributed cluster: a LocalCluster
by default, or the scheduler given with --scheduler, so that the same script runs on a cluster
(every worker needs `import wbik` and the URDF at the same path). The map is written as .npz and
as a picture (matplotlib, Agg backend).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/reachability.py --out map.npz
"""

import argparse
import json
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HELD_OUT = ["heel_x", "heel_y", "heel_rz", "ub_x", "ub_y"]  # legs and balance, as in pouring


def default_model():
    models = os.environ.get("WBIK_MODELS_DIR", str(Path(__file__).resolve().parent.parent / "models"))
    return str(Path(models) / "asimo21.urdf")


@dataclass
class Settings:
    model: str = field(default_factory=default_model)
    frame: str = "glass_orifice"  # the hand frame that is placed on the targets
    body_axis: tuple = (0.0, 0.0, 1.0)  # the frame's axis that is constrained ...
    direction: tuple = (0.0, 0.0, 1.0)  # ... to point along this world direction
    orientation: bool = True  # False: position only
    lower: tuple = (-0.1, -0.6, 0.3)  # grid box in world coordinates [m]
    upper: tuple = (0.6, 0.1, 1.3)
    cells: tuple = (8, 8, 8)  # cells per axis
    dt: float = 0.01  # s per step
    max_steps: int = 400
    position_tolerance: float = 1e-3  # m
    angle_tolerance: float = 1.0 * math.pi / 180.0  # rad
    stall_steps: int = 50  # give up when the error has not shrunk by 1e-6 in this many steps

    def centres(self):
        """The grid's cell centres along x, y and z."""
        return [self.lower[i] + (np.arange(self.cells[i]) + 0.5) *
                (self.upper[i] - self.lower[i]) / self.cells[i] for i in range(3)]

    def targets(self):
        """(n, 3) cell centres in C order of the (nx, ny, nz) grid."""
        x, y, z = np.meshgrid(*self.centres(), indexing="ij")
        return np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)


def standing_posture(model):
    """As in the pouring example: upper arms hanging, elbows bent 90 deg."""
    q = np.zeros(model.nq)
    for name, value in (("l_shoulder_yaw", -0.56), ("r_shoulder_yaw", 0.56),
                        ("l_elbow", -math.pi / 2), ("r_elbow", -math.pi / 2)):
        if model.has_dof(name):
            q[model.dof_index(name)] = value
    return q


def solve_chunk(settings, targets):
    """Runs the IK towards each target; returns the arrays (reachable, distance, angle, steps,
    final configuration) of the cells.

    Runs on a Dask worker: everything it needs is built here from the settings."""
    import wbik

    model = wbik.load_urdf(settings.model)
    data = wbik.Data(model)
    frame = model.frame_index(settings.frame)
    tasks = wbik.TaskSet()
    position = tasks.add_position_task(model, settings.frame)
    attitude = None
    if settings.orientation:
        attitude = tasks.add_attitude_2d_task(model, settings.frame, list(settings.body_axis))
        attitude.set_reference_axis(list(settings.direction))
    cost = wbik.JointLimitCost(model)
    solver = wbik.Solver(model, tasks, cost)
    solver.set_held_out([n for n in HELD_OUT if model.has_dof(n)])
    subset = wbik.KinematicSubset(model, [frame])
    body_axis = np.asarray(settings.body_axis, dtype=float)
    body_axis /= np.linalg.norm(body_axis)
    direction = np.asarray(settings.direction, dtype=float)
    direction /= np.linalg.norm(direction)
    start = standing_posture(model)
    pose = data.frame_pose[frame]  # a view of the frame's pose in data

    def errors():
        distance = float(np.linalg.norm(pose[:3, 3] - target))
        if attitude is None:
            return distance, 0.0
        axis = pose[:3, :3] @ body_axis
        return distance, math.atan2(np.linalg.norm(np.cross(axis, direction)), axis @ direction)

    n = len(targets)
    reachable = np.zeros(n, dtype=bool)
    distance = np.zeros(n)
    angle = np.zeros(n)
    steps = np.zeros(n, dtype=np.int32)
    configurations = np.zeros((n, model.nq))
    for i, target in enumerate(np.asarray(targets, dtype=float)):
        position.set_reference(target)
        q = start.copy()
        wbik.forward_kinematics(model, data, q, subset)
        d, a = errors()
        best, best_step, k = d + a, 0, 0
        while k < settings.max_steps and not (
                d < settings.position_tolerance and a < settings.angle_tolerance):
            if not solver.step(data, q, settings.dt).ok():
                break
            k += 1
            wbik.forward_kinematics(model, data, q, subset)
            d, a = errors()
            if d + a < best - 1e-6:
                best, best_step = d + a, k
            elif k - best_step >= settings.stall_steps:
                break
        reachable[i] = d < settings.position_tolerance and a < settings.angle_tolerance
        distance[i], angle[i], steps[i], configurations[i] = d, a, k, q
    return reachable, distance, angle, steps, configurations


def chunks_of(targets, size):
    return [targets[i:i + size] for i in range(0, len(targets), size)]


def assemble(settings, parts):
    names = ("reachable", "distance", "angle", "steps", "configuration")
    result = {}
    for j, name in enumerate(names):
        values = np.concatenate([p[j] for p in parts])
        result[name] = values.reshape(tuple(settings.cells) + values.shape[1:])
    return result


def compute_serial(settings, chunk=32):
    """The map without Dask, chunk by chunk in this process: the reference for the parallel run."""
    return assemble(settings, [solve_chunk(settings, c)
                               for c in chunks_of(settings.targets(), chunk)])


def compute_on(client, settings, chunk=32, timeout=None):
    """The map with every chunk as one task on the Dask cluster of `client`."""
    chunks = chunks_of(settings.targets(), chunk)
    futures = client.map(solve_chunk, [settings] * len(chunks), chunks, pure=False)
    return assemble(settings, client.gather(futures, errors="raise") if timeout is None else
                    [f.result(timeout=timeout) for f in futures])


def save(path, settings, result):
    x, y, z = settings.centres()
    # vars(), not dataclasses.asdict(): after Dask has shipped the class by value (cloudpickle),
    # asdict() of an instance in this process can come out empty.
    np.savez_compressed(path, x=x, y=y, z=z, settings=json.dumps(dict(vars(settings))), **result)


def plot(path, settings, result):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x, y, z = np.meshgrid(*settings.centres(), indexing="ij")
    reach = result["reachable"]
    figure = plt.figure(figsize=(11, 5))
    axes = figure.add_subplot(1, 2, 1, projection="3d")
    axes.scatter(x[~reach], y[~reach], z[~reach], s=2, c="0.8", label="not reached")
    points = axes.scatter(x[reach], y[reach], z[reach], s=14, c=result["steps"][reach],
                          cmap="viridis", label="reached")
    figure.colorbar(points, ax=axes, shrink=0.6, label="steps")
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_zlabel("z [m]")
    axes.set_title("%s: %d of %d cells reached" % (settings.frame, reach.sum(), reach.size))
    axes.legend(loc="upper left")
    # The slice with the most reached cells: how close the hand came everywhere in it.
    k = int(np.argmax(reach.sum(axis=(0, 1))))
    side = figure.add_subplot(1, 2, 2)
    image = side.imshow(1e3 * result["distance"][:, :, k].T, origin="lower", cmap="magma_r",
                        extent=(settings.lower[0], settings.upper[0], settings.lower[1],
                                settings.upper[1]))
    figure.colorbar(image, ax=side, label="closest distance [mm]")
    side.set_xlabel("x [m]")
    side.set_ylabel("y [m]")
    side.set_title("slice z = %.3f m" % z[0, 0, k])
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def parse_arguments(argv):
    d = Settings()
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--model", default=d.model, help="URDF file (default: models/asimo21.urdf)")
    p.add_argument("--frame", default=d.frame, help="the hand frame (default %(default)s)")
    p.add_argument("--body-axis", type=float, nargs=3, default=d.body_axis,
                   help="the frame's constrained axis, in its coordinates (default z)")
    p.add_argument("--direction", type=float, nargs=3, default=d.direction,
                   help="the world direction it must point along (default +z)")
    p.add_argument("--position-only", action="store_true", help="no orientation constraint")
    p.add_argument("--lower", type=float, nargs=3, default=d.lower, help="grid box corner [m]")
    p.add_argument("--upper", type=float, nargs=3, default=d.upper, help="opposite corner [m]")
    p.add_argument("--cells", type=int, nargs=3, default=d.cells, help="cells per axis")
    p.add_argument("--max-steps", type=int, default=d.max_steps)
    p.add_argument("--dt", type=float, default=d.dt)
    p.add_argument("--chunk", type=int, default=32, help="cells per Dask task")
    p.add_argument("--scheduler", help="address of a running Dask scheduler (default: a "
                   "LocalCluster on this machine)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    p.add_argument("--threads", action="store_true",
                   help="LocalCluster workers as threads of this process (wbik releases the GIL "
                   "in its steps) instead of processes")
    p.add_argument("--serial", action="store_true", help="no Dask: run in this process")
    p.add_argument("--out", default="reachability.npz", help="the map (default %(default)s)")
    p.add_argument("--picture", help="the picture (default: --out with .png)")
    a = p.parse_args(argv)
    if min(a.cells) < 1 or a.max_steps < 1 or a.chunk < 1 or not a.dt > 0:
        p.error("--cells, --max-steps and --chunk must be >= 1 and --dt > 0")
    if any(lo >= hi for lo, hi in zip(a.lower, a.upper)):
        p.error("--lower must be below --upper on every axis")
    settings = Settings(model=a.model, frame=a.frame, body_axis=tuple(a.body_axis),
                        direction=tuple(a.direction), orientation=not a.position_only,
                        lower=tuple(a.lower), upper=tuple(a.upper), cells=tuple(a.cells),
                        dt=a.dt, max_steps=a.max_steps)
    return a, settings


def main(argv=None):
    a, settings = parse_arguments(argv)
    if a.serial:
        result = compute_serial(settings, a.chunk)
    else:
        from dask.distributed import Client, LocalCluster

        if a.scheduler:
            with Client(a.scheduler) as client:
                result = compute_on(client, settings, a.chunk)
        else:
            with LocalCluster(n_workers=a.workers, threads_per_worker=1,
                              processes=not a.threads, dashboard_address=None) as cluster, \
                    Client(cluster) as client:
                result = compute_on(client, settings, a.chunk)
    save(a.out, settings, result)
    picture = a.picture or str(Path(a.out).with_suffix(".png"))
    plot(picture, settings, result)
    reach = result["reachable"]
    print("%d of %d cells reached (median %d steps); map: %s, picture: %s" % (
        reach.sum(), reach.size, int(np.median(result["steps"][reach])) if reach.any() else 0,
        a.out, picture))
    return 0


if __name__ == "__main__":
    sys.exit(main())
