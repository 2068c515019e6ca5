"""strider.make_vec: batched steps on C++ threads with Gymnasium's vector
conventions (SAME_STEP autoreset, final_obs / final_info, seed + i)."""

import numpy as np
import pytest

import strider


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


def step_singles(seeds, actions, max_steps):
    """The reference sequence: single envs, reset by hand when an episode ends."""
    singles = [strider.make("BipedalWalker-v3", max_episode_steps=max_steps) for _ in seeds]
    for env, s in zip(singles, seeds):
        env.reset(seed=s)
    out = []
    for a in actions:
        step = []
        for env, row in zip(singles, a):
            obs, r, te, tr, _ = env.step(row)
            final = None
            if te or tr:
                final, obs = obs, env.reset()[0]
            step.append((obs, r, te, tr, final))
        out.append(step)
    return out


@pytest.mark.parametrize("threads", [1, 2])
def test_autoreset_same_step_with_the_final_observation(threads):
    n, max_steps = 3, 7
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, (16, n, 4))
    envs = strider.make_vec("BipedalWalker-v3", n, seed=20, num_threads=threads,
                            max_episode_steps=max_steps)
    envs.reset()
    want = step_singles([20, 21, 22], actions, max_steps)
    ended = 0
    for t, a in enumerate(actions):
        obs, rewards, terminated, truncated, info = envs.step(a)
        done = terminated | truncated
        assert ("final_obs" in info) == done.any()
        for i, (w_obs, w_r, w_te, w_tr, w_final) in enumerate(want[t]):
            assert np.array_equal(obs[i], w_obs), (t, i)
            assert rewards[i] == w_r and terminated[i] == w_te and truncated[i] == w_tr
            if done[i]:
                ended += 1
                assert info["_final_obs"][i] and info["_final_info"][i]
                assert np.array_equal(info["final_obs"][i], w_final)
                assert info["final_info"][i]["episode"]["l"] == max_steps
            elif "final_obs" in info:
                assert info["final_obs"][i] is None and not info["_final_obs"][i]
    assert ended == 2 * n  # steps 7 and 14 of every env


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
    envs = strider.make_vec("BipedalWalker-v3", 2)
    with pytest.raises(strider.ResetNeeded, match="call reset"):
        envs.step(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="num_envs 0"):
        strider.make_vec("BipedalWalker-v3", 0)
    with pytest.raises(ValueError, match="3 seeds for 2"):
        envs.reset(seed=[1, 2, 3])
