#!/usr/bin/env python3
"""One cell of the paper's Figure 2 from Python: Driver, the smooth preference change, one seed,
DPB against the baselines — the same cell that scripts/reproduce computes, with the same seeds, so
the numbers are the same as its cell files (results/figure2/driver/cells/<algorithm>-seed<seed>.csv).

    /usr/bin/python3 examples/python/paper_cell.py [--seed 0] [--algorithms DPB,Greedy] [--quick]
                                                    [--cache cache] [--csv cell.csv] [--plot cell.png]

Each algorithm learns for T = 390 rounds in batches of b = 10 from a simulated person whose θ*
walks from θ₁* to θ₂* (§7.1); the metrics are m_CS, m_SR and m_CR of §6. ``--quick`` is the
reproduction's smoke configuration (2,000 trajectories, schedules scaled by 0.2, baselines with
M = 50, burn-in 200, thin 10). Plots with matplotlib if it is installed.
"""

import argparse
import csv
import time

import dpb


def scaled(rounds, scale):
    """A length of the paper's schedules scaled as the reproduction scales it (at least 1)."""
    return max(1, int(round(rounds * scale)))


def run_cell(seed=0, algorithms=dpb.ALGORITHMS, quick=False, cache="cache", pool_seed=1):
    """{algorithm: run_experiment's dict} for the Figure 2 Driver cell of ``seed``."""
    scale = 0.2 if quick else 1.0
    trajectories = 2000 if quick else 40000
    schedule = dict(samples=50, burn_in=200, thin=10) if quick else dict(samples=100, burn_in=1000, thin=50)

    # The trajectory set (shared with scripts/reproduce through the cache) and its pool.
    phi = dpb.env.Driver().features(trajectories, pool_seed, cache=cache)
    pool = dpb.PairPool.halves(phi)

    # θ*: ten points from θ₁* to θ₂*, 30 rounds each, the last held for 120 (T = 390).
    scenario = dpb.SmoothScenario.random(4, dpb.derive_seed("scenario/driver", seed), points=10,
                                         hold=scaled(30, scale), tail=scaled(120, scale))
    results = {}
    for name in algorithms:
        learner_seed = dpb.derive_seed("learner/figure2/driver/" + name, seed)
        settings = {} if name == "DPB" else schedule
        learner = dpb.make_learner(name, pool, seed=learner_seed, **settings)
        user = dpb.SimulatedUser(dpb.derive_seed("user/figure2/driver", seed))
        start = time.perf_counter()
        results[name] = dpb.run_experiment(learner, scenario, user, batch=10)
        results[name]["seconds"] = time.perf_counter() - start
    return scenario, results


def write_csv(path, results):
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["algorithm", "round", "cosine", "simple_regret", "cumulative_regret", "linear_regret"])
        for name, r in results.items():
            for row in zip(r["round"], r["cosine"], r["simple_regret"], r["cumulative_regret"], r["linear_regret"]):
                out.writerow([name, int(row[0])] + [repr(float(v)) for v in row[1:]])


def plot(path, scenario, results):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot")
        return
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    for ax, (key, label) in zip(axes, [("cosine", "m_CS"), ("simple_regret", "m_SR"), ("cumulative_regret", "m_CR")]):
        for name, r in results.items():
            ax.plot(r["round"], r[key], label=name)
        for c in scenario.change_points:
            ax.axvline(c, color="grey", linestyle="--", linewidth=0.5)
        ax.set_xlabel("round t")
        ax.set_title(label)
    axes[0].legend(fontsize="small")
    fig.suptitle("Figure 2 cell: Driver, smooth change")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print("plot:", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--algorithms", default=",".join(dpb.ALGORITHMS))
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--cache", default="cache", help="directory of the cached trajectory sets")
    parser.add_argument("--csv", help="write every round's metrics to this CSV file")
    parser.add_argument("--plot", help="draw the three metrics into this image (needs matplotlib)")
    args = parser.parse_args()

    scenario, results = run_cell(args.seed, args.algorithms.split(","), args.quick, args.cache)
    print("%-12s %8s %8s %8s %8s" % ("algorithm", "m_CS", "m_SR", "m_CR", "seconds"))
    for name, r in results.items():
        print("%-12s %8.3f %8.3f %8.2f %8.2f" % (name, r["cosine"][-1], r["simple_regret"][-1],
                                                 r["cumulative_regret"][-1], r["seconds"]))
    if args.csv:
        write_csv(args.csv, results)
    if args.plot:
        plot(args.plot, scenario, results)


if __name__ == "__main__":
    main()
