#!/usr/bin/python3
"""The soak's checks and figures (scripts/soak.sh), from the folder it wrote.

Fails (exit 1) when a finished episode lost a record or fused one twice
(fused + given up != acknowledged), when a lockstep episode's digest is not
`swarm episode`'s on its seed, or when a process that lived 20 minutes or
more moved by more than 5% in resident size or in CPU a tick from its minutes
1-10 to its last 10.
"""
import collections
import json
import os
import statistics
import sys

BOUND = 5.0  # percent
# A process is held to the bound when it lived LONG_LIFE seconds; its windows
# are WINDOW seconds (shorter for a trial: SOAK_LONG_LIFE, SOAK_WINDOW).
LONG_LIFE = int(os.environ.get("SOAK_LONG_LIFE", 1200))
WINDOW = int(os.environ.get("SOAK_WINDOW", 600))


def read_lines(path):
    return [line.split() for line in open(path)] if os.path.exists(path) else []


def episodes(path):
    return [json.loads(line) for line in open(path)] if os.path.exists(path) else []


def check_episodes(name, lines, expected, failures):
    by_seed = {e["seed"]: e["digest"] for e in expected}
    lost = [e for e in lines if e["acked"] != e["fused"] + e["given_up"]]
    for e in lost[:5]:
        failures.append(f"{name}: seed {e['seed']}: fused {e['fused']} + given up {e['given_up']} "
                        f"against acknowledged {e['acked']}")
    faulted = 0
    if expected:
        # An agent killed mid-episode leaves its UAVs hovering until the new
        # one rejoins (docs/dds.md, "Faults"): that episode is another one,
        # and says so in its events. Every other must be swarm episode's.
        for e in lines:
            hovered = " lost at step " in e.get("events", "")
            faulted += hovered
            if not hovered and by_seed.get(e["seed"]) != e["digest"]:
                failures.append(f"{name}: seed {e['seed']}: digest {e['digest']}, swarm episode's {by_seed.get(e['seed'])}")
    return len(lost) == 0, faulted


def percent(early, late):
    return (late - early) / early * 100.0 if early else float("nan")


def slope_per_hour(blocks, rates):
    """The least-squares slope of rates over the blocks' mid times, as % of
    their mean an hour, and the half-width of its 95% interval (t, n − 2)."""
    import scipy.stats
    times = [(b[0][0] + b[-1][0]) / 2 for b in blocks]
    if len(rates) < 3:
        return float("nan"), float("nan")
    fit = scipy.stats.linregress(times, rates)
    mean = statistics.mean(rates)
    half = scipy.stats.t.ppf(0.975, len(rates) - 2) * fit.stderr
    return fit.slope * 3600 / mean * 100, half * 3600 / mean * 100


def main(folder):
    runs = {}
    for name, pid, domain, *args in read_lines(os.path.join(folder, "runs")):
        runs[domain] = {"name": name, "args": " ".join(args), "realtime": "realtime" in args}
    samples = collections.defaultdict(list)  # pid -> [(t, rss, cpu)]
    labels = {}
    for t, pid, domain, rss, cpu, label in read_lines(os.path.join(folder, "samples")):
        samples[pid].append((int(t), int(rss), int(cpu)))
        labels[pid] = (domain, label)
    progress = collections.defaultdict(dict)  # run name -> t -> ticks
    for t, name, _, ticks in read_lines(os.path.join(folder, "progress")):
        progress[name][int(t)] = int(ticks)
    hz = os.sysconf("SC_CLK_TCK")
    failures = []

    print("== the runs")
    for domain, run in sorted(runs.items()):
        name = run["name"]
        lines = episodes(os.path.join(folder, f"{name}.jsonl"))
        expected = episodes(os.path.join(folder, f"{name}.expected.jsonl"))
        exact, faulted = check_episodes(name, lines, expected, failures)
        ticks = sum(e["length"] for e in lines)
        seconds = sum(e["seconds"] for e in lines)
        err = open(os.path.join(folder, f"{name}.err")).read() if os.path.exists(os.path.join(folder, f"{name}.err")) else ""
        restarts = err.count("started it again")
        kills = sum(1 for k in read_lines(os.path.join(folder, "kills")) if k[1] == domain)
        line = (f"{name} (domain {domain}): {run['args']}\n"
                f"  {len(lines)} episodes finished, {ticks} ticks ({ticks / seconds:.0f} ticks/s of stepping); "
                f"{sum(e['fused'] for e in lines)} records fused, {sum(e['given_up'] for e in lines)} given up on board, "
                f"acknowledged {sum(e['acked'] for e in lines)}: {'none lost, none fused twice' if exact else 'MISMATCH'}; "
                f"{sum(e['duplicates'] for e in lines)} duplicates ignored")
        if expected:
            same = not any(f.startswith(name + ":") and "digest" in f for f in failures)
            line += f"; digests = swarm episode's: {'every one' if same else 'NOT ALL'}"
            if faulted:
                line += f" but the {faulted} whose UAVs hovered after their agent was killed"
        line += f"\n  {kills} SIGKILLs, {restarts} restarts reported"
        if run["realtime"]:
            actions = sum(e["length"] for e in lines) * 64
            misses = sum(e["deadline_misses"] for e in lines)
            line += (f"; {misses} actions past their deadline of ~{actions} ({misses / max(actions, 1) * 100:.2f}%), "
                     f"{sum(e['late_uplinks'] for e in lines)} uplinks late; tick latency p50 "
                     f"{statistics.median(e['latency_p50_ms'] for e in lines):.1f} ms (median over episodes), "
                     f"p99 {max(e['latency_p99_ms'] for e in lines):.1f} ms (worst episode)")
        print(line)
    faults = read_lines(os.path.join(folder, "faults"))
    print(f"short runs with a SIGKILLed simulator or launcher: {len(faults)} "
          f"({sum(1 for f in faults if f[1] == 'simulator')} simulator, {sum(1 for f in faults if f[1] == 'launcher')} launcher), "
          "each ended within 10 s with no process left")

    print("\n== every process that lived 20 minutes or more: minutes 1-10 of its life against its last 10")
    print(f"{'run':<4} {'process':<18} {'lived':>7} {'RSS early kB':>13} {'late kB':>9} {'change':>8}   "
          f"{'CPU early':>11} {'late':>11} {'change':>8}")
    shorter = 0
    trends = []
    for pid, points in sorted(samples.items(), key=lambda p: (labels[p[0]], int(p[0]))):
        domain, label = labels[pid]
        if domain not in runs:
            continue
        run = runs[domain]
        first, last = points[0][0], points[-1][0]
        if last - first < LONG_LIFE:
            shorter += 1
            continue
        early = [p for p in points if first + 60 <= p[0] <= first + 60 + WINDOW]
        late = [p for p in points if p[0] >= last - WINDOW]
        rss_early = statistics.median(p[1] for p in early)
        rss_late = statistics.median(p[1] for p in late)

        def cpu_rate(window):
            cpu = (window[-1][2] - window[0][2]) / hz
            if run["realtime"]:
                return cpu / (window[-1][0] - window[0][0]), "s/s"
            ticks = progress[run["name"]]
            stepped = ticks.get(window[-1][0], 0) - ticks.get(window[0][0], 0)
            return cpu / stepped * 1000 if stepped else float("nan"), "ms/tick"

        series = [p for p in points if p[0] >= first + 60]
        blocks = [b for b in (series[i:i + 30] for i in range(0, len(series), 30)) if len(b) == 30]  # 5 minutes each
        rates = [cpu_rate(b)[0] for b in blocks]
        trends.append((run["name"], label, [r / rates[0] for r in rates], slope_per_hour(blocks, rates)))
        cpu_early, unit = cpu_rate(early)
        cpu_late, _ = cpu_rate(late)
        d_rss, d_cpu = percent(rss_early, rss_late), percent(cpu_early, cpu_late)
        print(f"{run['name']:<4} {label:<18} {last - first:>6}s {rss_early:>13.0f} {rss_late:>9.0f} {d_rss:>+7.1f}%   "
              f"{cpu_early:>7.3f} {unit:<7} {cpu_late:>7.3f} {d_cpu:>+7.1f}%")
        for what, d in (("resident size", d_rss), ("CPU a tick", d_cpu)):
            if not abs(d) <= BOUND:
                failures.append(f"{run['name']} {label} (pid {pid}): {what} moved by {d:+.1f}%")
    print(f"({shorter} processes lived under 20 minutes: restarted after a kill, or the short runs' own)")
    print("\n== CPU a tick in 5-minute blocks, against the first (and the least-squares trend, % an hour, 95% interval)")
    for name, label, relative, (slope, half) in trends:
        print(f"{name:<4} {label:<18} {' '.join(f'{r:.2f}' for r in relative)}   trend {slope:+.1f} ± {half:.1f} %/h")

    if failures:
        print("\nFAILED:\n  " + "\n  ".join(failures))
        return 1
    print("\nsoak passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
