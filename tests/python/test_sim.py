"""The simulation layer from Python: scenarios, simulated people, the metrics, run_experiment."""

import numpy as np
import pytest

import dpb


def test_static_scenario():
    s = dpb.StaticScenario([0.6, 0.8], 5)
    assert s.rounds == 5 and s.dim == 2 and s.change_points == []
    assert s.theta(1).tolist() == [0.6, 0.8] and s.theta(99).tolist() == [0.6, 0.8]
    assert s.thetas.shape == (5, 2)
    with pytest.raises(dpb.InvalidArgument, match="theta: t = 0 but rounds count from 1"):
        s.theta(0)


def test_abrupt_scenario_and_its_random_jumps():
    thetas = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    s = dpb.AbruptScenario(thetas, [3, 5], 8)
    assert [s.theta(t).tolist() for t in (1, 3, 4, 5, 6, 8)] == [[1, 0], [1, 0], [0, 1], [0, 1], [-1, 0], [-1, 0]]
    assert s.change_points == [3, 5]
    r = dpb.AbruptScenario.random(4, 11, [1.267, 1.775], [100, 200], 300)
    jumps = [np.linalg.norm(r.theta(c + 1) - r.theta(c)) for c in r.change_points]
    np.testing.assert_allclose(jumps, [1.267, 1.775], rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(r.thetas, axis=1), 1.0, rtol=1e-12)
    again = dpb.AbruptScenario.random(4, 11, [1.267, 1.775], [100, 200], 300)
    assert again.thetas.tolist() == r.thetas.tolist()
    with pytest.raises(dpb.InvalidArgument):
        dpb.AbruptScenario(thetas, [5, 3], 8)


def test_smooth_scenario_is_the_papers_walk():
    s = dpb.SmoothScenario.random(4, 2)
    assert s.rounds == 390 and s.change_points == list(range(30, 271, 30))
    p = s.points
    assert p.shape == (10, 4)
    np.testing.assert_allclose(np.linalg.norm(p, axis=1), 1.0, rtol=1e-12)
    a, b = p[0], p[-1]
    for k in range(10):  # normalise(θ₁ + k/9 (θ₂ − θ₁))
        point = a + k / 9 * (b - a)
        np.testing.assert_allclose(p[k], point / np.linalg.norm(point), rtol=1e-12)
    assert s.theta(31).tolist() == p[1].tolist()
    with pytest.raises(dpb.InvalidArgument):
        dpb.SmoothScenario([1.0, 0.0], [-1.0, 0.0], points=3)  # the segment's middle point is 0


def test_simulated_user_answers_by_the_link():
    theta = np.array([1.0, 0.0])
    x = np.array([0.8, 0.0])
    for link, mean in (("logistic", 1 / (1 + np.exp(-0.8))), ("probit", 0.7881446014166034)):
        user = dpb.SimulatedUser(4, link=link)
        share = np.mean([user.answer(x, theta) for _ in range(20000)])
        assert abs(share - mean) < 4 * np.sqrt(mean * (1 - mean) / 20000)
    first = [dpb.SimulatedUser(9).answer(x, theta) for _ in range(1)]
    u1, u2 = dpb.SimulatedUser(9), dpb.SimulatedUser(9)
    assert [u1.answer(x, theta) for _ in range(50)] == [u2.answer(x, theta) for _ in range(50)]
    assert first[0] in (0, 1)
    n = dpb.NoiselessUser()
    assert n.answer(x, theta) == 1 and n.answer(-x, theta) == 0 and n.answer(np.zeros(2), theta) == 0
    with pytest.raises(dpb.InvalidArgument, match="answer: theta has shape \\(3,\\) but must be \\(2,\\)"):
        n.answer(x, np.ones(3))
    with pytest.raises(dpb.InvalidArgument, match="link = 'logit' must be"):
        dpb.SimulatedUser(1, link="logit")


def test_metrics_against_their_formulas():
    rng = np.random.default_rng(3)
    phi = rng.normal(size=(50, 3))
    hat, star = rng.normal(size=3), rng.normal(size=3)
    assert dpb.cosine_similarity(hat, star) == pytest.approx(hat @ star / np.linalg.norm(hat) / np.linalg.norm(star))
    assert dpb.cosine_similarity(np.zeros(3), star) == 0.0
    assert dpb.best_trajectory(phi, star) == int(np.argmax(phi @ star))
    assert dpb.simple_regret(phi, hat, star) == pytest.approx(np.max(phi @ star) - phi[np.argmax(phi @ hat)] @ star)
    best = dpb.best_query_value(phi, star)
    assert best == pytest.approx(np.max(np.abs(phi @ star)))
    x = phi[0]
    sigma = lambda z: 1 / (1 + np.exp(-z))  # noqa: E731
    assert dpb.query_regret(best, x, star) == pytest.approx(sigma(best) - sigma(abs(x @ star)))
    assert dpb.derive_seed("user/figure2/driver", 0) == dpb.derive_seed("user/figure2/driver", 0)
    assert dpb.derive_seed("a", 0) != dpb.derive_seed("b", 0)


def test_run_experiment_records_every_round(pool):
    scenario = dpb.SmoothScenario.random(4, 1, points=3, hold=5, tail=7)
    result = dpb.run_experiment(dpb.Bandit(pool), scenario, dpb.SimulatedUser(2), batch=4)
    assert set(result) == {"round", "cosine", "simple_regret", "cumulative_regret", "linear_regret"}
    assert np.all(np.diff(result["linear_regret"]) >= 0)
    assert result["round"].tolist() == list(range(1, 18))
    assert np.all(np.diff(result["cumulative_regret"]) >= 0)
    assert np.all(result["simple_regret"] >= 0) and np.all(np.abs(result["cosine"]) <= 1)
    short = dpb.run_experiment(dpb.Bandit(pool), scenario, dpb.NoiselessUser(), rounds=6, batch=4)
    assert short["round"].tolist() == [1, 2, 3, 4, 5, 6]


def test_run_experiment_on_a_fixed_pool_needs_trajectories(pool):
    fixed = dpb.Bandit(dpb.FixedPool(pool.candidates))
    scenario = dpb.StaticScenario([0.5, 0.5, 0.5, 0.5], 8)
    with pytest.raises(dpb.InvalidArgument, match="trajectories is required for a learner on a dpb.FixedPool"):
        dpb.run_experiment(fixed, scenario, dpb.NoiselessUser())
    result = dpb.run_experiment(fixed, scenario, dpb.NoiselessUser(), trajectories=pool.features)
    assert len(result["round"]) == 8


def test_run_experiment_refuses_what_does_not_fit(pool):
    scenario = dpb.StaticScenario([1.0, 0.0, 0.0], 5)
    with pytest.raises(dpb.InvalidArgument, match="dimensions disagree"):
        dpb.run_experiment(dpb.Bandit(pool), scenario, dpb.NoiselessUser())
    with pytest.raises(dpb.InvalidArgument, match="scenario must be a dpb.StaticScenario"):
        dpb.run_experiment(dpb.Bandit(pool), "smooth", dpb.NoiselessUser())
    with pytest.raises(dpb.InvalidArgument, match="learner must be a dpb learner"):
        dpb.run_experiment(pool, scenario, dpb.NoiselessUser())
    with pytest.raises(dpb.InvalidArgument, match="batch = 0 must be >= 1"):
        dpb.run_experiment(dpb.Bandit(pool), dpb.StaticScenario([1.0, 0, 0, 0], 5), dpb.NoiselessUser(), batch=0)
