"""Gymnasium environments (``pip install 'fuzzynav[gym]'``): ``import fuzzynav.gym`` registers
``fuzzynav/Navigation-v0`` (`NavigationEnv`, and `NavigationVectorEnv` as its vector entry
point); `FuzzyPolicy` is the fuzzy navigator as a policy on its observations.

    import gymnasium, fuzzynav.gym
    env = gymnasium.make("fuzzynav/Navigation-v0", world="worlds/office.yaml")
    envs = gymnasium.make_vec("fuzzynav/Navigation-v0", num_envs=8,
                              vectorization_mode="vector_entry_point", world="forest")
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

from fuzzynav.gym.env import NavigationEnv, WorldSource
from fuzzynav.gym.policy import FuzzyPolicy
from fuzzynav.gym.vector import NavigationVectorEnv

__all__ = ["ENV_ID", "FuzzyPolicy", "NavigationEnv", "NavigationVectorEnv", "WorldSource"]

#: The registered id.
ENV_ID = "fuzzynav/Navigation-v0"

if ENV_ID not in registry:
    register(id=ENV_ID, entry_point="fuzzynav.gym.env:NavigationEnv",
             vector_entry_point="fuzzynav.gym.vector:NavigationVectorEnv")
