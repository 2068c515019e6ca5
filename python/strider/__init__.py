"""strider for Python: the seed-exact C++ BipedalWalker as a Gymnasium-style
environment and vector environment, and the trained walkers (docs/python.md).

    import strider
    env = strider.make("strider/BipedalWalker-v3")
    obs, info = env.reset(seed=0)
    envs = strider.make_vec("strider/BipedalWalker-v3", 8, seed=0, num_threads=2)
    policy = strider.load_policy("policies/es_bipedal_walker.pb")
    strider.evaluate("policies/es_bipedal_walker.pb", strider.held_out_seeds(100))

With gymnasium importable the envs are gymnasium.Env and
gymnasium.vector.VectorEnv, the spaces gymnasium Boxes, and the ids are
registered: gymnasium.make("strider/BipedalWalker-v3").
"""

from ._strider import ResetNeeded, cpp_steps_per_second
from .env import ENV_IDS, BipedalWalker, make
from .gym_base import AutoresetMode
from .policy import evaluate, load_policy
from .seeds import held_out_seeds
from .vector import VectorEnv, make_vec
from .registration import register_envs

__all__ = ["AutoresetMode", "BipedalWalker", "ENV_IDS", "ResetNeeded", "VectorEnv",
           "cpp_steps_per_second", "evaluate", "held_out_seeds", "load_policy", "make", "make_vec",
           "register_envs"]

GYMNASIUM = register_envs()
