"""strider.load_policy and strider.evaluate: every checkpoint kind gives, in a
Python loop on the Python env, the very returns of `strider evaluate`."""

import json
import subprocess

import numpy as np
import pytest

import strider
from conftest import A3C_POLICY, ES_POLICY, STRIDER

SEEDS = [2**31, 2**31 + 1, 2**31 + 2]  # the first test seeds, as `strider evaluate` uses


def cli_returns(path, seeds):
    """`strider evaluate PATH --seeds A:B --jsonl`: the return of each seed."""
    out = subprocess.run([STRIDER, "evaluate", str(path), "--seeds", f"{seeds[0]}:{seeds[-1] + 1}",
                          "--jsonl", "--threads", "2"], check=True, capture_output=True, text=True)
    lines = [json.loads(line) for line in out.stdout.splitlines()]
    assert [d["seed"] for d in lines] == seeds
    return [d["ret"] for d in lines]


def python_returns(policy, seeds, hardcore=False):
    returns = []
    for seed in seeds:
        # A fresh env per episode, as `strider evaluate`: one env keeps one
        # Box2D world through its resets, as Gymnasium's does, so its third
        # episode on may depend on the earlier ones (SEMANTICS.md 14).
        env = strider.BipedalWalker(hardcore=hardcore)
        obs, _ = env.reset(seed=seed)
        policy.reset()
        ret, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(policy(obs))
            ret += reward
            done = terminated or truncated
        returns.append(ret)
    return returns


@pytest.fixture(scope="module")
def checkpoints(tmp_path_factory):
    """Every kind: the committed ES MLP and A3C walkers, and generation 0 of an
    LSTM run and of a history-3 MLP run (random initial parameters)."""
    tmp = tmp_path_factory.mktemp("runs")
    kinds = {"es_mlp": ES_POLICY, "a3c": A3C_POLICY}
    for name, flags in (("es_lstm", ["--policy", "lstm", "--lstm-size", "8"]),
                        ("es_mlp_history3", ["--history", "3"])):
        run = tmp / name
        subprocess.run([STRIDER, "train", "--workers", "1", "--quiet", "--out", str(run),
                        "--generations", "0", "--seed", "3"] + flags,
                       check=True, capture_output=True, text=True)
        kinds[name] = run
    return kinds


@pytest.mark.parametrize("kind", ["es_mlp", "a3c", "es_lstm", "es_mlp_history3"])
def test_a_python_loop_returns_what_strider_evaluate_returns(checkpoints, kind):
    path = checkpoints[kind]
    policy = strider.load_policy(path)
    assert policy.algorithm == ("a3c" if kind == "a3c" else "es")
    assert policy.kind == ("lstm" if kind == "es_lstm" else "mlp")
    want = cli_returns(path, SEEDS)
    assert python_returns(policy, SEEDS) == want
    assert list(strider.evaluate(path, SEEDS)) == want
    assert list(strider.evaluate(str(path), SEEDS, threads=1)) == want
    if kind in ("es_mlp", "a3c"):
        assert min(want) > 300  # the committed walkers walk


def test_batched_calls_on_the_vector_env_give_the_same_returns(checkpoints):
    path = checkpoints["es_lstm"]
    policy = strider.load_policy(path)
    envs = strider.make_vec("BipedalWalker-v3", len(SEEDS), seed=SEEDS[0], num_threads=2)
    obs, _ = envs.reset()
    returns = np.zeros(len(SEEDS))
    first = np.ones(len(SEEDS), dtype=bool)  # still in its first episode
    start = np.ones(len(SEEDS), dtype=bool)
    while first.any():
        obs, rewards, terminated, truncated, _ = envs.step(policy(obs, episode_start=start))
        returns += np.where(first, rewards, 0.0)
        start = terminated | truncated
        first &= ~start
    assert list(returns) == cli_returns(path, SEEDS)


def test_the_policy_is_deterministic_and_checks_its_input():
    policy = strider.load_policy(ES_POLICY)
    obs = strider.make("BipedalWalker-v3").reset(seed=0)[0]
    batch = np.stack([obs, obs * 0.5])
    a = policy(batch)
    assert a.shape == (2, 4) and a.dtype == np.float32 and np.all(np.abs(a) <= 1)
    policy.reset()
    assert np.array_equal(policy(batch), a)
    assert np.array_equal(strider.load_policy(ES_POLICY)(batch.astype(np.float64)), a)
    assert policy(obs).shape == (4,)
    with pytest.raises(ValueError, match="history=1"):
        policy(np.zeros((2, 48), np.float32))
    with pytest.raises(TypeError, match="dtype int64"):
        policy(np.zeros(24, np.int64))
    with pytest.raises(ValueError, match="not finite"):
        policy(np.full(24, np.nan, np.float32))
    with pytest.raises(ValueError, match="episode_start"):
        policy(batch, episode_start=np.ones(3, bool))


def test_a_missing_or_damaged_checkpoint_raises_naming_the_file(tmp_path):
    with pytest.raises(ValueError, match="nowhere.pb"):
        strider.load_policy(tmp_path / "nowhere.pb")
    bad = tmp_path / "bad.pb"
    bad.write_bytes(ES_POLICY.read_bytes()[:100])
    with pytest.raises(ValueError, match="bad.pb"):
        strider.load_policy(bad)
    with pytest.raises(ValueError, match="nowhere.pb"):
        strider.evaluate(tmp_path / "nowhere.pb", [1])
    with pytest.raises(ValueError, match=r"seeds\[1\] -3 is out of range"):
        strider.evaluate(ES_POLICY, [1, -3])
