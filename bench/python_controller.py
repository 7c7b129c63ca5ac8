#!/usr/bin/env python3
"""What a controller written in Python costs (docs/python.md, "Controllers in Python").

On core (200 kHz), best of --repeat runs, each run's own wall time (the metrics' "wall_s",
the loop only):
  1. per call: a Python controller returning (0, 0, 0), called every sample, against the
     same run with the compensator off (control none), on flat ground where neither falls:
     (t_py - t_none) / samples; and the Python step 1 (examples/python/step1_controller.py)
     every sample against the C++ step 1 on slope30, the same way;
  2. at 1 kHz: the Python step 1 with rate_hz = 1000 against the C++ step 1 with
     control_rate_hz = 1000, the ratio of their run times (target <= 1.2).

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_controller.py [--duration S] [--repeat N]
"""
import argparse
import os
import sys

import hopslope

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples", "python"))
from step1_controller import Step1  # noqa: E402


class Zero(hopslope.Controller):
    def command(self, obs):
        return (0.0, 0.0, 0.0)


def best(repeat, fn):
    t = []
    for _ in range(repeat):
        r = fn()
        assert r.status == "ok", r.status_reason
        t.append(r.metrics["wall_s"])
    return min(t), r


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3.0, help="simulated time per run, s (default 3)")
    ap.add_argument("--repeat", type=int, default=5, help="runs per case, the fastest kept (default 5)")
    ap.add_argument("--engine", default="core")
    a = ap.parse_args()
    sc = hopslope.Scenario("slope30").update({"duration_s": a.duration})
    # The call's own cost: on flat ground, upright, the hopper hops in place for the whole
    # run with the compensator off and with a Python controller returning zero (the same
    # trajectory, bit for bit): the difference is the calls.
    flat = hopslope.Scenario("slope30").update({"duration_s": a.duration, "slope_deg": 0.0, "tilt_deg": 0.0})
    e = a.engine

    class Counting(Zero):
        calls = 0

        def command(self, obs):
            Counting.calls += 1
            return (0.0, 0.0, 0.0)

    t_none, r_none = best(a.repeat, lambda: hopslope.run(flat, e, control="none"))
    t_zero, r_zero = best(a.repeat, lambda: hopslope.run(flat, e, controller=Zero()))
    r_count = hopslope.run(flat, e, controller=Counting())
    n = r_none.metrics["steps"]
    assert r_zero.metrics["steps"] == n and r_zero.metrics["drift_m"] == r_none.metrics["drift_m"]
    assert Counting.calls == n, (Counting.calls, n)  # called every sample
    print(f"{e}, {a.duration:g} s at 200 kHz, best of {a.repeat} (run time = the metrics' wall_s)")
    print(f"  flat ground, upright: {n} samples, {Counting.calls} calls of the Python controller")
    print(f"    compensator off (C++)            {t_none:8.4f} s")
    print(f"    Python controller -> (0, 0, 0)   {t_zero:8.4f} s   {1e6 * (t_zero - t_none) / n:6.3f} us/call")

    t_c1, r_c1 = best(a.repeat, lambda: hopslope.run(sc, e, control="step1"))
    t_p1, r_p1 = best(a.repeat, lambda: hopslope.run(sc, e, controller=Step1(sc)))
    n1 = r_c1.metrics["steps"]
    assert r_p1.metrics["steps"] == n1
    print(f"  slope30, alpha0 = 0.006 deg: {n1} samples")
    print(f"    C++ step 1, every sample         {t_c1:8.4f} s")
    print(f"    Python step 1, every sample      {t_p1:8.4f} s   {1e6 * (t_p1 - t_c1) / n1:6.3f} us/call more than the C++ step 1"
          f"   (drift C++ {r_c1.drift_m!r}, Python {r_p1.drift_m!r})")

    sc1k = sc.copy().set("control_rate_hz", 1000.0)

    class Step1k(Step1):
        rate_hz = 1000.0

    t_c1k, r_c1k = best(a.repeat, lambda: hopslope.run(sc1k, e, control="step1"))
    t_p1k, r_p1k = best(a.repeat, lambda: hopslope.run(sc, e, controller=Step1k(sc)))
    calls = int(round(a.duration * 1000))
    print(f"    C++ step 1 at 1 kHz              {t_c1k:8.4f} s")
    print(f"    Python step 1 at 1 kHz           {t_p1k:8.4f} s   ratio {t_p1k / t_c1k:5.3f} (target <= 1.2); "
          f"{1e6 * (t_p1k - t_c1k) / calls:6.2f} us/call over {calls} calls"
          f"   (drift C++ {r_c1k.drift_m!r}, Python {r_p1k.drift_m!r})")


if __name__ == "__main__":
    main()
