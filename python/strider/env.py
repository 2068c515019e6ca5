"""strider.BipedalWalker: one walker with Gymnasium's Env API (a gymnasium.Env
when gymnasium is importable)."""

from . import _strider
from . import spaces
from .seeds import check_seed, entropy_seed

try:
    import gymnasium as _gym
    _EnvBase = _gym.Env
except ImportError:  # pragma: no cover - depends on the machine
    _EnvBase = object

ENV_IDS = {
    "strider/BipedalWalker-v3": False,
    "strider/BipedalWalkerHardcore-v3": True,
}


def hardcore_of(env_id):
    """True for the hardcore id; the "strider/" prefix may be left out."""
    name = env_id if env_id.startswith("strider/") else "strider/" + env_id
    if name not in ENV_IDS:
        raise ValueError(f"unknown environment id {env_id!r}: strider has "
                         f"{', '.join(ENV_IDS)}")
    return ENV_IDS[name]


class BipedalWalker(_EnvBase):
    """BipedalWalker-v3 (hardcore=False) or BipedalWalkerHardcore-v3, seed-exact
    with the reference: reset(seed=s) gives the reference's terrain s.

    history: the observation is the last `history` observations stacked, oldest
    first, zero-padded after a reset (shape (24 * history,)).
    max_episode_steps: the time limit (0: the registered 1600 / 2000).
    difficulty, obstacles: a modified hardcore course ("all" or "stump,pit").
    render_mode: None or "rgb_array"; render() returns the frame either way.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, hardcore=False, history=1, max_episode_steps=0, difficulty=1.0,
                 obstacles="all", render_mode=None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r}: strider renders only 'rgb_array'")
        self.render_mode = render_mode
        self._env = _strider.Env(hardcore=bool(hardcore), history=int(history),
                                 max_episode_steps=int(max_episode_steps),
                                 difficulty=float(difficulty), obstacles=str(obstacles))
        self._seeded = False
        self.hardcore = bool(hardcore)
        self.history = int(history)
        self.observation_space = spaces.observation_space(self.history)
        self.action_space = spaces.action_space()
        self.spec_id = "strider/BipedalWalkerHardcore-v3" if hardcore else "strider/BipedalWalker-v3"

    def reset(self, *, seed=None, options=None):
        """(obs, info). seed=None continues the generator of the last seeded
        reset, as the reference's does (the first reset draws a seed from the
        OS's entropy, as Gymnasium's)."""
        if options is not None and not isinstance(options, dict):
            raise TypeError(f"options must be a dict or None, not {type(options).__name__}")
        seed = check_seed(seed)
        if seed is None and not self._seeded:
            seed = entropy_seed()
        self._seeded = True
        return self._env.reset(seed)

    def step(self, action):
        """(obs, reward, terminated, truncated, info). A bad action (shape,
        dtype, NaN) raises and steps nothing; after the episode's end step()
        raises strider.ResetNeeded until reset()."""
        return self._env.step(action)

    def render(self, scale=1.0):
        """The current frame, a (400, 600, 3) uint8 RGB array (times scale)."""
        return self._env.render(scale)

    def terrain(self):
        """The episode's terrain: x, y (the reference's terrain_x, terrain_y),
        obstacles, init_force_x."""
        return self._env.terrain()

    @property
    def max_episode_steps(self):
        return self._env.max_episode_steps

    @property
    def elapsed_steps(self):
        return self._env.elapsed_steps

    def close(self):
        pass


def make(env_id, **kwargs):
    """strider.make("strider/BipedalWalker-v3", history=..., ...) without gymnasium."""
    return BipedalWalker(hardcore=hardcore_of(env_id), **kwargs)
