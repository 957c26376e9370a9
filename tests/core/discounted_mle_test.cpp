#include <dpb/core/discounted_mle.hpp>
#include <dpb/core/link.hpp>

#include <catch2/catch.hpp>

#include "../avx2_twin.hpp"

#include <cstring>
#include <random>
#include <vector>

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

TEST_CASE("eq. (5) passes: the AVX2 twins give the portable loops' bits", "[core][estimator][dispatch]") {
#ifdef DPB_AVX2_DISPATCH
  if (!dpb::test::avx2_twins_run()) return;
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  for (const Eigen::Index n : {917, 7, 1, 0}) {  // four at a time and the rest one by one
    Eigen::MatrixXd x(4, n);
    for (auto& v : x.reshaped()) v = 2.0 * normal(rng);
    if (n > 2) x.col(1).setZero();  // a zero observation
    Eigen::ArrayXd c(n), h(n);
    for (auto& v : c) v = normal(rng);
    for (auto& v : h) v = std::abs(normal(rng));
    const double t[4] = {-0.7, 0.3, -0.1, 0.6};
    std::vector<double> z_portable(std::size_t(n) + 1, 1.0), z_avx2(std::size_t(n) + 1, 2.0);
    dpb::detail::margins_portable<4>(x.data(), n, t, z_portable.data());
    dpb::detail::margins4_avx2(x.data(), n, t, z_avx2.data());
    CAPTURE(n);
    CHECK(std::memcmp(z_portable.data(), z_avx2.data(), std::size_t(n) * sizeof(double)) == 0);
    CHECK(z_avx2[std::size_t(n)] == 2.0);  // nothing written past the end
    double g_portable[4], g_avx2[4], gram_portable[16], gram_avx2[16];
    dpb::detail::combine_gram_portable<4>(x.data(), n, c.data(), h.data(), g_portable, gram_portable);
    dpb::detail::combine_gram4_avx2(x.data(), n, c.data(), h.data(), g_avx2, gram_avx2);
    CHECK(std::memcmp(g_portable, g_avx2, sizeof g_portable) == 0);
    CHECK(std::memcmp(gram_portable, gram_avx2, sizeof gram_portable) == 0);
    // and against the formulas, to rounding
    if (n > 0) {
      const Eigen::Vector4d theta(t[0], t[1], t[2], t[3]);
      for (Eigen::Index s = 0; s < n; ++s) CHECK(z_avx2[std::size_t(s)] == Approx(x.col(s).dot(theta)).epsilon(1e-12).margin(1e-14));
      const Eigen::Vector4d g = x * c.matrix();
      const Eigen::Matrix4d gram = x * h.matrix().asDiagonal() * x.transpose();
      for (int i = 0; i < 4; ++i) {
        CHECK(g_avx2[i] == Approx(g(i)).epsilon(1e-12).margin(1e-11));
        for (int j = 0; j < 4; ++j) CHECK(gram_avx2[j * 4 + i] == Approx(gram(i, j)).epsilon(1e-12).margin(1e-11));
      }
    }
  }
#else
  dpb::test::no_avx2_dispatch();
#endif
}
