"""strider.VectorEnv and make_vec: num_envs walkers stepped by C++ threads with
the GIL released, batched numpy arrays in and out (a gymnasium VectorEnv when
gymnasium is importable).

Autoreset (autoreset_mode=, gymnasium.vector.AutoresetMode; metadata
["autoreset_mode"]), with the conventions of Gymnasium's own vector envs:

- NEXT_STEP (the default, as Gymnasium's): the step after the one that ended
  an environment's episode resets it (unseeded: its generator continues) and
  ignores its action; that row is the new episode's first observation, with
  reward 0 and both flags False. info is {}.
- SAME_STEP: the step that ends an episode also resets it; the row is the new
  episode's first observation, the reward and flags are the ended episode's
  last, and info holds
      info["final_obs"]   object array (num_envs,): the last observation, None elsewhere
      info["final_info"]  {} (the walker's info is empty)
      info["_final_obs"], info["_final_info"]  bool masks of the rows that ended
  (the keys are there only in steps where some episode ended).
- DISABLED: never; a step raises strider.ResetNeeded while an ended episode
  is not reset: reset(options={"reset_mask": terminated | truncated}).

reset(seed=s) gives environment i the terrain of seed s + i, as Gymnasium's
vector environments do, and reset(seed=[...]) one seed each (None continues);
make_vec(seed=s) is the seed of the first reset() that gives none (without
either, the first reset draws one from the OS's entropy).
options={"reset_mask": mask} (a bool array) resets only those environments;
the other rows of the returned observation are their last observations.
"""

import numbers
import os

import numpy as np

from . import _strider
from . import spaces
from .env import full_id, hardcore_of, id_of
from .gym_base import AutoresetMode, VectorEnv as _VecBase, parse_autoreset_mode
from .registration import env_spec
from .seeds import check_seed, entropy_seed


def check_reset_mask(mask, num_envs):
    """options["reset_mask"], checked as Gymnasium's vector envs check it."""
    if not isinstance(mask, np.ndarray):
        raise TypeError(f"options['reset_mask'] must be a numpy array, got {type(mask).__name__}")
    if mask.shape != (num_envs,):
        raise ValueError(f"options['reset_mask'] must have shape ({num_envs},), got {mask.shape}")
    if mask.dtype != np.bool_:
        raise TypeError(f"options['reset_mask'] must have dtype bool, got {mask.dtype}")
    if not mask.any():
        raise ValueError("options['reset_mask'] must have at least one True value")
    return mask


class VectorEnv(_VecBase):
    """num_envs walkers (see the module's docstring for the conventions).

    Pickling keeps the keywords and make_vec's seed: before the first reset()
    only, since the walkers' Box2D worlds cannot be saved."""

    def __init__(self, num_envs, hardcore=False, seed=None, num_threads=None, history=1,
                 max_episode_steps=0, difficulty=1.0, obstacles="all",
                 autoreset_mode=AutoresetMode.NEXT_STEP, render_mode=None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r}: strider renders only 'rgb_array'")
        if num_threads is None:
            num_threads = min(int(num_envs), os.cpu_count() or 1)
        self.autoreset_mode = parse_autoreset_mode(autoreset_mode)
        self._kwargs = dict(num_envs=int(num_envs), hardcore=bool(hardcore), seed=check_seed(seed),
                            num_threads=int(num_threads), history=int(history),
                            max_episode_steps=int(max_episode_steps),
                            difficulty=float(difficulty), obstacles=str(obstacles),
                            autoreset_mode=self.autoreset_mode.value, render_mode=render_mode)
        self._core = _strider.VectorEnv(num_envs=int(num_envs), num_threads=int(num_threads),
                                        hardcore=bool(hardcore), history=int(history),
                                        max_episode_steps=int(max_episode_steps),
                                        difficulty=float(difficulty), obstacles=str(obstacles),
                                        autoreset_mode=self.autoreset_mode.value)
        self.num_envs = self._core.num_envs
        self.num_threads = self._core.num_threads
        self.hardcore = bool(hardcore)
        self.render_mode = render_mode
        self.metadata = {"autoreset_mode": self.autoreset_mode, "render_modes": ["rgb_array"],
                         "render_fps": 50}
        self._first_seed = self._kwargs["seed"]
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
        """(obs (num_envs, 24 * history) float32, info {}). options may hold
        "reset_mask": only those environments are reset (with their seeds)."""
        if options is not None and not isinstance(options, dict):
            raise TypeError(f"options must be a dict or None, not {type(options).__name__}")
        mask = (options or {}).get("reset_mask")
        if mask is not None:
            mask = check_reset_mask(mask, self.num_envs)
            if not self._core.started:
                raise _strider.ResetNeeded("reset(options={'reset_mask': ...}) before the first "
                                           "reset(): call reset() without a mask first")
        if seed is not None and not isinstance(seed, (numbers.Integral, list, tuple)):
            raise TypeError(f"seed must be an int, a list of num_envs ints (or None) or None, "
                            f"not {type(seed).__name__}")
        return self._core.reset(self._seeds(seed), mask)

    def step(self, actions):
        """actions: (num_envs, 4) float32 or float64. Returns (obs, rewards,
        terminated, truncated, info), arrays with num_envs rows."""
        return self._core.step(actions)

    def render(self):
        """A tuple of num_envs frames, each (400, 600, 3) uint8 RGB."""
        return self._core.render()

    def close_extras(self, **kwargs):
        """Nothing to release early: the threads stop with the env."""

    def __getstate__(self):
        if self._core.started:
            raise TypeError(
                f"cannot pickle a strider VectorEnv ({id_of(self.hardcore)}, "
                f"num_envs={self.num_envs}) after reset(): its walkers' Box2D worlds cannot be "
                "saved. Pickle it before its first reset(), or pass make_vec's arguments")
        return {"kwargs": dict(self._kwargs, seed=self._first_seed), "spec": self.spec}

    def __setstate__(self, state):
        self.__init__(**state["kwargs"])
        self.spec = state["spec"]


def make_vec(env_id, num_envs=1, seed=None, num_threads=None, **kwargs):
    """strider.make_vec("strider/BipedalWalker-v3", 8, seed=0, num_threads=2):
    environment i gets seed + i at the first reset(); num_threads defaults to
    one per core (at most num_envs); autoreset_mode (NEXT_STEP by default),
    render_mode, and BipedalWalker's keywords (history, ...)."""
    envs = VectorEnv(num_envs, hardcore=hardcore_of(env_id), seed=seed, num_threads=num_threads,
                     **kwargs)
    spec_kwargs = dict(kwargs, num_envs=envs.num_envs)
    if "autoreset_mode" in spec_kwargs:
        spec_kwargs["autoreset_mode"] = envs.autoreset_mode
    envs.spec = env_spec(full_id(env_id), spec_kwargs, vector=True)
    return envs
