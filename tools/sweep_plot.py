#!/usr/bin/python3
"""The maps of one hopslope sweep (hopslope sweep plot / merge / sweep --out).

Run by hopslope from an argument vector (never a shell) on Debian's /usr/bin/python3:
    sweep_plot.py FOLDER [--x KEY] [--y KEY]
FOLDER holds sweep.json and results.jsonl; the script writes into it:
    drift_maps.png           |drift| per engine (rows) x control mode (columns) over x, y; log colour;
                             'x' marks cells where the robot fell, 'D' cells that diverged or failed
    hold_fall_boundary.png   per mode, every engine's hold/fall boundary on one plot
    engine_disagreement.png  per mode, log10(max|drift| / min|drift|) across engines per cell
With more than two axes besides engine and control, each cell aggregates the others:
the largest |drift|, fallen if any case fell, diverged if any diverged.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402


def num(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("folder")
    ap.add_argument("--x")
    ap.add_argument("--y")
    a = ap.parse_args()
    with open(os.path.join(a.folder, "sweep.json")) as f:
        man = json.load(f)
    axes = man["axes"]
    rows = []
    with open(os.path.join(a.folder, "results.jsonl")) as f:
        for line in f:
            rows.append(json.loads(line))
    free = [k for k in axes if k not in ("engine", "control")]
    numeric = [k for k in free if all(num(r["axes"][k]) is not None for r in rows)]
    x = a.x or man.get("plot_x") or (numeric[0] if numeric else None)
    y = a.y or man.get("plot_y") or next((k for k in numeric if k != x), None)
    if x is None or x not in numeric:
        print("sweep_plot: no numeric axis to map; no maps drawn", file=sys.stderr)
        return 0
    if y is not None and y not in numeric:
        # engine and control are already the panels; another text axis has no order to map.
        print(f"sweep_plot: '{y}' is not a numeric axis; maps drawn over '{x}' alone", file=sys.stderr)
        y = None
    engines = sorted({r["axes"].get("engine", r["result"].get("engine", "?")) for r in rows},
                     key=lambda e: (axes and "engine" in axes and
                                    [r["axes"]["engine"] for r in rows].index(e)))
    modes = []
    for r in rows:
        m = r["axes"].get("control", r["result"].get("control", "-"))
        if m not in modes:
            modes.append(m)
    xs = sorted({num(r["axes"][x]) for r in rows})
    ys = sorted({num(r["axes"][y]) for r in rows}) if y else [0.0]

    # cell[(engine, mode)][(xi, yi)] = (max |drift| over held and fallen runs, fell?, bad?)
    cells = {}
    for r in rows:
        e = r["axes"].get("engine", r["result"].get("engine", "?"))
        m = r["axes"].get("control", r["result"].get("control", "-"))
        xi = xs.index(num(r["axes"][x]))
        yi = ys.index(num(r["axes"][y])) if y else 0
        res = r["result"]
        st = res.get("status", "failed")
        d = res.get("drift_m")
        c = cells.setdefault((e, m), {}).setdefault((xi, yi), [None, False, False])
        if st == "ok" and d is not None:
            c[0] = abs(d) if c[0] is None else max(c[0], abs(d))
            c[1] = c[1] or bool(res.get("fell"))
        elif st != "missing":
            c[2] = True

    def grid(e, m):
        z = [[float("nan")] * len(xs) for _ in ys]
        for (xi, yi), (d, _fell, _bad) in cells.get((e, m), {}).items():
            if d is not None:
                z[yi][xi] = max(d, 1e-9)
        return z

    finite = [v for cm in cells.values() for (d, _f, _b) in cm.values() if d is not None for v in [max(d, 1e-9)]]
    vmin = min(finite) if finite else 1e-9
    vmax = max(finite) if finite else 1.0
    if vmax <= vmin:
        vmax = vmin * 10

    def edges(v):
        if len(v) == 1:
            return [v[0] - 0.5, v[0] + 0.5]
        mids = [(v[i] + v[i + 1]) / 2 for i in range(len(v) - 1)]
        return [v[0] - (mids[0] - v[0])] + mids + [v[-1] + (v[-1] - mids[-1])]

    logx = len(xs) > 2 and xs[0] > 0 and xs[-1] / xs[0] > 50
    logy = y and len(ys) > 2 and ys[0] > 0 and ys[-1] / ys[0] > 50

    def setup(ax):
        if logx:
            ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        ax.set_xlabel(x)
        ax.set_ylabel(y or "")
        if not y:
            ax.set_yticks([])  # a map over x alone: the height carries nothing

    def cell_edges(v, log):
        if log and len(v) > 1:
            lv = [math.log10(t) for t in v]
            return [10 ** t for t in edges(lv)]
        return edges(v)

    ex, ey = cell_edges(xs, logx), cell_edges(ys, bool(logy))
    fig, axs = plt.subplots(len(engines), len(modes), figsize=(2.6 * len(modes) + 1.2, 2.1 * len(engines) + 0.6),
                            squeeze=False, sharex=True, sharey=True, layout="constrained")
    mesh = None
    for i, e in enumerate(engines):
        for j, m in enumerate(modes):
            ax = axs[i][j]
            mesh = ax.pcolormesh(ex, ey, grid(e, m), norm=LogNorm(vmin=vmin, vmax=vmax), cmap="viridis")
            for (xi, yi), (_d, fell, bad) in cells.get((e, m), {}).items():
                if bad:
                    ax.text(xs[xi], ys[yi], "D", ha="center", va="center", color="red", fontsize=7, weight="bold")
                elif fell:
                    ax.plot(xs[xi], ys[yi], "x", color="white", ms=4, mew=1)
            setup(ax)
            if i == 0:
                ax.set_title(f"control {m}", fontsize=9)
            if j == 0:
                ax.set_ylabel(f"{e}\n{y or ''}", fontsize=8)
            if i != len(engines) - 1:
                ax.set_xlabel("")
            if j != 0:
                ax.set_ylabel("")
    fig.colorbar(mesh, ax=axs, label="|drift| (m), held or up to the fall", shrink=0.8)
    fig.suptitle(f"{man['name']}: |drift|  (x fell, D diverged/failed)", fontsize=10)
    fig.savefig(os.path.join(a.folder, "drift_maps.png"), dpi=80)
    plt.close(fig)

    # Hold/fall boundary: per mode, a contour of the held fraction at 1/2 for every engine.
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axs = plt.subplots(1, len(modes), figsize=(3.2 * len(modes), 3.2), squeeze=False, sharey=True,
                            layout="constrained")
    for j, m in enumerate(modes):
        ax = axs[0][j]
        for i, e in enumerate(engines):
            z = [[float("nan")] * len(xs) for _ in ys]
            for (xi, yi), (d, fell, bad) in cells.get((e, m), {}).items():
                z[yi][xi] = 0.0 if (fell or bad or d is None) else 1.0
            col = colours[i % len(colours)]
            if y and len(xs) > 1 and len(ys) > 1:
                try:
                    # Wider and solid first, narrower and dashed after: coinciding boundaries stay visible.
                    ax.contour(xs, ys, z, levels=[0.5], colors=[col], linewidths=[3.5 - 0.8 * i],
                               linestyles=[["solid", "dashed", "dashdot", "dotted"][i % 4]])
                except (ValueError, TypeError):
                    pass
            held = [(xs[xi], ys[yi]) for (xi, yi), (d, f, b) in cells.get((e, m), {}).items()
                    if not (f or b or d is None)]
            if held:
                ax.scatter([p[0] for p in held], [p[1] for p in held], s=6 + 3 * i, marker="o", facecolors="none",
                           edgecolors=col, linewidths=0.6)
            ax.plot([], [], color=col, lw=3.5 - 0.8 * i, ls=["solid", "dashed", "dashdot", "dotted"][i % 4], label=e)
        setup(ax)
        ax.set_title(f"control {m}", fontsize=9)
        if j == 0:
            ax.legend(fontsize=7, loc="best")
    fig.suptitle("hold/fall boundary per engine (circles: held cells; lines: held/fell boundary)", fontsize=9)
    fig.savefig(os.path.join(a.folder, "hold_fall_boundary.png"), dpi=80)
    plt.close(fig)

    # Engine disagreement: log10 of the spread of |drift| across engines per cell.
    fig, axs = plt.subplots(1, len(modes), figsize=(3.2 * len(modes) + 1, 3.2), squeeze=False, sharey=True,
                            layout="constrained")
    mesh = None
    for j, m in enumerate(modes):
        ax = axs[0][j]
        z = [[float("nan")] * len(xs) for _ in ys]
        split = []
        for yi in range(len(ys)):
            for xi in range(len(xs)):
                ds, outcomes = [], set()
                for e in engines:
                    c = cells.get((e, m), {}).get((xi, yi))
                    if c is None:
                        continue
                    outcomes.add("bad" if c[2] else ("fell" if c[1] else "held"))
                    if c[0] is not None:
                        ds.append(max(c[0], 1e-9))
                if len(ds) >= 2:
                    z[yi][xi] = math.log10(max(ds) / min(ds))
                if len(outcomes) > 1:
                    split.append((xs[xi], ys[yi]))
        mesh = ax.pcolormesh(ex, ey, z, cmap="magma", vmin=0)
        for px, py in split:
            ax.plot(px, py, "+", color="cyan", ms=5, mew=1)
        setup(ax)
        ax.set_title(f"control {m}", fontsize=9)
    fig.colorbar(mesh, ax=axs, label="log10(max |drift| / min |drift|) across engines")
    fig.suptitle("engine disagreement (+: engines differ in hold/fall/diverged)", fontsize=9)
    fig.savefig(os.path.join(a.folder, "engine_disagreement.png"), dpi=80)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
