#!/usr/bin/python3
"""Recomputes a `dpb-study analyze` output directory from its raw export, independently.

Usage: /usr/bin/python3 tests/study/check_analysis.py OUT_DIR [--reference CONDITION]

Reads OUT_DIR/export/*.csv with the csv module, rebuilds every row of OUT_DIR/summary.csv and
OUT_DIR/tests.csv from the raw rows with numpy and scipy.stats (ttest_ind with equal_var=False,
ttest_rel), following the rules of docs/study-analysis.md, and compares: the same rows, n exactly,
means, standard deviations, t and df to a relative 1e-9, p-values to a relative 1e-7 (each with an
absolute 1e-12 floor for values near 0). Pass --reference when analyze was given one. Exits 1
with a message per mismatch, 0 with a summary line when everything agrees.

The degenerate cases follow dpb::stats (include/dpb/stats/t_test.hpp), where scipy returns NaN:
a zero standard error gives t = 0 and p = 1 for equal means, t = ±inf and p = 0 otherwise; Welch's
df is then n_a + n_b - 2.
"""

import argparse
import csv
import math
import pathlib
import sys
import warnings

import numpy as np
from scipy import stats

REL_VALUE = 1e-9
REL_P = 1e-7
ABS_FLOOR = 1e-12


def read_table(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def number(cell):
    return math.nan if cell == "" else float(cell)


def theta(text):
    return np.array([float(x) for x in text.split()], dtype=float)


def mean_std(values):
    x = np.asarray(values, dtype=float)
    return float(np.mean(x)), (float(np.std(x, ddof=1)) if len(x) >= 2 else math.nan)


def degenerate(difference, df):
    if difference == 0:
        return 0.0, df, 1.0
    return math.copysign(math.inf, difference), df, 0.0


def welch(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    va, vb = np.var(a, ddof=1) / len(a), np.var(b, ddof=1) / len(b)
    if va + vb == 0:
        return degenerate(float(np.mean(a) - np.mean(b)), float(len(a) + len(b) - 2))
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    r = stats.ttest_ind(a, b, equal_var=False)
    return float(r.statistic), float(df), float(r.pvalue)


def paired(a, b):
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    if np.var(d, ddof=1) == 0:
        return degenerate(float(np.mean(d)), float(len(d) - 1))
    r = stats.ttest_rel(a, b)
    return float(r.statistic), float(len(d) - 1), float(r.pvalue)


def recompute(export, reference):
    study = read_table(export / "study.csv")[0]
    conditions = study["conditions"].split(";") if study["conditions"] else []
    batches, b = int(study["batches"]), int(study["batch_size"])
    items = read_table(export / "questionnaire.csv")
    participants = {int(p["participant"]): p for p in read_table(export / "participants.csv")}
    answers = read_table(export / "answers.csv")
    responses = read_table(export / "responses.csv")
    estimates = read_table(export / "estimates.csv")

    expected_count = {"after_query": batches * b, "after_batch": batches, "after_condition": 1}
    iterations, counts = {}, {}
    for a in answers:
        iterations.setdefault((int(a["participant"]), a["condition"]), set()).add(int(a["iteration"]))
    for r in responses:
        key = (int(r["participant"]), r["condition"])
        counts.setdefault(key, {}).setdefault(r["question"], 0)
        counts[key][r["question"]] += 1
    complete = set()
    for key in set(iterations) | set(counts):
        done = len(iterations.get(key, ())) == batches * b
        for q in items:
            done = done and counts.get(key, {}).get(q["id"], 0) == expected_count[q["when"]]
        if done:
            complete.add(key)

    # Measure order: after_condition, after_query, after_batch items, response_ms, final_cosine.
    measures = [q["id"] for when in ("after_condition", "after_query", "after_batch") for q in items if q["when"] == when]
    measures += ["response_ms", "final_cosine"]
    when_of = {q["id"]: q["when"] for q in items}
    family = [q["id"] for q in items if q["when"] in ("after_condition", "after_query")]

    raw = {}  # (measure, condition, batch, iteration) -> participant -> [values]

    def add(key, participant, value):
        raw.setdefault(key, {}).setdefault(participant, []).append(value)

    for r in responses:
        p, c = int(r["participant"]), r["condition"]
        if (p, c) not in complete:
            continue
        q, v = r["question"], float(r["value"])
        if when_of[q] in ("after_condition", "after_query"):
            add((q, c, -1, -1), p, v)
        if when_of[q] in ("after_query", "after_batch"):
            add((q, c, int(r["batch"]), -1), p, v)
    for a in answers:
        p, c = int(a["participant"]), a["condition"]
        if (p, c) in complete:
            add(("response_ms", c, int(a["batch"]), int(a["iteration"])), p, float(a["response_ms"]))
    last = {}
    for e in estimates:
        key = (int(e["participant"]), e["condition"])
        if key not in last or int(e["batch"]) > int(last[key]["batch"]):
            last[key] = e
    for (p, c), e in last.items():
        person = participants[p]
        if person["simulated"] != "1" or (p, c) not in complete:
            continue
        star = theta(person["theta_after"] if int(person["change_batch"]) >= 0 else person["theta_before"])
        hat = theta(e["theta_hat"])
        norms = np.linalg.norm(hat) * np.linalg.norm(star)
        add(("final_cosine", c, -1, -1), p, float(hat @ star / norms) if norms > 0 else 0.0)

    cells = {key: {p: float(np.mean(v)) for p, v in by.items()} for key, by in raw.items()}

    def order(key):
        m, c, batch, iteration = key
        return (measures.index(m), conditions.index(c), batch, iteration)

    summary = {}
    for key in sorted(cells, key=order):
        values = list(cells[key].values())
        summary[key] = (len(values),) + mean_std(values)

    if reference:
        pairs = [(reference, c) for c in conditions if c != reference]
    else:
        pairs = [(conditions[i], conditions[j]) for i in range(len(conditions)) for j in range(i + 1, len(conditions))]
    m = len(family) * len(pairs)
    tested = list(family)
    if any(key[0] == "final_cosine" for key in cells):
        tested.append("final_cosine")
    tests = {}
    for measure in tested:
        for a, bb in pairs:
            va, vb = cells.get((measure, a, -1, -1), {}), cells.get((measure, bb, -1, -1), {})
            xa, xb = list(va.values()), list(vb.values())
            t = df = p = math.nan
            if len(xa) >= 2 and len(xb) >= 2:
                t, df, p = welch(xa, xb)
            mean_a = float(np.mean(xa)) if xa else math.nan
            mean_b = float(np.mean(xb)) if xb else math.nan
            adjusted = min(1.0, m * p) if measure in family and not math.isnan(p) else math.nan
            tests[(measure, a, bb, "welch")] = (len(xa), len(xb), mean_a, mean_b, t, df, p, adjusted)

            common = sorted(set(va) & set(vb))
            pa, pb = [va[k] for k in common], [vb[k] for k in common]
            t = df = p = math.nan
            if len(common) >= 2:
                t, df, p = paired(pa, pb)
            mean_a = float(np.mean(pa)) if pa else math.nan
            mean_b = float(np.mean(pb)) if pb else math.nan
            adjusted = min(1.0, m * p) if measure in family and not math.isnan(p) else math.nan
            tests[(measure, a, bb, "paired")] = (len(common), len(common), mean_a, mean_b, t, df, p, adjusted)
    return summary, tests


def agree(actual, expected, rel):
    if math.isnan(expected) or math.isnan(actual):
        return math.isnan(expected) and math.isnan(actual)
    if math.isinf(expected) or math.isinf(actual):
        return actual == expected
    return math.isclose(actual, expected, rel_tol=rel, abs_tol=ABS_FLOOR)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir", type=pathlib.Path)
    parser.add_argument("--reference", default="")
    args = parser.parse_args()
    warnings.simplefilter("ignore", RuntimeWarning)  # scipy's precision-loss note on near-constant data

    try:
        summary, tests = recompute(args.out_dir / "export", args.reference)
    except (OSError, KeyError, ValueError, IndexError) as e:
        print(f"check_analysis: cannot recompute {args.out_dir}: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    problems = []

    try:
        written_summary = read_table(args.out_dir / "summary.csv")
        written_tests = read_table(args.out_dir / "tests.csv")
    except OSError as e:
        print(f"check_analysis: {e}", file=sys.stderr)
        return 1
    written = written_summary
    seen = set()
    for row in written:
        key = (row["measure"], row["condition"], int(row["batch"] or -1), int(row["iteration"] or -1))
        seen.add(key)
        if key not in summary:
            problems.append(f"summary.csv has a row {key} that the export does not give")
            continue
        n, mean, std = summary[key]
        if int(row["n"]) != n:
            problems.append(f"summary.csv {key}: n = {row['n']}, recomputed {n}")
        for name, value in (("mean", mean), ("std", std)):
            if not agree(number(row[name]), value, REL_VALUE):
                problems.append(f"summary.csv {key}: {name} = {row[name]!r}, recomputed {value!r}")
    for key in summary:
        if key not in seen:
            problems.append(f"summary.csv lacks the row {key}")

    written = written_tests
    seen = set()
    names = ("n_a", "n_b", "mean_a", "mean_b", "t", "df", "p", "p_bonferroni")
    for row in written:
        key = (row["measure"], row["condition_a"], row["condition_b"], row["test"])
        seen.add(key)
        if key not in tests:
            problems.append(f"tests.csv has a row {key} that the export does not give")
            continue
        for name, value in zip(names, tests[key]):
            if name in ("n_a", "n_b"):
                ok = int(row[name]) == value
            else:
                ok = agree(number(row[name]), value, REL_P if name.startswith("p") else REL_VALUE)
            if not ok:
                problems.append(f"tests.csv {key}: {name} = {row[name]!r}, recomputed {value!r}")
    for key in tests:
        if key not in seen:
            problems.append(f"tests.csv lacks the row {key}")

    if problems:
        for p in problems:
            print("check_analysis: " + p, file=sys.stderr)
        print(f"check_analysis: {len(problems)} mismatches in {args.out_dir}", file=sys.stderr)
        return 1
    print(f"check_analysis: {args.out_dir}: {len(summary)} summary rows and {len(tests)} tests agree with "
          "scipy/numpy recomputed from export/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
