#!/usr/bin/python3
"""Evaluates policies on the same seeds and prints 95% confidence intervals.

    scripts/evaluate.py --policy greedy --policy torch:FILE [--episodes 200] [--seed 0]
                        [--scenario scenarios/default.yaml] [--swarm build/bin/swarm]

Every policy plays episodes seed, seed+1, ... (`swarm episode --json`). For each
policy: mean return, success rate, targets verified and length with a 95%
interval (mean ± 1.96·s/√n; Wilson's interval for the success rate); then, for
each later policy, the paired differences against the first on the same seeds
(mean ± 1.96·s_d/√n). Debian's python3 (no third-party modules).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

METRICS = [("return", "return"), ("success", "success rate"), ("verified", "targets verified"),
           ("length", "length"), ("false_claims", "false claims")]


def episodes(swarm, scenario, policy, count, seed):
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([swarm, "episode", scenario, "--policy", policy, "--episodes", str(count), "--seed", str(seed),
                        "--json", out.name, "--quiet"], check=True, stdout=subprocess.DEVNULL)
        with open(out.name) as lines:
            return [json.loads(line) for line in lines if line.strip()]


def mean_interval(values):
    n = len(values)
    mean = sum(values) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    half = 1.96 * sd / math.sqrt(n)
    return mean, mean - half, mean + half


def wilson(successes, n):
    z = 1.96
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return p, centre - half, centre + half


def value(record, key):
    return float(record[key]) if key != "success" else (1.0 if record[key] else 0.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--policy", action="append", required=True)
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--scenario", default="scenarios/default.yaml")
    parser.add_argument("--swarm", default=os.path.join(os.path.dirname(__file__), "..", "build", "bin", "swarm"))
    args = parser.parse_args()
    if args.episodes < 2:
        sys.exit("evaluate.py: --episodes must be at least 2")
    runs = {p: episodes(args.swarm, args.scenario, p, args.episodes, args.seed) for p in args.policy}
    print(f"scenario {args.scenario}, seeds {args.seed}..{args.seed + args.episodes - 1}, 95% intervals\n")
    for policy, records in runs.items():
        print(policy)
        for key, name in METRICS:
            values = [value(r, key) for r in records]
            if key == "success":
                m, lo, hi = wilson(sum(values), len(values))
            else:
                m, lo, hi = mean_interval(values)
            print(f"  {name:18s} {m:10.3f}  [{lo:.3f}, {hi:.3f}]")
    first = args.policy[0]
    for policy in args.policy[1:]:
        print(f"\n{policy} − {first}, paired by seed")
        for key, name in METRICS:
            diffs = [value(a, key) - value(b, key) for a, b in zip(runs[policy], runs[first])]
            m, lo, hi = mean_interval(diffs)
            print(f"  {name:18s} {m:+10.3f}  [{lo:+.3f}, {hi:+.3f}]")


if __name__ == "__main__":
    main()
