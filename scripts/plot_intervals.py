#!/usr/bin/python3
"""Draws Fig. 5 (box clipping) and Fig. 6 (cone clipping) from the CSV printed by the
interval_clipping example, i.e. from what the intervals actually computed.

    interval_clipping > intervals.csv
    /usr/bin/python3 scripts/plot_intervals.py intervals.csv [output_dir]

Writes fig5_box_clipping.png, fig5_box_path.png, fig6_cone_clipping.png and fig6_cone_path.png
into output_dir (default: docs/img next to this script's directory). Needs numpy and matplotlib
(Debian: python3-numpy, python3-matplotlib).
"""

import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import FancyArrowPatch, Polygon  # noqa: E402


def read_series(path):
    """{figure: {series: array of points ordered by index}}"""
    rows = defaultdict(lambda: defaultdict(list))
    with (sys.stdin if path == "-" else open(path, newline="")) as stream:
        for record in csv.DictReader(stream):
            point = (int(record["index"]), float(record["x"]), float(record["y"]),
                     float(record["z"]))
            rows[record["figure"]][record["series"]].append(point)
    figures = {}
    for figure, series in rows.items():
        figures[figure] = {name: np.array([p[1:] for p in sorted(points)])
                           for name, points in series.items()}
    return figures


def arrow(ax, start, end, color, style="-", width=1.8, label=None):
    ax.add_patch(FancyArrowPatch(start[:2], end[:2], arrowstyle="-|>", mutation_scale=14,
                                 color=color, linestyle=style, linewidth=width,
                                 shrinkA=0, shrinkB=0))
    if label:
        mid = 0.5 * (np.asarray(start[:2]) + np.asarray(end[:2]))
        ax.annotate(label, mid, textcoords="offset points", xytext=(4, 4), color=color)


def draw_box(ax, corners):
    ax.add_patch(Polygon(corners[:, :2], closed=True, facecolor="#e8f0fb", edgecolor="#3a6fb0",
                         linewidth=1.5))


def fig5_clipping(figures, out_dir):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    titles = {"fig5_single": "one limit exceeded (y)", "fig5_double": "both limits exceeded"}
    for ax, key in zip(axes, ["fig5_single", "fig5_double"]):
        data = figures[key]
        draw_box(ax, data["box"])
        origin = np.zeros(3)
        start, unclipped, clipped = data["start"][0], data["unclipped"][0], data["clipped"][0]
        arrow(ax, origin, start, "black")
        arrow(ax, start, unclipped, "0.45", style="--")
        arrow(ax, origin, unclipped, "0.7", style=":")
        arrow(ax, start, clipped, "#e67e22", style="--", width=1.4)
        arrow(ax, origin, clipped, "#c0392b")
        proxies = [
            plt.Line2D([], [], color="black", label=r"$x_{disp}$ before the step"),
            plt.Line2D([], [], color="0.45", linestyle="--",
                       label=r"$\delta x_{disp} = -\alpha\, \partial H/\partial x^T$ (eq. 10)"),
            plt.Line2D([], [], color="0.7", linestyle=":", label="unclipped displacement"),
            plt.Line2D([], [], color="#e67e22", linestyle="--", label="clipped step"),
            plt.Line2D([], [], color="#c0392b", label=r"$x_{disp,C}$ (clipped)")]
        ax.legend(handles=proxies, loc="lower right", fontsize=7)
        ax.plot(0, 0, "ko", markersize=4)
        ax.annotate(r"$x_{ref}$", (0, 0), textcoords="offset points", xytext=(-22, -12))
        ax.set_title(titles[key])
        ax.set_aspect("equal")
        ax.set_xlim(-1.1, 1.35)
        ax.set_ylim(-0.7, 0.95)
        ax.grid(alpha=0.3)
        ax.set_xlabel("x (task coordinates)")
        ax.set_ylabel("y")
    fig.suptitle("BoxInterval: per-axis clipping of the displacement (Fig. 5, eq. 10)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig5_box_clipping.png"), dpi=120)
    plt.close(fig)


def fig5_path(figures, out_dir):
    data = figures["fig5_path"]
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    draw_box(ax, data["box"])
    ax.plot(*data["free"][:, :2].T, ".-", color="0.6", markersize=4, label="no interval limit")
    ax.plot(*data["clipped"][:, :2].T, "o-", color="#c0392b", markersize=3,
            label="BoxInterval")
    ax.plot(*data["clipped_band"][:, :2].T, "s-", color="#27ae60", markersize=2.5,
            label="BoxInterval, slow-down band 0.3")
    ax.plot(*data["minimum"][0, :2], "k*", markersize=12, label="minimum of H")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_xlabel(r"$x_{disp}$, axis 1")
    ax.set_ylabel(r"$x_{disp}$, axis 2")
    ax.set_title("Displacement steps under a quadratic cost H")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig5_box_path.png"), dpi=120)
    plt.close(fig)


def great_circle(a, b, count=40):
    """Points on the shorter great-circle arc from unit a to unit b."""
    a, b = np.asarray(a), np.asarray(b)
    angle = np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b))
    if angle < 1e-12:
        return np.array([a, b])
    t = np.linspace(0.0, 1.0, count)[:, None]
    return (np.sin((1 - t) * angle) * a + np.sin(t * angle) * b) / np.sin(angle)


def sphere_cap(ax, max_z_angle=0.85):
    """A light wire frame of the upper unit sphere for orientation."""
    u = np.linspace(0, 2 * np.pi, 37)
    v = np.linspace(0, max_z_angle, 8)
    x = np.outer(np.cos(u), np.sin(v))
    y = np.outer(np.sin(u), np.sin(v))
    z = np.outer(np.ones_like(u), np.cos(v))
    ax.plot_wireframe(x, y, z, color="0.85", linewidth=0.5)


def fig6_clipping(figures, out_dir):
    data = figures["fig6_clip"]
    reference, start = data["reference"][0], data["start"][0]
    unclipped, clipped, first_order = (data["unclipped"][0], data["clipped"][0],
                                       data["first_order"][0])
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    sphere_cap(ax)
    ax.plot(*data["rim"].T, color="#3a6fb0", linewidth=2, label=r"cone rim ($\varphi_{max}$)")
    for vector, color, name in [(reference, "black", r"$a_{ref}$"), (start, "0.4", r"$a_{cmd}$"),
                                (unclipped, "0.6", r"$a_{cmd}$ + $\delta a$ (exact)"),
                                (clipped, "#c0392b", r"$a_{cmd,c}$")]:
        ax.plot([0, vector[0]], [0, vector[1]], [0, vector[2]], color=color, linewidth=1.8,
                label=name)
    ax.plot(*great_circle(start, unclipped).T, "--", color="0.5")
    ax.plot(*great_circle(reference, unclipped).T, ":", color="#c0392b")
    ax.set_xlim(-0.6, 0.6)
    ax.set_ylim(-0.6, 0.6)
    ax.set_zlim(0.0, 1.1)
    ax.view_init(elev=22, azim=-60)
    ax.set_title("on the unit sphere")
    ax.legend(loc="upper left", fontsize=8)

    # Top view along a_ref: the cone is the disk of radius sin(phi_max).
    ax = fig.add_subplot(1, 2, 2)
    ax.fill(*data["rim"][:, :2].T, color="#e8f0fb", edgecolor="#3a6fb0", linewidth=1.5)
    ax.plot(*great_circle(start, unclipped)[:, :2].T, "--", color="0.5",
            label=r"step of eq. 11 along its great circle")
    ax.plot(*great_circle(reference, unclipped)[:, :2].T, ":", color="#c0392b",
            label=r"plane of $a_{ref}$, $a_{cmd}+\delta a$ (eq. 12)")
    for vector, color, name, marker in [
            (reference, "black", r"$a_{ref}$", "o"), (start, "0.4", r"$a_{cmd}$", "o"),
            (first_order, "0.75", r"$a_{cmd}+\delta a$ (first order)", "x"),
            (unclipped, "0.6", r"$a_{cmd}+\delta a$ (exact)", "o"),
            (clipped, "#c0392b", r"$a_{cmd,c}$ (eq. 13, exact)", "o")]:
        ax.plot(vector[0], vector[1], marker, color=color, markersize=7, label=name)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(r"seen along $a_{ref}$")
    ax.legend(loc="lower left", fontsize=7)
    fig.suptitle(r"ConeInterval: clipping onto a cone of $\varphi_{max}$ = 30$^\circ$ "
                 "(Fig. 6, eq. 11-13)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig6_cone_clipping.png"), dpi=120)
    plt.close(fig)


def fig6_path(figures, out_dir):
    data = figures["fig6_path"]
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    sphere_cap(ax, 1.5)
    ax.plot(*data["rim"].T, color="#3a6fb0", linewidth=2, label="cone rim (30 deg)")
    ax.plot(*data["free"].T, ".-", color="0.6", markersize=3, label="no cone")
    ax.plot(*data["clipped"].T, "o-", color="#c0392b", markersize=2.5, label="ConeInterval")
    minimum = data["minimum"][0]
    ax.plot([0, minimum[0]], [0, minimum[1]], [0, minimum[2]], "k-", label="minimum of H")
    ax.view_init(elev=25, azim=-50)
    ax.set_title("on the unit sphere")
    ax.legend(loc="upper left", fontsize=8)

    ax = fig.add_subplot(1, 2, 2)
    ax.fill(*data["rim"][:, :2].T, color="#e8f0fb", edgecolor="#3a6fb0", linewidth=1.5)
    ax.plot(*data["free"][:, :2].T, ".-", color="0.6", markersize=3, label="no cone")
    ax.plot(*data["clipped"][:, :2].T, "o-", color="#c0392b", markersize=2.5,
            label="ConeInterval")
    ax.plot(minimum[0], minimum[1], "k*", markersize=12, label="minimum of H")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_title(r"seen along $a_{ref}$")
    ax.legend(loc="upper left", fontsize=8)
    fig.suptitle(r"Command axis under H = $-a \cdot c$: to the rim, then along it")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "fig6_cone_path.png"), dpi=120)
    plt.close(fig)


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    out_dir = argv[2] if len(argv) > 2 else os.path.join(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs", "img")
    os.makedirs(out_dir, exist_ok=True)
    figures = read_series(argv[1])
    fig5_clipping(figures, out_dir)
    fig5_path(figures, out_dir)
    fig6_clipping(figures, out_dir)
    fig6_path(figures, out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
