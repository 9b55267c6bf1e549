#!/usr/bin/python3
"""Figures of an experiment report (swarm experiment report), from its CSVs.

    /usr/bin/python3 scripts/plot_experiment.py results/<name>

curves.csv   -> curves.png: mean return, success rate and episode length against
                env steps, one line per training (the mean over its seeds) with a
                95% band across seeds (Student's t) when it has two or more.
<eval>.csv   -> <eval>.png: return, success, targets found and length per policy
                with 95% intervals; against the swept key when the evaluation
                sweeps one.
<eval>_steps.csv -> <eval>_steps.png: return, success rate and targets found
                reached by each step budget t, 95% bands (the paper's Figure 3).
pareto.csv   -> pareto.png: success rate against false claims per episode, one
                point per setting with its 95% intervals, the Pareto front joined.
Uses Debian's python3-matplotlib and python3-scipy; no network.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from scipy import stats  # noqa: E402

PANELS = [("return", "return"), ("success", "success rate"), ("verified", "targets found"),
          ("length", "episode length (steps)")]


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def mean_band(columns):
    """Mean and 95% t-interval across seeds, point by point."""
    means, lows, highs = [], [], []
    for values in zip(*columns):
        values = [v for v in values if not math.isnan(v)]
        if not values:
            means.append(math.nan), lows.append(math.nan), highs.append(math.nan)
            continue
        m = sum(values) / len(values)
        if len(values) > 1:
            s = math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))
            h = stats.t.ppf(0.975, len(values) - 1) * s / math.sqrt(len(values))
        else:
            h = 0.0
        means.append(m), lows.append(m - h), highs.append(m + h)
    return means, lows, highs


def save(fig, axes, title, path):
    """A figure's legend (on its first panel), title and PNG."""
    axes[0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_curves(directory):
    rows = read(os.path.join(directory, "curves.csv"))
    runs = {}
    for r in rows:
        runs.setdefault(r["training"], {}).setdefault(r["seed"], []).append(r)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    for training, seeds in runs.items():
        shortest = min(len(v) for v in seeds.values())
        steps = [number(r["env_steps"]) for r in next(iter(seeds.values()))[:shortest]]
        for ax, (key, label) in zip(axes, [("mean_return", "mean return (recent episodes)"),
                                           ("success_rate", "success rate (recent episodes)"),
                                           ("mean_length", "episode length (steps)")]):
            columns = [[number(r[key]) for r in v[:shortest]] for v in seeds.values()]
            m, lo, hi = mean_band(columns)
            line, = ax.plot(steps, m, label=f"{training} ({len(seeds)} seed{'s' if len(seeds) > 1 else ''})")
            if len(seeds) > 1:
                ax.fill_between(steps, lo, hi, color=line.get_color(), alpha=0.2)
            ax.set_xlabel("env steps")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
    save(fig, axes, "training curves: mean over seeds, 95% band across seeds", os.path.join(directory, "curves.png"))


def plot_evaluation(directory, name):
    rows = read(os.path.join(directory, name + ".csv"))
    if not rows or "sweep_key" not in rows[0]:  # not an evaluation's table (e.g. an analysis's)
        return
    labels = list(dict.fromkeys(r["label"] for r in rows))
    sweep = rows[0]["sweep_key"]
    fig, axes = plt.subplots(1, 4, figsize=(18, 4.2))
    for ax, (metric, title) in zip(axes, PANELS):
        if sweep:
            values = list(dict.fromkeys(r["value"] for r in rows))
            numeric = all(not math.isnan(number(v)) for v in values)
            xs = [number(v) for v in values] if numeric else list(range(len(values)))
            for label in labels:
                by_value = {r["value"]: r for r in rows if r["label"] == label and r["metric"] == metric}
                m = [number(by_value[v]["mean"]) if v in by_value else math.nan for v in values]
                lo = [number(by_value[v]["low"]) if v in by_value else math.nan for v in values]
                hi = [number(by_value[v]["high"]) if v in by_value else math.nan for v in values]
                line, = ax.plot(xs, m, marker="o", label=label)
                ax.fill_between(xs, lo, hi, color=line.get_color(), alpha=0.2)
            if not numeric:
                ax.set_xticks(xs, values)
            ax.set_xlabel(sweep)
        else:
            chosen = [next((r for r in rows if r["label"] == label and r["metric"] == metric), None) for label in labels]
            m = [number(r["mean"]) if r else math.nan for r in chosen]
            # max(0, …): the CSV's rounding can put a bound a hair past the mean
            # (an interval of zero width, e.g. a success rate of 1).
            err = [[max(0.0, mi - number(r["low"])) if r else 0 for mi, r in zip(m, chosen)],
                   [max(0.0, number(r["high"]) - mi) if r else 0 for mi, r in zip(m, chosen)]]
            colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
            ax.bar(range(len(labels)), m, yerr=err, capsize=4, color=[colors[i % len(colors)] for i in range(len(labels))],
                   label="mean, 95% interval")
            ax.set_xticks(range(len(labels)), labels, rotation=30, ha="right", fontsize=8)
            ax.set_xlabel("policy")
        ax.set_ylabel(title)
        ax.set_title(title)
        ax.grid(alpha=0.3)
    save(fig, axes, f"{name}: mean and 95% interval per policy" + (f" against {sweep}" if sweep else ""),
         os.path.join(directory, name + ".png"))


def plot_steps(directory, name):
    """<name>.csv from compare --steps-csv: the paper's Figure 3."""
    rows = read(os.path.join(directory, name + ".csv"))
    if not rows:
        return
    labels = list(dict.fromkeys(r["label"] for r in rows))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    for ax, (key, title) in zip(axes, [("return", "return so far"), ("success", "success rate by step t"),
                                       ("verified", "targets found by step t")]):
        for label in labels:
            mine = [r for r in rows if r["label"] == label]
            t = [number(r["t"]) for r in mine]
            line, = ax.plot(t, [number(r[key]) for r in mine], label=label)
            ax.fill_between(t, [number(r[key + "_low"]) for r in mine], [number(r[key + "_high"]) for r in mine],
                            color=line.get_color(), alpha=0.2)
        ax.set_xlabel("step budget t (steps)")
        ax.set_ylabel(title)
        ax.grid(alpha=0.3)
    save(fig, axes, f"{name[:-len('_steps')]}: against the step budget, mean and 95% band over episodes",
         os.path.join(directory, name + ".png"))


def plot_pareto(directory):
    """pareto.csv (a manifest with pareto: true): the trade-off of success and false claims."""
    rows = read(os.path.join(directory, "pareto.csv"))
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(8, 6))
    policies = list(dict.fromkeys(r["label"] for r in rows))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, policy in enumerate(policies):
        mine = [r for r in rows if r["label"] == policy]
        x = [number(r["false_claims"]) for r in mine]
        y = [number(r["success"]) for r in mine]
        xerr = [[max(0.0, xi - number(r["false_claims_low"])) for xi, r in zip(x, mine)],
                [max(0.0, number(r["false_claims_high"]) - xi) for xi, r in zip(x, mine)]]
        yerr = [[max(0.0, yi - number(r["success_low"])) for yi, r in zip(y, mine)],
                [max(0.0, number(r["success_high"]) - yi) for yi, r in zip(y, mine)]]
        ax.errorbar(x, y, xerr=xerr, yerr=yerr, fmt="o", ms=4, alpha=0.7, color=colors[i % len(colors)],
                    elinewidth=0.6, label=policy)
    front = sorted(((number(r["false_claims"]), number(r["success"])) for r in rows if r["front"] == "1"))
    if front:
        ax.plot([p[0] for p in front], [p[1] for p in front], "k--", lw=1, label="Pareto front")
    ax.set_xlabel("false claims per episode")
    ax.set_ylabel("success rate")
    ax.grid(alpha=0.3)
    save(fig, [ax], "success against false claims: one point per setting, 95% intervals",
         os.path.join(directory, "pareto.png"))


def main():
    arguments = [a for a in sys.argv[1:] if a != "--no-evaluations"]
    if len(arguments) != 1:
        sys.exit("usage: plot_experiment.py results/<name> [--no-evaluations]")
    directory = arguments[0]
    evaluations = "--no-evaluations" not in sys.argv  # the manifest's evaluation_figures: false
    if os.path.exists(os.path.join(directory, "curves.csv")):
        plot_curves(directory)
    if os.path.exists(os.path.join(directory, "pareto.csv")):
        plot_pareto(directory)
    for file in sorted(os.listdir(directory)):
        if file == "pareto.csv":
            continue
        if file.endswith("_steps.csv"):
            plot_steps(directory, file[:-4])
        elif evaluations and file.endswith(".csv") and file not in ("curves.csv", "convergence.csv"):
            plot_evaluation(directory, file[:-4])


if __name__ == "__main__":
    main()
