#!/usr/bin/python3
"""The Python module's cost per call, against the same calls in C++ and against NumPy.

The paper's DPB on Driver's 40,000 trajectories (K = 20,000, d = 4), told 390 answers of a
noiseless person; then `ask(10)` repeatedly and `tell` of one batch of 10 at a time from t = 390
on, in C++ (bench_python_calls) and through the module, alternating for several rounds; and the
NumPy reference's eq. (4) (bench/reference/dpb_reference.py, its fastest form) on the same V, θ̂,
α. Prints one Markdown table of median times per call.

    /usr/bin/python3 bench/python_overhead.py [--build build/default] [--rounds 5]
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def python_side(dpb, ask_calls, tell_calls):
    import numpy as np

    phi = dpb.env.Driver().features(40000, 1)
    bandit = dpb.paper_dpb(dpb.PairPool.halves(phi))
    theta = np.array([0.5, -0.5, 0.5, 0.5])
    for _ in range(39):
        q = bandit.ask(10)
        bandit.tell(q, (q.x @ theta > 0).astype(int))
    start = time.perf_counter()
    for _ in range(ask_calls):
        bandit.ask(10)
    ask = (time.perf_counter() - start) / ask_calls
    batch = bandit.ask(10)
    labels = (batch.x @ theta > 0).astype(int)
    start = time.perf_counter()
    for _ in range(tell_calls):
        bandit.tell(batch, labels)
    tell = (time.perf_counter() - start) / tell_calls
    return {"ask": ask, "tell": tell}, bandit


def numpy_ask(bandit, calls):
    sys.path.insert(0, str(ROOT / "bench" / "reference"))
    import dpb_reference as ref

    X = bandit.pool.candidates.T.copy()  # d×K, as the reference takes it
    theta, V, alpha = bandit.theta_hat, bandit.design, bandit.alpha
    best = None
    for fn in ref.ASK_VARIANTS.values():
        start = time.perf_counter()
        for _ in range(calls):
            fn(X, theta, V, alpha, 10)
        t = (time.perf_counter() - start) / calls
        best = t if best is None else min(best, t)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=str(ROOT / "build" / "default"))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--ask-calls", type=int, default=2000)
    parser.add_argument("--tell-calls", type=int, default=50)
    args = parser.parse_args()
    build = pathlib.Path(args.build)
    sys.path.insert(0, str(build / "python"))
    import dpb

    rows = {"C++": [], "Python": [], "NumPy": []}
    for _ in range(args.rounds):
        out = subprocess.run([str(build / "bench" / "bench_python_calls"), str(args.ask_calls), str(args.tell_calls)],
                             check=True, capture_output=True, text=True).stdout
        rows["C++"].append(json.loads(out))
        py, bandit = python_side(dpb, args.ask_calls, args.tell_calls)
        rows["Python"].append(py)
        rows["NumPy"].append({"ask": numpy_ask(bandit, max(1, args.ask_calls // 20)), "tell": float("nan")})

    def med(side, key):
        return statistics.median(r[key] for r in rows[side])

    print("| call | C++ | Python (dpb module) | binding's cost per call | NumPy reference |")
    print("|---|---|---|---|---|")
    for key, label in (("ask", "`ask(10)`, K = 20,000, d = 4, t = 390"),
                       ("tell", "`tell` of 10 answers, t = 390 … %d" % (390 + 10 * args.tell_calls))):
        c, p, n = med("C++", key), med("Python", key), med("NumPy", key)
        numpy_text = "%.1f µs" % (n * 1e6) if n == n else "—"
        print("| %s | %.1f µs | %.1f µs | %+.1f µs | %s |" % (label, c * 1e6, p * 1e6, (p - c) * 1e6, numpy_text))


if __name__ == "__main__":
    main()
