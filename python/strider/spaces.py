"""The observation and action spaces: Gymnasium's Box when gymnasium is
importable, otherwise a small Box of strider's own with the same attributes
(low, high, shape, dtype, sample, contains, seed)."""

import numpy as np

try:  # Gymnasium is optional (Debian 12 has no package of it).
    from gymnasium.spaces import Box as _GymBox
except ImportError:  # pragma: no cover - depends on the machine
    _GymBox = None

from . import _strider

# The reference's bounds (SEMANTICS.md section 4), from C++ (env/spaces.h);
# the observation is not clipped to them.
OBS_LOW = _strider.OBS_LOW
OBS_HIGH = _strider.OBS_HIGH
ACT_LOW = _strider.ACT_LOW
ACT_HIGH = _strider.ACT_HIGH


class Box:
    """A box in R^n (used only when gymnasium is not importable)."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        self.dtype = np.dtype(dtype)
        low = np.asarray(low, dtype=self.dtype)
        high = np.asarray(high, dtype=self.dtype)
        if shape is not None:
            low = np.broadcast_to(low, shape).copy()
            high = np.broadcast_to(high, shape).copy()
        if low.shape != high.shape:
            raise ValueError(f"Box: low has shape {low.shape}, high {high.shape}: give one shape")
        self.low, self.high = low, high
        self.shape = low.shape
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        return self.np_random.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return bool(x.shape == self.shape and np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape
                and self.dtype == other.dtype and np.array_equal(self.low, other.low)
                and np.array_equal(self.high, other.high))


def make_box(low, high):
    """A float32 Box: gymnasium's if it is importable, else strider's."""
    if _GymBox is not None:
        return _GymBox(low=low, high=high, dtype=np.float32)
    return Box(low, high, dtype=np.float32)


def observation_space(history=1):
    """The observation of `history` stacked observations (oldest first)."""
    return make_box(np.tile(OBS_LOW, history), np.tile(OBS_HIGH, history))


def action_space():
    return make_box(ACT_LOW, ACT_HIGH)


def batch(space, n):
    """The space of n stacked samples of `space` (a vector env's)."""
    return make_box(np.broadcast_to(space.low, (n,) + space.shape),
                    np.broadcast_to(space.high, (n,) + space.shape))
