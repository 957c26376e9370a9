#!/usr/bin/env python3
"""Nothing is lost: `dpb-study simulate` killed with SIGKILL at random moments, restarted each time
on the same database, ends with exactly the database of an uninterrupted run.

usage: kill_test.py DPB_STUDY STUDY_FILE WORK_DIR [--participants N] [--kills K] [--seed S]

Runs the simulation once without interruption (the reference), then again on a fresh database
while killing the process, until it finishes, at least K times while it was running: one kill in
five at a random moment of its start-up (uniform in [0, S], S a finished run's start-up time), the
others after it has written at least one new record (waited for by polling the database), plus a
uniform delay in [0, (T − S)/15], T the reference's run time. Then compares every table row by row
(the learner states byte for byte), leaving out only the wall-clock times of the records. Every
process it starts is killed by its pid at the end, whatever the outcome.
"""
import argparse
import os
import random
import signal
import sqlite3
import subprocess
import sys
import time

from processes import run_main, running


def start(cmd):
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    running.append(p)
    return p


def run(cmd):
    p = start(cmd)
    _, err = p.communicate()
    running.remove(p)
    if p.returncode != 0:
        sys.exit(f"kill_test: {' '.join(cmd)} failed ({p.returncode}): {err.decode(errors='replace')}")


def record_count(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        return con.execute("SELECT COUNT(*) FROM records").fetchone()[0]
    finally:
        con.close()


def wait_or_timeout(p, seconds):
    """True if the process ended within `seconds`."""
    try:
        p.wait(timeout=seconds)
        return True
    except subprocess.TimeoutExpired:
        return False


def wait_for_progress(p, db, before):
    """Waits until the database holds more records than `before` (True if the process ended first)."""
    while record_count(db) <= before:
        if wait_or_timeout(p, 0.001):
            return True
    return False


def rows(db):
    con = sqlite3.connect(db)
    try:
        check = con.execute("PRAGMA integrity_check").fetchone()[0]
        if check != "ok":
            sys.exit(f"kill_test: {db}: integrity_check says {check}")
        out = {
            "participants": con.execute(
                "SELECT participant, label, simulated, condition_order, attributes FROM participants "
                "ORDER BY participant").fetchall(),
            "records": con.execute(
                "SELECT participant, seq, kind, condition, position, item, batch, query, iteration, trajectory_a, "
                "trajectory_b, candidate, a_on_right, label, response_ms, question, value, event_kind, text FROM records "
                "ORDER BY participant, seq").fetchall(),
            "batches": con.execute("SELECT * FROM batches ORDER BY participant, condition, batch").fetchall(),
            "learner_states": con.execute(
                "SELECT * FROM learner_states ORDER BY participant, condition, batch").fetchall(),
        }
        return out
    finally:
        con.close()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dpb_study")
    ap.add_argument("study_file")
    ap.add_argument("work")
    ap.add_argument("--participants", type=int, default=4)
    ap.add_argument("--kills", type=int, default=25)
    ap.add_argument("--seed", type=int, default=20261215)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    ref, killed = os.path.join(a.work, "reference.db"), os.path.join(a.work, "killed.db")
    for f in (ref, killed):
        for suffix in ("", "-wal", "-shm"):
            if os.path.exists(f + suffix):
                os.remove(f + suffix)
    simulate = lambda db: [a.dpb_study, "simulate", "--db", db, "--participants", str(a.participants)]

    run([a.dpb_study, "new", a.study_file, "--db", ref])
    t0 = time.monotonic()
    run(simulate(ref))
    duration = time.monotonic() - t0
    # The start-up time: a run on the finished database opens it, replays everything, stops.
    t0 = time.monotonic()
    run(simulate(ref))
    startup = time.monotonic() - t0
    work = max(duration - startup, 0.01)

    run([a.dpb_study, "new", a.study_file, "--db", killed])
    rng = random.Random(a.seed)
    kills = restarts = 0
    progress = []
    while True:
        restarts += 1
        if restarts > 40 * a.kills:
            sys.exit(f"kill_test: not finished after {restarts} restarts")
        before = record_count(killed)
        p = start(simulate(killed))
        if kills < a.kills:
            if rng.random() < 0.2:
                # A kill during start-up (opening, replaying), before anything new is written.
                finished = wait_or_timeout(p, rng.uniform(0.0, startup))
            else:
                # A kill after at least one new record, at a random moment of the work that follows.
                finished = wait_for_progress(p, killed, before) or wait_or_timeout(p, rng.uniform(0.0, work / 15.0))
            if not finished:
                os.kill(p.pid, signal.SIGKILL)
                p.wait()
                running.remove(p)
                kills += 1
                progress.append(record_count(killed))
                continue
        else:
            p.wait()
        running.remove(p)
        if p.returncode != 0:
            sys.exit(f"kill_test: simulate failed after a restart ({p.returncode}): "
                     f"{p.stderr.read().decode(errors='replace')}")
        if kills >= a.kills:
            break
        # Finished before enough kills: start again on a new database with shorter delays.
        work /= 2
        os.remove(killed)
        run([a.dpb_study, "new", a.study_file, "--db", killed])
        kills, progress = 0, []

    want, got = rows(ref), rows(killed)
    for table in want:
        if want[table] != got[table]:
            w, g = want[table], got[table]
            first = next((i for i, (x, y) in enumerate(zip(w, g)) if x != y), min(len(w), len(g)))
            sys.exit(f"kill_test: table {table} differs: {len(w)} rows uninterrupted, {len(g)} after kills; "
                     f"first difference at row {first}: {w[first] if first < len(w) else None} vs "
                     f"{g[first] if first < len(g) else None}")
    distinct = len(set(progress))
    print(f"kill_test: {kills} kills over {restarts} starts (reference run {duration:.2f} s, start-up {startup:.3f} s); killed at "
          f"{distinct} distinct record counts between {min(progress)} and {max(progress)}; "
          + ", ".join(f"{t} {len(v)} rows" for t, v in want.items()) + ": identical")
    if distinct < 5:
        sys.exit("kill_test: the kills did not land at enough different points")


if __name__ == "__main__":
    run_main(main)
