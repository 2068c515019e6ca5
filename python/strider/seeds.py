"""Checks of the seeds Python passes: the C++ walker takes seeds in [0, 2^64)."""

import numbers
import secrets


def check_seed(seed, what="seed"):
    """None, or an int in [0, 2^64); anything else raises with what to pass."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise TypeError(f"{what} must be an int in [0, 2**64) or None, not {type(seed).__name__}")
    seed = int(seed)
    if not 0 <= seed < 2**64:
        raise ValueError(f"{what} {seed} is out of range: seeds are ints in [0, 2**64)")
    return seed


def entropy_seed():
    """A seed from the OS's entropy, for a first reset() that gives none (as
    Gymnasium seeds its generator then); the C++ walker would take 0."""
    return secrets.randbits(63)


def held_out_seeds(n):
    """The seeds `strider evaluate` uses by default: 2^31 + 0 .. n-1, the test
    range that no training run ever sees (docs/seeds.md)."""
    return [2**31 + j for j in range(n)]
