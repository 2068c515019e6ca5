"""A Gymnasium user's first five minutes with strider (docs/python.md): make
and check an env, wrap it, vectorise it, train a linear walker for a few
iterations, and load a trained strider walker. Prints a figure for each.

    PYTHONPATH=build/python:../shared/third_party/gymnasium-3f0476a8 \
        /usr/bin/python3 python/examples/first_five_minutes.py

(An installed strider, `pip install ./python`, needs neither the PYTHONPATH
entry of the build tree nor the `import strider`: gymnasium finds the ids.)
"""

import pathlib
import time

import gymnasium as gym
import numpy as np
from gymnasium.utils.env_checker import check_env

import strider

WALKER = pathlib.Path(__file__).resolve().parents[2] / "policies" / "es_bipedal_walker.pb"

# 1. Make it, and check it with Gymnasium's own checker.
env = gym.make("strider/BipedalWalker-v3")
check_env(env.unwrapped)
obs, info = env.reset(seed=0)  # seed 0: the reference's terrain 0, bit for bit
print(f"1. make: obs {obs.shape} {obs.dtype}, check_env passed")

# 2. Wrap it: one episode of random actions, its statistics from the wrapper.
env = gym.wrappers.RecordEpisodeStatistics(gym.wrappers.ClipAction(env))
env.action_space.seed(0)
obs, info = env.reset(seed=1)
done = False
while not done:
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    done = terminated or truncated
print(f"2. wrap: a random episode, return {info['episode']['r']:.2f} "
      f"in {info['episode']['l']} steps")

# 3. Vectorise it: 32 walkers on 2 C++ threads, with Gymnasium's vector wrappers.
envs = gym.make_vec("strider/BipedalWalker-v3", num_envs=32, num_threads=2)
envs = gym.wrappers.vector.RecordEpisodeStatistics(envs)
obs, info = envs.reset(seed=0)  # env i: seed 0 + i
rng = np.random.default_rng(0)
actions = rng.uniform(-1, 1, (200, 32, 4)).astype(np.float32)
start = time.perf_counter()
for a in actions:
    obs, rewards, terminated, truncated, info = envs.step(a)
print(f"3. vectorise: {200 * 32 / (time.perf_counter() - start):,.0f} steps/s "
      f"(random actions, {len(envs.return_queue)} episodes ended)")


# 4. Train a linear walker a few iterations: random search over 16 envs.
def returns(weights, seeds, steps=300):
    """One 300-step episode per row of weights (rows, 4, 24), on the seeds."""
    vec = strider.make_vec("strider/BipedalWalker-v3", len(weights), num_threads=2,
                           max_episode_steps=steps)
    obs, _ = vec.reset(seed=list(seeds))
    total, running = np.zeros(len(weights)), np.ones(len(weights), bool)
    while running.any():
        obs, reward, terminated, truncated, _ = vec.step(np.tanh(np.einsum("nij,nj->ni",
                                                                           weights, obs)))
        total += np.where(running, reward, 0.0)
        running &= ~(terminated | truncated)
    return total


w, test = np.zeros((4, 24)), [10**6 + k for k in range(16)]
before = returns(np.repeat(w[None], 16, 0), test).mean()
for it in range(15):
    delta = rng.standard_normal((8, 4, 24))
    seeds = np.repeat(rng.integers(0, 10**6, 8), 2)  # each +/- pair on one terrain
    r = returns(np.stack([w + s * 0.03 * d for d in delta for s in (1, -1)]), seeds)
    best = np.argsort(-np.maximum(r[0::2], r[1::2]))[:4]
    sigma = np.concatenate([r[0::2][best], r[1::2][best]]).std() + 1e-6
    w += 0.02 / (4 * sigma) * np.einsum("k,kij->ij", r[0::2][best] - r[1::2][best], delta[best])
after = returns(np.repeat(w[None], 16, 0), test).mean()
print(f"4. train: mean return on 16 new terrains {before:.2f} before, {after:.2f} after "
      "15 iterations")

# 5. Load a strider walker and run it on the vector env (NEXT_STEP autoreset:
#    a row's next episode starts on the step after the one that ended it).
policy = strider.load_policy(WALKER)
envs = gym.make_vec("strider/BipedalWalker-v3", num_envs=8, num_threads=2)
obs, _ = envs.reset(seed=strider.held_out_seeds(1)[0])
start, ended = np.ones(8, bool), np.zeros(8, bool)
first, total = np.ones(8, bool), np.zeros(8)
while first.any():
    obs, rewards, terminated, truncated, _ = envs.step(policy(obs, episode_start=start))
    total += np.where(first, rewards, 0.0)
    start, ended = ended, terminated | truncated
    first &= ~ended
print(f"5. load: {WALKER.name} on 8 test terrains, mean return {total.mean():.2f} "
      f"(min {total.min():.2f})")
