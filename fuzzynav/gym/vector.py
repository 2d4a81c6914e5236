"""The vector environment of ``fuzzynav/Navigation-v0`` (``make_vec(...,
vectorization_mode="vector_entry_point")``).

For now `NavigationVectorEnv` is a synchronous loop over ``num_envs`` single
`NavigationEnv`s (Gymnasium's `SyncVectorEnv`, autoreset in its default mode, next step:
the step after an episode ends returns the new episode's first observation with reward 0).
It is the place where the lockstep batch of issue 16 (item 1) will step every robot at
once; its observations, actions and autoreset will stay what they are.
"""

from __future__ import annotations

from typing import Any

from gymnasium.vector import AutoresetMode, SyncVectorEnv

from fuzzynav.errors import ParameterError
from fuzzynav.gym.env import NavigationEnv

__all__ = ["NavigationVectorEnv"]


class NavigationVectorEnv(SyncVectorEnv):
    """``num_envs`` navigation environments stepped together (module docstring); the
    keyword arguments are `NavigationEnv`'s, the same for every copy. ``reset(seed=s)``
    seeds copy i with s + i."""

    def __init__(self, num_envs: int, **kwargs: Any) -> None:
        if not isinstance(num_envs, int) or num_envs < 1:
            raise ParameterError(f"num_envs: expected a whole number >= 1, but got {num_envs!r}")
        kwargs.pop("max_episode_steps", None)  # the env truncates on simulated time itself
        super().__init__([lambda: NavigationEnv(**kwargs) for _ in range(num_envs)],
                         autoreset_mode=AutoresetMode.NEXT_STEP)
