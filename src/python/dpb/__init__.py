"""dpb: learning a person's time-varying preferences from pairwise comparisons.

The Discounted Preference Bandit (DPB) of Kim, Lee, Kim and Lee, "Time-Varying Preference Bandits
for Robot Behavior Personalization" (Appl. Sci. 2024), the paper's six baselines, its simulated
environments, scenarios and metrics, over the same C++ headers as the C++ library dpb.

Arrays follow NumPy's convention: a set of vectors is an (n, d) array, one vector per row.

    >>> import numpy as np, dpb
    >>> phi = np.random.default_rng(0).normal(size=(2000, 4))   # 2,000 trajectories, d = 4
    >>> bandit = dpb.Bandit(dpb.PairPool.halves(phi))
    >>> batch = bandit.ask(10)                # the 10 queries of eq. (4), best first
    >>> bandit.tell(batch, labels)            # labels[i] = 1: A preferred, 0: B
    >>> bandit.theta_hat                      # the estimate of θ*_t

See docs/python.md.
"""

import sys as _sys

from . import _dpb
from ._dpb import (
    DPP,
    AbruptScenario,
    Bandit,
    Batch,
    FixedPool,
    FormatError,
    Greedy,
    Information,
    InvalidArgument,
    Learner,
    MaxRegret,
    Medoid,
    NoiselessUser,
    NumericalError,
    PairPool,
    Random,
    SimulatedUser,
    SmoothScenario,
    StaticScenario,
    User,
    __version__,
    best_query_value,
    best_trajectory,
    cosine_similarity,
    derive_seed,
    env,
    paper_dpb,
    query_regret,
    run_experiment,
    simple_regret,
)

_sys.modules[__name__ + ".env"] = env

#: The paper's six baselines by the names its figures use.
BASELINES = {
    "Greedy": Greedy,
    "Medoid": Medoid,
    "DPP": DPP,
    "Information": Information,
    "MaxRegret": MaxRegret,
    "Random": Random,
}

#: Every algorithm of the paper's figures: DPB with the published settings and the six baselines.
ALGORITHMS = ("DPB",) + tuple(BASELINES)


def make_learner(name, pool, seed=0, **settings):
    """The learner the paper's figures call ``name`` on ``pool``.

    ``"DPB"`` is :func:`paper_dpb` (deterministic: ``seed`` is not used and no settings are
    taken; build a :class:`Bandit` for others); a baseline's name gives that class with ``seed``
    and ``settings`` (samples, burn_in, thin, B). Raises :class:`InvalidArgument` for an unknown name.

        >>> for name in dpb.ALGORITHMS:
        ...     learner = dpb.make_learner(name, pool, seed=1)
    """
    if name == "DPB":
        if settings:
            raise InvalidArgument(
                "dpb.make_learner: settings " + ", ".join(sorted(settings)) + " are given but 'DPB' is the "
                "published composition; build a dpb.Bandit for other settings")
        return paper_dpb(pool)
    if name not in BASELINES:
        raise InvalidArgument("dpb.make_learner: name = %r must be one of %s" % (name, ", ".join(ALGORITHMS)))
    return BASELINES[name](pool, seed, **settings)


__all__ = [
    "ALGORITHMS", "AbruptScenario", "BASELINES", "Bandit", "Batch", "DPP", "FixedPool", "FormatError", "Greedy",
    "Information", "InvalidArgument", "Learner", "MaxRegret", "Medoid", "NoiselessUser", "NumericalError",
    "PairPool", "Random", "SimulatedUser", "SmoothScenario", "StaticScenario", "User", "best_query_value",
    "best_trajectory", "cosine_similarity", "derive_seed", "env", "make_learner", "paper_dpb", "query_regret",
    "run_experiment", "simple_regret",
]
