#!/usr/bin/python3
"""Learned policies over their training seeds (issue 39): the part of a manifest's report
that treats training runs, not evaluation episodes, as the sample.

    /usr/bin/python3 scripts/seed_report.py RESULTS_DIR

`swarm experiment report` runs it when an evaluation plays a training with two or more
seeds, after writing RESULTS_DIR/seeds_index.csv (evaluation, value, label, learner, seed,
the comparison's JSON); what it prints (Markdown) goes into RESULTS_DIR/README.md. Per
evaluation (and swept value) and learner, over its training seeds:

- each run's score: its mean over the evaluation's episodes (success rate, targets found,
  length, return, false claims);
- the mean and the interquartile mean (IQM: the mean of the middle 50% of the runs, scipy's
  trim_mean with 25% cut from each end; for 5 runs the middle 3) of the runs' scores;
- their 95% intervals from a two-stage (stratified) bootstrap: each of 2,000 replicates
  draws the learner's runs with replacement and, within each drawn run, its episodes with
  replacement (the runs are the strata of the episodes), and takes the statistic of the
  replicate's run scores; percentile intervals; the generator is numpy's PCG64 seeded with 0,
  so a report is the same every time;
- for every pair of learners the probability of improvement P(X > Y) on success: the chance
  that a run of X scores above a run of Y (ties count a half; Agarwal et al., NeurIPS 2021),
  with the same bootstrap's interval;
- a performance profile (<evaluation>_profile.png): the fraction of each learner's runs
  whose success rate exceeds each level τ in [0, 1].

Writes <evaluation>_seeds.csv (learner × metric: runs, mean, IQM, intervals) and
<evaluation>_improvement.csv (pairs).
"""
import csv
import json
import math
import os
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

METRICS = [("success", "success rate", 3), ("verified", "targets found", 2), ("length", "length", 1),
           ("return", "return", 1), ("false_claims", "false claims", 1)]
REPLICATES = 2000


def iqm(scores):
    """The interquartile mean: the mean after cutting 25% of the values from each end."""
    return float(stats.trim_mean(np.asarray(scores, dtype=float), 0.25))


def run_scores(runs):
    return [float(np.mean(r)) for r in runs]


def bootstrap(runs, statistic, rng, replicates=REPLICATES):
    """Two-stage bootstrap: runs with replacement, then each drawn run's episodes with replacement.
    Returns the replicates' statistic values."""
    n = len(runs)
    out = np.empty(replicates)
    for b in range(replicates):
        chosen = rng.integers(0, n, size=n)
        scores = []
        for i in chosen:
            episodes = runs[i]
            scores.append(float(np.mean(episodes[rng.integers(0, len(episodes), size=len(episodes))])))
        out[b] = statistic(scores)
    return out


def interval(values):
    return float(np.percentile(values, 2.5)), float(np.percentile(values, 97.5))


def probability_of_improvement(x, y):
    """P(X > Y) over the runs' scores, ties a half."""
    wins = sum((1.0 if a > b else 0.5 if a == b else 0.0) for a in x for b in y)
    return wins / (len(x) * len(y))


def bootstrap_improvement(xruns, yruns, rng, replicates=REPLICATES):
    out = np.empty(replicates)
    for b in range(replicates):
        scores = []
        for runs in (xruns, yruns):
            chosen = rng.integers(0, len(runs), size=len(runs))
            scores.append([float(np.mean(runs[i][rng.integers(0, len(runs[i]), size=len(runs[i]))])) for i in chosen])
        out[b] = probability_of_improvement(*scores)
    return out


def episode_metrics(e):
    return {"success": 1.0 if e["success"] else 0.0, "verified": float(e["verified"]), "length": float(e["length"]),
            "return": float(e["return"]), "false_claims": float(e["false_claims"])}


def load(results):
    """evaluation -> value -> learner -> [(seed, {metric: np.array over episodes})]."""
    table = OrderedDict()
    cache = {}
    with open(os.path.join(results, "seeds_index.csv"), newline="") as f:
        for row in csv.DictReader(f):
            path = row["json"]
            if path not in cache:
                with open(path) as j:
                    cache[path] = json.load(j)
            policy = next((p for p in cache[path]["policies"] if p["label"] == row["letter"]), None)
            if policy is None:
                sys.exit(f"seed_report.py: {path} has no policy {row['letter']} ({row['label']})")
            episodes = [episode_metrics(e) for e in policy["episodes"]]
            values = {m: np.array([e[m] for e in episodes]) for m, _, _ in METRICS}
            table.setdefault(row["evaluation"], OrderedDict()).setdefault(row["value"], OrderedDict()) \
                 .setdefault(row["learner"], []).append((int(row["seed"]), values))
    return table


def fmt(x, digits):
    return f"{x:.{digits}f}"


def profile(path, title, learners):
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    levels = np.linspace(0, 1, 201)
    for learner, runs in learners.items():
        scores = np.array(run_scores([r[1]["success"] for r in runs]))
        ax.step(levels, [(scores > t).mean() for t in levels], where="post", label=f"{learner} ({len(scores)} runs)")
    ax.set_xlabel("success rate τ")
    ax.set_ylabel("fraction of runs with success > τ")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: seed_report.py RESULTS_DIR")
    results = sys.argv[1]
    table = load(results)
    rng = np.random.default_rng(0)
    lines = ["## Over training seeds\n",
             "Each learner's runs (one per training seed) scored by their mean over the evaluation's episodes; the "
             "mean and the interquartile mean (IQM) of the runs' scores with 95% intervals from a two-stage "
             "bootstrap (runs with replacement, then each run's episodes with replacement; 2,000 replicates), and "
             "the probability of improvement P(X > Y) on success between learners (docs/experiments.md, \"Several "
             "training seeds\"). Drawn by scripts/seed_report.py.\n"]
    for evaluation, by_value in table.items():
        seeds_csv = open(os.path.join(results, f"{evaluation}_seeds.csv"), "w", newline="")
        improvement_csv = open(os.path.join(results, f"{evaluation}_improvement.csv"), "w", newline="")
        seeds_out, improvement_out = csv.writer(seeds_csv), csv.writer(improvement_csv)
        seeds_out.writerow(["evaluation", "value", "learner", "metric", "runs", "mean", "mean_low", "mean_high", "iqm",
                            "iqm_low", "iqm_high", "run_scores"])
        improvement_out.writerow(["evaluation", "value", "x", "y", "metric", "p_improvement", "low", "high"])
        for value, learners in by_value.items():
            learners = OrderedDict((k, v) for k, v in learners.items() if len(v) >= 2)
            if not learners:
                continue
            heading = f"### {evaluation}" + (f", {value}" if value else "")
            lines.append(heading + "\n")
            lines.append("| learner | runs | " + " | ".join(f"{title}: mean | IQM" for _, title, _ in METRICS) + " |")
            lines.append("|---|---" + "|---|---" * len(METRICS) + "|")
            for learner, runs in learners.items():
                cells = [learner, str(len(runs))]
                for metric, _, digits in METRICS:
                    episode_runs = [r[1][metric] for r in runs]
                    scores = run_scores(episode_runs)
                    mean_b = bootstrap(episode_runs, lambda s: float(np.mean(s)), rng)
                    iqm_b = bootstrap(episode_runs, iqm, rng)
                    m, q = float(np.mean(scores)), iqm(scores)
                    (ml, mh), (ql, qh) = interval(mean_b), interval(iqm_b)
                    seeds_out.writerow([evaluation, value, learner, metric, len(runs)] +
                                       [f"{x:.6g}" for x in (m, ml, mh, q, ql, qh)] +
                                       [" ".join(f"{s:.6g}" for s in scores)])
                    cells += [f"{fmt(m, digits)} [{fmt(ml, digits)}, {fmt(mh, digits)}]",
                              f"{fmt(q, digits)} [{fmt(ql, digits)}, {fmt(qh, digits)}]"]
                lines.append("| " + " | ".join(cells) + " |")
            lines.append("")
            names = list(learners)
            if len(names) >= 2:
                lines.append("Probability of improvement on success, P(row > column), 95% interval:\n")
                lines.append("| X \\ Y | " + " | ".join(names) + " |")
                lines.append("|---" * (len(names) + 1) + "|")
                for x in names:
                    cells = []
                    for y in names:
                        if x == y:
                            cells.append("")
                            continue
                        xr, yr = [r[1]["success"] for r in learners[x]], [r[1]["success"] for r in learners[y]]
                        p = probability_of_improvement(run_scores(xr), run_scores(yr))
                        low, high = interval(bootstrap_improvement(xr, yr, rng))
                        improvement_out.writerow([evaluation, value, x, y, "success", f"{p:.6g}", f"{low:.6g}",
                                                  f"{high:.6g}"])
                        cells.append(f"{p:.2f} [{low:.2f}, {high:.2f}]")
                    lines.append(f"| {x} | " + " | ".join(cells) + " |")
                lines.append("")
            stem = evaluation + (f"_{value}" if value else "")
            profile(os.path.join(results, f"{stem}_profile.png"), f"{evaluation} {value}: performance profile",
                    learners)
            lines.append(f"![performance profile]({stem}_profile.png)\n")
        seeds_csv.close()
        improvement_csv.close()
    print("\n".join(lines))


if __name__ == "__main__":
    main()
