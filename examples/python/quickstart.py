#!/usr/bin/env python3
"""Quickstart: learn a person's preference weights θ* from "A or B?" answers with the discounted
preference bandit (Algorithm 1 of the paper), from Python.

The problem (as examples/quickstart.cpp): 2,000 trajectories whose d = 4 features lie uniformly on
the sphere of radius 1.5, paired as (i, i + 1000), so every query X = Φ_A − Φ_B has ‖X‖ ≤ D = 3. A
simulated person with hidden unit weights θ* answers "A" with probability σ(Xᵀθ*) (eq. (3)).
Halfway through, the person changes their mind (θ* → a new random direction) and the discounted
learner follows.

    /usr/bin/python3 examples/python/quickstart.py [seed]
"""

import sys

import numpy as np

import dpb


def random_unit(rng, d=4):
    v = rng.normal(size=d)
    return v / np.linalg.norm(v)


def make_learner(rng):
    """The trajectory set Φ ((N, d), one trajectory per row), its pool, and the paper's learner."""
    phi = np.array([1.5 * random_unit(rng) for _ in range(2000)])
    pool = dpb.PairPool.halves(phi)  # pair i: trajectory i against i + N/2
    # The published settings γ = 0.99, λ = 1, δ = 0.7, S = 1, c_μ = 0.2 and half of Theorem 1's
    # width; D = 3 bounds this pool's ‖X‖.
    return dpb.Bandit(pool, gamma=0.99, alpha_scale=0.5, lam=1.0, delta=0.7, S=1.0, D=3.0, c_mu=0.2)


def answers(batch, theta_star, rng):
    """The person's labels for a batch: 1 ("A") with probability σ(Xᵀθ*)."""
    p = 1.0 / (1.0 + np.exp(-batch.x @ theta_star))
    return (rng.random(len(batch)) < p).astype(int)


def main(seed=1, rounds=600, batch=10, change=True, report=print):
    """Runs the loop; the person changes their mind halfway when ``change`` is set. Returns the
    learner and the person's final θ*."""
    rng = np.random.default_rng(seed)
    bandit = make_learner(rng)
    theta_star = random_unit(rng)
    report("round  cos(theta_hat, theta*)  alpha_t")
    for t in range(0, rounds, batch):
        if change and t == rounds // 2:
            theta_star = random_unit(rng)
            report("--- the person's preference changes at round %d ---" % t)
        queries = bandit.ask(batch)  # the top b by eq. (4); show queries.pairs[i] = (A, B)
        bandit.tell(queries, answers(queries, theta_star, rng))  # one round per answer, then eq. (5)
        if (t + batch) % 50 == 0:
            cosine = dpb.cosine_similarity(bandit.theta_hat, theta_star)
            report("%5d  %22.3f  %7.2f" % (bandit.round, cosine, bandit.alpha))
    report("learned theta_hat = %s" % np.array2string(bandit.theta_hat, precision=3))
    report("true    theta*    = %s" % np.array2string(theta_star, precision=3))
    return bandit, theta_star


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1)
