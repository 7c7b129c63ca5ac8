"""hopslope.env: a Gymnasium-shaped environment over hopslope's runs, without Gymnasium
(not packaged in Debian 12): ``reset(seed=None, options=None) -> (obs, info)`` and
``step(action) -> (obs, reward, terminated, truncated, info)``, any engine, any scenario.

The run goes on in a worker thread; the environment is its controller (a
hopslope.Controller): at each decision the run waits for the next ``step()``'s action, so
the physics is exactly a run's (the same loop, health checks, fall detection and metrics).

Decisions (``decision=``):

- ``"tick"``: every control tick (``rate_hz``, default 1000 Hz) the action is the full
  command, the force on the body (fx, fy, fz) in N, held until the next tick (its opposite
  acts on the foot); a planar scenario moves in x-z, so fy should be 0 there. Forces beyond
  the scenario's ``max_force_N`` are scaled down to it (as the compensator's are).
- ``"hop"``: once per hop, at each flight's start (the run's start and every liftoff), the
  action is ``(touchdown_offset_deg, couple_gain)`` on top of the paper's compensator in
  mode "both" (hopslope.paper.PaperCompensator, the built-in compensator's arithmetic in
  Python, bit for bit): the flight's touchdown angle planned by eq. (11) plus the offset
  (deg), and step 2's pre-takeoff couple of the stance that follows times the gain (1: the
  paper's). Actions (0, 1) give the built-in compensator's run bit for bit. Planar
  scenarios only.

Observation (``obs``, a float64 NumPy array of 14, ``OBSERVATION_NAMES`` and
``OBSERVATION_UNITS``): time (s), body position x, y, z (m), body velocity (m/s), foot
position (m), foot velocity (m/s), the contact flag (1 in stance). Reward per step: minus the
body's drift along the slope made during the step (its displacement along the fall line's
heading since the previous observation), in absolute value (m), so the episode's return is
minus the path the body drifted; a fall (or a run that ends unhealthy) ends the episode
(``terminated``) with the reward ``fall_penalty`` (default -1) for that last step.
``truncated`` when the scenario's duration is reached (last step's reward 0). ``info``: ``time_s``, ``drift_m`` (since the start), ``status`` at the end, and
``result`` (the run's hopslope.Result) at the end.

Seeding: ``reset(seed=s)`` sets the scenario's ``seed`` (the sensing layer's noise stream) to
s and seeds ``action_space.sample()``; ``options`` is a dict of scenario overrides for this
episode (e.g. {"tilt_deg": 0.5}).
"""

import math as _math
import queue as _queue
import threading as _threading

import numpy as _np

import hopslope as _hs
from hopslope.paper import PaperCompensator as _PaperCompensator

OBSERVATION_NAMES = ("time_s", "body_x_m", "body_y_m", "body_z_m", "body_vx_m_s", "body_vy_m_s", "body_vz_m_s",
                     "foot_x_m", "foot_y_m", "foot_z_m", "foot_vx_m_s", "foot_vy_m_s", "foot_vz_m_s", "stance")
OBSERVATION_UNITS = ("s", "m", "m", "m", "m/s", "m/s", "m/s", "m", "m", "m", "m/s", "m/s", "m/s", "1")


class Box:
    """A box of float64 values (Gymnasium's Box shape, without Gymnasium): ``shape``,
    ``low``, ``high``, ``names``, ``units``; ``sample()`` draws uniformly (seeded by reset)."""

    def __init__(self, low, high, names, units):
        self.low = _np.asarray(low, dtype=_np.float64)
        self.high = _np.asarray(high, dtype=_np.float64)
        self.shape = self.low.shape
        self.dtype = _np.float64
        self.names = tuple(names)
        self.units = tuple(units)
        self._rng = _np.random.default_rng()

    def seed(self, seed):
        self._rng = _np.random.default_rng(seed)

    def sample(self):
        lo = _np.where(_np.isfinite(self.low), self.low, -1.0)
        hi = _np.where(_np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(lo, hi)

    def contains(self, x):
        x = _np.asarray(x, dtype=_np.float64)
        return x.shape == self.shape and bool(_np.all(x >= self.low) and _np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.tolist()}, {self.high.tolist()}, names={self.names})"


class _Closed(Exception):
    pass


class _EnvController(_hs.Controller):
    name = "env"

    def __init__(self, env):
        self.env = env
        self.rate_hz = env.rate_hz

    def command(self, obs):
        o = _np.array((obs.time_s, *obs.state, 1.0 if obs.stance else 0.0), dtype=_np.float64)
        self.env._to_agent.put(("obs", o))
        kind, action = self.env._to_run.get()
        if kind == "close":
            raise _Closed("the environment was closed")
        return action


class _HopController(_PaperCompensator):
    name = "env_hop"

    def __init__(self, env, scenario):
        super().__init__(scenario, "both")
        self.env = env

    def on_flight_start(self, obs):
        o = _np.array((obs.time_s, *obs.state, 1.0 if obs.stance else 0.0), dtype=_np.float64)
        self.env._to_agent.put(("obs", o))
        kind, action = self.env._to_run.get()
        if kind == "close":
            raise _Closed("the environment was closed")
        self.touchdown_offset_deg, self.couple_gain = action


class HopslopeEnv:
    """See the module's documentation. ``scenario``: a hopslope.Scenario or a name or file;
    ``engine``: any engine; ``rate_hz``: decisions per second (decision "tick"; with
    "hop" the compensator runs at the scenario's control_rate_hz)."""

    metadata = {"render_modes": []}

    def __init__(self, scenario="slope30", engine="core", *, decision="tick", rate_hz=1000.0, fall_penalty=-1.0):
        if decision not in ("tick", "hop"):
            raise ValueError(f"decision: must be 'tick' or 'hop' (got {decision!r})")
        if isinstance(rate_hz, bool) or not isinstance(rate_hz, (int, float)) or not (0.0 < rate_hz < _math.inf):
            raise ValueError(f"rate_hz: must be a finite number > 0 (got {rate_hz!r})")
        self.scenario = scenario if isinstance(scenario, _hs.Scenario) else _hs.Scenario(scenario)
        self.engine = engine
        self.decision = decision
        self.rate_hz = float(rate_hz)
        self.fall_penalty = float(fall_penalty)
        p = self.scenario.params
        f = p["max_force_N"]
        self.max_force_N = f
        if decision == "tick":
            self.action_space = Box([-f, -f, -f], [f, f, f], ("fx_N", "fy_N", "fz_N"), ("N", "N", "N"))
        else:
            # The sampling range; any finite action is taken.
            self.action_space = Box([-1.0, 0.0], [1.0, 2.0], ("touchdown_offset_deg", "couple_gain"), ("deg", "1"))
        inf = _np.inf
        low = [0.0] + [-inf] * 12 + [0.0]
        high = [inf] * 13 + [1.0]
        self.observation_space = Box(low, high, OBSERVATION_NAMES, OBSERVATION_UNITS)
        self._thread = None
        self._last = None
        self._drift0 = None
        self._prev_drift = 0.0
        self._heading = 0.0

    # ---- the episode's run, in a worker thread ----
    def _start(self, sc):
        self._to_agent = _queue.Queue()
        self._to_run = _queue.Queue()
        ctl = _EnvController(self) if self.decision == "tick" else _HopController(self, sc)

        def work():
            try:
                r = _hs.run(sc, self.engine, controller=ctl)
                self._to_agent.put(("end", r))
            except BaseException as e:  # bad input: handed to the agent's thread
                self._to_agent.put(("error", e))

        self._thread = _threading.Thread(target=work, name="hopslope-env", daemon=True)
        self._thread.start()

    def _next(self):
        kind, value = self._to_agent.get()
        if kind == "error":
            self._thread.join()
            self._thread = None
            raise value
        return kind, value

    def _drift(self, o):
        # Along the fall line's heading (x for a planar slope), as the run's drift_m.
        d = o[1:4] - self._drift0
        return d[0] * _math.cos(self._heading) + d[1] * _math.sin(self._heading)

    def reset(self, *, seed=None, options=None):
        self.close()
        sc = self.scenario.copy()
        if seed is not None:
            sc.set("seed", int(seed))
            self.action_space.seed(seed)
            self.observation_space.seed(seed)
        if options:
            sc.update(options)
        self._heading = _math.radians(float(sc.get("slope_heading_deg")))
        self._start(sc)
        kind, value = self._next()
        if kind == "end":  # the run ended before its first tick (cannot happen for a valid scenario)
            self._thread.join()
            self._thread = None
            raise RuntimeError(f"the run ended at once: {value.status} {value.status_reason}")
        self._last = value
        self._drift0 = value[1:4].copy()
        self._prev_drift = 0.0
        return value.copy(), {"time_s": float(value[0]), "drift_m": 0.0}

    def step(self, action):
        if self._thread is None:
            raise RuntimeError("step() before reset(), or after the episode ended: call reset()")
        try:
            a = _np.asarray(action, dtype=_np.float64).reshape(-1)
        except (TypeError, ValueError):
            raise TypeError(f"action: must be numbers (got {type(action).__name__})") from None
        if self.decision == "tick":
            if a.shape != (3,):
                raise ValueError(f"action: must be 3 numbers (fx, fy, fz) in N (got shape {_np.shape(action)})")
        elif a.shape != (2,):
            raise ValueError(f"action: must be 2 numbers (touchdown_offset_deg, couple_gain) (got shape {_np.shape(action)})")
        if not _np.all(_np.isfinite(a)):
            raise ValueError(f"action: must be finite (got {a.tolist()})")
        if self.decision == "tick":
            mag = _math.sqrt((a[0] * a[0] + a[1] * a[1]) + a[2] * a[2])
            if mag > self.max_force_N and mag > 0.0:
                a = a * (self.max_force_N / mag)
        self._to_run.put(("action", tuple(float(x) for x in a)))
        kind, value = self._next()
        if kind == "obs":
            drift = self._drift(value)
            reward = -abs(drift - self._prev_drift)
            self._prev_drift = drift
            self._last = value
            return value.copy(), reward, False, False, {"time_s": float(value[0]), "drift_m": drift}
        # The run ended: its duration reached, a fall, or an unhealthy end.
        r = value
        self._thread.join()
        self._thread = None
        fell = bool(r.metrics.get("fell")) or r.status != "ok"
        reward = self.fall_penalty if fell else 0.0
        info = {"time_s": float(r.metrics["sim_time_s"]), "drift_m": self._prev_drift, "status": r.status, "result": r}
        return self._last.copy(), reward, fell, not fell, info

    def close(self):
        if self._thread is not None:
            self._to_run.put(("close", None))
            # Drain until the run has ended (its controller raised _Closed).
            while True:
                kind, _ = self._to_agent.get()
                if kind in ("end", "error"):
                    break
                self._to_run.put(("close", None))
            self._thread.join()
            self._thread = None

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass


def make(scenario="slope30", engine="core", **kwargs):
    """HopslopeEnv(scenario, engine, **kwargs)."""
    return HopslopeEnv(scenario, engine, **kwargs)
