"""Hover at a target: two Gymnasium environments at two levels of the hierarchy.

Observation (float64, both levels): position error to the target [m] (3), velocity
[m/s] (3), attitude as the rotation matrix's nine entries, body frame to world
(row-major) (9), body rates [rad/s] (3); at the motor level also the rotor speeds
divided by the vehicle's top speed (4). Truth: the simulator's state (the chain's
sensors and estimator act inside the attitude-level environment, not in what it
observes).

Actions are in [-1, 1] per entry:
- motors: each rotor's command, -1 = the map's command_min, +1 = command_max;
- attitude: collective thrust (-1 = 0 N, +1 = max_thrust_to_weight x the weight),
  roll and pitch (+-max_tilt_deg), yaw (+-180 deg), flown by the attitude
  controller with zero feed-forward rates.

Reward per step (weights in RewardWeights, all configurable):
  alive - position * |e| - velocity * |v| - rates * |omega| - action * |a - a_prev|^2
An episode terminates when the vehicle leaves the box (|e| > max_distance) or tilts
past 90 degrees; it is truncated after max_steps. reset(seed=...) seeds the start
offset (uniform within start_spread of the target, on or above the ground); a start
in the air is a hover under way (every rotor at the hover speed), on the ground a
standstill.
"""
import abc
import dataclasses
import math
import os

import gymnasium
import numpy as np
from gymnasium import spaces

import kestrel_sim as ks

CONFIG = ks.CONFIG_DIR


@dataclasses.dataclass
class RewardWeights:
    alive: float = 1.0
    position: float = 1.0
    velocity: float = 0.1
    rates: float = 0.05
    action: float = 0.01


def _check_positive(name, value):
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ValueError('%s: must be a finite number > 0 (got %r)' % (name, value))
    return value


def _rotation(q):
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


class _HoverEnv(gymnasium.Env, abc.ABC):
    metadata = {'render_modes': []}

    def __init__(self, target=(0.0, 0.0, 1.0), control_hz=100.0, max_steps=500, start_spread=0.5,
                 max_distance=3.0, reward=None):
        self.target = np.asarray(target, dtype=float)
        if self.target.shape != (3,) or not np.all(np.isfinite(self.target)):
            raise ValueError('target: must be three finite numbers (got %r)' % (target,))
        self.control_hz = _check_positive('control_hz', control_hz)
        self.max_steps = int(_check_positive('max_steps', max_steps))
        self.start_spread = float(start_spread)
        if not (math.isfinite(self.start_spread) and self.start_spread >= 0):
            raise ValueError('start_spread: must be a finite number >= 0 (got %r)' % (start_spread,))
        self.max_distance = _check_positive('max_distance', max_distance)
        self.weights = reward if reward is not None else RewardWeights()
        if not isinstance(self.weights, RewardWeights):
            raise ValueError('reward: must be a kestrel_gym.RewardWeights (got %r)' % (reward,))
        self._steps = 0
        self._previous_action = None

    # -- each level's own parts ----------------------------------------------
    @abc.abstractmethod
    def _start(self, position):
        """A fresh simulation with the vehicle at `position`."""

    @abc.abstractmethod
    def _apply(self, action):
        """The action (clipped to [-1, 1]) as the level's command."""

    @abc.abstractmethod
    def _advance(self, ticks):
        """Fly that many ticks with the command applied."""

    @abc.abstractmethod
    def _state(self):
        """The true state, as kestrel_sim's state() dict."""

    def _extra(self, state):
        return []

    def _ticks_per_step(self, dt):
        ticks = int(round(1.0 / (self.control_hz * dt)))
        if ticks < 1:
            raise ValueError('control_hz: at most the loop rate %.0f Hz (got %r)' % (1.0 / dt, self.control_hz))
        return ticks

    def _observe(self):
        s = self._state()
        obs = np.concatenate([s['position'] - self.target, s['velocity'], _rotation(s['attitude']).ravel(),
                              s['angular_velocity'], self._extra(s)])
        return obs, s

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        offset = self.np_random.uniform(-self.start_spread, self.start_spread, size=3)
        start = self.target + offset
        start[2] = max(start[2], 0.0)
        self._start(start)
        self._steps = 0
        self._previous_action = None
        obs, _ = self._observe()
        return obs, {'start': start}

    def step(self, action):
        a = np.asarray(action, dtype=float)
        if a.shape != self.action_space.shape:
            raise ValueError('action: expected shape %s, got %s' % (self.action_space.shape, a.shape))
        if not np.all(np.isfinite(a)):
            raise ValueError('action: must be finite (got %r)' % (a,))
        a = np.clip(a, -1.0, 1.0)
        self._apply(a)
        self._advance(self._ticks)
        self._steps += 1
        obs, s = self._observe()
        error = np.linalg.norm(s['position'] - self.target)
        w = self.weights
        change = 0.0 if self._previous_action is None else float(np.sum((a - self._previous_action) ** 2))
        self._previous_action = a
        reward = (w.alive - w.position * error - w.velocity * np.linalg.norm(s['velocity'])
                  - w.rates * np.linalg.norm(s['angular_velocity']) - w.action * change)
        upright = _rotation(s['attitude'])[2, 2]  # the body z axis' world z component
        terminated = bool(error > self.max_distance or upright < 0.0 or not np.all(np.isfinite(obs)))
        truncated = self._steps >= self.max_steps
        return obs, float(reward), terminated, truncated, {'position_error': error}


class HoverMotorsEnv(_HoverEnv):
    """The plant alone (kestrel_sim.Plant): four motor commands per step."""

    def __init__(self, vehicle=os.path.join(CONFIG, 'vehicles', 'ardrone.yaml'), dt=0.001, ideal_motors=False, **kw):
        super().__init__(**kw)
        self.vehicle, self.dt, self.ideal_motors = vehicle, dt, ideal_motors
        probe = ks.Plant(vehicle, dt=dt, ideal_motors=ideal_motors)
        self._rotors = probe.rotors
        self._low, self._high = probe.command_range
        self._top_speed = probe.max_speed  # what the rotor speeds are scaled by
        self._hover_speed = probe.hover_speed
        self._ticks = self._ticks_per_step(dt)
        n_obs = 18 + self._rotors
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(n_obs,), dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(self._rotors,), dtype=np.float64)
        self._commands = np.zeros(self._rotors)
        self._plant = None

    def _start(self, position):
        self._plant = ks.Plant(self.vehicle, dt=self.dt, ideal_motors=self.ideal_motors, initial_position=position,
                               initial_rotor_speed=self._hover_speed if position[2] > 0.0 else 0.0)

    def _apply(self, a):
        self._commands = self._low + 0.5 * (a + 1.0) * (self._high - self._low)

    def _advance(self, ticks):
        self._plant.step(self._commands, ticks)

    def _state(self):
        return self._plant.state()

    def _extra(self, s):
        return s['rotor_speeds'] / self._top_speed


class HoverAttitudeEnv(_HoverEnv):
    """The chain below the position loop (kestrel_sim.Chain with an attitude setpoint injected)."""

    def __init__(self, scenario=None, max_tilt_deg=30.0, max_thrust_to_weight=2.0, **kw):
        super().__init__(**kw)
        self.scenario = scenario if scenario is not None else {
            'scenario': {'vehicle': 'vehicles/ardrone.yaml', 'controllers': 'controllers/ardrone.yaml',
                         'duration_s': 600.0}}
        if not isinstance(self.scenario, dict) or 'scenario' not in self.scenario:
            raise ValueError("scenario: must be a dict of a scenario file's shape ({'scenario': {...}})")
        self.max_tilt = math.radians(_check_positive('max_tilt_deg', max_tilt_deg))
        self.max_thrust_to_weight = _check_positive('max_thrust_to_weight', max_thrust_to_weight)
        probe = ks.Scenario.from_dict(self.scenario)
        self._weight = probe.mass * probe.gravity
        self._hover_speed = probe.hover_speed
        self._ticks = self._ticks_per_step(probe.dt)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(18,), dtype=np.float64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float64)
        self._chain = None

    def _start(self, position):
        d = {k: (dict(v) if isinstance(v, dict) else v) for k, v in self.scenario.items()}
        d['scenario']['initial_position'] = [float(x) for x in position]
        d['scenario']['initial_rotor_speed'] = self._hover_speed if position[2] > 0.0 else 0.0
        self._chain = ks.Chain(ks.Scenario.from_dict(d))

    def _apply(self, a):
        thrust = 0.5 * (a[0] + 1.0) * self.max_thrust_to_weight * self._weight
        roll, pitch, yaw = a[1] * self.max_tilt, a[2] * self.max_tilt, a[3] * math.pi
        cr, sr, cp, sp, cy, sy = (math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2),
                                  math.cos(yaw / 2), math.sin(yaw / 2))
        q = [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
             cr * cp * sy - sr * sp * cy]  # ZYX: yaw, then pitch, then roll
        self._chain.set_attitude_setpoint(thrust, q)

    def _advance(self, ticks):
        self._chain.step(ticks)

    def _state(self):
        return self._chain.state()
