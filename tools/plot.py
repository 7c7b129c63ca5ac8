#!/usr/bin/env python3
"""Plots for hopslope runs (Debian's /usr/bin/python3 with python3-matplotlib).

  plot.py run     --out DIR trajectory.csv            -> DIR/paths.png
  plot.py compare --out DIR traj_<engine>_<mode>.csv... -> DIR/paths.png, DIR/drift.png

paths.png: x-z paths of body and foot with the slope line (the paper's Figs. 2-4),
one panel per CSV; drift.png: body drift along the fall line against time, all runs
on one axis (symlog scale, since drifts span nm to cm); top.png, for runs in space
(a y column that is not all 0): the x-y paths of body and foot seen from above, one
panel per CSV, with the fall line's direction.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"plot.py: {path} has no samples")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def label_of(path):
    name = os.path.splitext(os.path.basename(path))[0]
    return name[5:].replace("_", " ") if name.startswith("traj_") else name


def slope_deg_guess(d):
    # The foot's resting points lie on the slope: fit z = x tan(phi) + rho/cos(phi)
    # through stance samples; fall back to 30 degrees.
    xs = [x for x, s in zip(d["foot_x_m"], d["stance"]) if s > 0.5]
    zs = [z for z, s in zip(d["foot_z_m"], d["stance"]) if s > 0.5]
    if len(xs) > 2 and max(xs) - min(xs) > 1e-6:
        n = len(xs)
        mx, mz = sum(xs) / n, sum(zs) / n
        sxx = sum((x - mx) ** 2 for x in xs)
        sxz = sum((x - mx) * (z - mz) for x, z in zip(xs, zs))
        return math.degrees(math.atan(sxz / sxx))
    return None


def panel_grid(files, out, name, height, draw, xlabel, ylabel, legend_loc):
    """One panel per trajectory file, three to a row: draw(ax, d, path) fills a panel and
    returns its title; the grid is written to DIR/name."""
    n = len(files)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, height * rows), squeeze=False)
    for ax, path in zip(axes.flat, files):
        ax.set_title(draw(ax, read(path), path), fontsize=9)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc=legend_loc)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)
    plt.close(fig)


def paths(files, out, slope_deg):
    """The side view: x-z paths of body and foot with the slope line."""
    def draw(ax, d, path):
        ax.plot(d["body_x_m"], d["body_z_m"], lw=0.8, label="body")
        ax.plot(d["foot_x_m"], d["foot_z_m"], lw=0.8, label="foot")
        xs = d["body_x_m"] + d["foot_x_m"]
        lo, hi = min(xs), max(xs)
        pad = max(0.05, (hi - lo) * 0.5)
        phi = math.radians(slope_deg)
        sx = [lo - pad, hi + pad]
        ax.plot(sx, [x * math.tan(phi) for x in sx], color="0.4", lw=1.5, label=f"slope {slope_deg:g} deg")
        return f"{label_of(path)}\ndrift {d['drift_m'][-1] * 1e3:.3g} mm"
    panel_grid(files, out, "paths.png", 4.6, draw, "x (m)", "z (m)", "upper left")


def in_space(d):
    return any(v != 0.0 for k in ("body_y_m", "foot_y_m") for v in d.get(k, []))


def top(files, out, heading_deg):
    """The top view: x-y paths of body and foot about their start, in mm."""
    def draw(ax, d, path):
        bx0, by0 = d["body_x_m"][0], d["body_y_m"][0]
        for who, color in (("body", "C0"), ("foot", "C1")):
            ax.plot([(x - bx0) * 1e3 for x in d[who + "_x_m"]], [(y - by0) * 1e3 for y in d[who + "_y_m"]],
                    lw=0.8, color=color, label=who)
        xs = [(x - bx0) * 1e3 for x in d["body_x_m"] + d["foot_x_m"]]
        ys = [(y - by0) * 1e3 for y in d["body_y_m"] + d["foot_y_m"]]
        span = max(1e-3, max(map(abs, xs + ys)))
        h = math.radians(heading_deg)
        ax.annotate("", xy=(0.8 * span * math.cos(h), 0.8 * span * math.sin(h)), xytext=(0, 0),
                    arrowprops=dict(arrowstyle="->", color="0.4"))
        ax.text(0.82 * span * math.cos(h), 0.82 * span * math.sin(h), "uphill", color="0.4", fontsize=7)
        along, across = d["drift_m"][-1], d.get("drift_across_m", [0.0])[-1]
        return f"{label_of(path)}\nalong {along * 1e3:.3g} mm, across {across * 1e3:.3g} mm"
    panel_grid(files, out, "top.png", 4.4, draw, "x - x_b(0) (mm)", "y - y_b(0) (mm)", "lower left")


STYLES = {"none": "-", "step1": "--", "both": ":", "damping": "-."}


def drift(files, out):
    fig, ax = plt.subplots(figsize=(8, 4.5))
    smallest = 1e-9
    colors = {}
    for path in files:
        d = read(path)
        label = label_of(path)
        words = label.split()
        # One colour per engine, one line style per control mode (12 runs, 4 engines).
        engine = words[0] if words else label
        mode = words[1] if len(words) > 1 else ""
        color = colors.setdefault(engine, "C%d" % len(colors))
        ax.plot(d["t_s"], d["drift_m"], lw=1.1, color=color, ls=STYLES.get(mode, "-"), label=label)
        nz = [abs(v) for v in d["drift_m"] if v != 0.0]
        if nz:
            smallest = max(smallest, min(min(nz), 1e-6))
    ax.set_yscale("symlog", linthresh=smallest)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("body drift along the fall line (m, symlog)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "drift.png"), dpi=110)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["run", "compare"])
    p.add_argument("--out", required=True, help="directory for the PNG files")
    p.add_argument("--slope-deg", type=float, default=None, help="slope angle (default: fitted from stance samples, else 30)")
    p.add_argument("--heading-deg", type=float, default=0.0, help="heading of the fall line, for the top view (default 0)")
    p.add_argument("csv", nargs="+", help="trajectory CSV files written by hopslope")
    a = p.parse_args()
    for f in a.csv:
        if not os.path.isfile(f):
            print(f"plot.py: no such file: {f}", file=sys.stderr)
            return 2
    slope = a.slope_deg
    if slope is None:
        slope = slope_deg_guess(read(a.csv[0])) or 30.0
        slope = round(slope, 1)
    paths(a.csv, a.out, slope)
    drift(a.csv, a.out)
    if any(in_space(read(f)) for f in a.csv):
        top(a.csv, a.out, a.heading_deg)
    return 0


if __name__ == "__main__":
    sys.exit(main())
