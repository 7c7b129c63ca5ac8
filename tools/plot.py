#!/usr/bin/env python3
"""Plots for hopslope runs (Debian's /usr/bin/python3 with python3-matplotlib).

  plot.py run     --out DIR trajectory.csv              -> DIR/paths.png, DIR/drift.png
  plot.py compare --out DIR traj_<engine>_<mode>.csv... -> DIR/paths.png, DIR/drift.png

Everywhere: one colour per engine, one line style per control mode, the engine and mode in
every panel's title, lengths in the SI prefix the data call for (um where the data are um),
falls and divergences marked (from run.json or summary.csv beside the CSV files).
The trajectories may be CSV or HDF5 (traj_*.h5 of --trajectory-format hdf5; needs
python3-h5py), the same columns either way (trajectory_io.py).

paths.png: per run, two panels side by side: the x-z paths of body and foot with the slope
line (the paper's Figs. 2-4), and the landing points: the foot's position along the fall
line at each touchdown (relative to the first) against the hop number, the axis scaled to
the data (so a 17 um drift fills the panel instead of vanishing beside a 0.35 m slope line).
drift.png: body drift along the fall line against time, one panel per control mode, every
engine in each (thicker lines underneath: coinciding engines stay visible).
top.png, for runs in space (a y column that is not all 0): the x-y paths of body and foot
seen from above, about their start, with the fall line's direction.
--format png|svg|pdf picks the files' format (default png); PNGs are drawn at 150 dpi.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from engine_colors import engine_color  # noqa: E402  (beside this script)
import trajectory_io  # noqa: E402  (beside this script)

DPI = 150
STYLES = {"none": "-", "step1": "--", "both": ":", "damping": "-."}
MODE_TITLES = {"none": "no control", "step1": "step 1 (eqs. 6-11)", "both": "both steps (eqs. 6-14)",
               "damping": "damping"}
_cache = {}


def read(path):
    if path not in _cache:
        names, data = trajectory_io.columns(path)  # CSV or HDF5
        if not names or not data[names[0]]:
            raise SystemExit(f"plot.py: {path} has no samples")
        _cache[path] = data
    return _cache[path]


def si(values):
    """(factor, unit) that shows these lengths (in m) with 1-3 digits before the point."""
    m = max((abs(v) for v in values if math.isfinite(v)), default=0.0)
    for f, u in ((1.0, "m"), (1e-2, "cm"), (1e-3, "mm"), (1e-6, "µm"), (1e-9, "nm")):
        if m >= f:
            return 1.0 / f, u
    return 1e9, "nm"


def fmt_len(v):
    if v is None or not math.isfinite(v):
        return "n/a"
    f, u = si([v])
    return f"{v * f:.3g} {u}"


class Run:
    """One trajectory file with its engine, mode and what became of it."""

    def __init__(self, path, info):
        self.path = path
        name = os.path.splitext(os.path.basename(path))[0]
        if info.get("engine"):
            self.engine, self.mode = info["engine"], info.get("mode", "")
        elif name.startswith("traj_"):
            parts = name[5:].split("_", 1)
            self.engine, self.mode = parts[0], parts[1] if len(parts) > 1 else ""
        else:
            self.engine, self.mode = name, ""
        self.fall_t = info.get("fall_t")
        self.status = info.get("status", "ok")
        self.status_t = info.get("status_t")
        self.d = read(path)

    def title(self):
        return f"{self.engine} · {MODE_TITLES.get(self.mode, self.mode)}"

    def end_mark(self):
        """(time, text) of a fall or divergence, or None."""
        if self.status not in ("ok", "") and self.status_t is not None:
            return self.status_t, self.status
        if self.fall_t is not None:
            return self.fall_t, "fell"
        return None


def run_infos(files):
    """Engine, mode, fall and status of each CSV, from run.json or summary.csv beside it."""
    out = {f: {} for f in files}
    d = os.path.dirname(os.path.abspath(files[0]))
    rj = os.path.join(d, "run.json")
    if os.path.isfile(rj) and len(files) == 1:
        try:
            j = json.load(open(rj))
            out[files[0]] = {"engine": j.get("engine"), "mode": j.get("control"), "fall_t": j.get("fall_time_s"),
                             "status": j.get("status", "ok"), "status_t": j.get("status_time_s")}
        except (OSError, ValueError):
            pass
        return out
    sp = os.path.join(d, "summary.csv")
    if not os.path.isfile(sp):
        return out
    with open(sp, newline="") as f:
        rows = list(csv.DictReader(trajectory_io.csv_lines(f)))
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0][5:]
        for r in rows:
            lab = r.get("label", "")
            keyed = {f"{r.get('engine')}_{lab}", f"{r.get('engine')}_{lab.replace('(', '_').replace(')', '_').replace('*', '_')}"}
            if name in keyed:
                ft = r.get("fall_time_s", "")
                out[path] = {"engine": r.get("engine"), "mode": r.get("control") if lab == r.get("control") else lab,
                             "fall_t": float(ft) if ft not in ("", None) else None, "status": r.get("status", "ok"),
                             "status_t": None}
                break
    return out


def touchdowns(d):
    """Indices of the samples where a contact starts."""
    st = d["stance"]
    return [i for i in range(1, len(st)) if st[i] > 0.5 and st[i - 1] <= 0.5] + ([0] if st and st[0] > 0.5 else [])


def along(d, i, phi, heading):
    """The foot's position along the fall line (uphill positive, metres along the slope)."""
    h = d["foot_x_m"][i] * math.cos(heading) + d.get("foot_y_m", [0.0] * len(d["foot_x_m"]))[i] * math.sin(heading)
    return h / math.cos(phi)


def save(fig, out, name, fmt):
    fig.savefig(os.path.join(out, f"{name}.{fmt}"), dpi=DPI)
    plt.close(fig)


def paths(runs, out, slope_deg, heading_deg, fmt, colors):
    """Per run: the side view and the landing points, side by side."""
    n = len(runs)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, 2 * cols, figsize=(3.4 * 2 * cols, 3.3 * rows), squeeze=False,
                             gridspec_kw={"width_ratios": [1.15, 1] * cols})
    phi, head = math.radians(slope_deg), math.radians(heading_deg)
    for k, r in enumerate(runs):
        ax, lx = axes[k // cols][2 * (k % cols)], axes[k // cols][2 * (k % cols) + 1]
        d, c = r.d, colors[r.engine]
        # Each axis in the unit of its own range: a controlled run's x wobble is um, its z cm
        # (so the panel is not to scale; the units say so).
        allx = d["body_x_m"] + d["foot_x_m"]
        allz = d["body_z_m"] + d["foot_z_m"]
        lo, hi = min(allx), max(allx)
        f, u = si([hi - lo])
        fz, uz = si([max(allz) - min(allz)])
        ax.plot([x * f for x in d["body_x_m"]], [z * fz for z in d["body_z_m"]], lw=0.8, color=c,
                ls=STYLES.get(r.mode, "-"), label="body")
        ax.plot([x * f for x in d["foot_x_m"]], [z * fz for z in d["foot_z_m"]], lw=0.8, color="0.25", label="foot")
        pad = (hi - lo) * 0.1 + 1e-12
        sx = [lo - pad, hi + pad]
        ax.plot([x * f for x in sx], [x * math.tan(phi) * fz for x in sx], color="0.55", lw=1.2,
                label=f"slope {slope_deg:g}°")
        mark = r.end_mark()
        if mark is not None:
            i = min(range(len(d["t_s"])), key=lambda j: abs(d["t_s"][j] - mark[0]))
            ax.plot(d["body_x_m"][i] * f, d["body_z_m"][i] * fz, "X", color="red", ms=9,
                    label=f"{mark[1]} {mark[0]:.2f} s")
        ax.set_xlim((lo - pad) * f, (hi + pad) * f)
        ax.set_xlabel(f"x ({u})" + ("" if u == uz else ", not to scale"))
        ax.set_ylabel(f"z ({uz})")
        ax.grid(alpha=0.3)
        ax.set_title(f"{r.title()}\npath, drift {fmt_len(d['drift_m'][-1])}", fontsize=8)
        if k == 0:
            ax.legend(fontsize=6, loc="upper left")
        # Landing points: along the fall line at each touchdown, relative to the first.
        tds = sorted(touchdowns(d))
        if mark is not None:
            tds = [i for i in tds if d["t_s"][i] <= mark[0]]
        if tds:
            s0 = along(d, tds[0], phi, head)
            vals = [along(d, i, phi, head) - s0 for i in tds]
            span = max(vals) - min(vals)
            f2, u2 = si([span if span > 0 else max(map(abs, vals) or [0.0])])
            lx.plot(range(1, len(vals) + 1), [v * f2 for v in vals], marker="o", ms=3, lw=0.8, color=c,
                    ls=STYLES.get(r.mode, "-"))
            mid = (max(vals) + min(vals)) / 2
            half = max(span * 0.6, 1e-9)  # the axis spans 1.2x the data's range
            lx.set_ylim((mid - half) * f2, (mid + half) * f2)
            lx.set_ylabel(f"foot along the fall line ({u2})")
            lx.set_title(f"{r.title()}\nlanding points, spread {fmt_len(span)}", fontsize=8)
            if mark is not None:
                lx.axvline(len(vals) + 0.5, color="red", lw=1, ls="--")
                lx.text(len(vals) + 0.5, (mid + half * 0.9) * f2, f" {mark[1]}", color="red", fontsize=7, va="top")
        else:
            lx.set_title(f"{r.title()}\nno touchdown", fontsize=8)
        lx.set_xlabel("hop (touchdown number)")
        lx.grid(alpha=0.3)
    for k in range(n, rows * cols):
        axes[k // cols][2 * (k % cols)].axis("off")
        axes[k // cols][2 * (k % cols) + 1].axis("off")
    fig.tight_layout()
    save(fig, out, "paths", fmt)


def drift(runs, out, fmt, colors):
    """Drift against time, a panel per control mode, every engine in each."""
    modes = []
    for r in runs:
        if r.mode not in modes:
            modes.append(r.mode)
    fig, axes = plt.subplots(1, len(modes), figsize=(4.4 * len(modes), 3.6), squeeze=False)
    engines = list(colors)
    for j, m in enumerate(modes):
        ax = axes[0][j]
        mine = [r for r in runs if r.mode == m]
        f, u = si([v for r in mine for v in r.d["drift_m"]])
        for r in mine:
            w = 3.2 - 0.7 * engines.index(r.engine) if len(mine) > 1 else 1.2
            ax.plot(r.d["t_s"], [v * f for v in r.d["drift_m"]], lw=max(w, 0.8), color=colors[r.engine],
                    ls=STYLES.get(r.mode, "-"), label=f"{r.engine}: {fmt_len(r.d['drift_m'][-1])}")
            mark = r.end_mark()
            if mark is not None:
                i = min(range(len(r.d["t_s"])), key=lambda q: abs(r.d["t_s"][q] - mark[0]))
                ax.plot(r.d["t_s"][i], r.d["drift_m"][i] * f, "X", color=colors[r.engine], mec="black", ms=9)
        ax.set_title(f"drift along the fall line · {MODE_TITLES.get(m, m)}\n"
                     f"{', '.join(r.engine for r in mine)}  (X: fell or diverged)", fontsize=8)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"body drift ({u})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, out, "drift", fmt)


def in_space(d):
    return any(v != 0.0 for k in ("body_y_m", "foot_y_m") for v in d.get(k, []))


def top(runs, out, heading_deg, fmt, colors):
    """The top view: x-y paths of body and foot about their start."""
    n = len(runs)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 4.2 * rows), squeeze=False)
    for ax, r in zip(axes.flat, runs):
        d = r.d
        bx0, by0 = d["body_x_m"][0], d["body_y_m"][0]
        xs = [x - bx0 for x in d["body_x_m"] + d["foot_x_m"]]
        ys = [y - by0 for y in d["body_y_m"] + d["foot_y_m"]]
        f, u = si(xs + ys)
        for who, color in (("body", colors[r.engine]), ("foot", "0.25")):
            ax.plot([(x - bx0) * f for x in d[who + "_x_m"]], [(y - by0) * f for y in d[who + "_y_m"]],
                    lw=0.8, color=color, ls=STYLES.get(r.mode, "-") if who == "body" else "-", label=who)
        span = max(1e-12, max(map(abs, xs + ys))) * f
        h = math.radians(heading_deg)
        ax.annotate("", xy=(0.8 * span * math.cos(h), 0.8 * span * math.sin(h)), xytext=(0, 0),
                    arrowprops=dict(arrowstyle="->", color="0.4"))
        ax.text(0.82 * span * math.cos(h), 0.82 * span * math.sin(h), "uphill", color="0.4", fontsize=7)
        along_m, across = d["drift_m"][-1], d.get("drift_across_m", [0.0])[-1]
        ax.set_title(f"{r.title()} · top view\nalong {fmt_len(along_m)}, across {fmt_len(across)}", fontsize=8)
        ax.set_xlabel(f"x - x_body(0) ({u})")
        ax.set_ylabel(f"y - y_body(0) ({u})")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower left")
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.tight_layout()
    save(fig, out, "top", fmt)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["run", "compare"])
    p.add_argument("--out", required=True, help="directory for the plot files")
    p.add_argument("--slope-deg", type=float, default=30.0, help="slope angle (default 30)")
    p.add_argument("--heading-deg", type=float, default=0.0, help="heading of the fall line, for the top view (default 0)")
    p.add_argument("--format", choices=["png", "svg", "pdf"], default="png", help="the plot files' format (default png)")
    p.add_argument("csv", nargs="+", help="trajectory files written by hopslope (.csv or .h5)")
    a = p.parse_args()
    for f in a.csv:
        if not os.path.isfile(f):
            print(f"plot.py: no such file: {f}", file=sys.stderr)
            return 2
    infos = run_infos(a.csv)
    # A run whose isolated worker crashed (status crashed) has no samples to draw.
    runs = [Run(f, infos[f]) for f in a.csv if infos[f].get("status") != "crashed"]
    if not runs:
        return 0
    colors = {}
    for r in runs:
        engine_color(r.engine, colors)
    paths(runs, a.out, a.slope_deg, a.heading_deg, a.format, colors)
    drift(runs, a.out, a.format, colors)
    if any(in_space(r.d) for r in runs):
        top(runs, a.out, a.heading_deg, a.format, colors)
    return 0


if __name__ == "__main__":
    sys.exit(main())
