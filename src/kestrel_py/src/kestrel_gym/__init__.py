"""kestrel_gym: Gymnasium environments over kestrel_sim (no ROS).

    import gymnasium as gym
    import kestrel_gym                      # registers the ids below
    env = gym.make("Kestrel/Hover-Attitude-v0")
    envs = gym.make_vec("Kestrel/Hover-Motors-v0", num_envs=4, vectorization_mode="sync")

Kestrel/Hover-Motors-v0    the plant alone: the action is the four motor commands
Kestrel/Hover-Attitude-v0  the whole chain below the position loop: the action is a
                           collective thrust, roll, pitch and yaw for the attitude
                           controller, the ESCs and the simulated vehicle
Reference: docs/python.md ("Learning environments").
"""
import gymnasium

from .hover import HoverAttitudeEnv, HoverMotorsEnv, RewardWeights

__all__ = ['HoverAttitudeEnv', 'HoverMotorsEnv', 'RewardWeights']

for _id, _entry in (('Kestrel/Hover-Motors-v0', 'kestrel_gym.hover:HoverMotorsEnv'),
                    ('Kestrel/Hover-Attitude-v0', 'kestrel_gym.hover:HoverAttitudeEnv')):
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point=_entry)
