#!/usr/bin/python3
"""The deployed-rules freshness study's analysis (experiments/deployed.yaml, issue 38, item 5).

    /usr/bin/python3 scripts/deployed_report.py RESULTS_DIR OUT_DIR

`swarm experiment report` runs it last and appends what it prints (Markdown) to
RESULTS_DIR/README.md. It reads the comparisons under OUT_DIR/eval/, one folder per
evaluation named <split>_<claims>_<prediction>_<delay>_<rule>
(scripts/make_deployed_manifest.py) holding one <speed>.json per target speed, and writes
RESULTS_DIR/deployed.csv: per split and point (claims, prediction, delay, speed, rule,
policy) success, targets found, false claims and precision, each with its 95% interval and
its paired difference from the same point under the rule `none` (and, for the modelling
choices, from the paper's claims, no prediction, the blockage alone), with the p-value of
the paired t-test and its Holm and Benjamini–Hochberg adjustments over its table.

Every difference is paired by seed. η is chosen on the validation seeds (by success, then
targets found, then the smaller η) and reported on the test seeds, so its figure is not
biased upward by the choice. A table's comparisons are one family: "H" marks a difference
that survives Holm–Bonferroni at 0.05 (is there any effect), "B" one that survives
Benjamini–Hochberg at 0.05 (a false-discovery rate of 5%). Precision is compared over the
seeds on which both episodes made a claim.
"""
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from freshness_report import policy_label  # noqa: E402
from multiple_comparisons import Family, paired_test  # noqa: E402

METRICS = ["success", "verified", "false_claims", "precision"]
RULE_ORDER = ["none", "neutral", "eta0.05", "eta0.2", "eta0.5", "law", "propagate"]
RULE_TEXT = {"none": "none (ψ = 1)", "neutral": "neutral η", "law": "the law", "propagate": "propagate"}
CHOICES = [  # (factor index in the key, the paper's value, the deployed value): claims, the belief's prediction
    (1, "paper", "field"),
    (2, "none", "motion"),
]


def episode_values(e):
    claims = e["verified"] + e["false_claims"]
    return {"success": 1.0 if e["success"] else 0.0, "verified": float(e["verified"]),
            "false_claims": float(e["false_claims"]),
            "precision": e["verified"] / claims if claims > 0 else math.nan}


def load(out_dir):
    """(split, claims, prediction, delay, rule, speed, policy) -> {seed: values}."""
    data, policies = {}, []
    root = os.path.join(out_dir, "eval")
    for name in sorted(os.listdir(root)):
        parts = name.split("_")
        if len(parts) != 5 or parts[0] not in ("validation", "test") or not os.path.isdir(os.path.join(root, name)):
            continue
        for file in sorted(os.listdir(os.path.join(root, name))):
            if not file.endswith(".json"):
                continue
            speed = float(file[: -len(".json")])
            with open(os.path.join(root, name, file)) as f:
                comparison = json.load(f)
            for p in comparison["policies"]:
                label = policy_label(p["spec"])
                if label not in policies:
                    policies.append(label)
                data[tuple(parts) + (speed, label)] = {e["seed"]: episode_values(e) for e in p["episodes"]}
    return data, policies


def mean_of(episodes, metric):
    values = [v[metric] for v in episodes.values() if not math.isnan(v[metric])]
    return sum(values) / len(values) if values else math.nan


def difference(a, b, metric):
    seeds = sorted(set(a) & set(b))
    return paired_test([a[s][metric] for s in seeds], [b[s][metric] for s in seeds])


def eta_value(rule):
    return 0.0 if rule == "none" else 0.005 if rule == "neutral" else float(rule[3:]) if rule.startswith("eta") else None


def best_eta(data, key):
    """The rule among none, neutral and the η grid with the best validation success at `key` (a test key)."""
    best = None
    for rule in RULE_ORDER:
        if eta_value(rule) is None:
            continue
        episodes = data.get(("validation",) + key[1:4] + (rule,) + key[5:])
        if episodes is None:
            continue
        score = (mean_of(episodes, "success"), mean_of(episodes, "verified"), -eta_value(rule))
        if best is None or score > best[0]:
            best = (score, rule)
    return None if best is None else best[1]


def fmt(x, digits=3, sign=False):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x:+.{digits}f}" if sign else f"{x:.{digits}f}"


def points(data, split="test"):
    """The test points without their rule: (split, claims, prediction, delay, speed, policy), in order."""
    keys = sorted({(k[0], k[1], k[2], k[3], k[5], k[6]) for k in data if k[0] == split})
    return keys


def with_rule(point, rule):
    return point[:4] + (rule,) + point[4:]


def rules_table(data, metric, rows, csv_rows):
    """Each freshness rule − none, per point (test seeds): one family."""
    family = Family()
    cells = []
    rule_columns = ["best η", "neutral", "law", "propagate"]
    for point in rows:
        base = data.get(with_rule(point, "none"))
        if base is None:
            continue
        row = [point, fmt(mean_of(base, metric))]
        chosen = best_eta(data, with_rule(point, "none"))
        tested = {}  # rule -> its comparison's index: the chosen η may be neutral's, tested once
        for column in rule_columns:
            rule = chosen if column == "best η" else column
            episodes = data.get(with_rule(point, rule)) if rule else None
            if rule == "none":  # no weighting chosen: nothing to compare
                row.append(("none", rule))
                continue
            if episodes is None:
                row.append(None)
                continue
            if rule not in tested:
                test = difference(episodes, base, metric)
                tested[rule] = family.add_test(test)
                csv_rows.append([metric, "rule", "none", rule, *point, *test, tested[rule], family])
            row.append((tested[rule], rule))
        cells.append(row)
    adjusted = family.adjusted()
    lines = [f"{family.size()} comparisons, one family (H: survives Holm–Bonferroni at 0.05; B: survives "
             "Benjamini–Hochberg at 0.05).\n",
             f"| claims | prediction | delay | speed | policy | none | best η (validation) − none | neutral − none | "
             "the law − none | propagate − none |", "|---" * 10 + "|"]
    for point, base_text, *columns in cells:
        texts = []
        for position, column in enumerate(columns):
            if column is None:
                texts.append("—")
                continue
            index, rule = column
            if index == "none":
                texts.append("none (ψ = 1) chosen")
                continue
            texts.append((f"{RULE_TEXT.get(rule, rule)}: " if position == 0 else "") + family.text(index, adjusted))
        lines.append(f"| {point[1]} | {point[2]} | {point[3]} | {point[4]:g} | {point[5]} | {base_text} | " +
                     " | ".join(texts) + " |")
    return lines + [""], family


def choices_table(data, metric, rows, csv_rows):
    """Each modelling choice (the deployed value − the paper's), every other factor fixed, rule none."""
    family = Family()
    lines_rows = []
    for factor, paper, deployed in CHOICES:
        for point in rows:
            if point[factor] != paper:
                continue
            other = list(point)
            other[factor] = deployed
            a, b = data.get(with_rule(tuple(other), "none")), data.get(with_rule(point, "none"))
            if a is None or b is None:
                continue
            test = difference(a, b, metric)
            index = family.add_test(test)
            csv_rows.append([metric, "choice", paper, deployed, *point, *test, index, family])
            lines_rows.append((factor, point, index, mean_of(b, metric), mean_of(a, metric)))
    adjusted = family.adjusted()
    lines = [f"{family.size()} comparisons, one family (H: Holm–Bonferroni, B: Benjamini–Hochberg, both at 0.05).\n",
             "| choice | fixed: claims / prediction | delay | speed | policy | the paper's | deployed | deployed − the paper's |",
             "|---" * 8 + "|"]
    for factor, point, index, before, after in lines_rows:
        fixed = f"{point[1]} / {point[2]}"
        choice = next(c for c in CHOICES if c[0] == factor)
        lines.append(f"| {choice[2]} − {choice[1]} | {fixed} | {point[3]} | {point[4]:g} | "
                     f"{point[5]} | {fmt(before)} | {fmt(after)} | {family.text(index, adjusted)} |")
    return lines + [""], family


def write_csv(path, csv_rows, data):
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["metric", "comparison", "from", "to", "split", "claims", "prediction", "delay", "speed", "policy",
                      "difference", "low", "high", "p", "p_holm", "p_bh", "family_size"])
        adjusted = {}  # per family, computed once
        for metric, kind, before, after, split, claims, prediction, delay, speed, policy, mean, low, high, p, index, family \
                in csv_rows:
            if id(family) not in adjusted:
                adjusted[id(family)] = family.adjusted()
            holm_p, bh_p = adjusted[id(family)]
            out.writerow([metric, kind, before, after, split, claims, prediction, delay, f"{speed:g}", policy] +
                         [f"{x:.6g}" for x in (mean, low, high, p, holm_p[index], bh_p[index])] + [family.size()])
        out.writerow([])
        out.writerow(["metric", "mean", "split", "claims", "prediction", "delay", "rule", "speed", "policy", "episodes"])
        for key, episodes in sorted(data.items()):
            for metric in METRICS:
                out.writerow([metric, f"{mean_of(episodes, metric):.6g}", *key[:5], f"{key[5]:g}", key[6], len(episodes)])


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: deployed_report.py RESULTS_DIR OUT_DIR")
    results, out_dir = sys.argv[1], sys.argv[2]
    data, _ = load(out_dir)
    if not data:
        sys.exit(f"deployed_report.py: no <split>_<claims>_<prediction>_<delay>_<rule> comparisons under {out_dir}/eval")
    rows = points(data)
    csv_rows = []
    lines = ["## What freshness buys under the deployed rules\n",
             "Drawn by scripts/deployed_report.py from the comparisons' episodes (test seeds; every difference paired "
             "by seed; η chosen on the validation seeds by success). All figures with their p-values and both "
             "adjustments: deployed.csv.\n"]
    for metric, title in (("success", "success rate"), ("precision", "precision (true claims / all claims)"),
                          ("false_claims", "false claims an episode")):
        lines.append(f"### The freshness rules against none: {title}\n")
        table, _ = rules_table(data, metric, rows, csv_rows)
        lines += table
    for metric, title in (("success", "success rate"), ("precision", "precision")):
        lines.append(f"### The modelling choices, rule none: {title}\n")
        table, _ = choices_table(data, metric, rows, csv_rows)
        lines += table
    write_csv(os.path.join(results, "deployed.csv"), csv_rows, data)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
