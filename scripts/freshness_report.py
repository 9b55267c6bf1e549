#!/usr/bin/python3
"""The freshness study's analysis (experiments/freshness.yaml, issue 25).

    /usr/bin/python3 scripts/freshness_report.py RESULTS_DIR OUT_DIR

`swarm experiment report` runs it last and appends what it prints (Markdown) to
RESULTS_DIR/README.md. It reads the comparisons' JSON under OUT_DIR/eval/, one
folder per evaluation named <split>_<blockage>_<rule>[-<group>] (split
`validation` or `test`; rule `none`, `eta<η>`, `law`, `law_buffered` or
`law_fused`; an optional group after '-' lets one point's policies come from
several evaluations) holding one <speed>.json per target speed, and writes to
RESULTS_DIR:

  freshness.csv     per split, blockage, speed, rule and policy: success, targets
                    found, targets found by steps 100 and 200, length, false claims,
                    each with its 95% interval and its difference from the same
                    policy under `none` on the same seeds (paired by seed).
  best_eta.png      the η with the highest success on the validation seeds, per speed.
  success_vs_eta.png  success on the test seeds against η, a line per speed, with the
                    law's success as a dashed line of the same colour.

Choices are made on the validation seeds and reported on the test seeds, so a
chosen η's figure is not biased upward by the choice. Uses Debian's numpy,
scipy and matplotlib.
"""
import csv
import json
import math
import os
import sys
from collections import defaultdict

import matplotlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from multiple_comparisons import Family  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

METRICS = ["success", "verified", "by100", "by200", "length", "false_claims"]
LAW_RULES = ["law", "law_buffered", "law_fused"]
RULE_TEXT = {
    "none": "no weighting (ψ = 1)",
    "law": "the law, fused and buffered",
    "law_buffered": "the law on buffered records only",
    "law_fused": "the law on the fused map only",
}


def rule_text(rule):
    return RULE_TEXT.get(rule, "η = " + rule[3:] if rule.startswith("eta") else rule)


def eta_of(rule):
    """η of a rule: 0 for none, the value for eta<η>, None for the law's."""
    if rule == "none":
        return 0.0
    if rule.startswith("eta"):
        return float(rule[3:])
    return None


def episode_values(episode):
    found = episode.get("verified_at", [])
    return {
        "success": 1.0 if episode["success"] else 0.0,
        "verified": float(episode["verified"]),
        "by100": float(sum(1 for t in found if t <= 100)),
        "by200": float(sum(1 for t in found if t <= 200)),
        "length": float(episode["length"]),
        "false_claims": float(episode["false_claims"]),
    }


def load(out_dir):
    """(split, blockage, rule, speed, policy label) -> {seed: values}."""
    data = {}
    policies = []
    root = os.path.join(out_dir, "eval")
    for name in sorted(os.listdir(root)):
        parts = name.split("_", 2)
        if len(parts) != 3 or parts[0] not in ("validation", "test"):
            continue
        split, blockage, rule = parts
        rule = rule.split("-")[0]
        for file in sorted(os.listdir(os.path.join(root, name))):
            if not file.endswith(".json"):
                continue
            speed = float(file[: -len(".json")])  # the swept targets.speed
            with open(os.path.join(root, name, file)) as f:
                comparison = json.load(f)
            for p in comparison["policies"]:
                label = policy_label(p["spec"])
                if label not in policies:
                    policies.append(label)
                data[(split, blockage, rule, speed, label)] = {
                    e["seed"]: episode_values(e) for e in p["episodes"]}
    return data, policies


def policy_label(spec):
    return os.path.basename(spec[len("torch:"):]) if spec.startswith("torch:") else spec


def mean_interval(values):
    n = len(values)
    mean = float(np.mean(values))
    if n < 2:
        return mean, math.nan, math.nan
    half = stats.t.ppf(0.975, n - 1) * float(np.std(values, ddof=1)) / math.sqrt(n)
    return mean, mean - half, mean + half


def wilson(successes, n):
    if n == 0:
        return math.nan, math.nan
    z = 1.959963984540054
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def summary(episodes, metric):
    values = [v[metric] for v in episodes.values()]
    mean, low, high = mean_interval(values)
    if metric == "success":
        low, high = wilson(sum(values), len(values))
    return mean, low, high


def paired(a, b, metric):
    """Mean of a − b over the seeds both have, with its 95% interval (Student's t)."""
    seeds = sorted(set(a) & set(b))
    return mean_interval([a[s][metric] - b[s][metric] for s in seeds])


def fmt(x, digits=3):
    return "—" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def signed(x, digits=3):
    return "—" if math.isnan(x) else f"{x:+.{digits}f}"


def interval_text(mean, low, high, digits=3, sign=False):
    f = signed if sign else fmt
    return f"{f(mean, digits)} [{f(low, digits)}, {f(high, digits)}]"


def axes_of(data):
    blockages = sorted({k[1] for k in data})
    rules = sorted({k[2] for k in data}, key=lambda r: (eta_of(r) is None, eta_of(r) or 0.0, r))
    speeds = sorted({k[3] for k in data})
    return blockages, rules, speeds


def write_csv(path, data, policies):
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["split", "blockage", "speed", "rule", "policy", "metric", "n", "mean", "low", "high",
                      "difference", "difference_low", "difference_high"])
        for (split, blockage, rule, speed, label), episodes in sorted(data.items()):
            base = data.get((split, blockage, "none", speed, label))
            for metric in METRICS:
                mean, low, high = summary(episodes, metric)
                d = paired(episodes, base, metric) if base is not None and rule != "none" else (math.nan,) * 3
                out.writerow([split, blockage, f"{speed:g}", rule, label, metric, len(episodes)] +
                             [f"{x:.6g}" for x in (mean, low, high) + tuple(d)])


def best_eta(data, blockage, speed, label, split="validation"):
    """The η (0 for none) with the highest success on `split`, ties to more targets, then the smaller η."""
    best = None
    for (s, b, rule, v, p), episodes in data.items():
        if (s, b, v, p) != (split, blockage, speed, label) or eta_of(rule) is None:
            continue
        key = (summary(episodes, "success")[0], summary(episodes, "verified")[0], -eta_of(rule))
        if best is None or key > best[0]:
            best = (key, rule)
    return None if best is None else best[1]


def speed_text(speed):
    return "0 (static)" if speed == 0 else fmt(speed, 2)


def seed_values(episodes, metric):
    return {seed: v[metric] for seed, v in episodes.items()}


def gain_tables(data, policies, blockages, rules, speeds, family):
    """Per blockage and policy, success on the test seeds under each rule and its difference from none."""
    lines = []
    law_rules = [r for r in LAW_RULES if r in rules]
    for blockage in blockages:
        for label in policies:
            if ("test", blockage, "none", speeds[0], label) not in data:
                continue
            lines.append(f"#### {blockage}, {label}: success on the test seeds, − no weighting's (paired)\n")
            lines.append("| speed | none | best η (validation) | its success | − none | " +
                         " | ".join(f"{rule_text(r)} | − none" for r in law_rules) + " |")
            lines.append("|---" * (5 + 2 * len(law_rules)) + "|")
            for speed in speeds:
                base = data.get(("test", blockage, "none", speed, label))
                if base is None:
                    continue
                row = [speed_text(speed), interval_text(*summary(base, "success"))]
                chosen = best_eta(data, blockage, speed, label)
                chosen_test = data.get(("test", blockage, chosen, speed, label)) if chosen else None
                if chosen_test is not None:
                    row += [fmt(eta_of(chosen), 3), interval_text(*summary(chosen_test, "success")),
                            interval_text(*paired(chosen_test, base, "success"), sign=True) +
                            family.add(seed_values(chosen_test, "success"), seed_values(base, "success"))]
                else:
                    row += ["—", "—", "—"]
                for rule in law_rules:
                    episodes = data.get(("test", blockage, rule, speed, label))
                    if episodes is None:
                        row += ["—", "—"]
                        continue
                    row += [interval_text(*summary(episodes, "success")),
                            interval_text(*paired(episodes, base, "success"), sign=True) +
                            family.add(seed_values(episodes, "success"), seed_values(base, "success"))]
                lines.append("| " + " | ".join(row) + " |")
            lines.append("")
    return lines


def answers(data, policies, blockages, rules, speeds):
    """The study's three questions, each with its figures (test seeds, paired by seed)."""
    lines = ["### The questions, with their figures\n"]
    # 1. Is there a regime where weighting beats weighing everything fully?
    wins = []
    for (split, blockage, rule, speed, label), episodes in data.items():
        if split != "test" or rule == "none":
            continue
        base = data.get((split, blockage, "none", speed, label))
        if base is None:
            continue
        mean, low, high = paired(episodes, base, "success")
        if low > 0:
            wins.append((mean, blockage, speed, label, rule, low, high))
    wins.sort(reverse=True)
    lines.append("**1. Where a freshness rule beats no weighting** (test seeds, success, 95% interval of the paired "
                 "difference above 0):\n")
    if not wins:
        lines.append("- nowhere: no rule's paired gain in success over no weighting has an interval above 0.\n")
    for mean, blockage, speed, label, rule, low, high in wins[:12]:
        lines.append(f"- {blockage}, speed {speed_text(speed)}, {label}, {rule_text(rule)}: "
                     f"{signed(mean)} [{signed(low)}, {signed(high)}]")
    if len(wins) > 12:
        lines.append(f"- … and {len(wins) - 12} more (freshness.csv)")
    lines.append("")
    # 2. Does the best η track speed; does the law match or beat it?
    lines.append("**2. The best η per speed** (chosen on the validation seeds by success) **and the law against "
                 "it** (test seeds, law − best η, success, paired):\n")
    lines.append("| blockage | policy | " + " | ".join(f"speed {speed_text(v)}" for v in speeds) + " |")
    lines.append("|---|---" + "|---" * len(speeds) + "|")
    for blockage in blockages:
        for label in policies:
            cells = []
            for speed in speeds:
                chosen = best_eta(data, blockage, speed, label)
                law = data.get(("test", blockage, "law", speed, label))
                chosen_test = data.get(("test", blockage, chosen, speed, label)) if chosen else None
                if chosen is None:
                    cells.append("—")
                    continue
                text = f"η {fmt(eta_of(chosen), 3)}"
                if law is not None and chosen_test is not None:
                    text += "; law " + interval_text(*paired(law, chosen_test, "success"), sign=True)
                cells.append(text)
            if any(c != "—" for c in cells):
                lines.append(f"| {blockage} | {label} | " + " | ".join(cells) + " |")
    lines.append("")
    # 3. Buffered against fused evidence.
    lines.append("**3. Buffered evidence against fused evidence ageing** (test seeds, success − no weighting's, "
                 "paired; the law on buffered records only, on the fused map only, on both):\n")
    lines.append("| blockage | policy | speed | buffered only | fused only | both |")
    lines.append("|---|---|---|---|---|---|")
    for blockage in blockages:
        for label in policies:
            for speed in speeds:
                base = data.get(("test", blockage, "none", speed, label))
                if base is None:
                    continue
                cells = []
                for rule in ("law_buffered", "law_fused", "law"):
                    episodes = data.get(("test", blockage, rule, speed, label))
                    cells.append("—" if episodes is None else interval_text(*paired(episodes, base, "success"),
                                                                            sign=True))
                lines.append(f"| {blockage} | {label} | {speed_text(speed)} | " + " | ".join(cells) + " |")
    lines.append("")
    return lines


def plot_best_eta(path, data, policies, blockages, speeds):
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for blockage in blockages:
        for label in policies:
            points = [(v, best_eta(data, blockage, v, label)) for v in speeds]
            points = [(v, eta_of(r)) for v, r in points if r is not None]
            if points:
                ax.plot([p[0] for p in points], [p[1] for p in points], marker="o",
                        linestyle="-" if blockage == blockages[0] else "--", label=f"{blockage}, {label}")
    ax.set_xlabel("target speed (P(move) a step)")
    ax.set_ylabel("best η on the validation seeds")
    ax.set_yscale("symlog", linthresh=0.005)
    ax.set_ylim(bottom=0)
    ax.set_title("The freshness rate that verifies most, against target speed")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_success_vs_eta(path, data, policies, blockages, rules, speeds):
    etas = [r for r in rules if eta_of(r) is not None]
    panels = [(b, p) for b in blockages for p in policies if ("test", b, "none", speeds[0], p) in data]
    if not panels or not etas:
        return
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.8), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (blockage, label) in zip(axes[0], panels):
        for i, speed in enumerate(speeds):
            xs, ys, lows, highs = [], [], [], []
            for rule in etas:
                episodes = data.get(("test", blockage, rule, speed, label))
                if episodes is None:
                    continue
                mean, low, high = summary(episodes, "success")
                xs.append(eta_of(rule))
                ys.append(mean)
                lows.append(low)
                highs.append(high)
            colour = colours[i % len(colours)]
            ax.plot(xs, ys, marker="o", color=colour, label=f"speed {speed_text(speed)}")
            ax.fill_between(xs, lows, highs, color=colour, alpha=0.15)
            law = data.get(("test", blockage, "law", speed, label))
            if law is not None:
                ax.axhline(summary(law, "success")[0], color=colour, linestyle="--", linewidth=1)
        ax.set_xscale("symlog", linthresh=0.005)
        ax.set_xlim(0, 1.1 * max(eta_of(r) for r in etas))
        ax.set_xlabel("η (0: no weighting)")
        ax.set_ylabel("success rate (test seeds)")
        ax.set_title(f"{blockage}, {label}", fontsize=9)
        ax.set_ylim(-0.02, 1.02)
    axes[0][0].legend(fontsize=7, title="dashed: the law", title_fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: freshness_report.py RESULTS_DIR OUT_DIR")
    results, out_dir = sys.argv[1], sys.argv[2]
    data, policies = load(out_dir)
    if not data:
        sys.exit(f"freshness_report.py: no <split>_<blockage>_<rule> comparisons under {out_dir}/eval")
    blockages, rules, speeds = axes_of(data)
    write_csv(os.path.join(results, "freshness.csv"), data, policies)
    plot_best_eta(os.path.join(results, "best_eta.png"), data, policies, blockages, speeds)
    plot_success_vs_eta(os.path.join(results, "success_vs_eta.png"), data, policies, blockages, rules, speeds)
    lines = ["## The freshness study\n",
             "Drawn by scripts/freshness_report.py from the comparisons' episodes: every difference is paired by "
             "seed against the same policy, blockage and speed without freshness weighting (`none`, ψ = 1); "
             "η is chosen on the validation seeds 10000.. and reported on the test seeds 0.., so its figure is "
             "not biased upward by the choice. All rows: freshness.csv (also targets found by steps 100 and "
             "200, length and false claims).\n",
             "![best η against speed](best_eta.png)\n", "![success against η](success_vs_eta.png)\n"]
    family = Family()
    tables = gain_tables(data, policies, blockages, rules, speeds, family)
    lines += answers(data, policies, blockages, rules, speeds)
    lines += ["### Success per rule\n", family.statement() + " Question 1 above counts the raw intervals.\n"]
    lines += tables
    print("\n".join(family.marked(line) for line in lines))


if __name__ == "__main__":
    main()
