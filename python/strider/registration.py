"""The ids in gymnasium's registry, when gymnasium is importable; the spec a
strider.make / make_vec env carries (as gymnasium.make's would)."""

import dataclasses

from strider_gymnasium import IDS, register_envs

__all__ = ["IDS", "register_envs", "env_spec"]


def env_spec(env_id, kwargs, max_episode_steps=None, vector=False):
    """The gymnasium EnvSpec of `env_id` made with `kwargs` (None without
    gymnasium), as gymnasium.make and make_vec set on the env they make."""
    try:
        import gymnasium
    except ImportError:
        return None
    spec = gymnasium.spec(env_id)
    extra = {"vectorization_mode": "vector_entry_point"} if vector else {}
    return dataclasses.replace(spec, kwargs={**spec.kwargs, **kwargs, **extra},
                               max_episode_steps=max_episode_steps)
