#!/usr/bin/python3
"""Loss on the wire (issue 40, item 3): `swarm run` at 0, 1, 5 and 10% datagram
loss (--wire-loss), for K = 3 and K = 16 UAVs on the default scenario, in
lockstep and in real time at 10 Hz (--tick-hz). Prints, as a Markdown table for
BENCHMARKS.md: ticks/s, p50/p99 tick latency, actions past their deadline (real
time), duplicates ignored, and whether records fused plus those given up equal
the acknowledged sum; in lockstep also whether the digest equals `swarm
episode`'s on the same seeds (it must, at any loss). Exits 1 if a run loses a
record or, in lockstep, parts from `swarm episode`.

usage: scripts/wire_loss_bench.py [--build DIR] [--episodes N] [--realtime-episodes N]
                                  [--losses 0,10,50,100] [--uavs 3,16] [--modes lockstep,realtime]
Timing needs a quiet machine: stop background work (SIGSTOP) while it runs.
"""
import argparse
import os
import re
import subprocess
import sys

SCENARIO = "scenarios/default.yaml"
SEED = 31000


def run(cmd, env=None):
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=1800, env=env)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stdout}\n{done.stderr}")
    return done.stdout


def number(pattern, text, default=None):
    m = re.search(pattern, text)
    if not m:
        if default is not None:
            return default
        sys.exit(f"no match for {pattern!r} in:\n{text}")
    return m.groups() if len(m.groups()) > 1 else m.group(1)


def measure(swarm, mode, uavs, loss, episodes, domain, tick_hz, recovery):
    cmd = [swarm, "run", SCENARIO, "--quiet", "--mode", mode, "--episodes", str(episodes), "--seed", str(SEED),
           "--domain", str(domain), "--wire-loss", str(loss), "--set", f"uavs.count={uavs}",
           "--set", f"dds.tick_hz={tick_hz}"]
    env = dict(os.environ)
    env.pop("SWARM_DDS_RECOVERY", None)
    if recovery:
        env["SWARM_DDS_RECOVERY"] = recovery
    out = run(cmd, env)
    ticks, seconds, rate = number(r"(\d+) ticks in ([\d.]+) s of stepping = (\d+) ticks/s", out)
    p50, p99 = number(r"p50 ([\d.]+) ms .*p99 ([\d.]+) ms", out)
    duplicates = int(number(r"(\d+) duplicates? ignored", out))
    fused, acked = (int(x) for x in number(r"(\d+) records? fused, acknowledged sequence numbers sum to (\d+)", out))
    given_up = int(number(r"\((\d+) of them given up on board\)", out, "0"))
    misses = int(number(r"(\d+) actions? missed their deadline", out, "0"))
    digest = number(r"digest ([0-9a-f]{16})", out)
    return {"ticks": int(ticks), "seconds": float(seconds), "rate": int(rate), "p50": float(p50), "p99": float(p99),
            "duplicates": duplicates, "whole": fused + given_up == acked, "fused": fused, "acked": acked,
            "misses": misses, "actions": int(ticks) * uavs, "digest": digest}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--episodes", type=int, default=10, help="lockstep episodes a cell (default 10)")
    parser.add_argument("--realtime-episodes", type=int, default=2, help="real-time episodes a cell (default 2)")
    parser.add_argument("--losses", default="0,10,50,100", help="per mille (default 0,10,50,100)")
    parser.add_argument("--uavs", default="3,16")
    parser.add_argument("--modes", default="lockstep,realtime")
    parser.add_argument("--tick-hz", type=int, default=10, help="real time's clock (default 10)")
    parser.add_argument("--domain", type=int, default=203)
    args = parser.parse_args()
    swarm = f"{args.build}/bin/swarm"
    losses = [int(x) for x in args.losses.split(",")]
    failures = []
    print("| K | mode | wire loss | recovery | ticks/s | p50 tick ms | p99 tick ms | past deadline | duplicates | "
          "fused + given up = acked | digest = `swarm episode` |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for uavs in (int(x) for x in args.uavs.split(",")):
        reference = {}
        for mode in args.modes.split(","):
            episodes = args.episodes if mode == "lockstep" else args.realtime_episodes
            if mode == "lockstep":
                out = run([swarm, "episode", SCENARIO, "--policy", "coverage-greedy", "--episodes", str(episodes),
                           "--seed", str(SEED), "--set", f"uavs.count={uavs}"])
                reference = number(r"digest ([0-9a-f]{16})", out)
            # Lossless, the loopback keeps Cyclone's lazy timing; the fast
            # timing that a lossy run gets is measured lossless too, for its cost.
            cells = [(loss, None) for loss in losses] + ([(0, "fast")] if 0 in losses else [])
            for loss, forced in cells:
                m = measure(swarm, mode, uavs, loss, episodes, args.domain, args.tick_hz, forced)
                recovery = forced or ("fast" if loss > 0 else "lazy")
                same = m["digest"] == reference if mode == "lockstep" else None
                if not m["whole"]:
                    failures.append(f"K={uavs} {mode} {loss}‰: fused {m['fused']} against acknowledged {m['acked']}")
                if same is False:
                    failures.append(f"K={uavs} lockstep {loss}‰: digest {m['digest']} ≠ swarm episode's {reference}")
                deadline = f"{m['misses']} of {m['actions']} ({100 * m['misses'] / m['actions']:.2f}%)" \
                    if mode == "realtime" else "–"
                print(f"| {uavs} | {mode if mode == 'lockstep' else f'real time {args.tick_hz} Hz'} | {loss / 10:g}% "
                      f"| {recovery} | {m['rate']} "
                      f"| {m['p50']:.2f} | {m['p99']:.2f} | {deadline} | {m['duplicates']} | "
                      f"{'yes' if m['whole'] else 'NO'} ({m['fused']}) | "
                      f"{'–' if same is None else ('yes' if same else 'NO')} |", flush=True)
    for f in failures:
        print("FAILED:", f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
