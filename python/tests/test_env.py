"""strider.BipedalWalker: Gymnasium's Env API, seed-exact with the reference
(the golden recordings in ../shared/reference/golden), bad input refused."""

import ast
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import strider
from conftest import BUILD_DIR, STRIDER, golden_lines, require_gymnasium


def test_ids_and_bounds_come_from_cpp():
    """One copy of the ids and the spaces' bounds (env/spaces.h): the package
    reads them from the extension, and the registration module, which must not
    import strider, holds the same ids."""
    import strider_gymnasium
    from strider import _strider
    assert strider_gymnasium.IDS == _strider.ENV_IDS
    assert strider_gymnasium.REWARD_THRESHOLD == _strider.REWARD_THRESHOLD
    assert set(strider.ENV_IDS) == set(_strider.ENV_IDS)
    env = strider.make("strider/BipedalWalker-v3", history=2)
    assert np.array_equal(env.observation_space.low, np.tile(_strider.OBS_LOW, 2))
    assert np.array_equal(env.action_space.high, _strider.ACT_HIGH)


def test_spaces_are_the_references():
    env = strider.make("strider/BipedalWalker-v3")
    obs_space, act_space = env.observation_space, env.action_space
    assert obs_space.shape == (24,) and obs_space.dtype == np.float32
    assert act_space.shape == (4,) and act_space.dtype == np.float32
    pi = np.float32(np.pi)
    assert obs_space.low[0] == -pi and obs_space.high[0] == pi
    assert list(obs_space.high[1:4]) == [5, 5, 5] and obs_space.high[8] == 5
    assert obs_space.low[8] == 0 and list(obs_space.low[14:]) == [-1] * 10
    assert list(act_space.low) == [-1] * 4 and list(act_space.high) == [1] * 4
    assert env.max_episode_steps == 1600
    assert strider.make("strider/BipedalWalkerHardcore-v3").max_episode_steps == 2000
    assert strider.make("BipedalWalker-v3").hardcore is False
    with pytest.raises(ValueError, match="unknown environment id 'CartPole-v1'"):
        strider.make("CartPole-v1")


def test_reset_and_step_shapes_and_dtypes():
    env = strider.make("strider/BipedalWalker-v3")
    obs, info = env.reset(seed=3)
    assert obs.shape == (24,) and obs.dtype == np.float32 and info == {}
    obs, reward, terminated, truncated, info = env.step(np.zeros(4, np.float32))
    assert obs.shape == (24,) and obs.dtype == np.float32
    assert isinstance(reward, float) and reward != 0
    assert terminated is False and truncated is False and info == {}
    assert env.elapsed_steps == 1


def test_reset_twice_with_one_seed_gives_the_same_observation():
    env = strider.make("strider/BipedalWalkerHardcore-v3")
    first, _ = env.reset(seed=11)
    for _ in range(30):
        env.step(np.full(4, 0.5))
    again, _ = env.reset(seed=11)
    other, _ = env.reset(seed=12)
    assert np.array_equal(first, again)
    assert not np.array_equal(first, other)


def test_unseeded_resets_continue_the_generator_like_the_reference():
    a, b = strider.make("BipedalWalker-v3"), strider.make("BipedalWalker-v3")
    a.reset(seed=5)
    b.reset(seed=5)
    assert np.array_equal(a.reset()[0], b.reset()[0])
    assert np.array_equal(a.terrain()["y"], b.terrain()["y"])
    # A first reset without a seed draws one (two fresh envs differ).
    c, d = strider.make("BipedalWalker-v3"), strider.make("BipedalWalker-v3")
    c.reset()
    d.reset()
    assert not np.array_equal(c.terrain()["y"], d.terrain()["y"])


@pytest.mark.parametrize("variant", ["normal", "hardcore"])
def test_the_terrain_of_seed_s_is_the_references(variant):
    env = strider.make("strider/BipedalWalkerHardcore-v3" if variant == "hardcore"
                       else "strider/BipedalWalker-v3")
    checked = 0
    for rec in golden_lines("terrain.jsonl"):
        if rec["variant"] != variant:
            continue
        env.reset(seed=rec["seed"])
        t = env.terrain()
        assert np.array_equal(t["x"], np.array(rec["terrain_x"])), rec["seed"]
        assert np.array_equal(t["y"], np.array(rec["terrain_y"])), rec["seed"]
        assert t["init_force_x"] == rec["init_force_x"]
        assert len(t["obstacles"]) == len(rec["obstacles"])
        checked += 1
    assert checked == 30


@pytest.mark.parametrize("hardcore", [False, True])
def test_an_episode_is_the_cpp_engines_step_for_step(hardcore):
    """The reference's random policy (the golden files' action stream) through
    Python gives `strider rollout --policy random`'s episodes: same length,
    same return to the last bit (the C++ program sums the rewards in the same
    order)."""
    cmd = [STRIDER, "rollout", "--policy", "random", "--seeds", "0:3", "--jsonl"]
    out = subprocess.run(cmd + (["--hardcore"] if hardcore else []), check=True,
                         capture_output=True, text=True).stdout
    for line in out.splitlines():
        want = json.loads(line)
        # A fresh env per episode, as `strider rollout` (and a fresh gym.make):
        # one env reset again and again keeps one Box2D world, as Gymnasium's
        # does, and from its third episode on may differ (SEMANTICS.md 14).
        env = strider.BipedalWalker(hardcore=hardcore)
        actions = np.random.Generator(np.random.PCG64(np.random.SeedSequence(10**6 + want["seed"])))
        env.reset(seed=want["seed"])
        ret, steps, done = 0.0, 0, False
        while not done:
            _, reward, terminated, truncated, _ = env.step(
                actions.uniform(-1.0, 1.0, size=4).astype(np.float32).astype(np.float64))
            ret, steps, done = ret + reward, steps + 1, terminated or truncated
        assert (steps, ret, terminated, truncated) == (
            want["steps"], want["ret"], want["terminated"], want["truncated"]), want


def test_the_reset_observation_is_the_references_bit_for_bit():
    """The first observation comes after one physics step, on the reference's
    own Box2D 2.3 (docs/parity.md): the golden reset observations, every bit
    (python/tests/test_gymnasium_parity.py steps whole episodes beside the
    real Gymnasium)."""
    for rec in golden_lines("normal_zero.jsonl"):
        if rec["type"] == "reset":
            env = strider.BipedalWalker()
            obs, _ = env.reset(seed=rec["seed"])
            assert obs.tobytes() == np.array(rec["obs"], np.float32).tobytes(), rec["seed"]


def test_float32_and_list_actions_step_like_float64():
    envs = [strider.make("BipedalWalker-v3") for _ in range(3)]
    rng = np.random.default_rng(0)
    for e in envs:
        e.reset(seed=2)
    for _ in range(50):
        a = rng.uniform(-1, 1, 4).astype(np.float32)
        r64 = envs[0].step(a.astype(np.float64))
        r32 = envs[1].step(a)
        rls = envs[2].step([float(x) for x in a])
        assert np.array_equal(r64[0], r32[0]) and np.array_equal(r64[0], rls[0])
        assert r64[1] == r32[1] == rls[1]


def test_bad_actions_raise_clearly_and_change_nothing():
    env, twin = strider.make("BipedalWalker-v3"), strider.make("BipedalWalker-v3")
    env.reset(seed=4)
    twin.reset(seed=4)
    good = np.array([0.3, -0.2, 0.1, 0.9])
    with pytest.raises(ValueError, match=r"action has shape \(3,\): expected \(4,\)"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match=r"shape \(2, 4\)"):
        env.step(np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"action\[2\] is nan: every entry must be finite"):
        env.step(np.array([0.0, 0.0, np.nan, 0.0]))
    with pytest.raises(ValueError, match=r"action\[0\] is inf"):
        env.step([np.inf, 0, 0, 0])
    with pytest.raises(TypeError, match="dtype int64: pass float32 or float64"):
        env.step(np.zeros(4, dtype=np.int64))
    with pytest.raises(TypeError, match="dtype bool"):
        env.step(np.zeros(4, dtype=bool))
    with pytest.raises(TypeError):
        env.step("left")
    with pytest.raises(TypeError, match="action is None"):
        env.step(None)
    assert env.elapsed_steps == 0
    # Still usable, and in the very state of an env that saw no bad call.
    for _ in range(20):
        a, b = env.step(good), twin.step(good)
        assert np.array_equal(a[0], b[0]) and a[1] == b[1]


def test_bad_seeds_and_options_raise():
    env = strider.make("BipedalWalker-v3")
    with pytest.raises(ValueError, match="out of range"):
        env.reset(seed=-1)
    with pytest.raises(TypeError, match="seed must be an int"):
        env.reset(seed=1.5)
    with pytest.raises(TypeError, match="options must be a dict"):
        env.reset(seed=1, options=3)
    with pytest.raises(ValueError, match="history 0"):
        strider.make("BipedalWalker-v3", history=0)
    with pytest.raises(ValueError, match="hardcore course"):
        strider.make("BipedalWalker-v3", difficulty=0.5)
    with pytest.raises(ValueError, match="unknown obstacle kind 'wall'"):
        strider.make("BipedalWalkerHardcore-v3", obstacles="stump,wall")


def test_stepping_without_a_reset_or_after_the_end_raises_reset_needed():
    env = strider.make("BipedalWalker-v3", max_episode_steps=3)
    with pytest.raises(strider.ResetNeeded, match="call reset"):
        env.step(np.zeros(4))
    env.reset(seed=0)
    for k in range(3):
        _, _, terminated, truncated, _ = env.step(np.zeros(4))
    assert truncated and not terminated
    with pytest.raises(strider.ResetNeeded, match="after the episode ended"):
        env.step(np.zeros(4))
    assert isinstance(strider.ResetNeeded("x"), RuntimeError)
    env.reset(seed=0)
    env.step(np.zeros(4))


def test_a_fall_terminates_with_minus_100():
    env = strider.make("BipedalWalker-v3")
    env.reset(seed=0)
    for _ in range(1600):
        _, reward, terminated, truncated, _ = env.step(np.array([1.0, 1.0, 1.0, 1.0]))
        if terminated or truncated:
            break
    assert terminated and reward == -100.0


def test_history_stacks_the_last_observations_oldest_first():
    env = strider.make("BipedalWalker-v3", history=3)
    plain = strider.make("BipedalWalker-v3")
    assert env.observation_space.shape == (72,)
    assert np.array_equal(env.observation_space.low[24:48], plain.observation_space.low)
    obs, _ = env.reset(seed=1)
    o0, _ = plain.reset(seed=1)
    assert obs.shape == (72,) and not obs[:48].any() and np.array_equal(obs[48:], o0)
    o1 = plain.step(np.zeros(4))[0]
    o2 = plain.step(np.zeros(4))[0]
    env.step(np.zeros(4))
    obs = env.step(np.zeros(4))[0]
    assert np.array_equal(obs, np.concatenate([o0, o1, o2]))


def test_render_returns_an_rgb_frame():
    env = strider.make("BipedalWalker-v3", render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (400, 600, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 5  # sky, terrain, walker...
    env.step(np.ones(4))
    assert env.render(scale=0.5).shape == (200, 300, 3)
    with pytest.raises(ValueError, match="render_mode 'human'"):
        strider.make("BipedalWalker-v3", render_mode="human")


def test_gymnasium_sees_the_registered_ids():
    gymnasium = require_gymnasium()
    env = gymnasium.make("strider/BipedalWalker-v3")
    assert isinstance(env.observation_space, gymnasium.spaces.Box)
    obs, _ = env.reset(seed=0)
    assert obs.tobytes() == strider.make("BipedalWalker-v3").reset(seed=0)[0].tobytes()
    envs = gymnasium.make_vec("strider/BipedalWalkerHardcore-v3", num_envs=2)
    assert isinstance(envs, strider.VectorEnv) and envs.num_envs == 2


WITHOUT_GYMNASIUM = """
import pickle, sys
import numpy as np
import strider
assert "gymnasium" not in sys.modules and strider.GYMNASIUM is False
env = strider.make("BipedalWalkerHardcore-v3", max_episode_steps=2)
assert isinstance(env.observation_space, strider.spaces.Box) and env.spec is None
obs = [env.reset(seed=5)[0], env.reset()[0]]
state = env.np_random.bit_generator.state
assert env.step(np.zeros(4))[3] is False and env.step(np.zeros(4))[3] is True
copied = pickle.loads(pickle.dumps(env))  # after the episode's end
obs.append(copied.reset()[0])
envs = strider.make_vec("BipedalWalker-v3", 2, seed=9, max_episode_steps=1)
assert envs.metadata["autoreset_mode"] is strider.AutoresetMode.NEXT_STEP
envs.reset()
steps = [envs.step(np.zeros((2, 4))) for _ in range(2)]
assert steps[0][3].all() and not steps[1][3].any() and not steps[1][1].any()
same = strider.make_vec("BipedalWalker-v3", 2, seed=9, max_episode_steps=1, autoreset_mode="SameStep")
same.reset()
assert sorted(same.step(np.zeros((2, 4)))[4]) == ["_final_info", "_final_obs", "final_info", "final_obs"]
print(repr(([o.tobytes() for o in obs], state)))
"""


def test_the_module_works_without_gymnasium():
    # A process of its own: conftest.py put gymnasium on this one's path.
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(BUILD_DIR / "python")
    out = subprocess.run([sys.executable, "-c", WITHOUT_GYMNASIUM], env=env,
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    obs, state = ast.literal_eval(out.stdout)  # bytes and a dict of ints, by repr
    here = strider.make("BipedalWalkerHardcore-v3")
    want = [here.reset(seed=5)[0].tobytes(), here.reset()[0].tobytes()]
    assert obs[:2] == want and state == here.np_random.bit_generator.state
    assert obs[2] == here.reset()[0].tobytes()  # the copy continued the generator
