"""strider under the real Gymnasium (1.4.0, ../shared/third_party/gymnasium-3f0476a8,
put on sys.path by conftest.py before strider is imported):

- gymnasium.utils.env_checker.check_env passes on both ids, raw, through
  strider.make and through gymnasium.make, with no warning it can avoid; and
  the checker catches the issue's failure (a reset that does not seed);
- np_random is the terrain generator, as in Gymnasium's walker: the same
  state after every reset, and draws or a generator set by hand move the next
  terrain in both alike (against Gymnasium's own walker on pybox2d 2.3.10);
- every wrapper of gymnasium.wrappers.vector that applies to a Box env runs on
  strider.make_vec and does what it says; the others are named with why not;
- pickling: an env pickles as its id, keywords, spec and np_random, or
  refuses mid-episode with a clear message; multiprocessing and
  AsyncVectorEnv work with the fork, spawn and forkserver start methods;
- side by side: strider.make_vec over N seeds steps the same bits as
  Gymnasium's SyncVectorEnv of N BipedalWalker-v3 (and Hardcore) envs with
  the same seeds and actions, in each autoreset mode, through resets: every
  observation byte, reward bit, flag, and info entry (final_obs, masks);
- python/examples/first_five_minutes.py (docs/python.md) runs, and its
  walker scores on the vector env what `strider.evaluate` gives.

Skipped, with the reason, only where ../shared's Gymnasium (or, for the
tests against Gymnasium's own walker, pybox2d's prerequisites) is missing.
"""

import copy
import multiprocessing
import os
import pickle
import subprocess
import sys
import warnings

import numpy as np
import pytest

from conftest import BUILD_DIR, ES_POLICY, GYMNASIUM_DIR, SOURCE_DIR, require_gymnasium

gymnasium = require_gymnasium()
import strider  # noqa: E402  after gymnasium is on sys.path (conftest.py)
from gymnasium.utils.env_checker import check_env  # noqa: E402
from gymnasium.vector import AutoresetMode, AsyncVectorEnv, SyncVectorEnv  # noqa: E402
import gymnasium.wrappers.vector as vector_wrappers  # noqa: E402

IDS = ["strider/BipedalWalker-v3", "strider/BipedalWalkerHardcore-v3"]
START_METHODS = ["fork", "spawn", "forkserver"]


def checker_warnings(env):
    """The messages of the warnings check_env gives on env."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    return [str(w.message) for w in caught]


def test_strider_is_built_on_the_real_gymnasium():
    env = strider.make(IDS[0])
    assert isinstance(env, gymnasium.Env)
    assert isinstance(env.observation_space, gymnasium.spaces.Box)
    assert isinstance(strider.make_vec(IDS[0], 2), gymnasium.vector.VectorEnv)
    assert strider.AutoresetMode is AutoresetMode


# --- the checker -------------------------------------------------------------

@pytest.mark.parametrize("env_id", IDS)
def test_check_env_passes_without_warnings(env_id):
    made = {
        "gymnasium.make(...).unwrapped": gymnasium.make(env_id).unwrapped,
        "gymnasium.make(..., render_mode='rgb_array').unwrapped":
            gymnasium.make(env_id, render_mode="rgb_array").unwrapped,
        "strider.make(...)": strider.make(env_id),
        "strider.make(..., history=2)": strider.make(env_id, history=2),
    }
    for how, env in made.items():
        assert checker_warnings(env) == [], how
    # Wrapped, the checker's only warning is its advice to check the raw env.
    wrapped = checker_warnings(gymnasium.make(env_id))
    assert len(wrapped) == 1 and "different from the unwrapped version" in wrapped[0], wrapped


def test_the_checker_catches_a_reset_that_does_not_seed():
    class Unseeded(strider.BipedalWalker):
        def reset(self, *, seed=None, options=None):
            self._np_random = None  # as before issue 27: np_random never set by reset
            return self._env.reset(strider.gym_base.pcg64_state(strider.gym_base.np_random(0)[0]))

    with pytest.raises(AssertionError, match="random number generator to have been generated"):
        check_env(Unseeded())


def test_spec_render_mode_metadata_and_close():
    env = gymnasium.make("strider/BipedalWalkerHardcore-v3", history=3, render_mode="rgb_array")
    spec = env.unwrapped.spec
    assert spec.id == "strider/BipedalWalkerHardcore-v3" and spec.reward_threshold == 300
    assert spec.kwargs == {"hardcore": True, "history": 3, "render_mode": "rgb_array"}
    assert env.spec.max_episode_steps == 2000  # TimeLimit, as Gymnasium's own walker
    again = spec.make()
    assert again.unwrapped.history == 3 and again.render_mode == "rgb_array"
    assert env.metadata == {"render_modes": ["rgb_array"], "render_fps": 50}
    env.reset(seed=0)
    assert env.render().shape == (400, 600, 3)
    env.close()
    env.close()
    assert strider.make("BipedalWalker-v3", max_episode_steps=9).spec.max_episode_steps == 9
    with pytest.raises(ValueError, match="render_mode 'human'"):
        strider.make("BipedalWalker-v3", render_mode="human")


# --- np_random is the terrain generator ---------------------------------------

def pcg64(env):
    return env.unwrapped.np_random.bit_generator.state


def test_np_random_follows_gymnasiums_walker(reference):
    ref_gym, _ = reference
    for env_id in IDS:
        ref = ref_gym.make(env_id.removeprefix("strider/"))
        env = gymnasium.make(env_id)
        for seed in (0, 123, None, 2**40 + 7, None):
            assert ref.reset(seed=seed)[0].tobytes() == env.reset(seed=seed)[0].tobytes()
            assert pcg64(ref) == pcg64(env), (env_id, seed)
        # Draws from np_random between resets move the next terrain in both.
        for e in (ref, env):
            e.unwrapped.np_random.random(3)
        assert ref.reset()[0].tobytes() == env.reset()[0].tobytes()
        # A generator set by hand (one no int seed gives) is the one the next
        # reset draws from.
        for e in (ref, env):
            child = np.random.SeedSequence(99).spawn(1)[0]
            e.unwrapped.np_random = np.random.Generator(np.random.PCG64(child))
        ref_obs, obs = ref.reset()[0], env.reset()[0]
        assert ref_obs.tobytes() == obs.tobytes() and pcg64(ref) == pcg64(env)
        assert obs.tobytes() != env.reset(seed=99)[0].tobytes()


def test_a_generator_of_another_kind_is_refused():
    env = strider.make(IDS[0])
    env.np_random = np.random.Generator(np.random.MT19937(1))
    with pytest.raises(TypeError, match="np_random is a MT19937: strider draws its terrains with "
                                        "numpy's PCG64"):
        env.reset()
    assert env.reset(seed=1)[0].shape == (24,)  # a seed makes a PCG64 generator again


# --- the vector wrappers ------------------------------------------------------

def rollout(envs, steps=120, seed=0, actions_seed=1):
    """Steps envs with seeded random actions, through resets (in DISABLED
    mode, a masked reset of the ended envs before the next step); the
    results, reset's first."""
    rng = np.random.default_rng(actions_seed)
    out = [envs.reset(seed=seed)]
    disabled = envs.metadata["autoreset_mode"] == AutoresetMode.DISABLED
    for _ in range(steps):
        step = envs.step(rng.uniform(-1, 1, (envs.num_envs, 4)).astype(np.float32))
        # A copy of info: RecordEpisodeStatistics' "_episode" is its own array,
        # which a masked reset then clears in place.
        out.append(step[:4] + (copy.deepcopy(step[4]),))
        ended = step[2] | step[3]
        if disabled and ended.any():
            envs.reset(options={"reset_mask": ended})
    return out


def make_vec(n=3, **kwargs):
    """A short-episode strider vector env (resets within a rollout)."""
    return strider.make_vec(IDS[0], n, num_threads=2, max_episode_steps=40, **kwargs)


def episode_statistics(raw, mode):
    """(returns, lengths) of the episodes a raw rollout ends, summed by hand:
    in NEXT_STEP mode the step after an episode's end is its reset."""
    n = len(raw[0][0])
    ret, length, after_end = np.zeros(n), np.zeros(n, int), np.zeros(n, bool)
    ended = []
    for obs, rewards, terminated, truncated, _ in raw[1:]:
        counted = ~after_end if mode == AutoresetMode.NEXT_STEP else np.ones(n, bool)
        ret = np.where(counted, ret + rewards, 0.0)
        length = np.where(counted, length + 1, 0)
        done = terminated | truncated
        ended += [(ret[i], length[i]) for i in np.flatnonzero(done)]
        ret, length = np.where(done, 0.0, ret), np.where(done, 0, length)
        after_end = done
    return ended


@pytest.mark.parametrize("mode", list(AutoresetMode), ids=lambda m: m.value)
def test_record_episode_statistics_in_every_autoreset_mode(mode):
    envs = vector_wrappers.RecordEpisodeStatistics(make_vec(autoreset_mode=mode))
    got = rollout(envs)
    raw = rollout(make_vec(autoreset_mode=mode))
    recorded = []
    for t, (g, r) in enumerate(zip(got[1:], raw[1:]), 1):
        assert np.array_equal(g[0], r[0]) and np.array_equal(g[1], r[1]), t
        done = r[2] | r[3]
        assert ("episode" in g[4]) == done.any(), t
        if done.any():
            assert np.array_equal(g[4]["_episode"], done)
            recorded += list(zip(g[4]["episode"]["r"][done], g[4]["episode"]["l"][done]))
    want = episode_statistics(raw, mode)
    assert recorded == want and len(want) >= 6
    assert list(envs.return_queue) == [r for r, _ in want]


def assert_rollout(name, envs, check, steps=60):
    """Runs a wrapped env through resets beside a raw one; check(raw step,
    wrapped step) must hold at every step."""
    raw = rollout(make_vec(), steps)
    for t, (got, want) in enumerate(zip(rollout(envs, steps)[1:], raw[1:]), 1):
        assert check(want, got), f"{name}, step {t}"


def half(obs):
    return obs * np.float32(0.5)


def wrapper_checks():
    """wrapper name -> (make the wrapped env, check(raw step, wrapped step))."""
    w, single = vector_wrappers, gymnasium.wrappers
    return {
        "DictInfoToList": (lambda: w.DictInfoToList(make_vec()),
                           lambda r, g: isinstance(g[4], list) and len(g[4]) == 3),
        "NormalizeObservation": (lambda: w.NormalizeObservation(make_vec()),
                                 lambda r, g: g[0].dtype == np.float32 and np.abs(g[0]).max() < 50
                                 and not np.array_equal(g[0], r[0])),
        # Scaled by a positive running factor: the signs stay, the values not.
        "NormalizeReward": (lambda: w.NormalizeReward(make_vec()),
                            lambda r, g: np.array_equal(np.sign(g[1]), np.sign(r[1]))
                            and (not r[1].any() or not np.array_equal(g[1], r[1]))),
        "TransformObservation": (lambda: w.TransformObservation(make_vec(), half),
                                 lambda r, g: np.array_equal(g[0], half(r[0]))),
        "VectorizeTransformObservation": (
            lambda: w.VectorizeTransformObservation(make_vec(), single.TransformObservation,
                                                    func=half, observation_space=None),
            lambda r, g: np.array_equal(g[0], half(r[0]))),
        "DtypeObservation": (lambda: w.DtypeObservation(make_vec(), np.float64),
                             lambda r, g: g[0].dtype == np.float64
                             and np.array_equal(g[0], r[0].astype(np.float64))),
        "RescaleObservation": (lambda: w.RescaleObservation(make_vec(), np.float32(-1), np.float32(1)),
                               lambda r, g: g[0].shape == (3, 24) and np.all(np.isfinite(g[0]))
                               and not np.array_equal(g[0], r[0])),
        "ReshapeObservation": (lambda: w.ReshapeObservation(make_vec(), (4, 6)),
                               lambda r, g: np.array_equal(g[0], r[0].reshape(3, 4, 6))),
        "FlattenObservation": (lambda: w.FlattenObservation(make_vec()),
                               lambda r, g: np.array_equal(g[0], r[0])),
        "TransformReward": (lambda: w.TransformReward(make_vec(), lambda x: 2 * x),
                            lambda r, g: np.array_equal(g[1], 2 * r[1])),
        "VectorizeTransformReward": (
            lambda: w.VectorizeTransformReward(make_vec(), single.TransformReward,
                                               func=lambda x: 2 * x),
            lambda r, g: np.array_equal(g[1], 2 * r[1])),
        "ClipReward": (lambda: w.ClipReward(make_vec(), -0.01, 0.01),
                       lambda r, g: np.array_equal(g[1], np.clip(r[1], -0.01, 0.01))),
    }


@pytest.mark.parametrize("name", sorted(wrapper_checks()))
def test_observation_and_reward_wrappers_run_and_do_what_they_say(name):
    make, check = wrapper_checks()[name]
    assert_rollout(name, make(), check)


def double_clipped(a):
    return np.clip(2 * a, -1, 1)


def action_wrappers():
    """wrapper name -> (the wrapped env, what it should turn actions a into)."""
    w, box = vector_wrappers, gymnasium.spaces.Box(-1, 1, (4,), np.float32)
    return {
        "ClipAction": (lambda: w.ClipAction(make_vec()), lambda a: np.clip(a, -1, 1)),
        "RescaleAction": (lambda: w.RescaleAction(make_vec(), np.float32(-2), np.float32(2)), lambda a: a / 2),
        "TransformAction": (lambda: w.TransformAction(make_vec(), double_clipped),
                            double_clipped),
        "VectorizeTransformAction": (
            lambda: w.VectorizeTransformAction(make_vec(), gymnasium.wrappers.TransformAction,
                                               func=double_clipped, action_space=box),
            double_clipped),
    }


@pytest.mark.parametrize("name", sorted(action_wrappers()))
def test_action_wrappers_step_the_transformed_actions(name):
    make, expected = action_wrappers()[name]
    envs, raw = make(), make_vec()
    rng = np.random.default_rng(3)
    envs.reset(seed=4)
    raw.reset(seed=4)
    for t in range(60):
        a = rng.uniform(-2, 2, (3, 4)).astype(np.float32)
        stepped = envs.actions(a.copy())  # what it passes on (it may write into its input)
        assert np.allclose(stepped, expected(a), atol=1e-6), (name, t)
        got, want = envs.step(a.copy()), raw.step(stepped)
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1]), (name, t)


def test_rendering_wrappers_get_the_frames_they_expect(tmp_path):
    envs = make_vec(render_mode="rgb_array")
    envs.reset(seed=0)
    frames = envs.render()
    # What RecordVideo's and HumanRendering's frame captures take of a vector
    # env's render(): a sequence of num_envs RGB frames.
    assert isinstance(frames, tuple) and len(frames) == 3
    assert all(f.shape == (400, 600, 3) and f.dtype == np.uint8 for f in frames)
    assert not np.array_equal(frames[0], frames[1])  # three terrains
    envs.step(np.ones((3, 4)))
    assert not np.array_equal(envs.render()[0], frames[0])
    # Both accept the env, then need a package this machine lacks.
    with pytest.raises(gymnasium.error.DependencyNotInstalled, match="(?i)moviepy is not"):
        vector_wrappers.RecordVideo(make_vec(render_mode="rgb_array"), str(tmp_path / "video"))
    human = vector_wrappers.HumanRendering(make_vec(render_mode="rgb_array"))
    with pytest.raises(gymnasium.error.DependencyNotInstalled, match=r"opencv \(cv2\) is not"):
        human.reset(seed=0)


# Not applicable to a Box-observation, Box-action env, or not installable here.
NOT_APPLICABLE = {
    "FilterObservation": "filters the keys of a Dict or Tuple observation space",
    "GrayscaleObservation": "needs an RGB image observation",
    "ResizeObservation": "needs an image observation",
    "ArrayConversion": "converts to jax or torch arrays: neither is installed (no Debian package)",
    "JaxToNumpy": "jax is not installed (no Debian package)",
    "JaxToTorch": "jax and torch are not installed (no Debian package)",
    "NumpyToTorch": "torch is not installed (no Debian package)",
}
# Applicable, and given the frames they take (tested above), but they need a
# package that is not installed here: moviepy has no Debian package, and
# python3-opencv brings 190 packages.
NEED_A_PACKAGE = {"RecordVideo": "moviepy", "HumanRendering": "opencv (cv2)"}
OTHERS = {"RecordEpisodeStatistics"} | set(NEED_A_PACKAGE)


def test_every_vector_wrapper_is_tested_or_named_with_its_reason():
    tested = set(wrapper_checks()) | set(action_wrappers()) | OTHERS
    assert set(vector_wrappers.__all__) == tested | set(NOT_APPLICABLE)
    assert not tested & set(NOT_APPLICABLE)


# --- pickling and fresh processes ---------------------------------------------

def test_an_env_pickles_as_its_id_keywords_spec_and_generator():
    env = gymnasium.make("strider/BipedalWalkerHardcore-v3", history=2, difficulty=0.5).unwrapped
    copied = pickle.loads(pickle.dumps(env))
    assert copied.hardcore and copied.history == 2 and copied.spec == env.spec
    assert copied.reset(seed=8)[0].tobytes() == env.reset(seed=8)[0].tobytes()
    # After an episode the copy's next reset draws the original's next terrain.
    while not env.step(np.ones(4))[2]:
        pass
    copied = copy.deepcopy(env)
    assert pcg64(copied) == pcg64(env)
    assert copied.reset()[0].tobytes() == env.reset()[0].tobytes()
    assert np.array_equal(copied.terrain()["y"], env.terrain()["y"])


def test_an_env_in_mid_episode_refuses_to_pickle_and_says_why():
    env = strider.make(IDS[0])
    env.reset(seed=0)
    env.step(np.zeros(4))
    with pytest.raises(TypeError, match=r"in the middle of an episode \(step 1\): its Box2D "
                                        r"world cannot be saved. Pickle it before"):
        pickle.dumps(env)
    envs = strider.make_vec(IDS[0], 2, seed=5)
    copied = pickle.loads(pickle.dumps(envs))
    assert np.array_equal(copied.reset()[0], envs.reset()[0])  # make_vec's seed kept
    with pytest.raises(TypeError, match="VectorEnv .* after reset"):
        pickle.dumps(envs)


def test_a_gymnasium_make_env_pickles_with_its_wrappers():
    env = pickle.loads(pickle.dumps(gymnasium.make(IDS[0])))
    assert env.reset(seed=3)[0].tobytes() == strider.make(IDS[0]).reset(seed=3)[0].tobytes()
    assert env.spec.max_episode_steps == 1600


def first_steps(env, seed, steps=30):
    """reset(seed) and `steps` zero-ish actions: the observations' bytes."""
    obs = [env.reset(seed=seed)[0].tobytes()]
    for k in range(steps):
        obs.append(env.step(np.full(4, 0.1 * (k % 3)))[0].tobytes())
    return obs


def run_in_worker(env, seed):
    """In a worker process: the env's first steps from reset(seed)."""
    return first_steps(env, seed)


@pytest.mark.parametrize("method", START_METHODS)
def test_multiprocessing_takes_pickled_envs(method):
    envs = [strider.make(env_id) for env_id in IDS]
    with multiprocessing.get_context(method).Pool(1) as pool:
        got = pool.starmap(run_in_worker, [(e, 40 + k) for k, e in enumerate(envs)])
    assert got == [first_steps(strider.make(e), 40 + k) for k, e in enumerate(IDS)]


def require_cloudpickle():
    """AsyncVectorEnv pickles its env functions with cloudpickle."""
    try:
        import cloudpickle  # noqa: F401
    except ImportError:
        pytest.fail("cloudpickle is missing: AsyncVectorEnv needs it (apt-get install "
                    "python3-cloudpickle; scripts/install-deps.sh build)")


@pytest.mark.parametrize("method", START_METHODS)
def test_async_vector_env_with_every_start_method(method):
    require_cloudpickle()
    # Two ways in: gymnasium.make_vec from the registered spec, and env
    # functions that return envs made (and pickled) in this process.
    made = [strider.make(IDS[0], max_episode_steps=40) for _ in range(2)]
    envs = [
        gymnasium.make_vec(IDS[0], 2, vectorization_mode="async", max_episode_steps=40,
                           vector_kwargs={"context": method}),
        AsyncVectorEnv([lambda e=e: e for e in made], context=method),
    ]
    want = rollout(strider.make_vec(IDS[0], 2, max_episode_steps=40), steps=50)
    for env in envs:
        got = rollout(env, steps=50)
        env.close()
        assert_same_steps(got, want)


def assert_same_steps(got, want):
    """Two rollouts' observations, rewards and flags are the same bits."""
    assert len(got) == len(want)
    for t, (g, w) in enumerate(zip(got, want)):
        fields = range(4) if len(g) == 5 else range(1)  # a step, or a reset's obs
        for k in fields:
            assert np.asarray(g[k]).tobytes() == np.asarray(w[k]).tobytes(), (t, k)


# --- side by side with Gymnasium's own walker, in each autoreset mode ---------

N, STEPS, LIMIT = 8, 300, 90


def info_difference(ref_info, info):
    """None when two vector infos hold the same keys, masks and bytes."""
    if set(ref_info) != set(info):
        return f"info keys: gymnasium {sorted(ref_info)}, strider {sorted(info)}"
    for key in ref_info:
        a, b = ref_info[key], info[key]
        if key == "final_obs":
            same = [(x is None and y is None) or (x is not None and y is not None
                                                   and x.tobytes() == y.tobytes()
                                                   and x.dtype == y.dtype)
                    for x, y in zip(a, b)]
            if len(a) != len(b) or not all(same):
                return f"final_obs differs in rows {[i for i, s in enumerate(same) if not s]}"
        elif isinstance(a, np.ndarray):
            if a.dtype != b.dtype or a.tobytes() != b.tobytes():
                return f"info[{key!r}]: gymnasium {a}, strider {b}"
        elif a != b:
            return f"info[{key!r}]: gymnasium {a!r}, strider {b!r}"
    return None


def step_difference(ref, got):
    for k, name in enumerate(("obs", "rewards", "terminated", "truncated")):
        a, b = ref[k], got[k]
        if a.dtype != b.dtype or a.shape != b.shape or a.tobytes() != b.tobytes():
            return f"{name}: gymnasium {a.dtype}{a.shape}, strider {b.dtype}{b.shape}, rows " \
                   f"{np.flatnonzero((a != b).reshape(len(a), -1).any(axis=1)).tolist()}"
    return info_difference(ref[4], got[4])


def run_side_by_side(ref_gym, gym_id, mode):
    """Steps both vector envs; returns (mismatches, terminations, truncations)."""
    ref = SyncVectorEnv([lambda: ref_gym.make(gym_id, max_episode_steps=LIMIT)] * N,
                        autoreset_mode=mode)
    env = strider.make_vec("strider/" + gym_id, N, num_threads=2, max_episode_steps=LIMIT,
                           autoreset_mode=mode)
    assert env.metadata["autoreset_mode"] == ref.metadata["autoreset_mode"] == mode
    rng = np.random.default_rng(7)
    mismatches = []
    a, b = ref.reset(seed=1000), env.reset(seed=1000)
    if a[0].tobytes() != b[0].tobytes() or a[1] != b[1]:
        mismatches.append("first reset")
    ended = np.zeros(N, bool)
    counts = np.zeros(2, int)
    for t in range(STEPS):
        if mode == AutoresetMode.DISABLED and ended.any():
            seeds = [2000 + t + i if i % 2 else None for i in range(N)] if t % 2 else None
            opts = {"reset_mask": ended.copy()}
            a, b = ref.reset(seed=seeds, options=dict(opts)), env.reset(seed=seeds, options=opts)
            if a[0].tobytes() != b[0].tobytes():
                mismatches.append(f"step {t}: masked reset")
        actions = rng.uniform(-1, 1, (N, 4)).astype(np.float32)
        want, got = ref.step(actions), env.step(actions)
        diff = step_difference(want, got)
        if diff:
            mismatches.append(f"step {t}: {diff}")
        ended = want[2] | want[3]
        counts += [want[2].sum(), want[3].sum()]
    ref.close()
    return mismatches, counts


@pytest.mark.parametrize("mode", list(AutoresetMode), ids=lambda m: m.value)
@pytest.mark.parametrize("gym_id", ["BipedalWalker-v3", "BipedalWalkerHardcore-v3"])
def test_make_vec_steps_gymnasiums_bits_side_by_side(reference, gym_id, mode):
    ref_gym, _ = reference
    mismatches, (terminations, truncations) = run_side_by_side(ref_gym, gym_id, mode)
    assert mismatches == []
    # Through resets of both kinds: falls and time limits (each env ~3 episodes).
    assert terminations >= 4 and truncations >= 4, (terminations, truncations)
    print(f"\n{gym_id} {mode.value}: {N} envs x {STEPS} steps, 0 mismatches, "
          f"{terminations} terminations, {truncations} truncations")


def test_the_side_by_side_comparison_catches_a_difference():
    obs = np.zeros((2, 24), np.float32)
    flags = np.zeros(2, bool)
    base = (obs, np.zeros(2), flags, flags, {})
    assert step_difference(base, base) is None
    one_ulp = obs.copy()
    one_ulp[1, 3] = np.nextafter(np.float32(0), np.float32(1))
    assert step_difference(base, (one_ulp,) + base[1:]).startswith("obs")
    final = np.full(2, None, object)
    final[0] = obs[0]
    info = {"final_obs": final, "_final_obs": np.array([True, False]), "final_info": {},
            "_final_info": np.array([True, False])}
    other = dict(info, final_obs=final.copy())
    other["final_obs"][0] = one_ulp[1]
    assert info_difference(info, info) is None
    assert info_difference(info, other) == "final_obs differs in rows [0]"
    assert info_difference(info, {}).startswith("info keys")


# --- the first five minutes of docs/python.md --------------------------------

def test_the_first_five_minutes_example_runs_and_its_walker_scores_as_evaluate(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = os.pathsep.join([str(BUILD_DIR / "python"), str(GYMNASIUM_DIR)])
    out = subprocess.run([sys.executable, str(SOURCE_DIR / "python" / "examples" /
                                              "first_five_minutes.py")],
                         env=env, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and out.stderr == "", out.stderr
    lines = out.stdout.splitlines()
    assert [line[:2] for line in lines] == ["1.", "2.", "3.", "4.", "5."], out.stdout
    assert "check_env passed" in lines[0]
    # Step 5's walker on the vector env returns what `strider evaluate` does.
    want = strider.evaluate(ES_POLICY, strider.held_out_seeds(8))
    assert f"mean return {want.mean():.2f} (min {want.min():.2f})" in lines[4], lines[4]
