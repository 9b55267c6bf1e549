#!/usr/bin/python3
"""The channel and faults studies' analysis (experiments/channel.yaml and
experiments/faults.yaml, issue 26).

    /usr/bin/python3 scripts/channel_report.py RESULTS_DIR OUT_DIR

`swarm experiment report` runs it last and appends what it prints (Markdown) to
RESULTS_DIR/README.md. It reads the comparisons' JSON under OUT_DIR/eval/, and
tells the two studies apart by their evaluations' names:

  channel: <world>_<axis>_<rule>[-<group>]/<value>.json, world `static` or
           `moving`, axis `burst`, `latency` or `budget`, rule `none` or
           `eta<η>`: every rule is paired by seed with `none` at the same
           world, axis, value and policy. Writes channel.csv and channel.png.
  faults:  faults_<kind>_<count>_ds[-<group>]/{false,true}.json (DS without and
           with reliability discounting) and faults_<kind>_<count>_bayes.json
           (the Bayes-verified map): every fault is paired with the same
           fusion and policy without faults (`none_0`: what the fault costs),
           and discounting with plain DS under the same fault (what it
           recovers). Writes faults.csv and faults.png.

A difference is "above" or "below" 0 when its 95% interval (Student's t,
paired by seed) excludes 0; success rates carry Wilson's interval. No choice is
made on these seeds, so no figure is biased upward by one. Uses Debian's numpy,
scipy and matplotlib, and scripts/freshness_report.py's statistics.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from freshness_report import episode_values, fmt, interval_text, paired, policy_label, signed, summary  # noqa: E402
from multiple_comparisons import Family  # noqa: E402

METRICS = ["success", "verified", "length", "false_claims"]
AXIS_TEXT = {"burst": "burst loss: link.burst.enter (leave 0.2)", "latency": "latency: link.latency.steps",
             "budget": "uplink budget: link.uplink_budget (0: none)"}
FUSION_TEXT = {"ds": "DS", "discount": "DS + discounting", "bayes": "Bayes"}
KIND_TEXT = {"none": "no fault", "false_alarm": "false alarms ×4", "dead": "dead", "stuck": "stuck"}


def comparisons(out_dir):
    """(evaluation id, sweep value or None, comparison JSON) for every comparison file."""
    root = os.path.join(out_dir, "eval")
    for name in sorted(os.listdir(root)):
        path = os.path.join(root, name)
        if name.endswith(".json"):
            with open(path) as f:
                yield name[: -len(".json")], None, json.load(f)
        elif os.path.isdir(path):
            for file in sorted(os.listdir(path)):
                if file.endswith(".json"):
                    with open(os.path.join(path, file)) as f:
                        yield name, file[: -len(".json")], json.load(f)


def episodes_by_policy(comparison):
    return {policy_label(p["spec"]): {e["seed"]: episode_values(e) for e in p["episodes"]}
            for p in comparison["policies"]}


def load(out_dir):
    """The channel study's {(world, axis, rule, value, policy): episodes} and the
    faults study's {(kind, count, fusion, policy): episodes}."""
    channel, faults, policies = {}, {}, []
    for name, value, comparison in comparisons(out_dir):
        base = name.split("-")[0]
        parts = base.split("_")
        for label, episodes in episodes_by_policy(comparison).items():
            if label not in policies:
                policies.append(label)
            if parts[0] == "faults" and len(parts) >= 4:
                kind, count, fusion = "_".join(parts[1:-2]), int(parts[-2]), parts[-1]
                if fusion == "ds":
                    fusion = "discount" if value == "true" else "ds"
                faults[(kind, count, fusion, label)] = episodes
            elif len(parts) == 3 and value is not None:
                world, axis, rule = parts
                channel[(world, axis, rule, float(value), label)] = episodes
    return channel, faults, policies


def rule_text(rule):
    return "no weighting" if rule == "none" else "η = " + rule[3:]


def value_text(axis, value):
    if axis == "budget" and value == 0:
        return "none"
    return f"{value:g}"


def difference_row(d):
    return interval_text(*d, sign=True)


def verdict(d):
    mean, low, high = d
    if math.isnan(low):
        return "—"
    return "above 0" if low > 0 else "below 0" if high < 0 else "not established"


# ---------------------------------------------------------------- channel


def channel_csv(path, data):
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["world", "axis", "value", "rule", "policy", "metric", "n", "mean", "low", "high",
                      "difference", "difference_low", "difference_high"])
        for (world, axis, rule, value, label), episodes in sorted(data.items()):
            base = data.get((world, axis, "none", value, label))
            for metric in METRICS:
                d = paired(episodes, base, metric) if base is not None and rule != "none" else (math.nan,) * 3
                out.writerow([world, axis, f"{value:g}", rule, label, metric, len(episodes)] +
                             [f"{x:.6g}" for x in summary(episodes, metric) + tuple(d)])


def values_of(episodes, metric):
    return {seed: v[metric] for seed, v in episodes.items()}


def channel_tables(data, policies, family):
    worlds = sorted({k[0] for k in data}, key=lambda w: w != "static")
    axes = [a for a in ("burst", "latency", "budget") if any(k[1] == a for k in data)]
    rules = sorted({k[2] for k in data if k[2] != "none"}, key=lambda r: float(r[3:]))
    lines, tally = [], {}
    for world in worlds:
        for axis in axes:
            values = sorted({k[3] for k in data if k[0] == world and k[1] == axis})
            lines.append(f"#### {world} targets, {AXIS_TEXT[axis]}\n")
            lines.append("Success under no weighting, and each η's paired difference from it (the same seeds); "
                         "then the mean length (time to the mission, 300 when it fails) and its difference.\n")
            head = "| value | policy | success (ψ = 1) | " + " | ".join(f"{rule_text(r)} − ψ = 1" for r in rules) + \
                   " | length (ψ = 1) | " + " | ".join(f"length, {rule_text(r)} − ψ = 1" for r in rules) + " |"
            lines += [head, "|---" * (4 + 2 * len(rules)) + "|"]
            for value in values:
                for label in policies:
                    base = data.get((world, axis, "none", value, label))
                    if base is None:
                        continue
                    cells = [value_text(axis, value), label, interval_text(*summary(base, "success"))]
                    lengths = []
                    for rule in rules:
                        episodes = data.get((world, axis, rule, value, label))
                        if episodes is None:
                            cells.append("—")
                            lengths.append("—")
                            continue
                        d = paired(episodes, base, "success")
                        cells.append(difference_row(d) + family.add(values_of(episodes, "success"),
                                                                    values_of(base, "success")))
                        lengths.append(difference_row(paired(episodes, base, "length")) +
                                       family.add(values_of(episodes, "length"), values_of(base, "length")))
                        key = (world, axis, value != values[0])
                        tally.setdefault(key, []).append(verdict(d))
                    cells.append(fmt(summary(base, "length")[0], 1))
                    cells += lengths
                    lines.append("| " + " | ".join(cells) + " |")
            lines.append("")
    return lines, tally


def channel_answer(data, tally, family):
    lines = ["### The answer: does delay from the channel make freshness weighting pay?\n",
             "The tables below: " + family.statement() + " The counts here are of the raw intervals.\n"]
    for (world, axis, channel_on), verdicts in sorted(tally.items()):
        if not channel_on:
            continue
        above = verdicts.count("above 0")
        below = verdicts.count("below 0")
        lines.append(f"- {world} targets, {axis}: of {len(verdicts)} paired comparisons of an η with ψ = 1 "
                     f"(every channel setting but the first, every policy), success is **above 0 in {above}**, "
                     f"below 0 in {below}, not established in {len(verdicts) - above - below}.")
    baseline = [v for (w, a, on), vs in tally.items() if not on for v in vs]
    lines.append(f"- Without the channel (each axis's first value, the same point three times), "
                 f"{baseline.count('above 0')} of {len(baseline)} comparisons are above 0 and "
                 f"{baseline.count('below 0')} below: the blockage alone, as the freshness study found.")
    lines.append("")
    return lines


def channel_plot(path, data, policies):
    worlds = sorted({k[0] for k in data}, key=lambda w: w != "static")
    axes_names = [a for a in ("burst", "latency", "budget") if any(k[1] == a for k in data)]
    rules = sorted({k[2] for k in data}, key=lambda r: -1.0 if r == "none" else float(r[3:]))
    fig, axes = plt.subplots(len(worlds), len(axes_names), figsize=(4.3 * len(axes_names), 3.4 * len(worlds)),
                             squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = ["-", "--", ":"]
    for row, world in enumerate(worlds):
        for col, axis in enumerate(axes_names):
            ax = axes[row][col]
            values = sorted({k[3] for k in data if k[0] == world and k[1] == axis})
            for p, label in enumerate(policies):
                for r, rule in enumerate(rules):
                    points = [(i, summary(data[(world, axis, rule, v, label)], "success")[0])
                              for i, v in enumerate(values) if (world, axis, rule, v, label) in data]
                    if points:
                        ax.plot([x for x, _ in points], [y for _, y in points], marker="o", markersize=3,
                                color=colours[p % len(colours)], linestyle=styles[r % len(styles)],
                                label=f"{label}, {rule_text(rule)}")
            ax.set_xticks(range(len(values)))
            ax.set_xticklabels([value_text(axis, v) for v in values])
            ax.set_title(f"{world}: {AXIS_TEXT[axis]}", fontsize=8)
            ax.set_ylim(-0.02, 1.02)
            ax.set_ylabel("success (seeds 0..199)")
    axes[0][0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def channel_report(results, data, policies):
    channel_csv(os.path.join(results, "channel.csv"), data)
    channel_plot(os.path.join(results, "channel.png"), data, policies)
    family = Family()
    tables, tally = channel_tables(data, policies, family)
    lines = ["## The channel study\n",
             "Drawn by scripts/channel_report.py from the comparisons' episodes: every η is paired by seed with "
             "no weighting (ψ = 1, `aoi.rate: 0`) at the same world, channel setting and policy. All rows, with "
             "targets found and false claims too: channel.csv.\n", "![success against the channel](channel.png)\n"]
    return [family.marked(line) for line in lines + channel_answer(data, tally, family) + tables]


# ---------------------------------------------------------------- faults


def faults_csv(path, data):
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["fault", "count", "fusion", "policy", "metric", "n", "mean", "low", "high",
                      "cost", "cost_low", "cost_high", "recovered", "recovered_low", "recovered_high"])
        for (kind, count, fusion, label), episodes in sorted(data.items()):
            clean = data.get(("none", 0, fusion, label))
            plain = data.get((kind, count, "ds", label))
            for metric in METRICS:
                cost = paired(episodes, clean, metric) if clean is not None and kind != "none" else (math.nan,) * 3
                recovered = paired(episodes, plain, metric) if fusion == "discount" and plain else (math.nan,) * 3
                out.writerow([kind, count, fusion, label, metric, len(episodes)] +
                             [f"{x:.6g}" for x in summary(episodes, metric) + tuple(cost) + tuple(recovered)])


def fault_text(kind, count):
    if kind == "none":
        return KIND_TEXT["none"]
    return f"{KIND_TEXT.get(kind, kind)}, {count} UAV" + ("s" if count > 1 else "")


def fault_order(data):
    return sorted({(k[0], k[1]) for k in data}, key=lambda f: (f[0] != "none", f[0], f[1]))


def faults_tables(data, policies, metric, title, family):
    fusions = [f for f in ("ds", "discount", "bayes") if any(k[2] == f for k in data)]
    lines = [f"#### {title}\n",
             "Each fusion's figure, then (for a fault) its paired difference from the same fusion without "
             "faults; for DS + discounting also its paired difference from plain DS under the same fault.\n"]
    head = "| fault | policy | " + " | ".join(f"{FUSION_TEXT[f]} | − no fault" for f in fusions) + \
           " | discounting − DS |"
    lines += [head, "|---" * (3 + 2 * len(fusions)) + "|"]
    digits = 3 if metric == "success" else 1
    for kind, count in fault_order(data):
        for label in policies:
            if not any((kind, count, f, label) in data for f in fusions):
                continue
            cells = [fault_text(kind, count), label]
            for fusion in fusions:
                episodes = data.get((kind, count, fusion, label))
                clean = data.get(("none", 0, fusion, label))
                if episodes is None:
                    cells += ["—", "—"]
                    continue
                cells.append(fmt(summary(episodes, metric)[0], digits))
                cells.append("—" if kind == "none" or clean is None else
                             interval_text(*paired(episodes, clean, metric), digits=digits, sign=True) +
                             family.add(values_of(episodes, metric), values_of(clean, metric)))
            plain, discounted = data.get((kind, count, "ds", label)), data.get((kind, count, "discount", label))
            cells.append(interval_text(*paired(discounted, plain, metric), digits=digits, sign=True) +
                         family.add(values_of(discounted, metric), values_of(plain, metric))
                         if plain and discounted else "—")
            lines.append("| " + " | ".join(cells) + " |")
    lines.append("")
    return lines


def faults_answer(data, policies):
    lines = ["### The answers: what a fault costs, and whether discounting recovers what Bayes loses\n"]
    for label in policies:
        for kind, count in fault_order(data):
            if kind == "none":
                continue
            parts = []
            for fusion in ("ds", "discount", "bayes"):
                episodes, clean = data.get((kind, count, fusion, label)), data.get(("none", 0, fusion, label))
                if episodes is None or clean is None:
                    continue
                d = paired(episodes, clean, "success")
                parts.append(f"{FUSION_TEXT[fusion]} {signed(d[0])} ({verdict(d)})")
            plain, discounted = data.get((kind, count, "ds", label)), data.get((kind, count, "discount", label))
            recovered = ""
            if plain and discounted:
                d = paired(discounted, plain, "success")
                f = paired(discounted, plain, "false_claims")
                recovered = (f"; discounting − DS: success {interval_text(*d, sign=True)} ({verdict(d)}), "
                             f"false claims {interval_text(*f, digits=1, sign=True)}")
            if parts:
                lines.append(f"- {label}, {fault_text(kind, count)}: success with the fault − without, "
                             + ", ".join(parts) + recovered + ".")
    lines.append("")
    return lines


def faults_plot(path, data, policies):
    faults = [f for f in fault_order(data)]
    fusions = [f for f in ("ds", "discount", "bayes") if any(k[2] == f for k in data)]
    fig, axes = plt.subplots(1, len(policies), figsize=(4.6 * len(policies), 3.6), squeeze=False)
    width = 0.8 / len(fusions)
    for ax, label in zip(axes[0], policies):
        for i, fusion in enumerate(fusions):
            xs, ys = [], []
            for j, (kind, count) in enumerate(faults):
                episodes = data.get((kind, count, fusion, label))
                if episodes is not None:
                    xs.append(j + (i - (len(fusions) - 1) / 2) * width)
                    ys.append(summary(episodes, "success")[0])
            ax.bar(xs, ys, width=width, label=FUSION_TEXT[fusion])
        ax.set_xticks(range(len(faults)))
        ax.set_xticklabels([("none" if k == "none" else f"{k} ×{c}") for k, c in faults], rotation=35, fontsize=7,
                           ha="right")
        ax.set_ylim(0, 1.02)
        ax.set_ylabel("success (seeds 0..199)")
        ax.set_title(label, fontsize=9)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def faults_report(results, data, policies):
    faults_csv(os.path.join(results, "faults.csv"), data)
    faults_plot(os.path.join(results, "faults.png"), data, policies)
    lines = ["## The faults study\n",
             "Drawn by scripts/channel_report.py from the comparisons' episodes, every difference paired by seed. "
             "All rows, with targets found and length too: faults.csv.\n", "![success per fault](faults.png)\n"]
    family = Family()
    tables = faults_tables(data, policies, "success", "Success", family)
    tables += faults_tables(data, policies, "false_claims", "False claims per episode", family)
    lines += faults_answer(data, policies)
    lines += ["The tables below: " + family.statement() + "\n"] + tables
    return [family.marked(line) for line in lines]


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: channel_report.py RESULTS_DIR OUT_DIR")
    results, out_dir = sys.argv[1], sys.argv[2]
    channel, faults, policies = load(out_dir)
    if not channel and not faults:
        sys.exit(f"channel_report.py: no channel or faults comparisons under {out_dir}/eval")
    lines = []
    if channel:
        lines += channel_report(results, channel, [p for p in policies if any(k[4] == p for k in channel)])
    if faults:
        lines += faults_report(results, faults, [p for p in policies if any(k[3] == p for k in faults)])
    print("\n".join(lines))


if __name__ == "__main__":
    main()
