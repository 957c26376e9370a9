#include <dpb/core/discounted_mle.hpp>
#include <dpb/core/link.hpp>

#include <catch2/catch.hpp>

#include <random>

namespace {

struct problem {
  Eigen::MatrixXd x;
  Eigen::VectorXd r, w;
};

problem random_problem(std::mt19937_64& rng, Eigen::Index d, Eigen::Index n, double scale, double gamma,
                       const Eigen::VectorXd& theta) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> coin;
  problem p{Eigen::MatrixXd(d, n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index s = 0; s < n; ++s) {
    for (Eigen::Index i = 0; i < d; ++i) p.x(i, s) = scale * normal(rng);
    p.r(s) = coin(rng) < dpb::logistic_link::mean(p.x.col(s).dot(theta)) ? 1.0 : 0.0;
    p.w(s) = std::pow(gamma, double(n - 1 - s));
  }
  return p;
}

}  // namespace

TEST_CASE("eq. (5) estimator: KKT conditions hold to 1e-9 inside and on the ball", "[core][estimator]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  int inside = 0, boundary = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Index d = 1 + trial % 6;
    const Eigen::Index n = 1 + (trial * 37) % 500;
    // Large θ and wide features push the unconstrained solution outside the ball in many trials.
    Eigen::VectorXd theta = Eigen::VectorXd::Random(d) * (trial % 2 ? 4.0 : 0.3);
    const double S = trial % 3 == 0 ? 0.5 : 1.0;
    const double lambda = trial % 4 == 0 ? 0.01 : 1.0;
    const auto p = random_problem(rng, d, n, trial % 2 ? 2.0 : 0.5, trial % 5 == 0 ? 1.0 : 0.97, theta);
    const dpb::discounted_mle<dpb::logistic_link> mle({}, lambda, S);
    const auto fit = mle.solve(p.x, p.r, p.w, Eigen::VectorXd::Zero(d));
    // Stationarity: ∇f(θ̂) + νθ̂ = 0; feasibility ‖θ̂‖ ≤ S; ν ≥ 0; complementary slackness.
    const Eigen::VectorXd g = mle.gradient(p.x, p.r, p.w, fit.theta, fit.multiplier);
    CAPTURE(trial, d, n, S, lambda, fit.multiplier, fit.theta.norm(), g.norm());
    CHECK(g.norm() <= 1e-9);
    CHECK(fit.theta.norm() <= S + 1e-9);
    CHECK(fit.multiplier >= 0.0);
    if (fit.multiplier > 0) {
      CHECK(std::abs(fit.theta.norm() - S) <= 1e-9);
      ++boundary;
    } else {
      ++inside;
    }
  }
  INFO("inside " << inside << ", on the boundary " << boundary);
  CHECK(inside >= 20);
  CHECK(boundary >= 20);
}

TEST_CASE("eq. (5) estimator: the minimum is not beaten by any nearby feasible point", "[core][estimator]") {
  // Independent of the KKT algebra: the objective at θ̂ is ≤ the objective at random feasible
  // perturbations (projected onto the ball), as it must be for the constrained minimiser.
  std::mt19937_64 rng{Catch::rngSeed() + 1};
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Index d = 3;
    const auto p = random_problem(rng, d, 200, 1.5, 0.99, Eigen::VectorXd::Constant(d, trial % 2 ? 3.0 : 0.2));
    const dpb::discounted_mle<dpb::logistic_link> mle({}, 1.0, 1.0);
    const auto fit = mle.solve(p.x, p.r, p.w, Eigen::VectorXd::Zero(d));
    const double best = mle.objective(p.x, p.r, p.w, fit.theta);
    for (int k = 0; k < 200; ++k) {
      Eigen::VectorXd other = fit.theta;
      for (auto& e : other) e += 1e-3 * normal(rng);
      if (other.norm() > 1.0) other /= other.norm();
      CHECK(mle.objective(p.x, p.r, p.w, other) >= best - 1e-12);
    }
  }
}

TEST_CASE("eq. (5) estimator: probit link, warm start gives the same solution", "[core][estimator]") {
  std::mt19937_64 rng{Catch::rngSeed() + 2};
  const auto p = random_problem(rng, 4, 300, 1.0, 0.95, Eigen::Vector4d(0.5, -0.2, 0.1, 0.3));
  const dpb::discounted_mle<dpb::probit_link> mle({}, 1.0, 1.0);
  const auto cold = mle.solve(p.x, p.r, p.w, Eigen::VectorXd::Zero(4));
  const auto warm = mle.solve(p.x, p.r, p.w, cold.theta + Eigen::VectorXd::Constant(4, 0.05));
  CHECK(mle.gradient(p.x, p.r, p.w, cold.theta, cold.multiplier).norm() <= 1e-9);
  CHECK((cold.theta - warm.theta).norm() <= 1e-10);
}
