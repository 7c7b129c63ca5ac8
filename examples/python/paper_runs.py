#!/usr/bin/env python3
"""The paper's three runs from Python: the 30-degree slope with alpha0 = 0.006 deg and the
compensator off ("none"), step 1 only ("step1") and both steps ("both"), 3 s each as in the
paper, beside the drifts the paper reports (79 cm, 2.25 cm, 13 um), and two plots: the x-z
paths and the drift against time, written as PNG files to the folder given.

    PYTHONPATH=<prefix>/lib/python3/dist-packages python3 paper_runs.py OUTDIR [--engine E]

--duration shortens the runs (the tests use it); the default is the paper's 3 s.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt

import hopslope

PAPER_DRIFT_M = {"none": 0.79, "step1": 0.0225, "both": 13e-6}  # scenarios/paper.json


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("outdir", help="folder for paths.png and drift.png (created if missing)")
    ap.add_argument("--engine", default="core", help="engine (hopslope.engines(); default core)")
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time per run, s (default 3, the paper's)")
    args = ap.parse_args()

    sc = hopslope.Scenario("slope30").update({"tilt_deg": 0.006, "duration_s": args.duration})
    results = {mode: hopslope.run(sc, args.engine, control=mode, trajectory=True) for mode in PAPER_DRIFT_M}

    print(f"slope 30 deg, alpha0 = 0.006 deg, {args.duration:g} s on {args.engine}")
    print(f"{'control':8} {'drift (m)':>14} {'paper (m)':>10}  status  fell")
    for mode, r in results.items():
        drift = "-" if r.drift_m is None else f"{r.drift_m:14.6g}"
        fell = f"at {r.metrics['fall_time_s']:.3f} s" if r.metrics["fell"] else "no"
        print(f"{mode:8} {drift:>14} {PAPER_DRIFT_M[mode]:10.3g}  {r.status:6}  {fell}")

    os.makedirs(args.outdir, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 4))
    for mode, r in results.items():
        t = r.trajectory
        ax.plot(t["body_x_m"], t["body_z_m"], label=f"{mode} (body)")
    ax.set_xlabel("x (m), uphill +")
    ax.set_ylabel("z (m)")
    ax.set_title(f"x-z paths, {args.engine}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.outdir, "paths.png"), dpi=100)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4))
    for mode, r in results.items():
        t = r.trajectory
        ax.plot(t["t_s"], t["drift_m"], label=mode)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("drift along the slope (m)")
    ax.set_title(f"drift against time, {args.engine}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.outdir, "drift.png"), dpi=100)
    plt.close(fig)
    print(f"plots: {args.outdir}/paths.png, {args.outdir}/drift.png")


if __name__ == "__main__":
    main()
