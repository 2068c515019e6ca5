"""strider.make_vec: batched steps on C++ threads with Gymnasium's vector
conventions (the three autoreset modes with final_obs / final_info and their
masks, reset_mask, seed + i), against single envs reset by hand.
(test_gymnasium.py steps it beside Gymnasium's own vector envs.)"""

import pickle

import numpy as np
import pytest

import strider

NEXT_STEP, SAME_STEP, DISABLED = (strider.AutoresetMode.NEXT_STEP, strider.AutoresetMode.SAME_STEP,
                                  strider.AutoresetMode.DISABLED)


def test_spaces_and_shapes():
    envs = strider.make_vec("strider/BipedalWalker-v3", 5, seed=0, num_threads=2)
    assert envs.num_envs == 5 and envs.num_threads == 2
    assert envs.single_observation_space.shape == (24,)
    assert envs.single_action_space.shape == (4,)
    assert envs.observation_space.shape == (5, 24) and envs.action_space.shape == (5, 4)
    assert envs.observation_space.dtype == np.float32
    obs, info = envs.reset()
    assert obs.shape == (5, 24) and obs.dtype == np.float32 and info == {}
    obs, rewards, terminated, truncated, info = envs.step(np.zeros((5, 4), np.float32))
    assert obs.shape == (5, 24) and obs.dtype == np.float32
    assert rewards.shape == (5,) and rewards.dtype == np.float64
    assert terminated.dtype == bool and truncated.dtype == bool and info == {}
    assert strider.make_vec("BipedalWalker-v3", 3, history=2).single_observation_space.shape \
        == (48,)


def test_environment_i_gets_seed_plus_i():
    envs = strider.make_vec("strider/BipedalWalkerHardcore-v3", 4, seed=100, num_threads=2)
    single = strider.make("strider/BipedalWalkerHardcore-v3")
    obs, _ = envs.reset()
    for i in range(4):
        assert np.array_equal(obs[i], single.reset(seed=100 + i)[0])
    again, _ = envs.reset(seed=100)
    assert np.array_equal(obs, again)
    listed, _ = envs.reset(seed=[103, 102, 101, 100])
    assert np.array_equal(listed, obs[::-1])


class Singles:
    """The reference sequence: one strider.make env per row, reset by hand
    as each autoreset mode says."""

    def __init__(self, seeds, max_steps, mode):
        self.envs = [strider.make("BipedalWalker-v3", max_episode_steps=max_steps)
                     for _ in seeds]
        self.obs = [env.reset(seed=s)[0] for env, s in zip(self.envs, seeds)]
        self.pending = [False] * len(seeds)
        self.mode = mode

    def step(self, actions):
        """[(obs, reward, terminated, truncated, final obs or None)] per row."""
        return [self.step_one(i, a) for i, a in enumerate(actions)]

    def step_one(self, i, action):
        env = self.envs[i]
        if self.pending[i]:  # NEXT_STEP: this step is the reset
            self.pending[i] = False
            self.obs[i] = env.reset()[0]
            return self.obs[i], 0.0, False, False, None
        obs, r, te, tr, _ = env.step(action)
        final = None
        if (te or tr) and self.mode == SAME_STEP:
            final, obs = obs, env.reset()[0]
        self.pending[i] = (te or tr) and self.mode == NEXT_STEP
        self.obs[i] = obs
        return obs, r, te, tr, final

    def reset_rows(self, mask, seeds):
        for i in np.flatnonzero(mask):
            self.obs[i] = self.envs[i].reset(seed=seeds[i])[0]
        return np.stack(self.obs)


def check_final_obs(info, done, want):
    """SAME_STEP's info: present only when a row ended, as Gymnasium's."""
    assert ("final_obs" in info) == done.any()
    if not done.any():
        return
    assert set(info) == {"final_obs", "_final_obs", "final_info", "_final_info"}
    assert info["final_info"] == {}
    assert np.array_equal(info["_final_obs"], done) and np.array_equal(info["_final_info"], done)
    for i, (_, _, _, _, final) in enumerate(want):
        if done[i]:
            assert info["final_obs"][i].dtype == np.float32
            assert np.array_equal(info["final_obs"][i], final)
        else:
            assert info["final_obs"][i] is None


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("mode", [NEXT_STEP, SAME_STEP, DISABLED], ids=lambda m: m.value)
def test_each_autoreset_mode_against_single_envs_reset_by_hand(mode, threads):
    n, max_steps = 3, 7
    rng = np.random.default_rng(1)
    envs = strider.make_vec("BipedalWalker-v3", n, seed=20, num_threads=threads,
                            max_episode_steps=max_steps, autoreset_mode=mode)
    assert envs.metadata["autoreset_mode"] == mode
    singles = Singles([20, 21, 22], max_steps, mode)
    assert np.array_equal(envs.reset()[0], np.stack(singles.obs))
    ended = 0
    for t in range(24):
        a = rng.uniform(-1, 1, (n, 4))
        obs, rewards, terminated, truncated, info = envs.step(a)
        want = singles.step(a)
        done = terminated | truncated
        for i, (w_obs, w_r, w_te, w_tr, _) in enumerate(want):
            assert np.array_equal(obs[i], w_obs), (t, i)
            assert rewards[i] == w_r and terminated[i] == w_te and truncated[i] == w_tr
        if mode == SAME_STEP:
            check_final_obs(info, done, want)
        else:
            assert info == {}
        if mode == DISABLED and done.any():
            seeds = [None, 90 + t, None]
            got, _ = envs.reset(seed=seeds, options={"reset_mask": done})
            assert np.array_equal(got, singles.reset_rows(done, seeds))
        ended += done.sum()
    # 7-step episodes end at steps 7, 14, 21 (NEXT_STEP: 7, 15, 23, a step
    # going to each reset).
    assert ended == 3 * n


def test_next_step_ignores_the_action_of_the_reset_step():
    envs = strider.make_vec("BipedalWalker-v3", 2, seed=3, max_episode_steps=2)
    first, _ = envs.reset()
    for a in (np.zeros((2, 4)), np.zeros((2, 4))):
        envs.step(a)
    obs, rewards, terminated, truncated, _ = envs.step(np.full((2, 4), 0.7))
    again = strider.make_vec("BipedalWalker-v3", 2, seed=3, max_episode_steps=2)
    again.reset()
    for a in (np.zeros((2, 4)), np.zeros((2, 4))):
        again.step(a)
    other = again.step(-np.ones((2, 4)))
    assert np.array_equal(obs, other[0]) and not rewards.any()
    assert not (terminated | truncated).any()


def test_disabled_mode_refuses_to_step_an_ended_episode():
    envs = strider.make_vec("BipedalWalker-v3", 3, seed=0, max_episode_steps=2,
                            autoreset_mode="Disabled")
    envs.reset()
    envs.step(np.zeros((3, 4)))
    last = envs.step(np.zeros((3, 4)))
    assert last[3].all()
    with pytest.raises(strider.ResetNeeded, match="environment 0's episode ended .*'reset_mask'.*nothing was stepped"):
        envs.step(np.zeros((3, 4)))
    obs, _ = envs.reset(options={"reset_mask": np.array([True, False, True])})
    assert np.array_equal(obs[1], last[0][1])  # the row not reset keeps its observation
    with pytest.raises(strider.ResetNeeded, match="environment 1's"):
        envs.step(np.zeros((3, 4)))


def test_bad_autoreset_modes_and_masks_raise():
    with pytest.raises(ValueError, match="autoreset_mode 'next'.*NEXT_STEP"):
        strider.make_vec("BipedalWalker-v3", 2, autoreset_mode="next")
    envs = strider.make_vec("BipedalWalker-v3", 2, seed=0)
    with pytest.raises(strider.ResetNeeded, match="before the first reset"):
        envs.reset(options={"reset_mask": np.array([True, False])})
    envs.reset()
    for mask, error, match in [([True, False], TypeError, "numpy array"),
                               (np.ones(3, bool), ValueError, r"shape \(2,\)"),
                               (np.ones(2, int), TypeError, "dtype bool"),
                               (np.zeros(2, bool), ValueError, "at least one True")]:
        with pytest.raises(error, match=match):
            envs.reset(options={"reset_mask": mask})
    with pytest.raises(TypeError, match="options must be a dict"):
        envs.reset(options=[1])


def test_render_gives_one_frame_per_env_and_pickling_keeps_the_arguments():
    envs = strider.make_vec("BipedalWalker-v3", 2, seed=7, render_mode="rgb_array",
                            autoreset_mode=SAME_STEP)
    copied = pickle.loads(pickle.dumps(envs))
    assert copied.metadata["autoreset_mode"] == SAME_STEP and copied.render_mode == "rgb_array"
    with pytest.raises(strider.ResetNeeded, match="render"):
        envs.render()
    assert np.array_equal(envs.reset()[0], copied.reset()[0])
    frames = envs.render()
    assert len(frames) == 2 and frames[0].shape == (400, 600, 3)
    with pytest.raises(TypeError, match="after reset"):
        pickle.dumps(envs)


def test_one_thread_and_two_give_the_same_steps():
    runs = []
    for threads in (1, 2):
        envs = strider.make_vec("BipedalWalkerHardcore-v3", 6, seed=3, num_threads=threads)
        envs.reset()
        rng = np.random.default_rng(7)
        steps = [envs.step(rng.uniform(-1, 1, (6, 4)).astype(np.float32))[:4]
                 for _ in range(100)]
        runs.append(steps)
    for a, b in zip(*runs):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)


def test_bad_actions_raise_and_step_no_environment():
    envs = strider.make_vec("BipedalWalker-v3", 3, seed=5, num_threads=2)
    twin = strider.make_vec("BipedalWalker-v3", 3, seed=5, num_threads=1)
    envs.reset()
    twin.reset()
    with pytest.raises(ValueError, match=r"actions has shape \(4,\): expected \(3, 4\)"):
        envs.step(np.zeros(4))
    with pytest.raises(ValueError, match=r"shape \(2, 4\)"):
        envs.step(np.zeros((2, 4)))
    bad = np.zeros((3, 4))
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"actions\[2, 1\] is nan.*nothing was stepped"):
        envs.step(bad)
    with pytest.raises(TypeError, match="dtype int32"):
        envs.step(np.zeros((3, 4), np.int32))
    strided = np.zeros((3, 8))[:, ::2]  # not contiguous: read in place
    a, b = envs.step(strided + 0.25), twin.step(np.full((3, 4), 0.25))
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_step_before_reset_raises():
    envs = strider.make_vec("BipedalWalker-v3", 2, autoreset_mode=SAME_STEP)
    with pytest.raises(strider.ResetNeeded, match="call reset"):
        envs.step(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="num_envs 0"):
        strider.make_vec("BipedalWalker-v3", 0)
    with pytest.raises(ValueError, match="3 seeds for 2"):
        envs.reset(seed=[1, 2, 3])
