"""Trained walkers in Python: load_policy(path) and evaluate(path, seeds)."""

import os

from . import _strider
from .seeds import check_seed


def load_policy(path):
    """The checkpoint at `path` (ES MLP or LSTM, or A3C's noise-free mean
    network; a file or a run folder for its latest) as a deterministic
    callable: policy(obs) -> actions, obs (24,) or (batch, 24) raw float
    observations, actions float32 (4,) or (batch, 4).

    It is stateful like the runs that trained it: row i's episode starts at
    its first call (the history and recurrent state restart) and continues on
    the next calls; pass episode_start (bool, one per row) where a new
    episode begins, or call policy.reset(). A new batch size restarts every
    row. On a vector env, episode_start for the call on the observations
    that step k returned is, by autoreset mode:
      NEXT_STEP (the default): terminated | truncated of step k - 1 (step k
        was those rows' reset);
      SAME_STEP: terminated | truncated of step k;
      DISABLED: the reset_mask of the reset that followed step k."""
    return _strider.Policy(os.fspath(path))


def evaluate(path, seeds, threads=0, hardcore=None):
    """The true return of one noise-free episode per seed, exactly as
    `strider evaluate CHECKPOINT --seeds ...` computes it (float64 array, in
    the order of seeds). threads: 0 = one per core. hardcore: True or False
    overrides the checkpoint's task (None: its own)."""
    seeds = [check_seed(s, f"seeds[{i}]") for i, s in enumerate(seeds)]
    if any(s is None for s in seeds):
        raise TypeError("evaluate: every seed must be an int")
    return _strider.evaluate(os.fspath(path), seeds, int(threads), hardcore)
