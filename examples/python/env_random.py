#!/usr/bin/env python3
"""hopslope.env with a random policy: episodes of the 30-degree slope on an engine, a
uniformly random force on the body (within max_force_N) at every 1 kHz tick, seeded, with
each episode's return, length and how it ended (with these pushes the hopper tips over
within the first second: the point is the interface, reset, step and the spaces, not the
policy).

    PYTHONPATH=<prefix>/lib/python3/dist-packages python3 env_random.py [--engine E] [--episodes N] [--duration S]
"""
import argparse

import numpy as np

import hopslope
from hopslope.env import HopslopeEnv


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engine", default="core")
    ap.add_argument("--episodes", type=int, default=3)
    ap.add_argument("--duration", type=float, default=3.0, help="episode length limit, s (default 3)")
    ap.add_argument("--scale", type=float, default=0.05, help="fraction of max_force_N the policy uses (default 0.05)")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    sc = hopslope.Scenario("slope30").set("duration_s", args.duration)
    env = HopslopeEnv(sc, args.engine, rate_hz=1000.0)
    print(f"observation: {env.observation_space.shape} {', '.join(env.observation_space.names)}")
    print(f"action: {env.action_space.shape} {', '.join(env.action_space.names)} within +-{env.max_force_N} N")
    for ep in range(args.episodes):
        obs, info = env.reset(seed=args.seed + ep)
        ret, steps = 0.0, 0
        while True:
            a = args.scale * env.action_space.sample()
            a[1] = 0.0  # a planar slope: no force across it
            obs, reward, terminated, truncated, info = env.step(a)
            ret += reward
            steps += 1
            if terminated or truncated:
                break
        how = "fell" if terminated else "time limit"
        print(f"episode {ep}: {steps} steps, return {ret:.6g} m, {how} at t = {info['time_s']:.3f} s, status {info['status']}")
    env.close()


if __name__ == "__main__":
    main()
