"""load_plugin(): an engine plugin (the example core_plugin built in the tree) loaded into
the process, then run as the command line runs it. (Last of the files: the engines it adds
stay loaded for the rest of the process.)"""

import os

import pytest

import hopslope
from conftest import assert_same_bits, cli_json, without

PLUGIN = os.environ.get("HOPSLOPE_TEST_PLUGIN", "")


def test_bad_plugins_are_valueerrors(tmp_path):
    with pytest.raises(ValueError, match="^--plugin: "):
        hopslope.load_plugin(str(tmp_path / "missing.so"))
    junk = tmp_path / "junk.so"
    junk.write_text("not a shared library")
    with pytest.raises(ValueError, match="^--plugin: "):
        hopslope.load_plugin(str(junk))
    with pytest.raises(TypeError, match="^load_plugin: path"):
        hopslope.load_plugin(3)


def test_a_plugin_engine_runs_as_on_the_cli():
    if not PLUGIN:
        pytest.skip("HOPSLOPE_TEST_PLUGIN is not set (ctest sets it)")
    # By its bare name: found in the build's lib/hopslope/plugins, as the binary finds it.
    assert hopslope.load_plugin("core_plugin") == "core_plugin"
    row = next(e for e in hopslope.engines() if e["name"] == "core_plugin")
    assert os.path.samefile(row["origin"], PLUGIN)
    sc = hopslope.Scenario("slope30").set("duration_s", 0.4)
    r = hopslope.run(sc, "core_plugin", control="both")
    ref = cli_json("run", "--json", "--plugin", PLUGIN, "--engine", "core_plugin", "--control", "both",
                   "--set", "duration_s=0.4")
    assert_same_bits(without(r.metrics, hopslope.TIMING_KEYS), without(ref, hopslope.TIMING_KEYS))
    with pytest.raises(ValueError, match="^--plugin: "):
        hopslope.load_plugin(PLUGIN)  # its engine name is taken now


CONTROLLER_PLUGIN = os.environ.get("HOPSLOPE_TEST_CONTROLLER_PLUGIN", "")


def test_a_plugin_controller_runs_as_on_the_cli():
    if not CONTROLLER_PLUGIN:
        pytest.skip("HOPSLOPE_TEST_CONTROLLER_PLUGIN is not set (ctest sets it)")
    # A plugin that provides a controller only: it names no engine, and its controller is
    # listed and runs, with the metrics the command line gives.
    assert hopslope.load_plugin(CONTROLLER_PLUGIN) == ""
    row = next(c for c in hopslope.controllers() if c["name"] == "leg_hold")
    assert os.path.samefile(row["origin"], CONTROLLER_PLUGIN)
    sc = hopslope.Scenario("slope30").set("duration_s", 0.4)
    r = hopslope.run(sc, "core", controller="leg_hold")
    ref = cli_json("run", "--json", "--plugin", CONTROLLER_PLUGIN, "--engine", "core", "--controller", "leg_hold",
                   "--set", "duration_s=0.4")
    assert r.metrics["controller"] == "leg_hold"
    assert_same_bits(without(r.metrics, hopslope.TIMING_KEYS), without(ref, hopslope.TIMING_KEYS))
