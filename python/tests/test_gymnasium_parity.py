"""strider steps the same bits as the real Gymnasium BipedalWalker.

The reference is Gymnasium's BipedalWalker-v3 / BipedalWalkerHardcore-v3
(Gymnasium 1.4.0, ../shared/third_party/gymnasium-3f0476a8) on pybox2d 2.3.10
(../shared/third_party/pybox2d-2.3.10, built here by scripts/pybox2d.sh into
$STRIDER_BUILD_DIR/pybox2d: conftest.py's `reference` fixture). This test runs
it beside strider's Python environment with the same actions and compares
every step bit for bit: the observation's float32 bytes, the reward's float64
bits, terminated and truncated. The golden files check recorded episodes; this checks any seed and
any policy against the live reference:

- one fresh env of each per episode (the reference's trajectory of
  reset(seed)), 50 seeds of each id under three policies: zero actions,
  Gymnasium's own BipedalWalkerHeuristics, random actions; every episode runs
  to its natural end;
- one env of each through many resets (seeded and not): Gymnasium keeps its
  Box2D world across resets, so later episodes depend on the earlier ones
  (the reference's SEMANTICS.md section 14), and strider must follow;
- that the comparison can fail: one perturbed action, one flipped bit.

Skipped, with the reason, when ../shared, swig, python3-dev or pygame (which
gymnasium.envs.box2d imports at import time) is missing.
"""

import struct

import numpy as np
import pytest

import strider

IDS = ["BipedalWalker-v3", "BipedalWalkerHardcore-v3"]
POLICIES = ["zero", "heuristic", "random"]
SEEDS = range(50)
# Through resets: None is reset() without a seed (the generator goes on).
RESET_SEEDS = [5, 7, 0, 3, None, None, 11, 2, 2, None, 42, 9, 0, None]


# --- policies: the same float64 action to both -------------------------------

class ZeroPolicy:
    def __call__(self, obs):
        return np.zeros(4)


class HeuristicPolicy:
    """Gymnasium's BipedalWalkerHeuristics as its module's __main__ runs it:
    zeros first, then step_heuristic on the last step's observation."""

    def __init__(self, bipedal_walker):
        self.heuristics = bipedal_walker.BipedalWalkerHeuristics()
        self.started = False

    def __call__(self, obs):
        if not self.started:
            self.started = True
            return np.zeros(4)
        return np.array(self.heuristics.step_heuristic(obs), dtype=np.float64)


class RandomPolicy:
    """float32 uniform in [-1, 1), from a Generator of its own seed, as float64."""

    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)

    def __call__(self, obs):
        return (self.rng.random(4, dtype=np.float32) * 2 - 1).astype(np.float64)


def make_policy(name, bipedal_walker, seed):
    if name == "zero":
        return ZeroPolicy()
    if name == "heuristic":
        return HeuristicPolicy(bipedal_walker)
    return RandomPolicy(seed)


# --- the comparison ----------------------------------------------------------

def float_bits(x):
    return struct.pack("<d", float(x))


def obs_difference(ref_obs, obs):
    """None when the two observations are the same bytes, else what differs."""
    if not (isinstance(obs, np.ndarray) and obs.dtype == np.float32
            and obs.shape == ref_obs.shape):
        return f"obs is {type(obs).__name__} {getattr(obs, 'dtype', '')} " \
               f"{getattr(obs, 'shape', '')}, gymnasium's {ref_obs.dtype} {ref_obs.shape}"
    if obs.tobytes() == ref_obs.tobytes():
        return None
    i = int(np.flatnonzero(ref_obs.view(np.uint32) != obs.view(np.uint32))[0])
    return (f"obs[{i}]: gymnasium {ref_obs[i]!r} (0x{ref_obs.view(np.uint32)[i]:08x}), "
            f"strider {obs[i]!r} (0x{obs.view(np.uint32)[i]:08x})")


def step_difference(ref_result, result):
    """None when two step() results are the same bits, else what differs."""
    ref_obs, ref_reward, ref_terminated, ref_truncated, _ = ref_result
    obs, reward, terminated, truncated, _ = result
    diff = obs_difference(ref_obs, obs)
    if diff:
        return diff
    if float_bits(ref_reward) != float_bits(reward):
        return (f"reward: gymnasium {float(ref_reward)!r} ({float(ref_reward).hex()}), "
                f"strider {float(reward)!r} ({float(reward).hex()})")
    if (bool(ref_terminated), bool(ref_truncated)) != (bool(terminated), bool(truncated)):
        return (f"terminated/truncated: gymnasium {bool(ref_terminated)}/{bool(ref_truncated)}, "
                f"strider {bool(terminated)}/{bool(truncated)}")
    return None


def run_episode(ref_env, env, seed, policy, perturb_step=None, trace=None):
    """Resets both (seed None: without one) and steps both with policy's
    actions to the episode's end. Returns (steps, None) or, at the first
    difference, (step, what differs); step 0 is reset(). perturb_step: that
    step's action is changed on strider's side only (to show a difference is
    caught). trace: a list that gets each step's (action, reference obs bytes)."""
    ref_obs, _ = ref_env.reset(seed=seed)
    obs, _ = env.reset(seed=seed)
    diff = obs_difference(ref_obs, obs)
    if diff:
        return 0, f"reset: {diff}"
    step = 0
    while True:
        step += 1
        action = policy(ref_obs)
        ref_result = ref_env.step(action.copy())
        if trace is not None:
            trace.append((action.copy(), ref_result[0].tobytes()))
        result = env.step(perturbed(action) if step == perturb_step else action.copy())
        diff = step_difference(ref_result, result)
        if diff:
            return step, f"{diff}; action {action.tolist()}"
        ref_obs = ref_result[0]
        if ref_result[2] or ref_result[3]:
            return step, None


def perturbed(action):
    changed = action.copy()
    changed[0] = -1.0 if changed[0] > 0 else 1.0
    return changed


def first_step_off_the_trace(ref_env, seed, trace):
    """The first step at which ref_env, reset(seed) and given trace's actions,
    leaves trace's observations; None when it follows it to the end."""
    ref_env.reset(seed=seed)
    for step, (action, obs_bytes) in enumerate(trace, 1):
        obs, _, terminated, truncated, _ = ref_env.step(action.copy())
        if obs.tobytes() != obs_bytes or ((terminated or truncated) and step < len(trace)):
            return step
    return None


def strider_id(gym_id):
    return "strider/" + gym_id


# --- the tests ---------------------------------------------------------------

@pytest.mark.parametrize("policy_name", POLICIES)
@pytest.mark.parametrize("gym_id", IDS)
def test_fresh_episodes_step_the_references_bits(reference, gym_id, policy_name):
    gymnasium, bipedal_walker = reference
    episodes = steps = 0
    for seed in SEEDS:
        ref_env = gymnasium.make(gym_id)
        env = strider.make(strider_id(gym_id))
        n, diff = run_episode(ref_env, env, seed,
                              make_policy(policy_name, bipedal_walker, seed))
        ref_env.close()
        assert diff is None, f"{gym_id} policy {policy_name} seed {seed} step {n}: {diff}"
        episodes += 1
        steps += n
    print(f"\n{gym_id} {policy_name}: {episodes} episodes, {steps} steps, bit-exact")


@pytest.mark.parametrize("gym_id", IDS)
def test_one_env_through_resets_steps_the_references_bits(reference, gym_id):
    gymnasium, _ = reference
    ref_env = gymnasium.make(gym_id)
    env = strider.make(strider_id(gym_id))
    steps, history_dependent = 0, []
    for episode, seed in enumerate(RESET_SEEDS):
        trace = []
        n, diff = run_episode(ref_env, env, seed, RandomPolicy(1000 + episode), trace=trace)
        assert diff is None, (f"{gym_id} through resets: episode {episode} "
                              f"(reset seed {seed}) step {n}: {diff}")
        steps += n
        if seed is not None:
            off = first_step_off_the_trace(gymnasium.make(gym_id), seed, trace)
            if off is not None:
                history_dependent.append(f"episode {episode} (seed {seed}) from step {off}")
    ref_env.close()
    # What makes this test more than the fresh-env one: in the reference, some
    # of these episodes differ from the same seed and actions on a fresh env.
    assert history_dependent, "no episode depends on the earlier ones: a weak sequence"
    print(f"\n{gym_id} through resets: {len(RESET_SEEDS)} episodes, {steps} steps, bit-exact;"
          f" differing from a fresh env: {', '.join(history_dependent)}")


def test_the_comparison_catches_one_changed_action(reference):
    gymnasium, bipedal_walker = reference
    for gym_id in IDS:
        ref_env = gymnasium.make(gym_id)
        env = strider.make(strider_id(gym_id))
        step, diff = run_episode(ref_env, env, 0, RandomPolicy(0), perturb_step=5)
        assert (step, diff is not None) == (5, True), (gym_id, step, diff)
        # The same episode unperturbed (same envs, reset again) matches.
        assert run_episode(ref_env, env, 0, RandomPolicy(0))[1] is None


def test_the_comparison_catches_one_bit():
    ref_obs = np.linspace(-1, 1, 24, dtype=np.float32)
    ref_obs[3] = 0.0
    ref = (ref_obs, -0.25, False, False, {})

    def changed(index, value):
        obs = ref_obs.copy()
        obs[index] = value
        return obs

    assert step_difference(ref, (ref_obs.copy(), -0.25, False, False, {})) is None
    one_ulp = changed(7, np.nextafter(ref_obs[7], np.float32(2)))
    assert step_difference(ref, (one_ulp, -0.25, False, False, {})).startswith("obs[7]")
    negative_zero = changed(3, np.float32(-0.0))
    assert step_difference(ref, (negative_zero, -0.25, False, False, {})).startswith("obs[3]")
    reward = np.nextafter(-0.25, 0.0)
    assert step_difference(ref, (ref_obs, reward, False, False, {})).startswith("reward")
    assert step_difference(ref, (ref_obs, -0.25, True, False, {})).startswith("terminated")
    as_float64 = ref_obs.astype(np.float64)
    assert step_difference(ref, (as_float64, -0.25, False, False, {})).startswith(
        "obs is ndarray float64")
