"""hopslope.env: the Gymnasium-shaped environment over a run."""

import numpy as np
import pytest

import hopslope
from hopslope.env import OBSERVATION_NAMES, HopslopeEnv


def flat(duration):
    return hopslope.Scenario("slope30").update({"slope_deg": 0.0, "tilt_deg": 0.0, "duration_s": duration})


def test_zero_actions_are_the_uncontrolled_run_bit_for_bit():
    sc = flat(0.4)
    env = HopslopeEnv(sc, "ode", rate_hz=1000.0)
    obs, info = env.reset()
    assert obs.shape == (14,) == env.observation_space.shape and obs.dtype == np.float64
    assert len(OBSERVATION_NAMES) == 14 and obs[0] == 0.0 and info["drift_m"] == 0.0
    steps, total = 0, 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(np.zeros(3))
        steps += 1
        total += reward
        assert reward <= 0.0
        if terminated or truncated:
            break
    assert truncated and not terminated and info["status"] == "ok"
    assert 399 <= steps <= 401  # 1 kHz for 0.4 s
    ref = hopslope.run(sc, "ode", control="none")
    r = info["result"]
    assert r.metrics["steps"] == ref.metrics["steps"]
    assert repr(r.metrics["drift_m"]) == repr(ref.metrics["drift_m"])
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(3))


def test_seeded_episodes_repeat_and_a_fall_terminates():
    sc = hopslope.Scenario("slope30").set("duration_s", 1.0)
    env = HopslopeEnv(sc, "core")
    returns = []
    for _ in range(2):
        env.reset(seed=7)
        ret = 0.0
        while True:
            a = env.action_space.sample()
            a[1] = 0.0
            _, reward, terminated, truncated, info = env.step(a)
            ret += reward
            if terminated or truncated:
                break
        returns.append((ret, info["time_s"], terminated))
    assert returns[0] == returns[1]
    assert returns[0][2]  # full random forces tip it over before 1 s
    assert returns[0][0] <= -1.0  # the fall penalty


def test_bad_actions_and_options_close_mid_episode():
    env = HopslopeEnv(flat(5.0), "core")
    env.reset(options={"tilt_deg": 0.5})
    with pytest.raises(ValueError, match="^action: "):
        env.step([1.0, 2.0])
    with pytest.raises(ValueError, match="^action: "):
        env.step([np.nan, 0.0, 0.0])
    obs, *_ = env.step([0.0, 0.0, 0.0])
    env.close()  # ends the run in its thread
    assert env._thread is None
    with pytest.raises(ValueError, match="^tilt_deg: "):
        env.reset(options={"tilt_deg": 100.0})
    with pytest.raises(ValueError, match="^decision: "):
        HopslopeEnv(flat(1.0), "core", decision="sometimes")


@pytest.mark.parametrize("engine", [e["name"] for e in hopslope.engines()])
@pytest.mark.parametrize("mode", ["step1", "damping", "both"])
def test_the_python_compensator_is_the_builtin_one_bit_for_bit(engine, mode):
    from hopslope.paper import PaperCompensator
    sc = hopslope.Scenario("slope30").update({"tilt_deg": 0.5, "duration_s": 0.8})
    c = hopslope.run(sc, engine, control=mode)
    p = hopslope.run(sc, engine, controller=PaperCompensator(sc, mode))
    assert c.status == p.status == "ok"
    assert repr(p.drift_m) == repr(c.drift_m) and p.metrics["hops"] == c.metrics["hops"]
    assert p.metrics["stances"] == c.metrics["stances"] >= 1  # through a stance (step 2 and damping act there)


def test_per_hop_decisions_on_top_of_the_compensator():
    sc = hopslope.Scenario("slope30").update({"tilt_deg": 0.5, "duration_s": 0.8})
    env = HopslopeEnv(sc, "ode", decision="hop")
    assert env.action_space.shape == (2,) and env.action_space.names == ("touchdown_offset_deg", "couple_gain")

    def episode(action):
        obs, _ = env.reset()
        assert obs[0] == 0.0  # the first decision: the run's start, in flight
        n = 0
        while True:
            obs, reward, terminated, truncated, info = env.step(action)
            n += 1
            if terminated or truncated:
                return n, info

    n, info = episode((0.0, 1.0))
    ref = hopslope.run(sc, "ode", control="both")
    assert info["status"] == "ok" and n == ref.metrics["hops"] + 1  # the start, then each liftoff
    assert repr(info["result"].drift_m) == repr(ref.drift_m)  # (0, 1) is the paper's compensator
    _, other = episode((0.2, 0.5))
    assert other["result"].drift_m != ref.drift_m
    with pytest.raises(ValueError, match="^action: "):
        env.reset()
        env.step((0.0, 1.0, 2.0))
    env.close()
