"""Checks the NumPy reference against dpb on the problems the C++ benchmarks exported
(bench_selection / bench_update --dpb_export=DIR), then times it.

    /usr/bin/python3 bench/reference/run.py DIR [--repetitions R] [--min-time SECONDS] [--json FILE]
                                                [--max-call SECONDS]

Every problem is checked before anything is timed: the same top-b indices in the same order and
scores within 1e-10 (relative) for ask; θ̂ within 1e-9 and V within 1e-12 (relative) for tell.
A mismatch exits with status 1. Times are per call, in CPU seconds of this thread (what Google
Benchmark's cpu_time measures) and in wall seconds, one sample per repetition. With --max-call,
a computation whose first (warm-up) call takes longer than that is not timed further; the JSON
then gives its "skipped" time instead of samples. Problems are loaded one at a time, so only one
problem's arrays are in memory at once.
"""

import argparse
import json
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import dpb_reference as ref  # noqa: E402


def load(directory):
    return {p.stem: np.load(p) for p in sorted(directory.glob("*.npy"))}


def ask_inputs(p):
    return p["X"], p["theta"], p["V"], float(p["alpha"][0]), int(p["b"][0])


def tell_inputs(p):
    return (p["V"], p["X"], p["R"], p["theta"], p["batch_X"], p["batch_R"], float(p["gamma"][0]),
            float(p["lambda"][0]), float(p["S"][0]), float(p["horizon"][0]), float(p["exact_answers"][0]),
            float(p["modelled"][0]), p["model_b"], p["model_Q"], float(p["model_scale"][0]))


def check_ask(name, p):
    for variant, fn in ref.ASK_VARIANTS.items():
        index, score = fn(*ask_inputs(p))
        if not np.array_equal(index, p["index"]):
            raise SystemExit(f"{name} ({variant}): top-b {index.tolist()} but dpb gave {p['index'].tolist()}")
        error = np.max(np.abs(score - p["score"]) / np.abs(p["score"]))
        if error > 1e-10:
            raise SystemExit(f"{name} ({variant}): scores differ from dpb's by {error:.3g} (relative)")
    return f"{name}: same top-{p['index'].size} as dpb, scores agree to 1e-10"


def check_tell(name, p):
    theta, nu, V = ref.tell(*tell_inputs(p))
    error = np.max(np.abs(theta - p["theta_after"]))
    if error > 1e-9:
        raise SystemExit(f"{name}: θ̂ differs from dpb's by {error:.3g}")
    v_error = np.max(np.abs(V - p["V_after"])) / np.max(np.abs(p["V_after"]))
    if v_error > 1e-12:
        raise SystemExit(f"{name}: V differs from dpb's by {v_error:.3g} (relative)")
    return f"{name}: θ̂ agrees with dpb's to {error:.1e}, V to {v_error:.1e}"


def timed(fn, args, min_time, max_call=float("inf")):
    """Mean CPU and wall seconds per call over enough calls to last min_time (CPU); or None and
    the CPU seconds of the warm-up call when that alone took longer than max_call."""
    start = time.thread_time()
    fn(*args)  # warm-up
    first = time.thread_time() - start
    if first > max_call:
        return None, first
    calls, cpu0, wall0 = 0, time.thread_time(), time.perf_counter()
    while True:
        fn(*args)
        calls += 1
        cpu = time.thread_time() - cpu0
        if cpu >= min_time:
            return cpu / calls, (time.perf_counter() - wall0) / calls


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("directory", type=pathlib.Path)
    parser.add_argument("--repetitions", type=int, default=5, help="0: check only")
    parser.add_argument("--min-time", type=float, default=0.5)
    parser.add_argument("--json", type=pathlib.Path)
    parser.add_argument("--only", choices=["ask", "tell"], help="check and time one kind of problem")
    parser.add_argument("--no-check", action="store_true", help="time only (after a checked run)")
    parser.add_argument("--max-call", type=float, default=float("inf"),
                        help="do not time a computation whose warm-up call takes longer (CPU seconds)")
    args = parser.parse_args()

    problems = sorted(d for d in args.directory.iterdir() if d.is_dir())
    if args.only:
        problems = [d for d in problems if d.name.startswith(args.only + "_")]
    if not args.no_check:
        for directory in problems:
            p = load(directory)
            print(check_ask(directory.name, p) if directory.name.startswith("ask_") else check_tell(directory.name, p),
                  flush=True)

    if args.repetitions == 0:
        return
    results = {}

    def sample(key, fn, inputs):
        samples = []
        for _ in range(args.repetitions):
            s = timed(fn, inputs, args.min_time, args.max_call)
            if s[0] is None:
                results[key] = {"skipped": s[1]}
                print(f"{key}: not timed, one call took {s[1]:.3g} s (CPU)", flush=True)
                return
            samples.append(s)
        results[key] = {"cpu": [s[0] for s in samples], "real": [s[1] for s in samples]}

    for directory in problems:
        name, p = directory.name, load(directory)
        if name.startswith("ask_"):
            for variant, fn in ref.ASK_VARIANTS.items():
                sample(f"{name}/{variant}", fn, ask_inputs(p))
        else:
            sample(name, ref.tell, tell_inputs(p))
        timed_here = [np.median(v["cpu"]) for k, v in results.items() if k.split("/")[0] == name and "cpu" in v]
        if timed_here:
            print(f"{name}: {min(timed_here) * 1e6:.1f} µs (median CPU)", flush=True)
    out = {"numpy": np.__version__, "python": sys.version.split()[0], "results": results}
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))
    else:
        print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
