#!/usr/bin/python3
"""Runs 10^5 steps of a Kestrel Gymnasium environment and prints the steps per second.

    source scripts/env.sh; /usr/bin/python3 scripts/gym_example.py [--env ID] [--num-envs N] [--steps N]

It trains nothing: the policy is a hand-written hover law on the attitude level
(thrust for the weight plus a PD on the height error, roll and pitch from a PD on
the horizontal error), or random actions (--random). It shows the loop a learning
library runs: reset with a seed, step, the vector's automatic resets, and the
episode returns. docs/python.md, "Learning environments"."""
import argparse
import time

import gymnasium as gym
import numpy as np

import kestrel_gym  # noqa: F401 (registers the ids)


def hover_policy(obs, thrust_to_weight):
    e, v = obs[:, 0:3], obs[:, 3:6]
    thrust = (1.0 - 1.5 * e[:, 2] - 1.0 * v[:, 2]) * 2.0 / thrust_to_weight - 1.0
    pitch = np.clip(-(0.6 * e[:, 0] + 0.5 * v[:, 0]), -1.0, 1.0)  # +pitch tilts the thrust towards +x
    roll = np.clip(0.6 * e[:, 1] + 0.5 * v[:, 1], -1.0, 1.0)      # +roll towards -y
    return np.stack([np.clip(thrust, -1, 1), roll, pitch, np.zeros(len(obs))], axis=1)


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--env', default='Kestrel/Hover-Attitude-v0')
    p.add_argument('--num-envs', type=int, default=4)
    p.add_argument('--steps', type=int, default=100000)
    p.add_argument('--random', action='store_true', help='random actions instead of the hover law')
    p.add_argument('--seed', type=int, default=0)
    a = p.parse_args()
    envs = gym.make_vec(a.env, num_envs=a.num_envs, vectorization_mode='sync')
    obs, _ = envs.reset(seed=a.seed)
    ttw = envs.envs[0].unwrapped.max_thrust_to_weight if hasattr(envs.envs[0].unwrapped, 'max_thrust_to_weight') else 2.0
    returns, ep_return = [], np.zeros(a.num_envs)
    t0 = time.perf_counter()
    steps = 0
    while steps < a.steps:
        if a.random or a.env != 'Kestrel/Hover-Attitude-v0':
            action = envs.action_space.sample()
        else:
            action = hover_policy(obs, ttw)
        obs, reward, terminated, truncated, _ = envs.step(action)
        ep_return += reward
        for i in np.flatnonzero(terminated | truncated):
            returns.append(ep_return[i])
            ep_return[i] = 0.0
        steps += a.num_envs
    wall = time.perf_counter() - t0
    print('%s x %d: %d steps in %.1f s: %.0f steps/s (%.1fx real time at 100 Hz control); %d episodes, mean return %.1f'
          % (a.env, a.num_envs, steps, wall, steps / wall, steps / wall / 100.0, len(returns),
             float(np.mean(returns)) if returns else float('nan')))
    envs.close()


if __name__ == '__main__':
    main()
