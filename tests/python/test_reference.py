"""The Python module against the C++ library, bit for bit: tests/python/reference.cpp runs the same
learners on the same trajectory set and writes every batch, θ̂, saved state and one experiment;
here the module is given the same inputs and must reproduce each number exactly (== on doubles)."""

import json
import os
import subprocess

import numpy as np
import pytest

import dpb

SCHEDULE = dict(samples=20, burn_in=40, thin=3)


@pytest.fixture(scope="module")
def reference():
    program = os.environ.get("DPB_PYTHON_REFERENCE")
    if not program:
        pytest.fail("DPB_PYTHON_REFERENCE (the path of the reference program) is not set")
    out = subprocess.run([program], check=True, capture_output=True, text=True, timeout=120).stdout
    return json.loads(out)


def learners(phi):
    """The same compositions as reference.cpp's, by its names."""
    pool = dpb.PairPool.halves(phi)
    return {
        "paper_dpb": dpb.paper_dpb(pool),
        "paper_dpb_official": dpb.Bandit(pool, gamma=0.99, alpha_scale=0.5, lam=1.0, delta=0.7, S=1.0, D=1.4, c_mu=0.2,
                                         first_batch_seed=77, normalise_theta=True),
        "probit_none_constant_fixed": dpb.Bandit(dpb.FixedPool(pool.candidates), link="probit", discount="none",
                                                 radius="constant", alpha=0.8, delta=0.1),
        "logistic_window_theorem1": dpb.Bandit(pool, discount="sliding_window", window=7, alpha_scale=1.0,
                                               lam=0.5, delta=0.1),
        "logistic_geometric_exact": dpb.Bandit(pool, gamma=0.9, alpha_scale=0.25, lam=2.0, delta=0.2, S=2.0,
                                               exact_answers=6),
        "Greedy": dpb.Greedy(pool, 5, **SCHEDULE),
        "Medoid": dpb.Medoid(pool, 5, B=12, **SCHEDULE),
        "DPP": dpb.DPP(pool, 5, B=12, **SCHEDULE),
        "Information": dpb.Information(pool, 5, **SCHEDULE),
        "MaxRegret": dpb.MaxRegret(pool, 5, **SCHEDULE),
        "Random": dpb.Random(pool, 5, **SCHEDULE),
    }


def test_every_composition_is_covered(reference):
    assert set(reference["learners"]) == set(learners(np.array(reference["phi"])))


@pytest.mark.parametrize("name", list(learners(np.random.default_rng(0).normal(size=(60, 4)))))
def test_batches_theta_and_state_match_cpp(reference, name):
    phi = np.array(reference["phi"])
    learner = learners(phi)[name]
    expected = reference["learners"][name]
    for k, want in enumerate(expected["batches"]):
        batch = learner.ask(len(want["indices"]))
        assert batch.indices.tolist() == [int(i) for i in want["indices"]], "batch %d" % k
        for field in ("score", "exploit", "explore"):
            assert getattr(batch, field).tolist() == want[field], "batch %d, %s" % (k, field)
        learner.tell(batch, want["labels"])
        assert learner.theta_hat.tolist() == want["theta"], "theta after batch %d" % k
        if "alpha" in want:
            assert learner.alpha == want["alpha"], "alpha after batch %d" % k
    assert learner.save().hex() == expected["state"]


def test_a_learner_loads_the_cpp_state_and_continues(reference):
    phi = np.array(reference["phi"])
    state = bytes.fromhex(reference["learners"]["paper_dpb"]["state"])
    learner = learners(phi)["paper_dpb"]
    learner.load(state)
    assert learner.round == 20
    assert learner.theta_hat.tolist() == reference["learners"]["paper_dpb"]["batches"][-1]["theta"]
    assert learner.save() == state


def test_run_experiment_matches_cpp(reference):
    phi = np.array(reference["phi"])
    learner = dpb.paper_dpb(dpb.PairPool.halves(phi))
    scenario = dpb.SmoothScenario.random(4, dpb.derive_seed("scenario/test", 3), points=4, hold=6, tail=9)
    user = dpb.SimulatedUser(dpb.derive_seed("user/test", 3))
    result = dpb.run_experiment(learner, scenario, user, batch=4)
    assert result["round"].tolist() == list(range(1, scenario.rounds + 1))
    for field in ("cosine", "simple_regret", "cumulative_regret"):
        assert result[field].tolist() == reference["experiment"][field], field
