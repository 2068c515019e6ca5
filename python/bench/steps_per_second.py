"""Steps/s of strider's environments through Python, against the C++
single-thread loop in the same run (random actions, resets included):

    PYTHONPATH=build/python /usr/bin/python3 python/bench/steps_per_second.py [--seconds 3]

Rows: the single env (strider.make) and the vector env (strider.make_vec) at
num_envs 1, 8, 32 with 1 and 2 threads. Actions are drawn ahead of time, so
the figures are the environments' and the bindings', not numpy's RNG. The C++
figure is measured before and after the Python rows (their mean is quoted,
both are printed) since a shared machine's speed drifts. Each row also gives
its steps per CPU second of the process (all its threads): the binding's cost
per step whatever the load. Prints the load average: on a busy machine the
wall-clock figures are not a quiet machine's (threads get no free core)."""

import argparse
import os
import time

import numpy as np

import strider


def load():
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def timed(run):
    """(steps/s of wall-clock time, steps per CPU second of this process's
    threads): the second tells what the threads would do on free cores."""
    c0 = time.process_time()
    steps, elapsed = run()
    return steps / elapsed, steps / (time.process_time() - c0)


def cpp(seconds, hardcore):
    return timed(lambda: strider.cpp_steps_per_second(seconds, hardcore))


def single(seconds, hardcore):
    return timed(lambda: single_steps(seconds, hardcore))


def single_steps(seconds, hardcore):
    env = strider.BipedalWalker(hardcore=hardcore)
    actions = np.random.default_rng(0).uniform(-1, 1, (4096, 4)).astype(np.float32)
    env.reset(seed=0)
    steps, t0 = 0, time.perf_counter()
    while True:
        for a in actions:
            _, _, terminated, truncated, _ = env.step(a)
            if terminated or truncated:
                env.reset()
        steps += len(actions)
        elapsed = time.perf_counter() - t0
        if elapsed >= seconds:
            return steps, elapsed


def vector(seconds, hardcore, num_envs, threads):
    return timed(lambda: vector_steps(seconds, hardcore, num_envs, threads))


def vector_steps(seconds, hardcore, num_envs, threads):
    envs = strider.make_vec("strider/BipedalWalkerHardcore-v3" if hardcore
                            else "strider/BipedalWalker-v3", num_envs, seed=0,
                            num_threads=threads)
    actions = np.random.default_rng(0).uniform(-1, 1, (256, num_envs, 4)).astype(np.float32)
    envs.reset()
    steps, t0 = 0, time.perf_counter()
    while True:
        for a in actions:
            envs.step(a)
        steps += len(actions) * num_envs
        elapsed = time.perf_counter() - t0
        if elapsed >= seconds:
            return steps, elapsed


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seconds", type=float, default=3.0, help="per row (default 3)")
    p.add_argument("--hardcore", action="store_true")
    o = p.parse_args()
    print(f"load average at the start: {load()} ({os.cpu_count()} cores)")
    before = cpp(o.seconds, o.hardcore)
    rows = [("single env (strider.make)", 1, single(o.seconds, o.hardcore))]
    for n in (1, 8, 32):
        for t in (1, 2):
            if t <= n:
                rows.append((f"make_vec num_envs {n:2d}, {t} thread(s)", t,
                             vector(o.seconds, o.hardcore, n, t)))
    after = cpp(o.seconds, o.hardcore)
    base = (before[0] + after[0]) / 2
    base_cpu = (before[1] + after[1]) / 2
    print(f"C++ single thread: {base:9,.0f} steps/s (before {before[0]:,.0f}, after "
          f"{after[0]:,.0f}); {base_cpu:,.0f} steps per CPU second")
    for name, _, (sps, cpu) in rows:
        print(f"{name:38s} {sps:9,.0f} steps/s  {sps / base:5.2f}x C++ | "
              f"{cpu:9,.0f} per CPU second {cpu / base_cpu:5.2f}x")
    print(f"load average at the end: {load()}")
    one = next(s for n, _, (s, _) in rows if n.startswith("make_vec num_envs  1"))
    top = next(s for n, _, (s, _) in rows if n.startswith("make_vec num_envs 32, 2"))
    print(f"targets: 1 env through Python {one / base:.0%} of C++ (>= 80%); "
          f"32 envs on 2 threads {top / base:.2f}x (>= 1.8x)")


if __name__ == "__main__":
    main()
