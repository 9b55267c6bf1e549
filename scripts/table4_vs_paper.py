#!/usr/bin/python3
"""Our Table 4 beside the paper's, row by row, from results/table4/default.csv.

The paper's figures are its Table 4 as published (mean ± std over its
evaluation episodes); ours are means with 95% intervals over seeds 0..199
(Student's t; Wilson's for the success rate). "reward" is each method's own
return, as the paper reports it. Prints Markdown: the rows, then each table's
ordering by success and by reward, and Kendall's tau between the orderings.

    /usr/bin/python3 scripts/table4_vs_paper.py [results/table4/default.csv]
"""
import csv
import itertools
import sys

# Table 4 of the paper: reward, success, targets, length (means; std where given).
PAPER = [
    ("Greedy (Least-Visited)", "least-visited", 2059.25, 0.36, 10.14, 249.42),
    ("MARL-DSC", "marl_dsc@0", 2363.11, 0.74, 11.52, 221.04),
    ("PPO", "ppo@0", 1640.28, 0.48, 9.56, 238.16),
    ("QMIX", "qmix@0", 2029.66, 0.62, 11.36, 222.30),
    ("MAPPO", "mappo@0", 1967.74, 0.60, 11.04, 241.76),
    ("AoI-DS-PPO", "aoi_ds_ppo@0", 2697.62, 0.78, 10.66, 159.56),
    ("AoI-DS-MAPPO", "aoi_ds_mappo@0", 2980.68, 0.92, 11.94, 150.40),
    ("AoI-DS-QMIX", "aoi_ds_qmix@0", 2973.61, 0.90, 11.80, 165.66),
]
OURS_ONLY = [("Coverage greedy (ours, not in the paper)", "coverage-greedy")]
METRICS = ("return", "success", "verified", "length")


def load(path):
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows[(r["label"], r["metric"])] = r
    return rows


def cell(rows, label, metric, digits):
    r = rows.get((label, metric))
    if r is None:
        sys.exit(f"table4_vs_paper: no {metric} for {label} in the CSV")
    f = f"{{:.{digits}f}}"
    return f"{f.format(float(r['mean']))} [{f.format(float(r['low']))}, {f.format(float(r['high']))}]"


def mean(rows, label, metric):
    return float(rows[(label, metric)]["mean"])


def kendall_tau(a, b):
    """Kendall's tau-a between two score lists over the same items."""
    pairs = list(itertools.combinations(range(len(a)), 2))
    s = sum((1 if (a[i] - a[j]) * (b[i] - b[j]) > 0 else -1 if (a[i] - a[j]) * (b[i] - b[j]) < 0 else 0)
            for i, j in pairs)
    return s / len(pairs)


def order(names, scores):
    ranked = sorted(zip(scores, names), key=lambda p: -p[0])
    return " > ".join(n for _, n in ranked)


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "results/table4/default.csv"
    rows = load(path)
    digits = {"return": 1, "success": 3, "verified": 2, "length": 1}
    print("| method | reward: paper | ours | success: paper | ours | targets: paper | ours | length: paper | ours |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, label, reward, success, targets, length in PAPER:
        ours = [cell(rows, label, m, digits[m]) for m in METRICS]
        print(f"| {name} | {reward:.1f} | {ours[0]} | {success:.2f} | {ours[1]} | {targets:.2f} | {ours[2]} "
              f"| {length:.1f} | {ours[3]} |")
    for name, label in OURS_ONLY:
        ours = [cell(rows, label, m, digits[m]) for m in METRICS]
        print(f"| {name} | — | {ours[0]} | — | {ours[1]} | — | {ours[2]} | — | {ours[3]} |")
    names = [p[0] for p in PAPER]
    print()
    for metric, index in (("success", 3), ("reward", 2)):
        paper_scores = [p[index] for p in PAPER]
        our_scores = [mean(rows, p[1], "success" if metric == "success" else "return") for p in PAPER]
        print(f"- by {metric}, the paper: {order(names, paper_scores)}")
        print(f"- by {metric}, ours: {order(names, our_scores)}")
        print(f"- Kendall's tau between the two orderings by {metric}: {kendall_tau(paper_scores, our_scores):+.2f}")


if __name__ == "__main__":
    main()
