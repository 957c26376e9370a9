#!/usr/bin/env python3
"""dpb-study end to end: `new` from a study file, `simulate` N participants, `analyze`; then the
report's files are checked and every number of its summary and tests is recomputed from the
exported CSV by check_analysis.py (scipy, independent of the C++ code). Also: every subcommand's
--help, and a bad study file refused with nothing created. Checks the pipeline, never an outcome;
prints the tests of the simulated study for the record.

usage: end_to_end.py DPB_STUDY STUDY_FILE WORK_DIR CHECK_ANALYSIS [--participants N]
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys

from processes import run_main, running


def run(cmd, expect=0):
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    running.append(p)
    out, err = p.communicate()
    running.remove(p)
    if p.returncode != expect:
        sys.exit(f"end_to_end: {' '.join(cmd)} exited {p.returncode}, expected {expect}:\n"
                 f"{out.decode(errors='replace')}{err.decode(errors='replace')}")
    return out.decode(errors="replace"), err.decode(errors="replace")


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dpb_study")
    ap.add_argument("study_file")
    ap.add_argument("work")
    ap.add_argument("check_analysis")
    ap.add_argument("--participants", type=int, default=10)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)

    for sub in ("new", "simulate", "event", "status", "export", "analyze"):
        out, _ = run([a.dpb_study, sub, "--help"])
        if "--db" not in out:
            sys.exit(f"end_to_end: `{sub} --help` does not document --db:\n{out}")

    bad = os.path.join(a.work, "bad-study.json")
    with open(bad, "w") as f:
        json.dump({"name": "bad", "trajectories": {"environment": "driver", "count": 40}, "schedule": {"batches": 0}}, f)
    _, err = run([a.dpb_study, "new", bad, "--db", os.path.join(a.work, "bad.db")], expect=1)
    if "bad-study.json" not in err or "batches" not in err:
        sys.exit(f"end_to_end: the bad study file's message names neither the file nor the field: {err}")
    if os.path.exists(os.path.join(a.work, "bad.db")):
        sys.exit("end_to_end: a refused study file left a database behind")

    db = os.path.join(a.work, "study.db")
    run([a.dpb_study, "new", a.study_file, "--db", db, "--cache", os.path.join(a.work, "cache")])
    run([a.dpb_study, "new", a.study_file, "--db", db], expect=1)  # a study is created once
    run([a.dpb_study, "simulate", "--db", db, "--participants", str(a.participants)])
    status, _ = run([a.dpb_study, "status", "--db", db])
    if status.count("finished") != a.participants:
        sys.exit(f"end_to_end: status does not show {a.participants} finished participants:\n{status}")
    report = os.path.join(a.work, "report")
    run([a.dpb_study, "analyze", "--db", db, "--out", report])

    with open(a.study_file) as f:
        spec = json.load(f)
    sched = spec.get("schedule", {})
    batches, b = sched.get("batches", 5), sched.get("batch_size", 6)
    conditions = len(spec.get("conditions", [0, 0]))
    answers = rows(os.path.join(report, "export", "answers.csv"))
    responses = rows(os.path.join(report, "export", "responses.csv"))
    events = rows(os.path.join(report, "export", "events.csv"))
    want = a.participants * conditions * batches * b
    if len(answers) != want:
        sys.exit(f"end_to_end: {len(answers)} answers exported, expected {want}")
    want_responses = a.participants * conditions * (batches * b + batches + 1)  # Q2, Q3, Q1
    if len(responses) != want_responses:
        sys.exit(f"end_to_end: {len(responses)} responses exported, expected {want_responses}")
    changes = [e for e in events if e["kind"] == "environment_changed"]
    if len(changes) != a.participants * conditions:
        sys.exit(f"end_to_end: {len(changes)} environment_changed events, expected {a.participants * conditions}")
    for name in ("REPORT.md", "summary.csv", "tests.csv", "figure_q1_q2.png", "figure_q3.png",
                 "figure_response_time.png"):
        path = os.path.join(report, name)
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            sys.exit(f"end_to_end: {name} is missing or empty")
        if name.endswith(".png"):
            with open(path, "rb") as f:
                if f.read(8) != b"\x89PNG\r\n\x1a\n":
                    sys.exit(f"end_to_end: {name} is not a PNG")
    with open(os.path.join(report, "REPORT.md")) as f:
        text = f.read()
    for c in ("DPB", "Greedy", "figure_q1_q2.png", "figure_q3.png", "figure_response_time.png"):
        if c not in text:
            sys.exit(f"end_to_end: REPORT.md does not mention {c}")

    out, _ = run(["/usr/bin/python3", a.check_analysis, report])
    print(out.strip())
    for t in rows(os.path.join(report, "tests.csv")):
        print("  {measure} {condition_a} vs {condition_b} ({test}): {mean_a} vs {mean_b}, t = {t}, "
              "p = {p}, Bonferroni p = {p_bonferroni}".format(**t))


if __name__ == "__main__":
    run_main(main)
