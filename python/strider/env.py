"""strider.BipedalWalker: one walker with Gymnasium's Env API (a gymnasium.Env
when gymnasium is importable)."""

from . import _strider
from . import spaces
from .gym_base import Env, pcg64_state, set_pcg64_state
from .registration import env_spec
from .seeds import check_seed

# id -> hardcore, from C++ (env/spaces.h); strider_gymnasium.IDS, which
# registers them without importing strider, must match (python/tests).
ENV_IDS = {env_id: hardcore for env_id, (hardcore, _) in _strider.ENV_IDS.items()}


def full_id(env_id):
    """The id with its "strider/" prefix (which may be left out); ValueError
    for an id strider does not have."""
    name = env_id if env_id.startswith("strider/") else "strider/" + env_id
    if name not in ENV_IDS:
        raise ValueError(f"unknown environment id {env_id!r}: strider has "
                         f"{', '.join(ENV_IDS)}")
    return name


def hardcore_of(env_id):
    """True for the hardcore id; the "strider/" prefix may be left out."""
    return ENV_IDS[full_id(env_id)]


def id_of(hardcore):
    return next(env_id for env_id, h in ENV_IDS.items() if h == hardcore)


class BipedalWalker(Env):
    """BipedalWalker-v3 (hardcore=False) or BipedalWalkerHardcore-v3, seed-exact
    with the reference: reset(seed=s) gives the reference's terrain s.

    history: the observation is the last `history` observations stacked, oldest
    first, zero-padded after a reset (shape (24 * history,)).
    max_episode_steps: the time limit (0: the registered 1600 / 2000).
    difficulty, obstacles: a modified hardcore course ("all" or "stump,pit").
    render_mode: None or "rgb_array"; render() returns the frame either way.

    The terrain generator is self.np_random, as in Gymnasium's walker: a
    reset draws the terrain from it, so reset(seed=s) (which makes it anew,
    gymnasium.Env.reset) gives terrain s and reset() continues it.

    Pickling keeps the id, the keywords, the spec and np_random; the copy is a
    fresh env (a new Box2D world) that needs reset(). An env in the middle of
    an episode refuses to pickle: its world cannot be saved.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, hardcore=False, history=1, max_episode_steps=0, difficulty=1.0,
                 obstacles="all", render_mode=None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r}: strider renders only 'rgb_array'")
        self.render_mode = render_mode
        self._options = dict(history=int(history), max_episode_steps=int(max_episode_steps),
                             difficulty=float(difficulty), obstacles=str(obstacles))
        self._env = _strider.Env(hardcore=bool(hardcore), **self._options)
        self._options["render_mode"] = render_mode
        self.hardcore = bool(hardcore)
        self.history = int(history)
        self.observation_space = spaces.observation_space(self.history)
        self.action_space = spaces.action_space()
        self.spec_id = id_of(self.hardcore)

    def reset(self, *, seed=None, options=None):
        """(obs, info). seed=s makes np_random anew from s (the reference's
        terrain s); seed=None continues it, as the reference's does (the
        first reset seeds it from the OS's entropy, as Gymnasium's). options
        is accepted and unused, as in the reference."""
        if options is not None and not isinstance(options, dict):
            raise TypeError(f"options must be a dict or None, not {type(options).__name__}")
        super().reset(seed=check_seed(seed))
        rng = self.np_random
        result = self._env.reset(pcg64_state(rng))
        set_pcg64_state(rng, self._env.rng_state)
        return result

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
        """Nothing to release early (the world goes with the env); may be
        called more than once."""

    def __getstate__(self):
        if self._env.started and not self._env.over:
            raise TypeError(
                f"cannot pickle this {self.spec_id} env in the middle of an episode "
                f"(step {self._env.elapsed_steps}): its Box2D world cannot be saved. Pickle it "
                "before its first reset() or after its episode ended: the copy keeps the id, "
                "the keywords and np_random, so its next reset() draws the terrain this env's "
                "would")
        return {"id": self.spec_id, "options": dict(self._options), "spec": self.spec,
                "np_random": self._np_random, "np_random_seed": self._np_random_seed}

    def __setstate__(self, state):
        self.__init__(hardcore=hardcore_of(state["id"]), **state["options"])
        self.spec = state["spec"]
        self._np_random = state["np_random"]
        self._np_random_seed = state["np_random_seed"]


def make(env_id, **kwargs):
    """strider.make("strider/BipedalWalker-v3", history=..., ...): the env,
    with the spec gymnasium.make would give it when gymnasium is importable
    (no wrappers: the env keeps its own time limit)."""
    env = BipedalWalker(hardcore=hardcore_of(env_id), **kwargs)
    env.spec = env_spec(full_id(env_id), kwargs, env.max_episode_steps)
    return env
