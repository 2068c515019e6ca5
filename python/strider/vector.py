"""strider.VectorEnv and make_vec: num_envs walkers stepped by C++ threads with
the GIL released, batched numpy arrays in and out (a gymnasium VectorEnv when
gymnasium is importable).

Autoreset: Gymnasium's SAME_STEP mode. When an environment's episode ends
(terminated or truncated) in step(), it is reset inside that step (unseeded:
its generator continues, as Gymnasium's autoreset calls reset()). The step
returns the new episode's first observation in that row, its reward and flags
are the ended episode's last, and info holds

    info["final_obs"]   object array (num_envs,): the last observation, None elsewhere
    info["final_info"]  object array: {"episode": {"r": return, "l": length}}
    info["_final_obs"], info["_final_info"]  bool masks of the rows that ended

(the keys are present only in steps where some episode ended).
Seeds: reset(seed=s) gives environment i the terrain of seed s + i, as
Gymnasium's vector environments do; make_vec(seed=s) is the seed of the first
reset() that gives none (without either, the first reset draws one from the
OS's entropy).
"""

import os

import numpy as np

from . import _strider
from . import spaces
from .env import hardcore_of
from .seeds import check_seed, entropy_seed

try:
    import gymnasium as _gym
    _VecBase = _gym.vector.VectorEnv
    try:
        _SAME_STEP = _gym.vector.AutoresetMode.SAME_STEP
    except AttributeError:  # gymnasium < 1.1 names no modes
        _SAME_STEP = "same-step"
except ImportError:  # pragma: no cover - depends on the machine
    _VecBase = object
    _SAME_STEP = "same-step"


class VectorEnv(_VecBase):
    """num_envs walkers (see the module's docstring for the conventions)."""

    metadata = {"autoreset_mode": _SAME_STEP, "render_modes": []}

    def __init__(self, num_envs, hardcore=False, seed=None, num_threads=None, history=1,
                 max_episode_steps=0, difficulty=1.0, obstacles="all"):
        if num_threads is None:
            num_threads = min(int(num_envs), os.cpu_count() or 1)
        self._core = _strider.VectorEnv(num_envs=int(num_envs), num_threads=int(num_threads),
                                        hardcore=bool(hardcore), history=int(history),
                                        max_episode_steps=int(max_episode_steps),
                                        difficulty=float(difficulty), obstacles=str(obstacles))
        self.num_envs = self._core.num_envs
        self.num_threads = self._core.num_threads
        self.hardcore = bool(hardcore)
        self.render_mode = None
        self._first_seed = check_seed(seed)
        self._seeded = False
        self.single_observation_space = spaces.observation_space(int(history))
        self.single_action_space = spaces.action_space()
        self.observation_space = spaces.batch(self.single_observation_space, self.num_envs)
        self.action_space = spaces.batch(self.single_action_space, self.num_envs)

    def _seeds(self, seed):
        if seed is None:
            seed = self._first_seed
        self._first_seed = None
        if seed is None and not self._seeded:
            seed = entropy_seed()
        self._seeded = True
        if seed is None:
            return [None] * self.num_envs
        if isinstance(seed, (list, tuple)):
            if len(seed) != self.num_envs:
                raise ValueError(f"reset: {len(seed)} seeds for {self.num_envs} environments: "
                                 "give one per environment, or one int")
            return [check_seed(s, f"seed[{i}]") for i, s in enumerate(seed)]
        first = check_seed(seed)
        return [check_seed(first + i, f"seed + {i}") for i in range(self.num_envs)]

    def reset(self, *, seed=None, options=None):
        """(obs (num_envs, 24 * history) float32, info)."""
        if options is not None and not isinstance(options, dict):
            raise TypeError(f"options must be a dict or None, not {type(options).__name__}")
        return self._core.reset(self._seeds(seed))

    def step(self, actions):
        """actions: (num_envs, 4) float32 or float64. Returns (obs, rewards,
        terminated, truncated, info), arrays with num_envs rows."""
        return self._core.step(actions)

    def close(self, **kwargs):
        pass


def make_vec(env_id, num_envs=1, seed=None, num_threads=None, **kwargs):
    """strider.make_vec("strider/BipedalWalker-v3", 8, seed=0, num_threads=2):
    environment i gets seed + i at the first reset(); num_threads defaults to
    one per core (at most num_envs); kwargs as BipedalWalker's (history, ...)."""
    return VectorEnv(num_envs, hardcore=hardcore_of(env_id), seed=seed, num_threads=num_threads,
                     **kwargs)
