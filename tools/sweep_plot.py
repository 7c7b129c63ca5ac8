#!/usr/bin/python3
"""The maps of one hopslope sweep (hopslope sweep plot / merge / sweep --out).

Run by hopslope from an argument vector (never a shell) on Debian's /usr/bin/python3:
    sweep_plot.py FOLDER [--x KEY] [--y KEY] [--label KEY=TEXT]... [--format png|svg|pdf]
FOLDER holds sweep.json and results.jsonl; the script writes into it (at 150 dpi; --format
picks svg or pdf instead of png; --label gives an axis its human label, which hopslope
takes from its parameter table, e.g. "slope angle φ (deg)"):
    drift_maps.png           |drift| per engine (rows) x control mode (columns) over x, y; log colour;
                             'x' marks cells where the robot fell, 'D' cells that diverged or failed
    hold_fall_boundary.png   per mode, every engine's hold/fall boundary on one plot
    engine_disagreement.png  per mode, log10(max|drift| / min|drift|) across engines per cell
With more than two axes besides engine and control, each cell aggregates the others:
the largest |drift|, fallen if any case fell, diverged if any diverged.
With a `seed` axis of more than one value (a Monte Carlo), also, aggregated over the seeds
for every engine, control and level of the other axes:
    monte_carlo.csv, monte_carlo.json  n (runs that ended ok), fell, fall probability with its
                             Wilson 95 % interval (z = 1.96), median and 90th percentile of
                             |drift| over the runs that held, and the runs that diverged or failed
    monte_carlo.png          (one other axis with more than one value only) fall probability with the Wilson band and the
                             drift median / p90 against that axis, one line per engine, a column
                             per control mode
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


DPI = 150
FMT = "png"
LABELS = {"engine": "engine", "control": "control mode", "seed": "seed"}


def label(key):
    """An axis key's human label: from --label, else the key itself."""
    return LABELS.get(key, key) if key else ""


def save(fig, folder, name):
    fig.savefig(os.path.join(folder, f"{name}.{FMT}"), dpi=DPI)
    plt.close(fig)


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
    ap.add_argument("--label", action="append", default=[], help="KEY=TEXT: the axis label of KEY")
    ap.add_argument("--format", choices=["png", "svg", "pdf"], default="png")
    a = ap.parse_args()
    global FMT
    FMT = a.format
    for kv in a.label:
        k, _, text = kv.partition("=")
        LABELS[k] = text
    with open(os.path.join(a.folder, "sweep.json")) as f:
        man = json.load(f)
    axes = man["axes"]
    rows = []
    with open(os.path.join(a.folder, "results.jsonl")) as f:
        for line in f:
            rows.append(json.loads(line))
    free = [k for k in axes if k not in ("engine", "control")]
    if "seed" in free and len({r["axes"]["seed"] for r in rows}) > 1:
        monte_carlo(a.folder, rows, [k for k in free if k != "seed"])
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
        ax.set_xlabel(label(x))
        ax.set_ylabel(label(y))
        if not y:
            ax.set_yticks([])  # a map over x alone: the height carries nothing

    def cell_edges(v, log):
        if log and len(v) > 1:
            lv = [math.log10(t) for t in v]
            return [10 ** t for t in edges(lv)]
        return edges(v)

    ex, ey = cell_edges(xs, logx), cell_edges(ys, bool(logy))
    fig, axs = plt.subplots(len(engines), len(modes), figsize=(3.2 * len(modes) + 1.4, 2.6 * len(engines) + 0.8),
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
            ax.text(0.02, 0.96, e, transform=ax.transAxes, fontsize=7, va="top", color="white")
            if j == 0:
                ax.set_ylabel(f"{e}\n{label(y)}", fontsize=8)
            if i != len(engines) - 1:
                ax.set_xlabel("")
            if j != 0:
                ax.set_ylabel("")
    fig.colorbar(mesh, ax=axs, label="|drift| (m), held or up to the fall", shrink=0.8)
    fig.suptitle(f"{man['name']}: |drift|  (x fell, D diverged/failed)", fontsize=10)
    save(fig, a.folder, "drift_maps")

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
    save(fig, a.folder, "hold_fall_boundary")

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
    save(fig, a.folder, "engine_disagreement")
    return 0


def wilson(k, n, z=1.96):
    """Wilson score interval of k successes in n trials."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    den = 1 + z * z / n
    mid = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, mid - half), min(1.0, mid + half))


def quantile(v, q):
    """Linear interpolation between order statistics (numpy's default)."""
    if not v:
        return float("nan")
    v = sorted(v)
    h = (len(v) - 1) * q
    lo = math.floor(h)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (h - lo) * (v[hi] - v[lo])


def monte_carlo(folder, rows, levels):
    groups = {}
    order = []
    for r in rows:
        e = r["axes"].get("engine", r["result"].get("engine", "?"))
        m = r["axes"].get("control", r["result"].get("control", "-"))
        key = (e, m) + tuple(r["axes"][k] for k in levels)
        if key not in groups:
            groups[key] = {"n": 0, "fell": 0, "bad": 0, "drift": []}
            order.append(key)
        g = groups[key]
        res = r["result"]
        st = res.get("status", "failed")
        if st == "missing":
            continue
        if st != "ok" or res.get("drift_m") is None:
            g["bad"] += 1
            continue
        g["n"] += 1
        if res.get("fell"):
            g["fell"] += 1
        else:
            g["drift"].append(abs(res["drift_m"]))
    out = []
    for key in order:
        g = groups[key]
        lo, hi = wilson(g["fell"], g["n"])
        rec = {"engine": key[0], "control": key[1]}
        rec.update({k: key[2 + i] for i, k in enumerate(levels)})
        rec.update({"n": g["n"], "fell": g["fell"], "p_fall": g["fell"] / g["n"] if g["n"] else float("nan"),
                    "wilson_lo": lo, "wilson_hi": hi, "held": len(g["drift"]),
                    "drift_median_m": quantile(g["drift"], 0.5), "drift_p90_m": quantile(g["drift"], 0.9),
                    "diverged_or_failed": g["bad"]})
        out.append(rec)
    cols = list(out[0].keys()) if out else []
    # The provenance lines of results.csv, this file's schema id first (as every CSV of hopslope).
    prov = ["# schema: hopslope-monte-carlo-1\n"]
    rp = os.path.join(folder, "results.csv")
    if os.path.isfile(rp):
        with open(rp, newline="") as f:
            for line in f:
                if not line.startswith("#"):
                    break
                if not line.startswith("# schema:"):
                    prov.append(line)
    with open(os.path.join(folder, "monte_carlo.csv"), "w") as f:
        f.write("".join(prov))
        f.write(",".join(cols) + "\n")
        for rec in out:
            f.write(",".join(repr(rec[c]) if isinstance(rec[c], float) else str(rec[c]) for c in cols) + "\n")
    with open(os.path.join(folder, "monte_carlo.json"), "w") as f:
        json.dump([{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in rec.items()} for rec in out],
                  f, indent=1)
    varying = [k for k in levels if len({rec[k] for rec in out}) > 1]
    if len(varying) != 1:
        return
    x = varying[0]
    modes = []
    for rec in out:
        if rec["control"] not in modes:
            modes.append(rec["control"])
    engines = []
    for rec in out:
        if rec["engine"] not in engines:
            engines.append(rec["engine"])
    fig, axs = plt.subplots(2, len(modes), figsize=(4.5 * len(modes), 6.5), squeeze=False)
    for j, m in enumerate(modes):
        for e in engines:
            pts = sorted((num(rec[x]), rec) for rec in out if rec["engine"] == e and rec["control"] == m)
            xs = [p for p, _ in pts]
            line, = axs[0][j].plot(xs, [r["p_fall"] for _, r in pts], "o-", ms=3, label=e)
            axs[0][j].fill_between(xs, [r["wilson_lo"] for _, r in pts], [r["wilson_hi"] for _, r in pts],
                                   color=line.get_color(), alpha=0.15)
            axs[1][j].plot(xs, [r["drift_median_m"] for _, r in pts], "o-", ms=3, color=line.get_color(),
                           label=f"{e} median")
            axs[1][j].plot(xs, [r["drift_p90_m"] for _, r in pts], "^--", ms=3, color=line.get_color(),
                           label=f"{e} p90")
        n = max(rec["n"] for rec in out)
        axs[0][j].axhline(0.05, color="grey", lw=0.6, ls=":")
        axs[0][j].set_title(f"control {m}: fall probability (Wilson 95 %, n <= {n})", fontsize=9)
        axs[0][j].set_ylim(-0.02, 1.02)
        axs[1][j].set_title(f"control {m}: |drift| of the runs that held", fontsize=9)
        axs[1][j].set_yscale("log")
        for ax in (axs[0][j], axs[1][j]):
            ax.set_xlabel(label(x))
            xv = sorted({num(rec[x]) for rec in out})
            if len(xv) > 2 and xv[0] > 0 and xv[-1] / xv[0] > 50:
                ax.set_xscale("log")
            elif len(xv) > 2 and xv[0] == 0 and xv[1] > 0 and xv[-1] / xv[1] >= 20:
                ax.set_xscale("symlog", linthresh=xv[1])
                ax.set_xlim(-0.2 * xv[1], xv[-1] * 1.5)
            ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, folder, "monte_carlo")


if __name__ == "__main__":
    sys.exit(main())
