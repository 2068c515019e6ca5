"""Steps per second of strider.make_vec against what a Gymnasium user has:
Gymnasium's own BipedalWalker-v3 (on pybox2d 2.3.10) in SyncVectorEnv and
AsyncVectorEnv, the same number of envs, random actions, resets included
(every contender autoresets in Gymnasium's default NEXT_STEP mode).

The contenders are made once, then measured in turn, round after round, in
one run (the order rotates each round), so that a change in the machine's
load falls on all of them; the script prints each round and the medians.
Beside the wall-clock steps/s it gives the steps per CPU second (this
process's threads, and AsyncVectorEnv's worker processes), which other load
on the machine changes far less.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/against_gymnasium.py

Gymnasium comes from ../shared/third_party/gymnasium-3f0476a8 (or
--gymnasium), pybox2d is built by scripts/pybox2d.sh into <build>/pybox2d
(once, about 30 s) from ../shared/third_party/pybox2d-2.3.10.
"""

import argparse
import os
import pathlib
import statistics
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
from reference_gymnasium import import_gymnasium  # noqa: E402
SHARED = pathlib.Path(os.environ.get("STRIDER_SHARED_DIR", ROOT.parent / "shared"))


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--num-envs", type=int, default=32)
    p.add_argument("--threads", type=int, default=2, help="strider's C++ threads")
    p.add_argument("--seconds", type=float, default=5.0, help="per contender per round")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--no-async", action="store_true", help="leave AsyncVectorEnv out")
    p.add_argument("--build-dir", type=pathlib.Path, default=ROOT / "build")
    p.add_argument("--gymnasium", type=pathlib.Path,
                   default=SHARED / "third_party" / "gymnasium-3f0476a8")
    return p.parse_args()


def contenders(args, gymnasium):
    """name -> a vector env, reset with seed 0."""
    import strider  # after gymnasium is on the path: strider is a gymnasium VectorEnv
    fns = [lambda: gymnasium.make("BipedalWalker-v3")] * args.num_envs
    made = {f"strider.make_vec ({args.threads} threads)":
            strider.make_vec("strider/BipedalWalker-v3", args.num_envs,
                             num_threads=args.threads),
            "gymnasium SyncVectorEnv": gymnasium.vector.SyncVectorEnv(fns)}
    if not args.no_async:
        made["gymnasium AsyncVectorEnv"] = gymnasium.vector.AsyncVectorEnv(fns)
    for envs in made.values():
        envs.reset(seed=0)
    return made


def cpu_seconds(envs):
    """CPU time of this process (all its threads) and of envs' worker
    processes (AsyncVectorEnv's), from /proc."""
    ticks = os.sysconf("SC_CLK_TCK")
    total = time.process_time()
    for process in getattr(envs, "processes", []):
        with open(f"/proc/{process.pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        total += (int(fields[11]) + int(fields[12])) / ticks  # utime, stime
    return total


def steps_per_second(envs, actions, seconds):
    """(env steps per second, per CPU second) of stepping envs with the
    cycled actions."""
    n, start, cpu = 0, time.perf_counter(), cpu_seconds(envs)
    while time.perf_counter() - start < seconds:
        envs.step(actions[n % len(actions)])
        n += 1
    steps = n * envs.num_envs
    return steps / (time.perf_counter() - start), steps / (cpu_seconds(envs) - cpu)


def main():
    args = parse_args()
    gymnasium = import_gymnasium(args.build_dir, args.gymnasium, "against_gymnasium")
    import numpy as np
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (500, args.num_envs, 4)).astype(np.float32)
    made = contenders(args, gymnasium)
    names = list(made)
    print(f"{args.num_envs} envs, random actions, resets included, {args.rounds} rounds of "
          f"{args.seconds:g} s each; load average {os.getloadavg()[0]:.1f} at the start")
    figures = {name: [] for name in names}
    for r in range(args.rounds):
        order = names[r % len(names):] + names[:r % len(names)]
        for name in order:
            figures[name].append(steps_per_second(made[name], actions, args.seconds))
        print(f"round {r + 1} (steps/s, per CPU s): " +
              ", ".join(f"{n} {figures[n][-1][0]:,.0f} / {figures[n][-1][1]:,.0f}"
                        for n in names))
    for envs in made.values():
        envs.close()
    print(f"load average {os.getloadavg()[0]:.1f} at the end\n")
    print(f"{'median':32s} {'steps/s':>10s} {'strider is':>10s} {'per CPU s':>10s} "
          f"{'strider is':>10s}")
    wall = {n: statistics.median(f[0] for f in v) for n, v in figures.items()}
    cpu = {n: statistics.median(f[1] for f in v) for n, v in figures.items()}
    for name in names:
        print(f"{name:32s} {wall[name]:>10,.0f} {wall[names[0]] / wall[name]:>9.1f}x "
              f"{cpu[name]:>10,.0f} {cpu[names[0]] / cpu[name]:>9.1f}x")


if __name__ == "__main__":
    main()
