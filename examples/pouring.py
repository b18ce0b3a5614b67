#!/usr/bin/env python3
"""The pouring example of the paper's Section V, in Python.

ASIMO holds a glass in its right hand and a bottle in its left and pours. The script builds the
scenario of examples/pouring_scenario.hpp from wbik's building blocks -- the model, the three
tasks, the glass cone and the bottle-tip box, the joint-limit cost, the solver and the low-pass
filter of the bottle inclination -- runs the paper's four interval cases and prints (and with
--summary-json writes) the same figures as the C++ `pouring` binary.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/pouring.py --summary-json out.json
"""

import argparse
import json
import math
import os
import sys
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

import wbik

DEG = math.pi / 180.0
BOTTLE_LENGTH = 0.27
HELD_OUT = ["heel_x", "heel_y", "heel_rz", "ub_x", "ub_y"]


@dataclass(frozen=True)
class Intervals:
    """Interval half-sizes of one case; 0 is exact tracking of that part."""

    cone_deg: float = 0.0  # glass axis (2-D attitude)
    xy_mm: float = 0.0  # bottle tip relative to the glass orifice, horizontally
    z_mm: float = 0.0  # ... and vertically


PAPER_CASES = [Intervals(), Intervals(15.0), Intervals(15.0, 20.0), Intervals(15.0, 20.0, 40.0)]


@dataclass(frozen=True)
class Settings:
    dt: float = 0.002  # 500 Hz
    duration: float = 10.0  # s
    settle_time: float = 1.0  # the first second converges to the initial task
    pour_time: float = 1.0  # phi is driven to 180 deg from here ...
    return_time: float = 6.0  # ... and back to 0 from here
    phi_time_constant: float = 0.12  # of each of the 3 low-pass stages [s]
    phi_max_speed: float = 1.2  # [rad/s]
    null_space_step: float = 2.0  # alpha of eq. 2 [1/s]
    position_step: float = 0.02  # rate of eq. 10 [m^2/s]: alpha_pos = rate * dt
    attitude_step: float = 0.4  # rate of eq. 11 [rad^2/s]: alpha_att = rate * dt
    slow_down_band: float = 0.25  # fraction of each interval in which steps slow down
    relative_height: float = 0.20  # bottle tip above the glass orifice [m]


def make_model(urdf_path, wrist_range=math.pi, shoulder_yaw_range=2.0, grip_from_base=0.05):
    """asimo21 with the limits and bottle grip of docs/pouring.md and natural zero points."""
    spec = wbik.parse_urdf_file(urdf_path)
    joints = spec.joints  # a copy: changed here and assigned back
    for j in joints:
        if j.name in ("l_wrist", "r_wrist"):
            j.lower, j.upper = -wrist_range, wrist_range
        elif j.name in ("l_shoulder_yaw", "r_shoulder_yaw"):
            j.lower, j.upper = -shoulder_yaw_range, shoulder_yaw_range
        elif j.name in ("bottle_tip_joint", "bottle_base_joint"):
            # The bottle runs along the hand's x axis through the fist; its z axis points to the tip.
            origin = j.origin
            origin[0, 3] = (BOTTLE_LENGTH - grip_from_base
                            if j.name == "bottle_tip_joint" else -grip_from_base)
            j.origin = origin
    spec.joints = joints
    model = wbik.ModelBuilder(spec).build()
    builder = wbik.ModelBuilder(model)
    for i, name in enumerate(model.dof_names):
        if model.lower_limits[i] < 0.0 < model.upper_limits[i]:
            builder.set_zero_point(name, 0.0)
    return builder.build()


def standing_posture(model):
    """Upper arms hanging, elbows bent 90 deg, forearms turned inwards (docs/model.md)."""
    q = np.zeros(model.nq)
    q[model.dof_index("l_shoulder_yaw")] = -0.56
    q[model.dof_index("r_shoulder_yaw")] = 0.56
    q[model.dof_index("l_elbow")] = -math.pi / 2.0
    q[model.dof_index("r_elbow")] = -math.pi / 2.0
    return q


class Scenario:
    """Everything one run needs, built once; step() is the control step."""

    def __init__(self, model, intervals, settings):
        self.model, self.intervals, self.settings = model, intervals, settings
        self.data = wbik.Data(model)
        self.cost = wbik.JointLimitCost(model)
        self.tasks = wbik.TaskSet()
        self.relative = self.tasks.add_relative_position_task(model, "bottle_tip", "glass_orifice")
        inclination_options = wbik.Attitude1DOptions()
        # Upright, the bottle leaves the pole by turning about the left forearm's horizontal
        # direction: toward the glass, which is to its right.
        inclination_options.initial_tilt_axis = wbik.FrameAxis("l_forearm", [0.0, 0.0, -1.0])
        self.inclination = self.tasks.add_attitude_1d_task(
            model, "bottle_tip", [0.0, 0.0, 1.0], wbik.FrameAxis(), inclination_options)
        glass_options = wbik.Attitude2DOptions()
        glass_options.fallback_axis = wbik.FrameAxis("r_forearm", [0.0, 0.0, 1.0])
        self.glass = self.tasks.add_attitude_2d_task(model, "glass_orifice", [0.0, 0.0, 1.0],
                                                     glass_options)
        solver_options = wbik.SolverOptions()
        solver_options.null_space_step = settings.null_space_step
        self.solver = wbik.Solver(model, self.tasks, self.cost, solver_options)
        self.phi = wbik.LowPassTrajectory(settings.phi_time_constant, settings.phi_max_speed, 0.0)
        self.q = standing_posture(model)
        self.time = 0.0
        self.solver.set_held_out(HELD_OUT)
        self.relative.set_reference([0.0, 0.0, settings.relative_height])
        self.inclination.set_reference([0.0])
        self.glass.set_reference_axis([0.0, 0.0, 1.0])
        self.cone = self.box = None
        if intervals.cone_deg > 0.0:
            self.cone = wbik.ConeInterval(intervals.cone_deg * DEG, settings.attitude_step,
                                          settings.dt)
            self.tasks.attach_interval(self.glass, self.cone)
        if intervals.xy_mm > 0.0 or intervals.z_mm > 0.0:
            half_sizes = np.array([intervals.xy_mm, intervals.xy_mm, intervals.z_mm]) * 1e-3
            self.box = wbik.BoxInterval(half_sizes, settings.position_step, settings.dt)
            self.tasks.attach_interval(self.relative, self.box)
        for interval in (self.cone, self.box):
            if interval is not None:
                interval.slow_down_band = settings.slow_down_band
        wbik.forward_kinematics(model, self.data, self.q)
        self.frame_pose = self.data.frame_pose  # a view: always the current poses

    def phi_target(self, t):
        s = self.settings
        return math.pi if s.pour_time <= t < s.return_time else 0.0

    def step(self):
        s = self.settings
        # The pouring direction is chosen when pouring starts, with the bottle upright.
        if self.time < s.pour_time and self.time + s.dt >= s.pour_time:
            self.inclination.reset_held_axis()
        phi_ref = min(math.pi, max(0.0, self.phi.step(self.phi_target(self.time), s.dt)))
        self.inclination.set_reference([phi_ref])
        status = self.solver.step(self.data, self.q, s.dt)
        self.time += s.dt
        wbik.forward_kinematics(self.model, self.data, self.q)
        return status

    def point(self, frame):
        return self.frame_pose[frame, :3, 3]

    def axis(self, frame):
        return self.frame_pose[frame, :3, 2]


def angle_to_vertical(a):
    """atan2(|a x z|, a . z), as the C++ example computes the angle between a and +z."""
    return math.atan2(math.sqrt(a[1] * a[1] + a[0] * a[0]), a[2])


def run(model, intervals, settings):
    """Runs one case; returns the figures the paper's claims are checked against."""
    s = Scenario(model, intervals, settings)
    tip, orifice = model.frame_index("bottle_tip"), model.frame_index("glass_orifice")
    box = np.array([intervals.xy_mm * 1e-3, intervals.xy_mm * 1e-3, intervals.z_mm * 1e-3])
    lower_limits, upper_limits = model.lower_limits, model.upper_limits
    lower, upper = lower_limits - 1e-9, upper_limits + 1e-9
    glass_low, glass_high = np.full(3, math.inf), np.full(3, -math.inf)
    r = dict(peak_cost=0.0, peak_cost_time=0.0, max_relpos_error_mm=0.0,
             max_inclination_error_deg=0.0, max_glass_axis_error_deg=0.0,
             max_interval_violation=0.0, joint_limit_violations=0,
             min_limit_distance=math.inf, closest_limit_coordinate=-1, closest_limit_time=0.0,
             max_joint_accel=0.0, max_glass_tilt_deg=0.0, max_box_use=np.zeros(3),
             glass_travel_mm=np.zeros(3), glass_height_min=0.0, glass_height_max=0.0,
             failed_steps=0, finite=True)
    steps = int(math.floor(settings.duration / settings.dt + 0.5))
    dt2 = settings.dt * settings.dt
    q_prev, q_prev2 = s.q.copy(), s.q.copy()
    reference = s.relative.reference
    for k in range(steps):
        if not s.step().ok():
            r["failed_steps"] += 1
        q = s.q
        if not np.isfinite(q).all():
            r["finite"] = False
            break
        t = s.time
        settled = t > settings.settle_time
        r["joint_limit_violations"] += int(np.count_nonzero((q < lower) | (q > upper)))
        distances = np.minimum(q - lower_limits, upper_limits - q)
        closest = int(np.argmin(distances))  # the first of equal ones, as a loop with '<' finds
        if distances[closest] < r["min_limit_distance"]:
            r["min_limit_distance"] = float(distances[closest])
            r["closest_limit_coordinate"], r["closest_limit_time"] = closest, t
        if settled and k >= 2:
            acc = float(np.abs((q - 2.0 * q_prev + q_prev2) / dt2).max())
            r["max_joint_accel"] = max(r["max_joint_accel"], acc)
        q_prev2, q_prev = q_prev, q.copy()
        cost = s.cost.value(q)
        relative = s.point(tip) - s.point(orifice)
        glass_axis = s.axis(orifice)
        phi = angle_to_vertical(s.axis(tip))
        tilt = angle_to_vertical(glass_axis)
        if settled:
            if cost > r["peak_cost"]:
                r["peak_cost"], r["peak_cost_time"] = cost, t
            e = np.maximum(np.abs(relative - reference) - box, 0.0)
            excess = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
            r["max_relpos_error_mm"] = max(r["max_relpos_error_mm"], 1e3 * excess)
            r["max_inclination_error_deg"] = max(
                r["max_inclination_error_deg"], abs(phi - s.inclination.reference[0]) / DEG)
            r["max_glass_axis_error_deg"] = max(r["max_glass_axis_error_deg"],
                                                max(0.0, tilt / DEG - intervals.cone_deg))
            r["max_glass_tilt_deg"] = max(r["max_glass_tilt_deg"], tilt / DEG)
        if t >= settings.pour_time:
            glass_low = np.minimum(glass_low, s.point(orifice))
            glass_high = np.maximum(glass_high, s.point(orifice))
        if s.box is not None:
            displacement = s.box.displacement
            over = np.maximum(np.abs(displacement) - box, 0.0)
            r["max_interval_violation"] = max(r["max_interval_violation"], 1e3 * float(over.max()))
            for i in range(3):
                if box[i] > 0.0:
                    r["max_box_use"][i] = max(r["max_box_use"][i], abs(displacement[i]) / box[i])
        if s.cone is not None:
            r["max_interval_violation"] = max(
                r["max_interval_violation"],
                max(0.0, s.cone.displacement_angle / DEG - intervals.cone_deg))
    if np.isfinite(glass_low).all():
        r["glass_travel_mm"] = 1e3 * (glass_high - glass_low)
        r["glass_height_min"], r["glass_height_max"] = float(glass_low[2]), float(glass_high[2])
    return r


def summary_json(model, results, reference_peak):
    """The JSON of `pouring --summary-json`, numbers with 10 significant digits as there."""
    def number(x):
        return "%.10g" % x

    def vector(v):
        return "[" + ",".join(number(x) for x in v) + "]"

    cases = []
    for index, r in results:
        closest = r["closest_limit_coordinate"]
        fields = [("case", str(index)), ("peak_cost", number(r["peak_cost"])),
                  ("peak_cost_time", number(r["peak_cost_time"])),
                  ("peak_cost_ratio", number(r["peak_cost"] / reference_peak)),
                  ("max_relpos_error_mm", number(r["max_relpos_error_mm"])),
                  ("max_inclination_error_deg", number(r["max_inclination_error_deg"])),
                  ("max_glass_axis_error_deg", number(r["max_glass_axis_error_deg"])),
                  ("max_interval_violation", number(r["max_interval_violation"])),
                  ("joint_limit_violations", str(r["joint_limit_violations"])),
                  ("min_limit_distance", number(r["min_limit_distance"])),
                  ("closest_limit_coordinate",
                   '"%s"' % (model.dof_names[closest] if closest >= 0 else "")),
                  ("closest_limit_time", number(r["closest_limit_time"])),
                  ("max_joint_accel_rad_s2", number(r["max_joint_accel"])),
                  ("max_glass_tilt_deg", number(r["max_glass_tilt_deg"])),
                  ("max_box_use", vector(r["max_box_use"])),
                  ("glass_travel_mm", vector(r["glass_travel_mm"])),
                  ("glass_height_min", number(r["glass_height_min"])),
                  ("glass_height_max", number(r["glass_height_max"]))]
        cases.append("{" + ",".join('"%s":%s' % f for f in fields) + "}")
    text = '{"cases":[' + ",".join(cases) + "]}\n"
    json.loads(text)  # well-formed
    return text


def print_table(results, intervals_of, reference_peak):
    print("case  cone  xy    z     peak cost  ratio   relpos err  incl err  glass err  interval  "
          "limit    max|qdd|   glass tilt\n"
          "      [deg] [mm]  [mm]             to 1    [mm]        [deg]     [deg]      viol.     "
          "dist.    [rad/s^2]  [deg]")
    for index, r in results:
        i = intervals_of[index]
        print("%-5d %-5.0f %-5.0f %-5.0f %-10.4f %-7.3f %-11.4f %-9.4f %-10.4f %-9.2g %-8.4f %-10.2f "
              "%.1f" % (index, i.cone_deg, i.xy_mm, i.z_mm, r["peak_cost"],
                        r["peak_cost"] / reference_peak, r["max_relpos_error_mm"],
                        r["max_inclination_error_deg"], r["max_glass_axis_error_deg"],
                        r["max_interval_violation"], r["min_limit_distance"],
                        r["max_joint_accel"], r["max_glass_tilt_deg"]))


def default_model():
    models = os.environ.get("WBIK_MODELS_DIR", str(Path(__file__).resolve().parent.parent / "models"))
    return str(Path(models) / "asimo21.urdf")


def parse_arguments(argv):
    p = argparse.ArgumentParser(
        description="Runs the bottle-pouring scenario of Gienger et al., Section V, and prints per "
        "case the peak joint-limit cost, its ratio to case 1 and the tracking errors.")
    p.add_argument("--case", type=int, choices=[1, 2, 3, 4],
                   help="run only case N (1: no intervals, 2: +-15 deg glass cone, "
                   "3: + +-20 mm horizontally, 4: + +-40 mm vertically)")
    p.add_argument("--cone-deg", type=float, help="custom case: cone half-angle [deg]")
    p.add_argument("--xy-mm", type=float, help="custom case: horizontal box half-size [mm]")
    p.add_argument("--z-mm", type=float, help="custom case: vertical box half-size [mm]")
    p.add_argument("--dt", type=float, default=0.002, help="control period in s (default 0.002)")
    p.add_argument("--duration", type=float, default=10.0, help="length of the run in s")
    p.add_argument("--summary-json", metavar="FILE", help="write the per-case figures as JSON")
    p.add_argument("--model", default=default_model(),
                   help="another URDF with the same joint and frame names")
    a = p.parse_args(argv)
    custom = [a.cone_deg, a.xy_mm, a.z_mm]
    if any(v is not None and (v < 0.0 or not math.isfinite(v)) for v in custom):
        p.error("interval sizes must be finite and >= 0")
    if a.cone_deg is not None and a.cone_deg > 180.0:
        p.error("--cone-deg must be at most 180")
    if a.case is not None and any(v is not None for v in custom):
        p.error("--case and a custom interval exclude each other")
    if not (0.0 < a.dt <= 0.05):
        p.error("--dt must be in (0, 0.05]")
    if not (0.0 < a.duration <= 600.0):
        p.error("--duration must be in (0, 600]")
    return a


def main(argv=None):
    a = parse_arguments(argv)
    settings = replace(Settings(), dt=a.dt, duration=a.duration)
    try:
        model = make_model(a.model)
    except wbik.ModelError as e:
        print("pouring.py: %s" % e, file=sys.stderr)
        return 1
    if any(v is not None for v in (a.cone_deg, a.xy_mm, a.z_mm)):
        cases = {0: Intervals(a.cone_deg or 0.0, a.xy_mm or 0.0, a.z_mm or 0.0)}
    else:
        cases = {i + 1: c for i, c in enumerate(PAPER_CASES) if a.case in (None, i + 1)}
    # Ratios are always to case 1, which is run when not among the cases.
    results = [(index, run(model, intervals, settings)) for index, intervals in cases.items()]
    reference = dict(results).get(1) or run(model, PAPER_CASES[0], settings)
    reference_peak = reference["peak_cost"]
    print_table(results, cases, reference_peak)
    if a.summary_json:
        Path(a.summary_json).write_text(summary_json(model, results, reference_peak))
    return 0 if all(r["finite"] and r["failed_steps"] == 0 for _, r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
