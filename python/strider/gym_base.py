"""The base classes strider's environments derive from: Gymnasium's own when
gymnasium is importable (Env, vector.VectorEnv, vector.AutoresetMode), else
small stand-ins with the same seeding rules, so that strider works without it.

Either way an env's terrain generator is `env.np_random`, a numpy Generator on
PCG64 that `reset(seed=s)` makes anew from s (gymnasium.utils.seeding) and a
reset without a seed continues (the first one draws from the OS's entropy)."""

import enum

import numpy as np

try:
    import gymnasium
except ImportError:  # pragma: no cover - depends on the machine
    gymnasium = None


def np_random(seed=None):
    """(Generator, entropy) as gymnasium.utils.seeding.np_random makes them:
    SeedSequence(seed) -> PCG64 -> Generator; seed None draws from the OS."""
    sequence = np.random.SeedSequence(seed)
    return np.random.Generator(np.random.PCG64(sequence)), sequence.entropy


class _AutoresetMode(enum.Enum):
    """gymnasium.vector.AutoresetMode's values (for gymnasium < 1.1 or none)."""

    NEXT_STEP = "NextStep"
    SAME_STEP = "SameStep"
    DISABLED = "Disabled"


class _Env:
    """A stand-in for gymnasium.Env: np_random and the reset(seed=) rule."""

    metadata = {"render_modes": []}
    render_mode = None
    spec = None
    _np_random = None
    _np_random_seed = None

    def reset(self, *, seed=None, options=None):
        """Seeds np_random when a seed is given (as gymnasium.Env.reset)."""
        if seed is not None:
            self._np_random, self._np_random_seed = np_random(seed)

    @property
    def np_random(self):
        """The env's generator; made from the OS's entropy on first use."""
        if self._np_random is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value
        self._np_random_seed = -1

    @property
    def np_random_seed(self):
        """The seed np_random was made from (-1 if it was set by hand)."""
        if self._np_random is None:
            self._np_random, self._np_random_seed = np_random()
        return self._np_random_seed

    @property
    def unwrapped(self):
        return self

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *args):
        self.close()
        return False


class _VectorEnv:
    """A stand-in for gymnasium.vector.VectorEnv: close() and its attributes."""

    metadata = {}
    spec = None
    render_mode = None
    closed = False

    def close(self, **kwargs):
        if not self.closed:
            self.close_extras(**kwargs)
        self.closed = True

    def close_extras(self, **kwargs):
        pass

    @property
    def unwrapped(self):
        return self

    def __enter__(self):
        return self

    def __exit__(self, *args):
        self.close()
        return False


if gymnasium is not None:
    Env = gymnasium.Env
    VectorEnv = gymnasium.vector.VectorEnv
    AutoresetMode = getattr(gymnasium.vector, "AutoresetMode", _AutoresetMode)
else:  # pragma: no cover - depends on the machine
    Env, VectorEnv, AutoresetMode = _Env, _VectorEnv, _AutoresetMode


def pcg64_state(rng):
    """np_random's PCG64 state as the C++ env takes it: (state_hi, state_lo,
    inc_hi, inc_lo, has_uint32, uinteger). Raises TypeError for a generator
    on another bit generator."""
    if not isinstance(rng, np.random.Generator) or type(rng.bit_generator) is not np.random.PCG64:
        what = type(rng.bit_generator).__name__ if isinstance(rng, np.random.Generator) \
            else type(rng).__name__
        raise TypeError(f"np_random is a {what}: strider draws its terrains with numpy's PCG64, "
                        "as Gymnasium's seeding does; set np_random to "
                        "np.random.Generator(np.random.PCG64(...)) or reset(seed=...)")
    s = rng.bit_generator.state
    state, inc = s["state"]["state"], s["state"]["inc"]
    return (state >> 64, state & (2**64 - 1), inc >> 64, inc & (2**64 - 1),
            bool(s["has_uint32"]), int(s["uinteger"]))


def set_pcg64_state(rng, t):
    """Sets np_random's PCG64 to the C++ env's state tuple (see pcg64_state)."""
    state_hi, state_lo, inc_hi, inc_lo, has_uint32, uinteger = t
    rng.bit_generator.state = {
        "bit_generator": "PCG64",
        "state": {"state": (state_hi << 64) | state_lo, "inc": (inc_hi << 64) | inc_lo},
        "has_uint32": int(has_uint32),
        "uinteger": uinteger,
    }


def parse_autoreset_mode(mode):
    """An AutoresetMode from the enum itself or its value ("NextStep", ...)."""
    if isinstance(mode, enum.Enum) and type(mode).__name__ == "AutoresetMode":
        mode = mode.value
    try:
        return AutoresetMode(mode)
    except ValueError:
        raise ValueError(f"autoreset_mode {mode!r}: pass gymnasium.vector.AutoresetMode."
                         "NEXT_STEP, SAME_STEP or DISABLED (or 'NextStep', 'SameStep', "
                         "'Disabled')") from None
