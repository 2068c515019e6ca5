"""Trains a linear walker with Augmented Random Search (plain numpy) on
strider's vector environment: each iteration runs 2 * DIRS episodes at once
(the policy plus and minus a random direction, each pair on one terrain) and
steps the weights along the best directions. Prints the mean return of the
policy before and after.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/train_random_search.py
"""
import sys

import numpy as np

import strider

DIRS, BEST, STEP, NOISE, ITERS, MAX_STEPS = 8, 4, 0.02, 0.03, int((sys.argv[1:] or [40])[0]), 400
envs = strider.make_vec("strider/BipedalWalker-v3", 2 * DIRS, num_threads=2,
                        max_episode_steps=MAX_STEPS)


def returns(weights, seeds):
    """One episode per row of weights (rows, 4, 24), on the given seeds."""
    obs, _ = envs.reset(seed=list(seeds))
    total, running = np.zeros(len(weights)), np.ones(len(weights), bool)
    while running.any():
        actions = np.tanh(np.einsum("nij,nj->ni", weights, obs))
        obs, reward, terminated, truncated, _ = envs.step(actions)
        total += np.where(running, reward, 0.0)
        running &= ~(terminated | truncated)
    return total


rng = np.random.default_rng(0)
w = np.zeros((4, 24))
test = [10**6 + k for k in range(2 * DIRS)]  # seeds no iteration trains on
print(f"before: mean return {returns(np.repeat(w[None], 2 * DIRS, 0), test).mean():8.2f}")
for it in range(ITERS):
    delta = rng.standard_normal((DIRS, 4, 24))
    seeds = np.repeat(rng.integers(0, 10**6, DIRS), 2)  # each +/- pair on one terrain
    r = returns(np.stack([w + s * NOISE * d for d in delta for s in (1, -1)]), seeds)
    plus, minus = r[0::2], r[1::2]
    best = np.argsort(-np.maximum(plus, minus))[:BEST]
    sigma = np.concatenate([plus[best], minus[best]]).std() + 1e-6
    w += STEP / (BEST * sigma) * np.einsum("k,kij->ij", plus[best] - minus[best], delta[best])
    if it % 10 == 9:
        print(f"iteration {it + 1}: mean return of the directions {r.mean():8.2f}")
print(f"after:  mean return {returns(np.repeat(w[None], 2 * DIRS, 0), test).mean():8.2f}")
