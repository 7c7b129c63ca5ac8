#!/usr/bin/env python3
"""The plot of `hopslope tolerance`: per engine x control mode, the fall probability of
each evaluated level with its Wilson interval against the level, the held-out block at the
limit, the criterion as a line and the limit marked.

    tolerance_plot.py tolerance.json out.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    src, dst = sys.argv[1], sys.argv[2]
    j = json.load(open(src))
    res = j["results"]
    n = max(1, len(res))
    cols = min(2, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(6.0 * cols, 3.6 * rows), squeeze=False)
    crit = j["criterion_p"]
    for i, r in enumerate(res):
        ax = axes[i // cols][i % cols]
        lv = sorted(r["levels"], key=lambda l: l["level"])
        xs = [l["level"] for l in lv]
        ps = [l["p"] for l in lv]
        lo = [l["p"] - l["lo"] for l in lv]
        hi = [l["hi"] - l["p"] for l in lv]
        if j["deterministic"]:  # one run per level: held (0) or fell (1), no interval
            ax.plot(xs, ps, "o", label="one run per level (deterministic): 0 held, 1 fell")
        else:
            ax.errorbar(xs, ps, yerr=[lo, hi], fmt="o", capsize=3, label="search (Wilson %g %%)" % (100 * j["confidence"]))
        if "validation" in r:
            v = r["validation"]
            ax.errorbar([r["limit"]], [v["p"]], yerr=[[v["p"] - v["lo"]], [v["hi"] - v["p"]]], fmt="s", color="C2",
                        capsize=3, label="held-out seeds %d-%d" % tuple(v["seeds"]))
        if not j["deterministic"]:
            ax.axhline(crit, color="C3", lw=1, ls="--", label="criterion %s" % j["criterion"])
        if r["limit"] is not None:
            ax.axvline(r["limit"], color="k", lw=1, label="limit %g" % r["limit"])
        if j["scale"] == "log":
            ax.set_xscale("log")
        ax.set_ylim(-0.02, 1.02)
        ax.set_xlabel(j["knob"])
        ax.set_ylabel("fall probability")
        ax.set_title("%s %s: %s" % (r["engine"], r["control"], r["status"]))
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(alpha=0.3)
    for k in range(len(res), rows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.suptitle("hopslope tolerance %s (%s)" % (j["knob"], j["scenario"]))
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    main()
