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


def episode_return(env, policy, seed):
    """reset(seed) (None: continue the generator), the policy restarted, one
    episode to its end: its return."""
    obs, _ = env.reset(seed=seed)
    policy.reset()
    ret, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(policy(obs))
        ret += reward
        done = terminated or truncated
    return ret


def python_returns(policy, seeds, hardcore=False):
    # A fresh env per episode, as `strider evaluate`: one env keeps one Box2D
    # world through its resets, as Gymnasium's does, so its third episode on
    # may depend on the earlier ones (SEMANTICS.md 14).
    return [episode_return(strider.BipedalWalker(hardcore=hardcore), policy, seed)
            for seed in seeds]


# configs/a3c_hardcore_conv.toml's network keys in small: convolutions before
# the LSTM, leaky ReLU, a softsign mean, clip_scale inputs.
CONV_KEYS = ('policy = "lstm"\nlstm_size = 8\nhistory = 2\nhidden = [16]\nconv = [6, 4]\n'
             'conv_kernels = [3, 2]\nactivation = "leaky_relu"\nmean_output = "softsign"\n'
             'obs_transform = "clip_scale"\n')
# An A3C mixture (two LSTM experts and a gate, as ES's) in small.
MIXTURE_KEYS = 'policy = "mixture"\nlstm_size = 8\nhidden = [16]\ngate_hidden = 4\n'


@pytest.fixture(scope="module")
def checkpoints(tmp_path_factory):
    """Every kind: the committed ES MLP and A3C walkers, generation 0 of an
    LSTM run, of a history-3 MLP run and of a convolutional LSTM run (random
    initial parameters), and short A3C runs of the convolutional LSTM and of a
    mixture."""
    tmp = tmp_path_factory.mktemp("runs")
    kinds = {"es_mlp": ES_POLICY, "a3c": A3C_POLICY}
    conv = tmp / "conv.toml"
    conv.write_text(CONV_KEYS)
    for name, flags in (("es_lstm", ["--policy", "lstm", "--lstm-size", "8"]),
                        ("es_mlp_history3", ["--history", "3"]),
                        ("es_conv", ["--config", str(conv)])):
        run = tmp / name
        subprocess.run([STRIDER, "train", "--workers", "1", "--quiet", "--out", str(run),
                        "--generations", "0", "--seed", "3"] + flags,
                       check=True, capture_output=True, text=True)
        kinds[name] = run
    mixture = tmp / "mixture.toml"
    mixture.write_text(MIXTURE_KEYS)
    for name, keys in (("a3c_conv", conv), ("a3c_mixture", mixture)):
        run = tmp / name
        subprocess.run([STRIDER, "train", "--algo", "a3c", "--workers", "1", "--quiet", "--out",
                        str(run), "--config", str(keys), "--seed", "3", "--total-steps", "2000",
                        "--envs-per-learner", "2", "--eval-every-steps", "0"],
                       check=True, capture_output=True, text=True)
        kinds[name] = run
    return kinds


@pytest.mark.parametrize("kind", ["es_mlp", "a3c", "es_lstm", "es_mlp_history3", "es_conv",
                                  "a3c_conv", "a3c_mixture"])
def test_a_python_loop_returns_what_strider_evaluate_returns(checkpoints, kind):
    path = checkpoints[kind]
    policy = strider.load_policy(path)
    assert policy.algorithm == ("a3c" if kind.startswith("a3c") else "es")
    assert policy.kind == ("lstm" if kind in ("es_lstm", "es_conv", "a3c_conv") else
                           "mixture" if kind == "a3c_mixture" else "mlp")
    if kind == "a3c_mixture":
        assert policy.description == "mixture of lstm 8, gate 4, history 1, hidden [16]"
    if kind.endswith("conv"):
        assert policy.description == (
            "lstm 8, conv [6, 4] kernels [3, 2], history 2, hidden [16], activation "
            "leaky_relu, mean_output softsign, obs_transform clip_scale")
    want = cli_returns(path, SEEDS)
    assert python_returns(policy, SEEDS) == want
    assert list(strider.evaluate(path, SEEDS)) == want
    assert list(strider.evaluate(str(path), SEEDS, threads=1)) == want
    if kind in ("es_mlp", "a3c"):
        assert min(want) > 300  # the committed walkers walk


def two_episodes_by_hand(path, seed):
    """A single env's first two episodes (reset(seed), then reset()), the
    policy restarted at each: what a vector env's row should give."""
    env, policy = strider.make("BipedalWalker-v3"), strider.load_policy(path)
    return [episode_return(env, policy, reset_seed) for reset_seed in (seed, None)]


def vector_episodes(path, mode, rule):
    """The first two returns of each row of a vector env in `mode`, the
    policy told of episode starts by `rule` ("next_step", "same_step" or
    "disabled": docs/python.md)."""
    policy = strider.load_policy(path)
    envs = strider.make_vec("BipedalWalker-v3", len(SEEDS), seed=SEEDS[0], num_threads=2,
                            autoreset_mode=mode)
    obs, _ = envs.reset()
    n = len(SEEDS)
    returns, ret = [[] for _ in range(n)], np.zeros(n)
    start = np.ones(n, dtype=bool)  # the first call starts every row
    ended = np.zeros(n, dtype=bool)  # ended at the last step
    while min(len(r) for r in returns) < 2:
        obs, rewards, terminated, truncated, _ = envs.step(policy(obs, episode_start=start))
        ret += np.where(ended & (mode == strider.AutoresetMode.NEXT_STEP), 0.0, rewards)
        done = terminated | truncated
        for i in np.flatnonzero(done):
            returns[i].append(ret[i])
        ret[done] = 0.0
        if rule == "next_step":
            start = ended  # this step was the reset of the rows that ended before it
        elif rule == "same_step":
            start = done  # the rows that ended were reset in this step
        else:
            start = done  # disabled: the rows reset by hand just below
            if done.any():
                obs, _ = envs.reset(options={"reset_mask": done})
        ended = done
    return [r[:2] for r in returns]


@pytest.mark.parametrize("mode", list(strider.AutoresetMode), ids=lambda m: m.value)
def test_episode_start_on_the_vector_env_in_each_autoreset_mode(checkpoints, mode):
    # An LSTM, whose state makes a missed or early episode start show.
    path = checkpoints["es_lstm"]
    rule = {strider.AutoresetMode.NEXT_STEP: "next_step",
            strider.AutoresetMode.SAME_STEP: "same_step",
            strider.AutoresetMode.DISABLED: "disabled"}[mode]
    got = vector_episodes(path, mode, rule)
    want = [two_episodes_by_hand(path, s) for s in SEEDS]
    assert got == want
    assert [r[0] for r in got] == cli_returns(path, SEEDS)
    if mode == strider.AutoresetMode.NEXT_STEP:  # SAME_STEP's rule is wrong here
        wrong = vector_episodes(path, mode, "same_step")
        assert [r[0] for r in wrong] == [r[0] for r in want]
        assert [r[1] for r in wrong] != [r[1] for r in want]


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


def test_a_missing_or_damaged_checkpoint_raises_its_kind_naming_the_file(tmp_path):
    # The Status's kind picks the exception: not there, FileNotFoundError (an
    # OSError); damaged, ValueError.
    with pytest.raises(FileNotFoundError, match="nowhere.pb"):
        strider.load_policy(tmp_path / "nowhere.pb")
    with pytest.raises(FileNotFoundError, match="latest.pb"):
        strider.load_policy(tmp_path)  # a run folder without checkpoints/latest.pb
    bad = tmp_path / "bad.pb"
    bad.write_bytes(ES_POLICY.read_bytes()[:100])
    with pytest.raises(ValueError, match="bad.pb"):
        strider.load_policy(bad)
    with pytest.raises(FileNotFoundError, match="nowhere.pb"):
        strider.evaluate(tmp_path / "nowhere.pb", [1])
    with pytest.raises(ValueError, match=r"seeds\[1\] -3 is out of range"):
        strider.evaluate(ES_POLICY, [1, -3])
