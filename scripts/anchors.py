"""The anchors: the two published BipedalWalkerHardcore walkers scored beside
strider's on strider's test seeds, in strider's exact env and in the real
Gymnasium (issue 26, docs/hardcore.md "The anchors").

    PYTHONPATH=build/python /usr/bin/python3 scripts/anchors.py \\
        --estool /work/.mirror/hardmaru+estool/repo \\
        --dgriff /work/.mirror/dgriff777+a3c_continuous/repo

The published walkers are read from git mirrors of their repositories (a
session's `fetch github:hardmaru/estool` and `fetch
github:dgriff777/a3c_continuous` bring them; `git clone --mirror` of the same
addresses does too), at the commits pinned below, and never written into the
repository:
  - estool: hardmaru/estool, zoo/bipedhard.256.16.v3.json (a 40-40 tanh MLP,
    2,804 parameters, raw observations in, tanh actions out), as its
    model.py runs it;
  - dgriff: dgriff777/a3c_continuous at e47c8e0,
    trained_models/BipedalWalkerHardcore-v2.dat (its A3C_CONV: 4 stacked
    observations clipped to +-3.15 and scaled to +-10, four 1-D
    convolutions with leaky ReLU 0.1, an LSTM cell of 128, softsign mean),
    loaded with Debian's python3-torch and run noise-free, as its
    player_util.action_test does.
Either is left out (and the script says so) when its mirror is not given.
strider's walkers are .pb checkpoints (--strider, default the committed
hardcore walkers), run through strider.load_policy.

Every walker plays the same episodes: test seeds 2^31 + j, j < --episodes
(no run trains or selects on them), BipedalWalkerHardcore-v3, the true
reward, to the 2,000-step time limit. In strider's env and in Gymnasium
(1.4.0 from ../shared/third_party on pybox2d 2.3.10, built by
scripts/pybox2d.sh) the episodes are the same bit for bit, so both columns
must agree; the script prints both so that anyone can see they do. Each
episode runs in a fresh env (the reference's trajectory of reset(seed), the
one `strider evaluate` plays); --one-env plays them all in one env instead,
as a user's loop over reset(seed) does, and since Gymnasium keeps its Box2D
world across resets its figures then differ a little (both envs alike).
Prints a table (mean, std, falls, finishes, episodes >= 300, mean length)
and, with --json, writes every episode's figures.
"""

import argparse
import io
import json
import math
import os
import pathlib
import statistics
import subprocess
import sys
import time

from reference_gymnasium import import_gymnasium

ROOT = pathlib.Path(__file__).resolve().parents[1]
SHARED = pathlib.Path(os.environ.get("STRIDER_SHARED_DIR", ROOT.parent / "shared"))
TEST_SEED_BASE = 1 << 31
ENV_ID = "BipedalWalkerHardcore-v3"

ESTOOL = {"repo": "https://github.com/hardmaru/estool",
          "commit": "4533644af15feb60e651d71836a6f6409f14d10e",
          "path": "zoo/bipedhard.256.16.v3.json"}
DGRIFF = {"repo": "https://github.com/dgriff777/a3c_continuous",
          "commit": "e47c8e077e45b884eb5207df084baf156717df2d",
          "path": "trained_models/BipedalWalkerHardcore-v2.dat"}


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--estool", type=pathlib.Path, help="a git mirror of hardmaru/estool")
    p.add_argument("--dgriff", type=pathlib.Path,
                   help="a git mirror of dgriff777/a3c_continuous")
    p.add_argument("--strider", type=pathlib.Path, nargs="*",
                   default=[ROOT / "policies" / "es_hardcore_walker.pb",
                            ROOT / "policies" / "a3c_hardcore_walker.pb"],
                   help="strider checkpoints (missing ones are left out)")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--envs", default="strider,gymnasium",
                   help="which envs: strider, gymnasium or both (comma-separated)")
    p.add_argument("--build-dir", type=pathlib.Path, default=ROOT / "build")
    p.add_argument("--gymnasium", type=pathlib.Path,
                   default=SHARED / "third_party" / "gymnasium-3f0476a8")
    p.add_argument("--json", type=pathlib.Path, help="write every episode's figures here")
    p.add_argument("--one-env", action="store_true",
                   help="play every episode in one env, reset with each seed, as a user's "
                        "loop would (Gymnasium keeps its Box2D world across resets, so an "
                        "episode then depends on the ones before it); default: a fresh env "
                        "per episode, each the reference's trajectory of reset(seed), as "
                        "`strider evaluate` plays them")
    return p.parse_args()


def git_show(mirror, source):
    """The bytes of source's file at its commit in the git mirror; exits
    saying what to fetch when the mirror lacks it."""
    spec = f"{source['commit']}:{source['path']}"
    out = subprocess.run(["git", "--git-dir", str(mirror_git_dir(mirror)), "show", spec],
                         capture_output=True)
    if out.returncode != 0:
        sys.exit(f"anchors: {mirror} has no {spec} ({out.stderr.decode().strip()}); "
                 f"give a mirror of {source['repo']} (git clone --mirror {source['repo']})")
    return out.stdout


def mirror_git_dir(path):
    """A bare mirror is its own git dir; a checkout has .git inside."""
    return path / ".git" if (path / ".git").exists() else path


class EstoolPolicy:
    """estool's Model.get_action for the 'bipedhard' game: h = act(h W + b)
    over 24 -> 40 -> 40 -> 4, tanh on every layer, W stored (in, out)
    row-major then b, layer by layer."""

    def __init__(self, params):
        import numpy as np
        shapes = [(24, 40), (40, 40), (40, 4)]
        self.layers, k = [], 0
        for n_in, n_out in shapes:
            w = np.array(params[k:k + n_in * n_out]).reshape(n_in, n_out)
            k += n_in * n_out
            b = np.array(params[k:k + n_out])
            k += n_out
            self.layers.append((w, b))
        if k != len(params):
            sys.exit(f"anchors: estool's file holds {len(params)} parameters, "
                     f"its 24-40-40-4 network {k}")

    def reset(self):
        pass

    def __call__(self, obs):
        import numpy as np
        h = np.array(obs).flatten()
        for w, b in self.layers:
            h = np.tanh(np.matmul(h, w) + b)
        return h


def dgriff_network(torch):
    """A module with A3C_CONV's layers and parameter names (so that its
    state dict loads), written from its description."""
    nn = torch.nn

    class Net(nn.Module):
        def __init__(self):
            super().__init__()
            self.conv1 = nn.Conv1d(4, 32, 3, stride=1, padding=1)
            self.conv2 = nn.Conv1d(32, 32, 3, stride=1, padding=1)
            self.conv3 = nn.Conv1d(32, 64, 2, stride=1, padding=1)
            self.conv4 = nn.Conv1d(64, 64, 1, stride=1)
            self.lstm = nn.LSTMCell(1600, 128)
            self.critic_linear = nn.Linear(128, 1)
            self.actor_linear = nn.Linear(128, 4)
            self.actor_linear2 = nn.Linear(128, 4)

        def mean(self, frames, state):
            x = frames.unsqueeze(0)
            for conv in (self.conv1, self.conv2, self.conv3, self.conv4):
                x = torch.nn.functional.leaky_relu(conv(x), 0.1)
            h, c = self.lstm(x.view(1, -1), state)
            return torch.nn.functional.softsign(self.actor_linear(h)), (h, c)

    return Net()


class DgriffPolicy:
    """The A3C walker noise-free: 4 observations stacked (the first one 4
    times at an episode's start), each clipped to +-3.15 and scaled to +-10
    in float32 as its MaxMinFilter, the mean clamped to [-1, 1]."""

    def __init__(self, data):
        import torch
        self.torch = torch
        torch.set_num_threads(1)
        state = torch.load(io.BytesIO(data), map_location="cpu")
        if not isinstance(state, dict):
            state = state.state_dict()
        self.net = dgriff_network(torch)
        self.net.load_state_dict(state)
        self.net.eval()
        self.frames = []

    def reset(self):
        self.frames = []

    def __call__(self, obs):
        import numpy as np
        ob = np.float32(obs).clip(-3.15, 3.15)
        ob = (((ob - -3.15) * (10.0 - -10.0)) / (3.15 - -3.15)) + -10.0
        if not self.frames:
            self.frames = [ob] * 4
            self.state = (self.torch.zeros(1, 128), self.torch.zeros(1, 128))
        else:
            self.frames = self.frames[1:] + [ob]
        with self.torch.no_grad():
            frames = self.torch.from_numpy(np.stack(self.frames, axis=0)).float()
            mean, self.state = self.net.mean(frames, self.state)
        return self.torch.clamp(mean, -1.0, 1.0).numpy()[0]


def episode(env, policy, seed):
    """(return, steps, how it ended: 'fall', 'finish' or 'time-out')."""
    import numpy as np
    obs, _ = env.reset(seed=seed)
    policy.reset()
    total, steps = 0.0, 0
    while True:
        action = np.asarray(policy(obs), dtype=np.float32)
        obs, reward, terminated, truncated, _ = env.step(action)
        total += float(reward)
        steps += 1
        if terminated:
            return total, steps, "fall" if reward == -100 else "finish"
        if truncated:
            return total, steps, "time-out"


def main():
    args = parse_args()
    envs = [e for e in args.envs.split(",") if e]
    if any(e not in ("strider", "gymnasium") for e in envs):
        sys.exit(f"anchors: --envs takes strider and/or gymnasium, not {args.envs}")
    gymnasium = (import_gymnasium(args.build_dir, args.gymnasium, "anchors")
                 if "gymnasium" in envs else None)
    import strider  # after gymnasium: strider's env is then a gymnasium.Env

    walkers = {}
    if args.estool:
        params = json.loads(git_show(args.estool, ESTOOL))[0]
        walkers["estool bipedhard.256.16.v3 (ES, 40-40 MLP)"] = lambda: EstoolPolicy(params)
    else:
        print("anchors: no --estool mirror, so hardmaru/estool's walker is left out")
    if args.dgriff:
        try:
            import torch  # noqa: F401
        except ImportError:
            sys.exit("anchors: dgriff's walker needs torch: apt-get install python3-torch")
        data = git_show(args.dgriff, DGRIFF)
        walkers["dgriff777 a3c_continuous (A3C, conv + LSTM)"] = lambda: DgriffPolicy(data)
    else:
        print("anchors: no --dgriff mirror, so dgriff777/a3c_continuous's walker is left out")
    for path in args.strider:
        if path.exists():
            # load_policy's callable has reset() and __call__(obs), as the others.
            walkers[f"strider {path.name}"] = lambda p=path: strider.load_policy(p)
        else:
            print(f"anchors: {path} is missing, left out")

    for name, source in (("estool", ESTOOL), ("dgriff", DGRIFF)):
        if getattr(args, name):
            print(f"{name}: {source['repo']} at {source['commit']}, {source['path']}")
    seeds = [TEST_SEED_BASE + j for j in range(args.episodes)]
    print(f"{args.episodes} test episodes (seeds 2^31 + j), {ENV_ID}, true reward; "
          f"envs: {', '.join(envs)}; "
          + ("one env through every reset" if args.one_env else "a fresh env per episode"))
    makers = {"strider": lambda: strider.make(f"strider/{ENV_ID}"),
              "gymnasium": lambda: gymnasium.make(ENV_ID)}
    rows, episodes = [], {}
    for name, make_policy in walkers.items():
        for env_name in envs:
            env, policy = makers[env_name](), make_policy()
            start, results = time.perf_counter(), []
            for k, seed in enumerate(seeds):
                if k > 0 and not args.one_env:
                    env.close()
                    env = makers[env_name]()
                results.append(episode(env, policy, seed))
                if (k + 1) % 10 == 0 or k + 1 == len(seeds):
                    print(f"  {name} in {env_name}: {k + 1}/{len(seeds)} episodes, mean "
                          f"{statistics.fmean(r[0] for r in results):.2f}, "
                          f"{time.perf_counter() - start:.0f} s", file=sys.stderr, flush=True)
            env.close()
            episodes[f"{name} | {env_name}"] = [
                {"seed": s, "return": r, "steps": n, "end": e}
                for s, (r, n, e) in zip(seeds, results)]
            returns = [r[0] for r in results]
            rows.append((name, env_name, statistics.fmean(returns),
                         statistics.pstdev(returns) if len(returns) > 1 else 0.0,
                         sum(r[2] == "fall" for r in results),
                         sum(r[2] == "finish" for r in results),
                         sum(r >= 300 for r in returns),
                         statistics.fmean(r[1] for r in results)))
    print()
    print("| walker | env | mean | std | falls | finishes | episodes >= 300 | mean steps |")
    print("|---|---|---|---|---|---|---|---|")
    for name, env_name, mean, std, falls, finishes, over, steps in rows:
        print(f"| {name} | {env_name} | {mean:.2f} | {std:.1f} | {falls} | {finishes} | "
              f"{over} | {steps:.0f} |")
    for name in walkers:
        runs = [episodes.get(f"{name} | {e}") for e in ("strider", "gymnasium")]
        if all(runs):
            same = sum(a == b for a, b in zip(*runs))
            print(f"{name}: {same} of {len(seeds)} episodes the same in both envs "
                  "(return bit for bit, steps, end)")
            if same != len(seeds):
                print(f"anchors: {name}'s episodes differ between strider's env and "
                      "Gymnasium's", file=sys.stderr)
    if args.json:
        tmp = args.json.with_suffix(args.json.suffix + ".tmp")
        tmp.write_text(json.dumps(episodes, indent=1) + "\n")
        tmp.replace(args.json)


if __name__ == "__main__":
    main()
