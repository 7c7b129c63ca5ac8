#!/usr/bin/env python3
"""A sweep into NumPy: the initial leg tilt alpha0 against the compensator mode on the
30-degree slope, run by hopslope's sweep (the command line's own code: the same records,
byte for byte, as `hopslope sweep`), its results read as NumPy arrays and summarised.

    PYTHONPATH=<prefix>/lib/python3/dist-packages python3 sweep_numpy.py [--out DIR]

--duration and --tilts shorten it (the tests use them); the default is 3 s per run over
alpha0 = 0.003 ... 1 deg.
"""
import argparse
import json
import os
import tempfile

import numpy as np

import hopslope


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engines", default="core", help="comma-separated engines (default core)")
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time per run, s (default 3)")
    ap.add_argument("--tilts", default="0.003,0.006,0.012,0.1,1", help="alpha0 values, deg")
    ap.add_argument("--out", help="keep the sweep folder here (default: a temporary folder, removed)")
    args = ap.parse_args()

    tilts = [float(t) for t in args.tilts.split(",")]
    spec = {
        "name": "tilt_vs_control",
        "question": "How does the drift grow with alpha0 under each compensator mode?",
        "scenario": "slope30",
        "set": {"duration_s": args.duration},
        "axes": [{"key": "control", "values": ["none", "step1", "both"]},
                 {"key": "tilt_deg", "values": tilts}],
    }
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "spec.json")
        with open(path, "w") as f:
            json.dump(spec, f)
        res = hopslope.sweep(path, engines=args.engines.split(","), out=args.out)

    c = res.columns  # results.csv as arrays: one per column
    drift = c["drift_m"]  # NaN where a run did not end healthy (no drift reported)
    print(f"{len(res)} cases; columns: {', '.join(list(c)[:8])}, ...")
    print(f"{'engine':8} {'control':8} " + " ".join(f"{t:>11g}" for t in tilts) + "   (|drift| in m, by alpha0 in deg)")
    for engine in np.unique(c["engine"]):
        for mode in ("none", "step1", "both"):
            sel = (c["engine"] == engine) & (c["control"] == mode)
            order = np.argsort(c["tilt_deg"][sel])
            row = np.abs(drift[sel][order])
            print(f"{engine:8} {mode:8} " + " ".join(f"{v:11.3g}" for v in row))
    both = np.abs(drift[c["control"] == "both"])
    none = np.abs(drift[c["control"] == "none"])
    print(f"median |drift|: none {np.nanmedian(none):.3g} m, both {np.nanmedian(both):.3g} m")
    if res.folder:
        print(f"sweep folder: {res.folder}")


if __name__ == "__main__":
    main()
