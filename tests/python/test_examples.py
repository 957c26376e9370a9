"""The Python examples stay true: the quickstart learns (as the C++ quickstart's test asks), and one
Figure 2 cell from Python gives the same numbers as scripts/reproduce's program."""

import os
import subprocess
import sys

import numpy as np
import pytest

import dpb

EXAMPLES = os.path.join(os.environ.get("DPB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")),
                        "examples", "python")
sys.path.insert(0, EXAMPLES)

import paper_cell  # noqa: E402
import quickstart  # noqa: E402


def test_quickstart_learns_the_published_problem():
    """50 seeds, 300 answers each (no change of mind): cos(θ̂, θ*) > 0.9 in at least 48."""
    good = 0
    for seed in range(50):
        bandit, theta_star = quickstart.main(seed, rounds=300, change=False, report=lambda *_: None)
        good += dpb.cosine_similarity(bandit.theta_hat, theta_star) > 0.9
    assert good >= 48


def test_quickstart_follows_a_change_of_mind():
    followed = 0
    for seed in range(20):
        bandit, theta_star = quickstart.main(seed, rounds=600, report=lambda *_: None)
        followed += dpb.cosine_similarity(bandit.theta_hat, theta_star) > 0.8
    assert followed >= 17


def test_quickstart_runs_as_a_program():
    out = subprocess.run([sys.executable, os.path.join(EXAMPLES, "quickstart.py"), "2"], check=True,
                         capture_output=True, text=True, timeout=120).stdout
    assert "the person's preference changes at round 300" in out and "learned theta_hat" in out


def cell_file(directory, algorithm, seed):
    rows = []
    with open(os.path.join(directory, "figure2", "driver", "cells", "%s-seed%d.csv" % (algorithm, seed))) as f:
        for line in f:
            if line[:1].isdigit():
                rows.append([float(v) for v in line.split(",")])
    return np.array(rows)


def test_a_figure2_cell_from_python_is_the_reproductions_cell(tmp_path):
    program = os.environ.get("DPB_REPRODUCE")
    if not program:
        pytest.skip("the reproduction program is not built (DPB_BUILD_EXAMPLES=OFF)")
    algorithms = ["DPB", "Greedy", "MaxRegret", "Random"]
    subprocess.run([program, "--quick", "--figure", "2", "--env", "driver", "--algorithms", ",".join(algorithms),
                    "--seeds", "2", "--out", str(tmp_path / "results"), "--cache", str(tmp_path / "cache"),
                    "--no-progress", "--no-plots", "--threads", "2"],
                   check=True, capture_output=True, timeout=600)
    for seed in (0, 1):
        _, results = paper_cell.run_cell(seed, algorithms, quick=True, cache=str(tmp_path / "cache"))
        for name in algorithms:
            cpp = cell_file(tmp_path / "results", name, seed)
            python = np.column_stack([results[name][k] for k in
                                      ("round", "cosine", "simple_regret", "cumulative_regret", "linear_regret")])
            assert python.tolist() == cpp.tolist(), "%s, seed %d" % (name, seed)
