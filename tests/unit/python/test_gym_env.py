#!/usr/bin/env python3
"""Unit tests of kestrel_gym (docs/python.md, "Learning environments"): both
environments pass Gymnasium's own checker, seeds are honoured (same seed, same
episode; another seed, another start), vectorised environments step together,
the reward is the documented sum with its weights, a crash terminates, and bad
arguments raise ValueError naming the field."""
import unittest

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env

import kestrel_gym
from kestrel_gym import HoverAttitudeEnv, HoverMotorsEnv, RewardWeights

IDS = ('Kestrel/Hover-Motors-v0', 'Kestrel/Hover-Attitude-v0')


def episode(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        out.append(np.append(obs, reward))
        if terminated or truncated:
            break
    return out


class Environments(unittest.TestCase):
    def test_gymnasium_checker_passes(self):
        for env_id in IDS:
            env = gym.make(env_id).unwrapped
            check_env(env, skip_render_check=True)

    def test_spaces(self):
        motors, attitude = gym.make(IDS[0]), gym.make(IDS[1])
        self.assertEqual(motors.observation_space.shape, (22,))
        self.assertEqual(motors.action_space.shape, (4,))
        self.assertEqual(attitude.observation_space.shape, (18,))
        self.assertEqual(attitude.action_space.shape, (4,))

    def test_seeds_are_honoured(self):
        rng = np.random.default_rng(3)
        actions = rng.uniform(-0.2, 0.2, size=(30, 4))
        for env_id in IDS:
            a, b = gym.make(env_id), gym.make(env_id)
            first, again = episode(a, 7, actions), episode(b, 7, actions)
            self.assertEqual(len(first), len(again))
            for x, y in zip(first, again):
                self.assertTrue(np.array_equal(x, y), '%s: the same seed and actions gave %r and %r' % (env_id, x, y))
            other, _ = a.reset(seed=8)
            self.assertFalse(np.array_equal(other, first[0]), '%s: another seed, another start' % env_id)

    def test_vectorised_environments_step_together(self):
        for env_id in IDS:
            envs = gym.make_vec(env_id, num_envs=4, vectorization_mode='sync')
            obs, _ = envs.reset(seed=11)
            self.assertEqual(obs.shape, (4, envs.single_observation_space.shape[0]))
            self.assertEqual(len({tuple(o) for o in obs}), 4, 'each sub-environment gets its own seed')
            obs, reward, terminated, truncated, _ = envs.step(np.zeros((4, 4)))
            self.assertEqual(reward.shape, (4,))
            envs.close()

    def test_reward_is_the_documented_sum(self):
        w = RewardWeights(alive=2.0, position=3.0, velocity=0.5, rates=0.25, action=1.0)
        env = HoverAttitudeEnv(reward=w)
        env.reset(seed=1)
        env.step(np.zeros(4))
        obs, reward, _, _, info = env.step(np.array([0.1, 0.0, 0.0, 0.0]))
        expected = (2.0 - 3.0 * np.linalg.norm(obs[0:3]) - 0.5 * np.linalg.norm(obs[3:6])
                    - 0.25 * np.linalg.norm(obs[15:18]) - 1.0 * 0.1 ** 2)
        self.assertAlmostEqual(reward, expected, places=12)
        self.assertAlmostEqual(info['position_error'], np.linalg.norm(obs[0:3]), places=12)

    def test_hovering_thrust_holds_and_no_thrust_falls(self):
        env = HoverAttitudeEnv(start_spread=0.0, max_steps=100)
        obs, _ = env.reset(seed=0)
        hover = 2.0 / env.max_thrust_to_weight - 1.0  # the weight, as the action's thrust entry
        for _ in range(100):
            obs, _, terminated, truncated, _ = env.step(np.array([hover, 0.0, 0.0, 0.0]))
        self.assertFalse(terminated)
        self.assertTrue(truncated, 'max_steps ends the episode')
        self.assertLess(abs(obs[2]), 0.3, 'the weight held for 1 s keeps it near 1 m: error %.3f m' % obs[2])
        motors = HoverMotorsEnv(start_spread=0.0, max_distance=0.5)
        motors.reset(seed=0)
        for k in range(200):
            _, _, terminated, _, info = motors.step(-np.ones(4))  # idle: it falls
            if terminated:
                break
        self.assertTrue(terminated, 'falling 0.5 m from the target ends the episode (error %.2f m)' % info['position_error'])

    def test_bad_arguments_raise_value_error(self):
        with self.assertRaisesRegex(ValueError, 'target: must be three finite numbers'):
            HoverMotorsEnv(target=(0.0, float('nan'), 1.0))
        with self.assertRaisesRegex(ValueError, 'control_hz: at most the loop rate 1000 Hz'):
            HoverMotorsEnv(control_hz=5000.0)
        with self.assertRaisesRegex(ValueError, 'max_tilt_deg: must be a finite number > 0'):
            HoverAttitudeEnv(max_tilt_deg=-1.0)
        env = HoverMotorsEnv()
        env.reset(seed=0)
        with self.assertRaisesRegex(ValueError, r'action: expected shape \(4,\), got \(3,\)'):
            env.step(np.zeros(3))
        with self.assertRaisesRegex(ValueError, 'action: must be finite'):
            env.step(np.array([0.0, np.inf, 0.0, 0.0]))


class Example(unittest.TestCase):
    def test_the_example_runs_and_its_hover_law_holds_the_target(self):
        import os
        import re
        import subprocess
        root = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', '..'))
        r = subprocess.run(['/usr/bin/python3', os.path.join(root, 'scripts', 'gym_example.py'), '--steps', '4000'],
                           capture_output=True, text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)
        m = re.search(r'x 4: (\d+) steps in .* s: (\d+) steps/s .*; (\d+) episodes, mean return ([-\d.]+)', r.stdout)
        self.assertIsNotNone(m, r.stdout)
        self.assertEqual(int(m.group(1)), 4000)
        self.assertGreaterEqual(int(m.group(3)), 4, 'four 500-step episodes at least')
        self.assertGreater(float(m.group(4)), 300.0, 'the hover law keeps the reward up (of at most 500): %s' % r.stdout)


if __name__ == '__main__':
    import rosunit
    rosunit.unitrun('kestrel_py', 'test_gym_env', '__main__')
