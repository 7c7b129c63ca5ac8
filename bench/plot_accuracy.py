#!/usr/bin/python3
"""Speed against accuracy: real-time factor against error, one line per engine.

Usage: plot_accuracy.py ACCURACY_CSV OUT_PNG
ACCURACY_CSV is written by `hopslope bench --accuracy --out DIR` (DIR/accuracy.csv).
Left: error against the engine's own finest-dt run (self-consistency, Erez, Tassa and
Todorov 2015); right: error against core at the finest dt. Points are labelled with dt.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def csv_lines(f):
    """The lines of a hopslope CSV after its leading '# key: value' provenance lines."""
    lead = True
    for line in f:
        if lead and line.startswith("#"):
            continue
        lead = False
        yield line


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    rows = list(csv.DictReader(csv_lines(open(argv[1], newline=""))))
    engines = []
    for r in rows:
        if r["engine"] not in engines:
            engines.append(r["engine"])
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    for ax, key, title in ((axes[0], "err_self_rms_m", "error against own finest dt"),
                           (axes[1], "err_core_rms_m", "error against core (finest dt)")):
        for e in engines:
            pts = []
            for r in rows:
                if r["engine"] != e:
                    continue
                err, rtf = float(r[key]), float(r["realtime_factor"])
                if math.isfinite(err) and err > 0 and rtf > 0:
                    pts.append((err, rtf, float(r["dt_s"]), r["fell"] == "1"))
            if not pts:
                continue
            line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=e)
            for err, rtf, dt, fell in pts:
                ax.annotate(f"{dt * 1e6:g} us" + (" F" if fell else ""), (err, rtf), fontsize=7,
                            textcoords="offset points", xytext=(3, 3), color=line.get_color())
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("body position error, RMS over 1 ms samples (m)")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("real-time factor (simulated s / wall s)")
    axes[0].legend()
    fig.suptitle("slope30, control both, 1 s: speed against accuracy (F = fell)")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
