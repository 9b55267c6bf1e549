#!/usr/bin/python3
"""Env steps per second from Python beside `swarm bench`'s in-process figures,
in one run (BENCHMARKS.md, "From Python").

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python.py [--seconds 2] [--rounds 3]

An env step is one joint step of all K UAVs, actions drawn at random (in numpy
for the batch: one [N, K] array per call, drawn before the clock starts).
Prints a Markdown table: each figure the median of --rounds, rounds interleaved.
"""
import argparse
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "build" / "python"))
import swarm_dds  # noqa: E402


def cpp_bench(swarm, scenario, seconds):
    """swarm bench on one core: (observations built, no observations) steps/s."""
    out = subprocess.run(["taskset", "-c", "1", swarm, "bench", "--seconds", str(seconds), "--scenario", scenario],
                         check=True, capture_output=True, text=True).stdout
    figures = {}
    for line in out.splitlines():
        if line.startswith("env steps, random policy, observations built"):
            figures["obs"] = float(line.split()[-1])
        elif line.startswith("env steps, random policy, no observations"):
            figures["none"] = float(line.split()[-1])
    return figures


def parallel_env_rate(scenario, seconds):
    env = swarm_dds.parallel_env(scenario, seed=0)
    env.reset()
    rng = np.random.default_rng(0)
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        if not env.agents:
            env.reset()
        env.step({a: int(rng.integers(5)) for a in env.agents})
        steps += 1
    return steps / (time.perf_counter() - start)


def batch_rate(scenario, seconds, observation, threads, copy, envs):
    batch = swarm_dds.VectorEnv(scenario, num_envs=envs, seed=0, observation=observation, threads=threads, copy=copy)
    batch.reset()
    rng = np.random.default_rng(0)
    actions = [rng.integers(0, 5, (envs, batch.uav_count)) for _ in range(64)]
    calls, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        batch.step(actions[calls % 64])
        calls += 1
    return calls * envs / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "default.yaml"))
    parser.add_argument("--swarm", default=str(ROOT / "build" / "bin" / "swarm"))
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--envs", type=int, default=64)
    args = parser.parse_args()

    cases = [("swarm bench (C++, one core), observations built", lambda: cpp_bench(args.swarm, args.scenario,
                                                                                   args.seconds)["obs"]),
             ("swarm bench (C++, one core), no observations", None),
             ("ParallelEnv, planes, dict actions", lambda: parallel_env_rate(args.scenario, args.seconds))]
    for observation in ("compact", "planes", "none"):
        for threads in (1, 2):
            for copy in ((True, False) if observation != "none" else (False,)):
                label = f"VectorEnv N={args.envs}, {observation}, threads={threads}, copy={copy}"
                cases.append((label, lambda o=observation, t=threads, c=copy: batch_rate(
                    args.scenario, args.seconds, o, t, c, args.envs)))
    results = {label: [] for label, _ in cases}
    for _ in range(args.rounds):
        cpp = cpp_bench(args.swarm, args.scenario, args.seconds)
        results[cases[0][0]].append(cpp["obs"])
        results[cases[1][0]].append(cpp["none"])
        for label, run in cases[2:]:
            results[label].append(run())
    print(f"| measurement ({pathlib.Path(args.scenario).name}) | env steps/s (median of {args.rounds}) | rounds |")
    print("|---|---:|---|")
    for label, values in results.items():
        print(f"| {label} | {statistics.median(values):,.0f} | {', '.join(f'{v:,.0f}' for v in values)} |")


if __name__ == "__main__":
    main()
