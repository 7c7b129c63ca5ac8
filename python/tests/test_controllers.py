"""Controllers written in Python: the paper's step 1 rewritten in Python gives the C++ step 1's
drift on every engine; a controller that raises or returns garbage ends its run with status
controller_error and a message, never a crash; rate, reset, events, telemetry, Ctrl-C."""

import math
import os
import signal
import sys
import threading

import pytest

import hopslope
from conftest import SOURCE_DIR

sys.path.insert(0, os.path.join(SOURCE_DIR, "examples", "python"))
from step1_controller import Step1  # noqa: E402

ENGINES = [e["name"] for e in hopslope.engines()]


@pytest.mark.parametrize("engine", ENGINES)
def test_python_step1_gives_the_cpp_step1_drift(engine):
    # 1 s: the drop, the first stance, its liftoff (the flight planned by eq. 11) and the
    # next touchdown and stance, with alpha0 = 0.5 deg so that step 1 has work to do.
    sc = hopslope.Scenario("slope30").update({"tilt_deg": 0.5, "duration_s": 1.0})
    cpp = hopslope.run(sc, engine, control="step1")
    ctl = Step1(sc)
    py = hopslope.run(sc, engine, controller=ctl)
    assert cpp.status == py.status == "ok", py.status_reason
    assert ctl.flights >= 2  # the start, then a liftoff
    assert abs(py.drift_m - cpp.drift_m) <= 1e-12, (py.drift_m, cpp.drift_m)
    assert py.metrics["hops"] == cpp.metrics["hops"] and py.metrics["hops"] >= 1
    assert py.metrics["controller"] == "python"


class Const(hopslope.Controller):
    def __init__(self, value):
        self.value = value

    def command(self, obs):
        return self.value


SHORT = hopslope.Scenario("slope30").set("duration_s", 0.1)


@pytest.mark.parametrize("value,words", [
    ((1.0, 2.0), "of 2 items"),
    ((1.0, 2.0, 3.0, 4.0), "of 4 items"),
    ((float("nan"), 0.0, 0.0), "nan as fx"),
    ((0.0, float("inf"), 0.0), "inf as fy"),
    ((0.0, 0.0, "1"), "str as fz"),
    ((0.0, None, 0.0), "NoneType as fy"),
    (None, "returned a NoneType"),
    (3.0, "returned a float"),
])
def test_a_bad_result_ends_the_run_with_controller_error(value, words):
    r = hopslope.run(SHORT, "core", controller=Const(value))
    assert r.status == "controller_error"
    assert words in r.status_reason and "command()" in r.status_reason, r.status_reason
    assert r.metrics["status"] == "controller_error" and r.drift_m is None


def test_an_exception_ends_the_run_with_its_message():
    class Raises(hopslope.Controller):
        def command(self, obs):
            if obs.time_s > 0.05:
                raise ZeroDivisionError("no more of this")
            return (0.0, 0.0, 0.0)

    r = hopslope.run(SHORT, "ode", controller=Raises())
    assert r.status == "controller_error"
    assert "ZeroDivisionError: no more of this" in r.status_reason
    assert 0.05 <= r.metrics["status_time_s"] < 0.0501
    # The process goes on: another run works.
    assert hopslope.run(SHORT, "ode", controller=Const((0.0, 0.0, 0.0))).status == "ok"


def test_numbers_of_any_kind_and_a_list_are_taken():
    np = pytest.importorskip("numpy")
    for value in ([0, 0, 0], (0.0, 0.0, 0.0), np.zeros(3), (np.float64(0.0), 0, 0.0)):
        r = hopslope.run(SHORT, "core", controller=Const(value))
        assert r.status == "ok", (value, r.status_reason)
    # A zero force is the uncontrolled run, bit for bit.
    ref = hopslope.run(SHORT, "core", control="none")
    r = hopslope.run(SHORT, "core", controller=Const((0.0, 0.0, 0.0)))
    assert r.metrics["drift_m"] == ref.metrics["drift_m"] and r.metrics["steps"] == ref.metrics["steps"]


def test_rate_reset_events_telemetry_and_settings():
    class Counting(hopslope.Controller):
        rate_hz = 1000.0
        name = "counting"

        def __init__(self):
            self.calls = 0
            self.resets = 0
            self.events = []

        def reset(self):
            self.resets += 1
            self.calls = 0

        def on_event(self, event):
            self.events.append(event)

        def command(self, obs):
            self.calls += 1
            assert isinstance(obs.stance, bool) and len(obs.state) == 12
            assert obs.body_pos_m == obs.state[0:3] and obs.foot_vel_m_s == obs.state[9:12]
            return (0.0, 0.0, 0.0)

        def telemetry(self):
            return {"calls": self.calls, "half": 0.5}

        def settings(self):
            return {"gain": 2.5}

    c = Counting()
    sc = hopslope.Scenario("slope30").set("duration_s", 0.5)
    r = hopslope.run(sc, "core", controller=c)
    assert r.status == "ok"
    assert c.resets == 1
    assert abs(c.calls - 500) <= 1  # 1 kHz for 0.5 s
    kinds = [e.kind for e in c.events]
    assert kinds[:2] == ["touchdown", "loaded"] and "liftoff" in kinds
    assert all(isinstance(e.time_s, float) for e in c.events)
    assert abs(c.events[0].time_s - r.metrics["first_touchdown_s"]) < 1.5e-3  # seen at the next tick
    assert r.metrics["controller"] == "counting"
    assert r.metrics["controller_telemetry"]["counting"] == {"calls": c.calls, "half": 0.5}
    assert r.metrics["controller_settings"]["counting.gain"]["value"] == "2.5"
    hopslope.run(sc, "core", controller=c)
    assert c.resets == 2


def test_an_observation_kept_after_the_run_stays_valid():
    class Keeps(hopslope.Controller):
        def command(self, obs):
            self.obs = obs
            return (0.0, 0.0, 0.0)

    k = Keeps()
    hopslope.run(SHORT, "core", controller=k)
    assert 0.099 < k.obs.time_s <= 0.1 and len(k.obs.state) == 12  # the last one seen


def test_wrong_controller_types_are_typeerrors():
    with pytest.raises(TypeError, match="^controller: "):
        hopslope.run(SHORT, "core", controller=object())

    class BadRate(hopslope.Controller):
        rate_hz = "fast"

        def command(self, obs):
            return (0.0, 0.0, 0.0)

    with pytest.raises(TypeError, match="rate_hz"):
        hopslope.run(SHORT, "core", controller=BadRate())

    class NegativeRate(BadRate):
        rate_hz = -1.0

    with pytest.raises(ValueError, match="rate_hz"):
        hopslope.run(SHORT, "core", controller=NegativeRate())


def test_ctrl_c_during_a_python_controller_run():
    before = signal.getsignal(signal.SIGINT)
    # Flat ground, upright: the uncontrolled hopper hops in place for the whole 100 s.
    sc = hopslope.Scenario().update({"slope_deg": 0.0, "tilt_deg": 0.0, "duration_s": 100.0})
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        r = hopslope.run(sc, "core", controller=Const((0.0, 0.0, 0.0)))
    finally:
        timer.cancel()
    assert r.status == "interrupted"
    assert r.metrics["sim_time_s"] < 100.0
    assert signal.getsignal(signal.SIGINT) is before


def test_a_controller_by_name_is_the_clis():
    from conftest import assert_same_bits, cli, cli_json, without
    sc = hopslope.Scenario("slope30").set("duration_s", 0.4)
    for name in [c["name"] for c in hopslope.controllers()]:
        r = hopslope.run(sc, "ode", controller=name, control="both")
        ref = cli_json("run", "--json", "--engine", "ode", "--controller", name, "--control", "both", "--set", "duration_s=0.4")
        assert_same_bits(without(r.metrics, hopslope.TIMING_KEYS), without(ref, hopslope.TIMING_KEYS))
    with pytest.raises(ValueError, match="^controller: ") as e:
        hopslope.run(sc, controller="no_such_controller")
    p = cli("run", "--controller", "no_such_controller", check=False)
    assert p.returncode == 2 and p.stderr.strip().endswith(str(e.value))
