#!/usr/bin/python3
"""Draws Figs. 8, 9 and 10 of the pouring example (paper, Section V) from the CSV files written by
`pouring --csv DIR`, i.e. from what the controller actually did.

    build/release/examples/pouring --csv /tmp/pouring
    /usr/bin/python3 scripts/plot_pouring.py /tmp/pouring docs/img

Reads DIR/case<N>.csv (time series) and DIR/case<N>_joints.csv (world positions of every joint
origin) for N = 1..4 and writes into the output directory (default: docs/img next to this
script's directory):

    fig8_glass_trajectory.png  the glass orifice's path during pouring, cases 1 and 4
    fig9_cost.png              the joint-limit cost of the four cases, with the phi reference
    fig10_snapshots.png        stick figures at five phases, case 1 above case 4

Fig. 9 needs all four time series, Fig. 10 also the joints files of cases 1 and 4, so run all four
cases (no --case). Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib).
"""

import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

# Dimensions of models/asimo21.urdf that the CSV files do not carry (docs/model.md, Dimensions).
WRIST_TO_HAND_REF = 0.08  # the fist centre lies this far beyond the wrist, along the forearm
BOTTLE_LENGTH = 0.27  # bottle_tip to bottle_base, along the bottle axis
GLASS_HEIGHT = 0.10  # glass_orifice to glass_base, along the glass axis
HEAD_CENTRE_ABOVE_TILT_AXIS = 0.07  # the head box spans 1.08 .. 1.30 m; the tilt axis is at 1.13 m
HEAD_RADIUS = 0.10

CASE_LABELS = {
    1: "case 1: no intervals",
    2: "case 2: ±15° glass cone",
    3: "case 3: + ±20 mm horizontally",
    4: "case 4: + ±40 mm vertically",
}
CASE_SHORT_LABELS = {1: "case 1: no intervals", 4: "case 4: ±15° cone, ±20 mm xy, ±40 mm z"}
CASE_COLOURS = {1: "#1f5fa8", 2: "#2a9d3f", 3: "#8a4fb5", 4: "#d1452c"}
PHASE_MARKERS = ["o", "^", "s", "v", "D"]


class UsageError(Exception):
    pass


def read_csv(path):
    """{column name: float array}, in the order of the header line."""
    if not os.path.isfile(path):
        raise UsageError(f"'{path}' does not exist (run `pouring --csv DIR` first)")
    with open(path, newline="") as stream:
        rows = list(csv.reader(stream))
    if len(rows) < 2:
        raise UsageError(f"'{path}' has no samples")
    header, values = rows[0], np.array(rows[1:], dtype=float)
    return {name: values[:, i] for i, name in enumerate(header)}


def vectors(table, prefix):
    """The (n, 3) array of the columns prefix + x, y, z."""
    return np.column_stack([table[f"{prefix}{axis}"] for axis in "xyz"])


class Case:
    def __init__(self, csv_dir, index, with_joints):
        self.index = index
        self.series = read_csv(os.path.join(csv_dir, f"case{index}.csv"))
        self.t = self.series["t"]
        self.joints = None
        if with_joints:
            self.joints = read_csv(os.path.join(csv_dir, f"case{index}_joints.csv"))
            if not np.allclose(self.joints["t"], self.t):
                raise UsageError(f"case{index}.csv and case{index}_joints.csv are not one run")

    def point(self, name):
        return vectors(self.series, f"{name}_")

    def joint(self, name):
        return vectors(self.joints, f"{name}_")


def phase_indices(case):
    """Five instants that every case shares, found on the phi reference (the same in all cases):
    pouring starts, half-way up, the end of the upside-down dwell, half-way back, the end."""
    phi = case.series["phi_ref_deg"]
    start = max(int(np.argmax(phi > 0.0)) - 1, 0)
    top = int(np.argmax(phi >= phi.max() - 1e-9))
    dwell_end = top + int(np.argmax(np.diff(phi[top:]) < 0.0))
    up = int(np.argmax(phi >= 90.0))
    down = dwell_end + int(np.argmax(phi[dwell_end:] <= 90.0))
    return [start, up, dwell_end, down, len(phi) - 1]


def phase_title(case, i):
    return f"t = {case.t[i]:.1f} s, φ_ref = {case.series['phi_ref_deg'][i]:.0f}°"


# ----------------------------------------------------------------------------------- Fig. 8
def fig8_glass_trajectory(cases, out_dir):
    # Each view keeps the right-handed orientation: seen from the front (+x), the robot's left (+y)
    # is on the viewer's right; seen from the robot's right (-y), forward (+x) is on the right.
    views = [("front view, from +x", 1, 2, "y [m] (robot's left →)"),
             ("side view, from the robot's right", 0, 2, "x [m] (forward →)"),
             ("top view", 0, 1, "x [m] (forward →)")]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    phases = phase_indices(cases[1])
    pour_start = phases[0]
    for ax, (title, h, v, horizontal_label) in zip(axes, views):
        for index in (1, 4):
            case = cases[index]
            glass = case.point("glass")[pour_start:]
            colour = CASE_COLOURS[index]
            ax.plot(glass[:, h], glass[:, v], color=colour, linewidth=1.8,
                    label=CASE_SHORT_LABELS[index])
            # One arrowhead between consecutive phases shows the direction of travel.
            for a, b in zip(phases[:-1], phases[1:]):
                m = (a + b) // 2 - pour_start
                ax.annotate("", glass[m + 1, [h, v]], glass[m, [h, v]],
                            arrowprops=dict(arrowstyle="-|>", color=colour, linewidth=0,
                                            mutation_scale=13, shrinkA=0, shrinkB=0))
            for k, i in enumerate(phases):
                p = case.point("glass")[i]
                ax.plot(p[h], p[v], PHASE_MARKERS[k], color=colour, markersize=7,
                        markeredgecolor="black", markeredgewidth=0.6)
        ax.set_title(title)
        ax.set_xlabel(horizontal_label)
        ax.set_ylabel(f"{'xyz'[v]} [m]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, linewidth=0.4, alpha=0.6)
    # One legend below the panels: the two cases and the phase markers (those of Fig. 10).
    handles = [plt.Line2D([], [], linestyle="", marker=m, color="grey", markeredgecolor="black",
                          markersize=7, label=phase_title(cases[1], i))
               for m, i in zip(PHASE_MARKERS, phases)]
    lines, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles=lines + handles, loc="lower center", ncol=7, fontsize=8.5, frameon=False,
               columnspacing=1.2, handletextpad=0.4)
    fig.suptitle("Fig. 8 — glass orifice during pouring (from t = "
                 f"{cases[1].t[pour_start]:.1f} s): the controller tracks only the bottle "
                 "relative to the glass;\nwhere the glass itself goes is chosen by the "
                 "joint-limit criterion in the null space", fontsize=11)
    fig.tight_layout(rect=(0, 0.05, 1, 0.93))
    path = os.path.join(out_dir, "fig8_glass_trajectory.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    for index in (1, 4):
        glass = cases[index].point("glass")[pour_start:]
        extent = 1e3 * (glass.max(axis=0) - glass.min(axis=0))
        print(f"fig8: case {index} glass travel (x, y, z) during pouring [mm]: "
              f"{extent[0]:.0f}, {extent[1]:.0f}, {extent[2]:.0f}; "
              f"height {glass[:, 2].min():.3f} .. {glass[:, 2].max():.3f} m")
    return path


# ----------------------------------------------------------------------------------- Fig. 9
def fig9_cost(cases, out_dir):
    fig, ax = plt.subplots(figsize=(10, 6.0))
    reference = cases[1]
    phases = phase_indices(reference)
    settle_end = reference.t[phases[0]]
    ax.axvspan(0.0, settle_end, color="#eeeeee", zorder=0)
    ax.text(0.5 * settle_end, 0.98, "settling\nonto the\ninitial\ntask", ha="center", va="top",
            fontsize=8, color="#555555", transform=ax.get_xaxis_transform())
    peak_case1 = None
    for index in sorted(cases):
        case = cases[index]
        cost = case.series["cost"]
        after = case.t > settle_end
        peak = int(np.flatnonzero(after)[np.argmax(cost[after])])
        if index == 1:
            peak_case1 = cost[peak]
        ratio = cost[peak] / peak_case1
        colour = CASE_COLOURS[index]
        ax.plot(case.t, cost, color=colour, linewidth=1.8,
                label=f"{CASE_LABELS[index]}  (peak {cost[peak]:.3f}, {100 * ratio:.0f} %)")
        ax.plot(case.t[peak], cost[peak], "o", color=colour, markeredgecolor="black",
                markeredgewidth=0.6)
        print(f"fig9: case {index} peak cost {cost[peak]:.4f} at t = {case.t[peak]:.2f} s, "
              f"ratio to case 1 {ratio:.3f} (logged samples)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("joint-limit cost H (eq. 4)")
    ax.set_xlim(0.0, reference.t[-1])
    ax.set_ylim(bottom=0.0)
    ax.grid(True, linewidth=0.4, alpha=0.6)
    phi_axis = ax.twinx()
    phi_axis.plot(reference.t, reference.series["phi_ref_deg"], color="black", linestyle="--",
                  linewidth=1.0, label="φ_ref (right axis)")
    phi_axis.set_ylabel("bottle inclination reference φ_ref [deg]")
    phi_axis.set_ylim(0.0, 200.0)
    phi_axis.set_yticks([0, 45, 90, 135, 180])
    lines, labels = ax.get_legend_handles_labels()
    phi_lines, phi_labels = phi_axis.get_legend_handles_labels()
    ax.legend(lines + phi_lines, labels + phi_labels, loc="upper center", ncol=2, fontsize=9,
              bbox_to_anchor=(0.5, -0.12), frameon=False)
    ax.set_title("Fig. 9 — joint-limit cost during pouring; peaks after the first second, "
                 "ratios to case 1", fontsize=11)
    fig.tight_layout()
    path = os.path.join(out_dir, "fig9_cost.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


# ---------------------------------------------------------------------------------- Fig. 10
class View:
    """Horizontal orthographic projection from the direction `azimuth` about the vertical (0 is
    straight in front of the robot, on +x; negative is towards its right). Being horizontal, it
    keeps heights: the screen's vertical coordinate is the world z."""

    def __init__(self, azimuth_deg):
        a = np.radians(azimuth_deg)
        self.towards_viewer = np.array([np.cos(a), np.sin(a), 0.0])
        self.right = np.array([-np.sin(a), np.cos(a), 0.0])

    def __call__(self, points):
        points = np.atleast_2d(points)
        return np.column_stack([points @ self.right, points[:, 2]])

    def depth(self, points):
        """Larger is nearer the viewer."""
        return float(np.mean(np.atleast_2d(points) @ self.towards_viewer))


def hand_point(case, side, i):
    elbow, wrist = case.joint(f"{side}_elbow")[i], case.joint(f"{side}_wrist")[i]
    forearm = (wrist - elbow) / np.linalg.norm(wrist - elbow)
    return wrist + WRIST_TO_HAND_REF * forearm


def stick_figure(case, i):
    """World polylines of the robot and its two objects at sample i: {name: (n, 3) array}."""
    joint = lambda name: case.joint(name)[i]  # noqa: E731
    pelvis, neck, head_tilt = joint("ub_pan"), joint("head_pan"), joint("head_tilt")
    parts = {
        "legs": np.array([joint("heel_rz"), pelvis]),
        "trunk": np.array([pelvis, neck, head_tilt]),
        "shoulders": np.array([joint("l_shoulder_pitch"), joint("r_shoulder_pitch")]),
    }
    for side in ("l", "r"):
        parts[f"{side}_arm"] = np.array([joint(f"{side}_shoulder_pitch"), joint(f"{side}_elbow"),
                                         joint(f"{side}_wrist"), hand_point(case, side, i)])
    tip, tip_axis = case.point("bottle")[i], case.point("bottle_axis")[i]
    orifice, glass_axis = case.point("glass")[i], case.point("glass_axis")[i]
    parts["bottle"] = np.array([tip - BOTTLE_LENGTH * tip_axis, tip])
    parts["glass"] = np.array([orifice - GLASS_HEIGHT * glass_axis, orifice])
    trunk_axis = (head_tilt - pelvis) / np.linalg.norm(head_tilt - pelvis)
    parts["head_centre"] = (head_tilt + HEAD_CENTRE_ABOVE_TILT_AXIS * trunk_axis)[None, :]
    return parts


def check_grips(case, indices):
    """The fists drawn from the forearms must hold the objects drawn from the time series: a
    mismatch means the CSV comes from a model with other dimensions than this script assumes."""
    for i in indices:
        for side, name in (("l", "bottle"), ("r", "glass")):
            hand = hand_point(case, side, i)
            end, axis = case.point(name)[i], case.point(f"{name}_axis")[i]
            off_axis = np.linalg.norm(np.cross(hand - end, axis))
            if off_axis > 5e-3:
                print(f"warning: case {case.index}, t = {case.t[i]:.2f} s: the {side} hand is "
                      f"{1e3 * off_axis:.0f} mm off the {name} axis; the model's dimensions "
                      "differ from the ones this script assumes", file=sys.stderr)


def draw_snapshot(ax, case, i, view, colour, reference_height):
    parts = stick_figure(case, i)
    body = "#333333"
    # Painter's order: the arm further from the viewer first, and paler; the objects stay opaque.
    arms = sorted(("l", "r"), key=lambda s: view.depth(parts[f"{s}_arm"]))
    for z, side in enumerate(arms):
        arm = view(parts[f"{side}_arm"])
        ax.plot(arm[:, 0], arm[:, 1], "-o", color="#a0a0a0" if z == 0 else body, linewidth=2.4,
                markersize=3.5, zorder=2 + 3 * z)
        held = "bottle" if side == "l" else "glass"
        segment = view(parts[held])
        ax.plot(segment[:, 0], segment[:, 1], color="#5b8c3a" if held == "bottle" else "#58a6d6",
                linewidth=5.0 if held == "bottle" else 7.0, solid_capstyle="butt", alpha=0.9,
                zorder=3 + 3 * z)
    for name in ("legs", "trunk", "shoulders"):
        line = view(parts[name])
        ax.plot(line[:, 0], line[:, 1], "-o", color=body, linewidth=2.4, markersize=3.5, zorder=4)
    head = view(parts["head_centre"])[0]
    ax.add_patch(Circle(head, HEAD_RADIUS, facecolor="white", edgecolor=body, linewidth=1.6,
                        zorder=4))
    # The glass axis against the vertical (the cone's axis), both from the orifice.
    orifice, axis = case.point("glass")[i], case.point("glass_axis")[i]
    reach = 0.15
    vertical = view(np.array([orifice, orifice + [0.0, 0.0, reach]]))
    tilted = view(np.array([orifice, orifice + reach * axis]))
    ax.plot(vertical[:, 0], vertical[:, 1], ":", color="black", linewidth=1.1, zorder=8)
    ax.annotate("", tilted[1], tilted[0], zorder=9,
                arrowprops=dict(arrowstyle="-|>", color=colour, linewidth=1.8,
                                shrinkA=0, shrinkB=0))
    # The bottle axis out of its opening, and the controlled relative position (tip to orifice).
    tip, tip_axis = case.point("bottle")[i], case.point("bottle_axis")[i]
    pointing = view(np.array([tip, tip + 0.07 * tip_axis]))
    ax.annotate("", pointing[1], pointing[0], zorder=9,
                arrowprops=dict(arrowstyle="-|>", color="#2f5f1a", linewidth=1.5,
                                shrinkA=0, shrinkB=0))
    link = view(np.array([tip, orifice]))
    ax.plot(link[:, 0], link[:, 1], "--", color="#666666", linewidth=0.9, zorder=8)
    # Screen height is world height: the line compares the two rows at this phase.
    ax.axhline(reference_height, color="#1f5fa8", linestyle="-.", linewidth=0.8, alpha=0.7,
               zorder=1)
    tilt = np.degrees(np.arccos(np.clip(axis[2], -1.0, 1.0)))
    ax.text(0.97, 0.02, f"glass tilt {tilt:.1f}°\nglass at z = {orifice[2]:.3f} m\n"
            f"cost H = {case.series['cost'][i]:.2f}", transform=ax.transAxes, fontsize=8.5,
            va="bottom", ha="right", zorder=10,
            bbox=dict(facecolor="white", edgecolor="none", alpha=0.8, pad=1.5))


def fig10_snapshots(cases, out_dir, azimuth):
    view = View(azimuth)
    phases = phase_indices(cases[1])
    rows = (1, 4)
    for index in rows:
        check_grips(cases[index], phases)
    # One scale for all panels, fitted to the upper body, the arms and the objects: the legs are a
    # single line from the heel to the pelvis in this model and are cut off below the hips.
    points = []
    for index in rows:
        for i in phases:
            for name, line in stick_figure(cases[index], i).items():
                if name == "legs":
                    continue
                pad = HEAD_RADIUS if name == "head_centre" else 0.0
                projected = view(line)
                points += [projected - pad, projected + pad]
    points = np.vstack(points)
    low, high = points.min(axis=0) - 0.04, points.max(axis=0) + 0.04
    low[1] -= 0.12  # room below the pelvis for each panel's text
    width, height = high - low
    # Explicit margins in inches: equal-aspect panels, tightly packed.
    panel_w, gap, left, right, top, bottom = 3.0, 0.08, 0.35, 0.08, 0.95, 0.08
    panel_h = panel_w * height / width
    fig_w = left + len(phases) * panel_w + (len(phases) - 1) * gap + right
    fig_h = top + len(rows) * panel_h + (len(rows) - 1) * gap + bottom
    fig, axes = plt.subplots(len(rows), len(phases), figsize=(fig_w, fig_h), sharex=True,
                             sharey=True)
    fig.subplots_adjust(left=left / fig_w, right=1 - right / fig_w, bottom=bottom / fig_h,
                        top=1 - top / fig_h, wspace=gap / panel_w, hspace=gap / panel_h)
    for r, index in enumerate(rows):
        for c, i in enumerate(phases):
            ax = axes[r, c]
            draw_snapshot(ax, cases[index], i, view, CASE_COLOURS[index],
                          cases[1].point("glass")[i][2])
            ax.set_xlim(low[0], high[0])
            ax.set_ylim(low[1], high[1])
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            if r == 0:
                ax.set_title(phase_title(cases[index], i), fontsize=10)
            if c == 0:
                ax.set_ylabel(CASE_SHORT_LABELS[index], fontsize=10, color=CASE_COLOURS[index])
    side = "right" if azimuth < 0 else "left"
    fig.suptitle(
        "Fig. 10 — stick figures through the joint origins, seen horizontally from the robot's "
        f"front {side} ({abs(azimuth):.0f}° from straight ahead); bottle (green) in the left "
        "hand, glass (blue) in the right.\nArrows: glass and bottle axes; dotted: the vertical; "
        "dashed: bottle opening to glass orifice (the controlled relative position); "
        "dash-dotted: case 1's glass height", fontsize=10, y=1 - 0.1 / fig_h, va="top")
    path = os.path.join(out_dir, "fig10_snapshots.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    for index in rows:
        tilts = [np.degrees(np.arccos(cases[index].point("glass_axis")[i][2])) for i in phases]
        heights = [cases[index].point("glass")[i][2] for i in phases]
        print(f"fig10: case {index} at t = " +
              ", ".join(f"{cases[index].t[i]:.1f}" for i in phases) + " s: glass tilt " +
              ", ".join(f"{x:.1f}" for x in tilts) + " deg, glass height " +
              ", ".join(f"{z:.3f}" for z in heights) + " m")
    return path


def main(argv):
    default_out = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                               "docs", "img")
    parser = argparse.ArgumentParser(
        description="Draws Figs. 8-10 of the pouring example from `pouring --csv DIR`.")
    parser.add_argument("csv_dir", help="the directory given to pouring --csv")
    parser.add_argument("out_dir", nargs="?", default=default_out,
                        help="where the PNG files go (default: %(default)s)")
    parser.add_argument("--azimuth", type=float, default=-65.0,
                        help="Fig. 10 viewing direction about the vertical, deg; 0 is straight "
                        "in front of the robot, negative towards its right (default: %(default)s)")
    args = parser.parse_args(argv)
    try:
        if not os.path.isdir(args.csv_dir):
            raise UsageError(f"'{args.csv_dir}' is not a directory")
        os.makedirs(args.out_dir, exist_ok=True)
        if not os.access(args.out_dir, os.W_OK):
            raise UsageError(f"cannot write into '{args.out_dir}'")
        cases = {n: Case(args.csv_dir, n, with_joints=n in (1, 4)) for n in (1, 2, 3, 4)}
        if any(not np.allclose(c.series["phi_ref_deg"], cases[1].series["phi_ref_deg"])
               for c in cases.values()):
            raise UsageError("the four cases do not share one phi reference (different runs?)")
        for path in (fig8_glass_trajectory(cases, args.out_dir), fig9_cost(cases, args.out_dir),
                     fig10_snapshots(cases, args.out_dir, args.azimuth)):
            print(f"wrote {path}")
    except (UsageError, OSError, KeyError, ValueError) as error:
        what = f"missing column {error}" if isinstance(error, KeyError) else str(error)
        print(f"plot_pouring: {what}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
