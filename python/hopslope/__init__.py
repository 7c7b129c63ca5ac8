"""hopslope from Python: the slope-hopping spring-mass robot on the paper's own model
(engine ``core``) and on Bullet, ODE and MuJoCo, with the paper's compensator.

Every function calls the code the command line runs, so numbers, messages and files are
the command line's: ``run`` is ``hopslope run --json``, ``compare`` is ``hopslope compare
--json``, ``sweep`` is ``hopslope sweep`` and ``conformance`` is ``hopslope conformance
--json``. Bad input raises ``ValueError`` (``hopslope.ParamError``, whose message is the
command line's ``<parameter>: <why>`` and whose ``.key`` names the parameter) or
``TypeError`` (a value of the wrong Python type). Runs release the GIL; Ctrl-C during a
run ends it with status ``interrupted`` (``run``) or raises ``KeyboardInterrupt`` (the
commands, which publish nothing then, as the command line). docs/python.md has it all.
"""

import collections as _collections
import csv as _csv
import json as _json
import numbers as _numbers
import os as _os
import shutil as _shutil
import tempfile as _tempfile
import warnings as _warnings

import numpy as _np

from . import _hopslope as _ext

ParamError = _ext.ParamError
OutputError = _ext.OutputError
Observation = _ext.Observation
leg_atan2 = _ext.leg_atan2  # hopslope's atan2(y, x): the leg angle as every engine and controller computes it

__all__ = [
    "ParamError", "OutputError", "Scenario", "Result", "SweepResult", "TRAJECTORY_UNITS", "Controller", "HopEvent",
    "params", "engines", "controllers", "scenarios", "load_plugin", "run", "compare", "sweep", "conformance",
    "leg_atan2", "Observation",
]

# The trajectory's arrays (Result.trajectory), named and ordered like the columns of the
# command line's trajectory.csv, with their units. Angles are in degrees, as in the CSV.
TRAJECTORY_UNITS = {
    "t_s": "s",                 # time
    "body_x_m": "m",            # body position, world x (uphill is +x for a planar slope)
    "body_z_m": "m",            # body position, world z (up)
    "foot_x_m": "m",
    "foot_z_m": "m",
    "body_vx_m_s": "m/s",       # body velocity
    "body_vz_m_s": "m/s",
    "leg_angle_deg": "deg",     # leg angle alpha from vertical, + = body uphill
    "stance": "1",              # 1 in stance, 0 in flight
    "force_x_N": "N",           # actuator force on the body (its opposite acts on the foot)
    "force_z_N": "N",
    "normal_force_N": "N",      # ground normal force on the foot
    "drift_m": "m",             # body displacement along the fall line's heading since the first sample
    "body_y_m": "m",
    "foot_y_m": "m",
    "body_vy_m_s": "m/s",
    "force_y_N": "N",
    "drift_across_m": "m",      # body displacement across the fall line
}

# The timings of a run's JSON: the only keys that differ between two runs of the same inputs.
TIMING_KEYS = ("wall_s", "steps_per_s")


def _plugin_dir():
    here = _os.path.dirname(_os.path.abspath(__file__))
    parent = _os.path.dirname(here)
    if _os.path.basename(parent) in ("dist-packages", "site-packages"):
        # installed: <prefix>/lib/python3/dist-packages/hopslope -> <prefix>/lib/hopslope/plugins
        return _os.path.normpath(_os.path.join(parent, "..", "..", "hopslope", "plugins"))
    # the build tree: <build>/python/hopslope -> <build>/lib/hopslope/plugins
    return _os.path.normpath(_os.path.join(parent, "..", "lib", "hopslope", "plugins"))


_ext.set_install_plugin_dir(_plugin_dir())


def _check_str(what, value):
    if not isinstance(value, str):
        raise TypeError(f"{what}: must be a str (got {type(value).__name__})")
    return value


def _str_list(what, values):
    if values is None:
        return []
    if isinstance(values, str):
        values = values.split(",")
    try:
        values = list(values)
    except TypeError:
        raise TypeError(f"{what}: must be a list of str (got {type(values).__name__})") from None
    for v in values:
        _check_str(what, v)
    return values


def _number_list(what, values):
    if values is None:
        return []
    try:
        values = list(values)
    except TypeError:
        raise TypeError(f"{what}: must be a list of numbers (got {type(values).__name__})") from None
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, _numbers.Real):
            raise TypeError(f"{what}: must be a list of numbers (got {type(v).__name__})")
        out.append(float(v))
    return out


def _path(what, value):
    if isinstance(value, _os.PathLike):
        value = _os.fspath(value)
    return _check_str(what, value)


def _int(what, value):
    if isinstance(value, bool) or not isinstance(value, _numbers.Integral):
        raise TypeError(f"{what}: must be an int (got {type(value).__name__})")
    return int(value)


def _value_text(key, value):
    """A Python value as the command line's --set text (a float: its shortest round-trip repr)."""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, _numbers.Integral):
        return str(int(value))
    if isinstance(value, _numbers.Real):
        return repr(float(value))
    if isinstance(value, str):
        return value
    raise TypeError(f"{key}: a value must be a number or a str (got {type(value).__name__})")


class Scenario:
    """A scenario: a built-in name (``hopslope.scenarios()``) or a scenario .json file, then
    overrides. Every override is checked at once, with the command line's messages: an
    unknown key, a value that does not parse or is out of range raises ``ValueError``
    naming the parameter (and leaves the scenario as it was); a value of another type than
    a number or a str raises ``TypeError``."""

    def __init__(self, name_or_path="slope30", sets=None):
        self._sets = []
        self._source = _path("scenario", name_or_path)
        self._sc = _ext._Scenario(self._source)
        if sets is not None:
            self.update(sets)

    def _apply(self, sc, key, value):
        _check_str("Scenario.set: key", key)
        if isinstance(value, _numbers.Real) and not isinstance(value, (bool, _numbers.Integral)):
            # A float as it is (no text in between); keys that take no number get its text.
            if not sc.set_number(key, float(value)):
                sc.set_text(key, repr(float(value)))
        else:
            sc.set_text(key, _value_text(key, value))
        return f"{key}={_value_text(key, value)}"

    def set(self, key, value):
        """Sets one parameter (``hopslope.params()`` lists them; engine settings are
        ``"<engine>.<key>"``) and validates the scenario. Returns the scenario."""
        sc = self._sc.copy()
        text = self._apply(sc, key, value)
        sc.validate()
        self._sc = sc
        self._sets.append(text)
        return self

    def update(self, mapping):
        """Sets several parameters, then validates once (for values that are valid only
        together). Returns the scenario."""
        if not hasattr(mapping, "items"):
            raise TypeError(f"Scenario.update: needs a mapping of key to value (got {type(mapping).__name__})")
        sc = self._sc.copy()
        texts = [self._apply(sc, k, v) for k, v in mapping.items()]
        sc.validate()
        self._sc = sc
        self._sets.extend(texts)
        return self

    def get(self, key):
        """A parameter's value as text (numbers with full round-trip precision)."""
        return self._sc.get(_check_str("Scenario.get: key", key))

    def copy(self):
        c = Scenario.__new__(Scenario)
        c._source, c._sc, c._sets = self._source, self._sc.copy(), list(self._sets)
        return c

    @property
    def params(self):
        """Every parameter as the run's JSON has it under "params"."""
        return self._sc.params()

    @property
    def source(self):
        """The built-in name or file it was made from."""
        return self._source

    @property
    def overrides(self):
        """The overrides applied, as the command line's ``--set key=value`` texts."""
        return list(self._sets)

    def __repr__(self):
        return f"hopslope.Scenario({self._source!r}, overrides={self._sets!r})"


def _scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, (str, _os.PathLike)):
        return Scenario(scenario)
    raise TypeError(f"scenario: must be a hopslope.Scenario or a scenario name or path (got {type(scenario).__name__})")


class Result:
    """One run. ``metrics``: the dict of ``hopslope run --json`` (the same keys, the same
    values bit for bit, "wall_s" and "steps_per_s" being the timings); ``status``: "ok",
    "diverged", "engine_error", "interrupted" or "controller_error" (for a status other than "ok" the metrics
    stop at the last healthy sample and no drift is reported; ``status_reason`` says why);
    ``settings``: every engine setting the run used, key -> value text (``setting_notes``:
    their notes); ``trajectory``: with ``run(..., trajectory=True)``, one NumPy array per
    column of trajectory.csv (``TRAJECTORY_UNITS``), every ``decimation``-th sample."""

    def __init__(self, raw, engine, scenario):
        self.metrics = raw["metrics"]
        self.status = raw["status"]
        self.status_reason = raw["status_reason"]
        self.settings = raw["settings"]
        self.setting_notes = raw["setting_notes"]
        self.trajectory = raw["trajectory"]
        self.engine = engine
        self.scenario = scenario

    @property
    def ok(self):
        return self.status == "ok"

    @property
    def drift_m(self):
        """The drift along the slope (m), or None when the run did not end healthy."""
        return self.metrics.get("drift_m")

    def __repr__(self):
        return f"<hopslope.Result engine={self.engine!r} status={self.status!r} drift_m={self.drift_m!r}>"


# A hop-cycle event as Controller.on_event() gets it: `kind` is "touchdown" (a contact began),
# "loaded" (it has lasted the bounce time: a stance), "liftoff" (a stance ended), "bounce" (a
# contact ended before the bounce time) or "fall"; `time_s` the time of the observation.
HopEvent = _collections.namedtuple("HopEvent", ["kind", "time_s"])


class Controller:
    """A controller written in Python: subclass it and give it to run(..., controller=obj).

    The run calls ``command(obs)`` at the controller's rate (``rate_hz``, Hz; 0, the
    default: every sample; in between the last force is held) and applies what it returns:
    3 numbers (fx, fy, fz), the force on the body in N (its opposite acts on the foot: the
    actuator pair); a planar scenario moves in x-z, so return fy = 0 there. ``obs`` is a
    hopslope.Observation: ``time_s`` (s), ``stance`` (the contact flag, bool), ``state`` (the
    12-tuple body x, y, z, body vx, vy, vz, foot x, y, z, foot vx, vy, vz in m and m/s),
    ``body_pos_m``, ``body_vel_m_s``, ``foot_pos_m``, ``foot_vel_m_s`` (3-tuples), the same
    object at every call, updated in place (copy what you keep: ``obs.state``).

    Optional: ``reset()``, called once before the first command() of each run;
    ``on_event(event)``, called before command() with a HopEvent when the hop cycle (the
    world's, as the metrics count hops) sees one at that tick; ``telemetry()`` -> dict of name
    -> number and ``settings()`` -> dict of key -> value, read after the run and written into
    its JSON under ``name`` (``controller_telemetry``, ``controller_settings``).

    An exception raised in any of them, or a result that is not 3 finite numbers, ends the
    run with status "controller_error" and the message (the metrics stop at the last
    healthy sample); it never crashes the process. The GIL is taken only around each call.
    """

    rate_hz = 0.0
    name = "python"

    def reset(self):
        pass

    def on_event(self, event):
        pass

    def command(self, obs):
        raise NotImplementedError(f"{type(self).__name__}.command(obs) is not written")

    def telemetry(self):
        return {}

    def settings(self):
        return {}


def scenarios():
    """The names of the built-in scenarios."""
    return list(_ext.builtin_scenarios())


def params(scenario="slope30"):
    """Every parameter (key, unit, value in `scenario` as text, range, meaning), then every
    engine setting (value: its default), as ``hopslope params`` lists them."""
    return _ext.params(_scenario(scenario)._sc)


def engines():
    """The engines: built in, then those of load_plugin() (name, description, three_d,
    origin, settings)."""
    return _ext.engines()


def load_plugin(path):
    """Loads an engine plugin (a path with a '/', or a bare name looked up as
    libhopslope_<name>.so in $HOPSLOPE_PLUGIN_PATH, then the install's plugin folder), as
    ``--plugin`` does. Returns the engine's name; raises ValueError for a bad plugin."""
    return _ext.load_plugin(_path("load_plugin: path", path))


def controllers():
    """The controllers a scenario's ``controller`` key (or run(controller=NAME)) may name:
    built in, then those of plugins (name, description, origin, settings: their option
    table, "<controller>.<key>"), as ``hopslope controllers`` lists them."""
    return _ext.controllers()


def run(scenario="slope30", engine="core", *, control=None, controller=None, trajectory=False, yes=False):
    """Runs `scenario` (a Scenario, or a built-in name or file) on `engine`, as ``hopslope
    run --json --engine ENGINE [--control CONTROL]`` does, and returns a Result. `control`:
    the paper compensator's mode (none | step1 | damping | both; default the scenario's);
    `controller`: a hopslope.Controller object (a controller written in Python, used instead
    of the scenario's), or the name of a controller (hopslope.controllers(), as the
    scenario key ``controller``); `trajectory`: also keep the trajectory; `yes`: allow more
    than 1e8 samples. The GIL is released while it runs (a Python controller takes it only
    for its calls); Ctrl-C ends the run with status "interrupted"."""
    sc = _scenario(scenario)
    _check_str("engine", engine)
    if control is not None:
        _check_str("control", control)
    if not isinstance(trajectory, bool):
        raise TypeError(f"trajectory: must be a bool (got {type(trajectory).__name__})")
    obj = None
    if isinstance(controller, str):
        sc = sc.copy().set("controller", controller)
    elif isinstance(controller, Controller):
        obj = controller
    elif controller is not None:
        raise TypeError("controller: must be a hopslope.Controller (subclass it) or a controller's name "
                        f"(got {type(controller).__name__})")
    raw = _ext.run(sc._sc, engine, control or "", trajectory, bool(yes), obj)
    return Result(raw, engine, sc)


def _finish(rc, what):
    if rc >= 128:
        raise KeyboardInterrupt(f"{what}: interrupted")
    if rc != 0:
        _warnings.warn(f"{what}: exit status {rc} (see the messages above)", RuntimeWarning, stacklevel=3)


def compare(scenario="slope30", *, engines=None, tilts_deg=None, jobs=0, out=None, yes=False):
    """``hopslope compare --json``: every engine x {none, step1, both} on `scenario`, plus
    each engine's no-control drift over alpha0 (`tilts_deg`, deg). Returns the list the
    command prints (each run's JSON with its "label"). `out`: also publish the result
    folder there, without plots (`hopslope plot OUT` draws them); `jobs`: parallel runs
    (0 = every core)."""
    sc = _scenario(scenario)
    rc, text = _ext.compare(sc.source, sc.overrides, _str_list("engines", engines),
                            _number_list("tilts_deg", tilts_deg), _int("jobs", jobs),
                            "" if out is None else _path("out", out), False, bool(yes))
    _finish(rc, "compare")
    return _json.loads(text)


class SweepResult:
    """A finished sweep: ``records``, the lines of results/results.jsonl (plan order), each
    a dict with the case's axes and its run's JSON; ``columns``, results/results.csv as
    NumPy arrays by column (numbers as float64, other columns as str arrays); ``folder``,
    the sweep folder (None when the sweep ran in a temporary folder, since removed)."""

    def __init__(self, folder, keep):
        results = _os.path.join(folder, "results")
        with open(_os.path.join(results, "results.jsonl"), "rb") as f:
            self.records = [_json.loads(line) for line in f if line.strip()]
        with open(_os.path.join(results, "results.csv"), newline="") as f:
            # past the leading "# key: value" provenance lines
            lines = iter(f)
            first = next(lines, "")
            while first.startswith("#"):
                first = next(lines, "")
            rows = list(_csv.reader([first, *lines]))
        header, body = rows[0], rows[1:]
        self.columns = {}
        for i, name in enumerate(header):
            values = [r[i] for r in body]
            try:
                self.columns[name] = _np.array([float(v) if v != "" else _np.nan for v in values], dtype=_np.float64)
            except ValueError:
                self.columns[name] = _np.array(values, dtype=str)
        self.folder = folder if keep else None

    def __len__(self):
        return len(self.records)


def sweep(spec, *, engines=None, jobs=0, out=None, resume=False, yes=False, shard=None, isolate=None):
    """``hopslope sweep SPEC``: every case of the spec, run in parallel (`jobs`, 0 = every
    core). With `out`, the sweep folder is `out` (sweep.json, records, results/; the same
    bytes as the command line's; no maps: `hopslope sweep plot OUT` draws them); without, a
    temporary folder, removed after reading. Returns
    a SweepResult (for a shard, `shard` = "K/N", None: only its records are written)."""
    spec = _path("spec", spec)
    keep = out is not None
    if shard is not None and not keep:
        raise ValueError("shard: a shard needs out= (its records are the result)")
    folder = _path("out", out) if keep else _tempfile.mkdtemp(prefix="hopslope-sweep-")
    try:
        target = folder if keep else _os.path.join(folder, "sweep")
        rc, _text = _ext.sweep(spec, _str_list("engines", engines), _int("jobs", jobs), target, bool(resume),
                               bool(yes), "" if shard is None else _check_str("shard", shard),
                               "" if isolate is None else _check_str("isolate", isolate), False)
        _finish(rc, "sweep")
        if shard is not None or not _os.path.isdir(_os.path.join(target, "results")):
            return None
        return SweepResult(target, keep)
    finally:
        if not keep:
            _shutil.rmtree(folder, ignore_errors=True)


def conformance(engine, *, checks=None, sets=None):
    """``hopslope conformance --json --engine ENGINE``: the conformance suite on one engine
    with the tolerances it declares. Returns the command's dict ("passed", "checks", ...).
    `checks`: names of the checks to run (default all); `sets`: "<engine>.<key>=value"."""
    rc, text = _ext.conformance(_check_str("engine", engine), _str_list("checks", checks), _str_list("sets", sets))
    if rc >= 128:
        raise KeyboardInterrupt("conformance: interrupted")
    return _json.loads(text)
