"""The Python bindings against the command line: the same metrics bit for bit on every
engine, the same messages for bad input, the same sweep records byte for byte, Ctrl-C."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import hopslope
from conftest import assert_same_bits, bits, cli, cli_json, without

ENGINES = [e["name"] for e in hopslope.engines()]

# Short runs through the first touchdown (0.348 s) into the first stance and flight, with
# the full compensator and a non-default float given as a Python float.
SETS = {"duration_s": 0.45, "tilt_deg": 0.75}


def cli_sets(sets):
    out = []
    for k, v in sets.items():
        out += ["--set", f"{k}={v!r}" if isinstance(v, float) else f"{k}={v}"]
    return out


def test_the_four_engines_are_built():
    assert {"core", "ode", "bullet", "mujoco"} <= set(ENGINES)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("control", ["none", "both"])
def test_run_metrics_are_the_clis_bit_for_bit(engine, control):
    r = hopslope.run(hopslope.Scenario("slope30", SETS), engine, control=control)
    ref = cli_json("run", "--json", "--engine", engine, "--control", control, *cli_sets(SETS))
    # Exactly the JSON's keys, in its order; every value but the timings bit for bit.
    assert list(r.metrics.keys()) == list(ref.keys())
    assert_same_bits(without(r.metrics, hopslope.TIMING_KEYS), without(ref, hopslope.TIMING_KEYS))
    assert r.status == ref["status"] == "ok"
    assert r.metrics["engine"] == engine and r.metrics["control"] == control
    assert r.settings == {k: v["value"] for k, v in ref["engine_settings"].items()}
    assert isinstance(r.drift_m, float) and bits(r.drift_m) == bits(ref["drift_m"])


def test_run_takes_a_scenario_file_and_an_engine_setting(tmp_path):
    f = tmp_path / "s.json"
    f.write_text('{"name": "mine", "params": {"duration_s": 0.4, "slope_deg": 20, "tilt_deg": 0.5}}')
    sc = hopslope.Scenario(f).set("ode.erp", 0.5)
    r = hopslope.run(sc, "ode", control="step1")
    ref = cli_json("run", "--json", "--engine", "ode", "--control", "step1", "--scenario", str(f), "--set", "ode.erp=0.5")
    assert_same_bits(without(r.metrics, hopslope.TIMING_KEYS), without(ref, hopslope.TIMING_KEYS))
    assert r.settings["ode.erp"] == "0.5"


def test_trajectory_is_the_csv_of_the_cli(tmp_path):
    sets = {"duration_s": 0.4, "decimation": 50}
    r = hopslope.run(hopslope.Scenario("slope30", sets), "core", control="both", trajectory=True)
    out = tmp_path / "run"
    cli("run", "--engine", "core", "--control", "both", *cli_sets(sets), "--out", str(out), "--no-plots")
    lines = [l for l in (out / "trajectory.csv").read_text().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    assert list(r.trajectory.keys()) == header == list(hopslope.TRAJECTORY_UNITS.keys())
    table = np.array([[float(x) for x in row.split(",")] for row in lines[1:]])
    for i, name in enumerate(header):
        a = r.trajectory[name]
        assert a.dtype == np.float64 and a.shape == (len(lines) - 1,)
        assert a.tobytes() == table[:, i].tobytes(), name
    assert r.trajectory["stance"].max() == 1.0  # the run reaches a stance


def cli_error(*args):
    p = cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("hopslope: bad input: ")
    return line[len("hopslope: bad input: "):]


@pytest.mark.parametrize("key,value,cli_value", [
    ("body_mass_kg", 2000.0, "2000.0"),
    ("tilt_deg", float("nan"), "nan"),
    ("no_such_key", 1, "1"),
    ("control", "sideways", "sideways"),
    ("decimation", 0, "0"),
])
def test_bad_values_raise_valueerror_with_the_clis_message(key, value, cli_value):
    sc = hopslope.Scenario("slope30")
    before = sc.params
    with pytest.raises(ValueError) as e:
        sc.set(key, value)
    assert isinstance(e.value, hopslope.ParamError)
    assert e.value.key == key
    assert str(e.value) == cli_error("run", "--set", f"{key}={cli_value}")
    assert sc.params == before  # nothing changed


def test_bad_input_names_the_thing():
    with pytest.raises(ValueError, match="^scenario: "):
        hopslope.Scenario("no_such_scenario")
    with pytest.raises(ValueError, match="^engine: ") as e:
        hopslope.run("slope30", "no_such_engine")
    assert str(e.value) == cli_error("run", "--engine", "no_such_engine")
    with pytest.raises(ValueError, match="^control: "):
        hopslope.run("slope30", control="sideways")
    # A setting of an engine that is not in the run would be ignored: refused, as on the CLI.
    with pytest.raises(ValueError, match="^ode.erp: ") as e:
        hopslope.run(hopslope.Scenario().set("ode.erp", 0.5), "core")
    assert str(e.value) == cli_error("run", "--engine", "core", "--set", "ode.erp=0.5")
    # An engine setting is checked by the engine of the run, as on the CLI.
    with pytest.raises(ValueError, match="^ode.no_such_setting: ") as e:
        hopslope.run(hopslope.Scenario().set("ode.no_such_setting", 1), "ode")
    assert str(e.value) == cli_error("run", "--engine", "ode", "--set", "ode.no_such_setting=1")
    # More than 1e8 samples needs yes=True, as --yes.
    with pytest.raises(ValueError, match="^duration_s: ") as e:
        hopslope.run(hopslope.Scenario().set("duration_s", 1000.0))
    assert str(e.value) == cli_error("run", "--set", "duration_s=1000.0")
    # Values that need one another are set together.
    sc = hopslope.Scenario()
    with pytest.raises(ValueError, match="mu_kinetic"):
        sc.set("mu_kinetic", 0.8)
    sc.update({"mu_static": 0.9, "mu_kinetic": 0.8})
    assert sc.get("mu_kinetic") == "0.8"


def test_wrong_types_raise_typeerror_naming_the_thing():
    sc = hopslope.Scenario()
    with pytest.raises(TypeError, match="^tilt_deg: "):
        sc.set("tilt_deg", [1.0])
    with pytest.raises(TypeError, match="key"):
        sc.set(3, 1.0)
    with pytest.raises(TypeError, match="^engine: "):
        hopslope.run(sc, 3)
    with pytest.raises(TypeError, match="^scenario: "):
        hopslope.run(42)
    with pytest.raises(TypeError, match="^tilts_deg: "):
        hopslope.compare(tilts_deg=["x"])


def test_sweep_records_are_the_clis_byte_for_byte(tmp_path):
    spec = tmp_path / "tiny.json"
    spec.write_text("""{
      "name": "tiny", "question": "the bindings' sweep equals the command line's",
      "scenario": "slope30", "set": {"duration_s": 0.4},
      "axes": [{"key": "control", "values": ["none", "both"]}, {"key": "tilt_deg", "values": [0.006, 1]}]
    }""")
    a, b = tmp_path / "cli", tmp_path / "py"
    cli("sweep", str(spec), "--engines", "core,ode", "--out", str(a), "--no-plots", "--jobs", "2")
    res = hopslope.sweep(spec, engines=["core", "ode"], out=b, jobs=2)
    for name in ("results/results.jsonl", "results/results.csv"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    # The records log: the same lines (their order is the order cases finished).
    rec = "records-1-of-1.jsonl"
    assert sorted((a / rec).read_bytes().splitlines()) == sorted((b / rec).read_bytes().splitlines())
    assert len(res) == 8 and res.folder == str(b)
    assert res.columns["drift_m"].dtype == np.float64 and res.columns["drift_m"].shape == (8,)
    assert list(res.columns["engine"]) == ["core"] * 4 + ["ode"] * 4
    # Without out=: a temporary folder, removed; the same records.
    tmp = hopslope.sweep(spec, engines=["core", "ode"])
    assert tmp.folder is None and tmp.records == res.records


def test_compare_is_the_clis(tmp_path):
    sets = {"duration_s": 0.4}
    got = hopslope.compare(hopslope.Scenario("slope30", sets), engines=["core", "ode"], tilts_deg=[0.006, 1.0],
                           out=tmp_path / "cmp")
    assert (tmp_path / "cmp" / "runs.json").is_file() and (tmp_path / "cmp" / "summary.csv").is_file()
    ref = cli_json("compare", "--json", "--engines", "core,ode", "--tilts", "0.006,1", *cli_sets(sets))
    assert len(got) == len(ref)
    for g, r in zip(got, ref):
        assert_same_bits(without(g, hopslope.TIMING_KEYS), without(r, hopslope.TIMING_KEYS))


def test_conformance_is_the_clis():
    checks = ["FreeFlightCentreOfMassOnTheParabola", "ReportsItsSettings"]
    got = hopslope.conformance("ode", checks=checks)
    args = ["conformance", "--json", "--engine", "ode"]
    for c in checks:
        args += ["--check", c]
    assert_same_bits(got, cli_json(*args))
    assert got["passed"] is True and [c["name"] for c in got["checks"]] == checks
    with pytest.raises(ValueError, match="^--check: unknown check"):
        hopslope.conformance("ode", checks=["nope"])


def test_params_and_engines_list_what_the_cli_lists():
    keys = [p["key"] for p in hopslope.params()]
    assert "tilt_deg" in keys and "ode.erp" in keys
    row = next(p for p in hopslope.params() if p["key"] == "body_mass_kg")
    assert row["unit"] == "kg" and row["value"] == "0.095" and row["range"] == "in [1e-04, 1000] kg"
    text = cli("params").stdout
    for p in hopslope.params():
        assert p["key"] in text
    assert [e["name"] for e in hopslope.engines()] == [l.split()[0] for l in cli("engines").stdout.splitlines()]
    assert "slope30" in hopslope.scenarios()


def test_ctrl_c_ends_a_long_run_with_status_interrupted():
    """SIGINT from a timer thread during a run of 1000 s (2e8 samples, minutes): the run
    stops within the polling interval with status interrupted, no KeyboardInterrupt, and
    Python's own SIGINT handler is back afterwards. The timer thread itself can only run
    because the run released the GIL."""
    before = signal.getsignal(signal.SIGINT)
    sc = hopslope.Scenario().set("duration_s", 1000.0)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    try:
        r = hopslope.run(sc, "core", control="both", yes=True)
    finally:
        timer.cancel()
    wall = time.monotonic() - t0
    assert r.status == "interrupted"
    assert r.metrics["status"] == "interrupted"
    assert r.drift_m is None  # no drift reported for a run that did not end
    assert 0.4 < wall < 60
    assert r.metrics["sim_time_s"] < 1000.0
    assert signal.getsignal(signal.SIGINT) is before
    # And the handler is Python's again: a SIGINT now is a KeyboardInterrupt.
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1.0)


def test_a_run_in_a_thread_lets_other_threads_run():
    """The GIL is released during a run: a Python thread keeps counting meanwhile."""
    stop = threading.Event()
    ticks = []

    def count():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        hopslope.run(hopslope.Scenario().set("duration_s", 2.0), "core", control="both")
    finally:
        stop.set()
        t.join()
    assert len(ticks) > 20
