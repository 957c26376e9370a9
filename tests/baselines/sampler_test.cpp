#include "quadrature.hpp"

#include <dpb/baselines/adaptive_metropolis.hpp>
#include <dpb/baselines/mcmc_schedule.hpp>
#include <dpb/baselines/posterior_sampler.hpp>
#include <dpb/baselines/random_walk_metropolis.hpp>
#include <dpb/core/error.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

static_assert(dpb::posterior_sampler<dpb::random_walk_metropolis>);
static_assert(dpb::posterior_sampler<dpb::adaptive_metropolis>);
static_assert(!dpb::posterior_sampler<double>);

namespace {

/// The unit-ball posterior of a few answers (columns y_i ψ_i), written out independently of the
/// library's likelihood classes.
struct ball_posterior {
  Eigen::MatrixXd psi;
  bool logistic = true;  // log σ(z); otherwise log min(1, e^z) = min(0, z)

  double operator()(const Eigen::VectorXd& w) const {
    if (w.squaredNorm() > 1.0) return -std::numeric_limits<double>::infinity();
    double s = 0.0;
    for (Eigen::Index i = 0; i < psi.cols(); ++i) {
      const double z = psi.col(i).dot(w);
      s += logistic ? -std::log1p(std::exp(-z)) : std::min(0.0, z);
    }
    return s;
  }
  double density(const Eigen::VectorXd& w) const { return std::exp((*this)(w)); }
};

/// `n` independent draws: n chains, each kept only at its last state (schedule.samples = 1), so
/// no autocorrelation enters the KS and moment tolerances.
template <class Sampler>
std::vector<Eigen::VectorXd> independent_draws(Sampler sampler, ball_posterior f, Eigen::Index d, int n,
                                               std::mt19937_64& rng) {
  std::vector<Eigen::VectorXd> out;
  out.reserve(std::size_t(n));
  for (int i = 0; i < n; ++i) out.push_back(sampler.sample(f, d, rng).col(0));
  return out;
}

/// |sample mean − μ| within 4.5 standard errors and |sample variance − σ²| within 4.5 of its
/// standard error sqrt((μ₄ − σ⁴)/n), for n i.i.d. draws (CLT; two-sided p ≈ 7e-6 each).
void check_moments(const std::vector<double>& v, double mean, double variance, double fourth) {
  const double n = double(v.size());
  double m = 0.0;
  for (double x : v) m += x / n;
  double s2 = 0.0;
  for (double x : v) s2 += (x - m) * (x - m) / (n - 1.0);
  CAPTURE(m, mean, s2, variance);
  CHECK(std::abs(m - mean) < 4.5 * std::sqrt(variance / n));
  CHECK(std::abs(s2 - variance) < 4.5 * std::sqrt((fourth - variance * variance) / n));
}

void check_disk(const std::vector<Eigen::VectorXd>& draws, const dpb_test::disk_reference& ref) {
  const std::size_t n = draws.size();
  std::vector<double> x, y, angle, radius;
  for (const auto& w : draws) {
    x.push_back(w(0));
    y.push_back(w(1));
    angle.push_back(std::atan2(w(1), w(0)));
    radius.push_back(w.norm());
  }
  check_moments(x, ref.mean(0), ref.covariance(0, 0), ref.fourth_central(0));
  check_moments(y, ref.mean(1), ref.covariance(1, 1), ref.fourth_central(1));
  // KS at level 0.001 for each of the two marginals.
  const double crit = dpb_test::ks_critical(1e-3, n);
  const double d_angle = dpb_test::ks_statistic(angle, ref.angle_cdf);
  const double d_radius = dpb_test::ks_statistic(radius, ref.radius_cdf);
  CAPTURE(d_angle, d_radius, crit);
  CHECK(d_angle < crit);
  CHECK(d_radius < crit);
}

ball_posterior disk_problem(bool logistic) {
  ball_posterior f;
  f.psi.resize(2, 3);
  f.psi << 2.0, -0.5, 1.5,
           0.5, 2.5, -1.0;
  f.logistic = logistic;
  return f;
}

}  // namespace

TEST_CASE("reference quadrature: the uniform disk and interval", "[baselines][sampler]") {
  // Uniform on the disk: mean 0, E[x²] = 1/4, E[x⁴] = 1/8, P(angle ≤ 0) = 1/2, P(r ≤ 1/2) = 1/4.
  const dpb_test::disk_reference disk([](const Eigen::Vector2d&) { return 1.0; }, 512, 64);
  CHECK(disk.mean.norm() < 1e-12);
  CHECK(disk.covariance(0, 0) == Approx(0.25).epsilon(1e-10));
  CHECK(disk.fourth_central(0) == Approx(0.125).epsilon(1e-10));
  CHECK(disk.angle_cdf(0.0) == Approx(0.5).epsilon(1e-12));
  CHECK(disk.radius_cdf(0.5) == Approx(0.25).epsilon(1e-12));
  // Uniform on [−1, 1]: variance 1/3, fourth central moment 1/5.
  const dpb_test::interval_reference line([](double) { return 1.0; }, 100);
  CHECK(line.variance == Approx(1.0 / 3.0).epsilon(1e-12));
  CHECK(line.fourth_central == Approx(0.2).epsilon(1e-12));
  CHECK(line.cdf(0.5) == Approx(0.75).epsilon(1e-12));
}

TEST_CASE("random-walk Metropolis, published settings: 1-D logistic posterior matches quadrature", "[baselines][sampler]") {
  ball_posterior f;
  f.psi.resize(1, 3);
  f.psi << 2.5, 1.0, -1.5;
  const dpb_test::interval_reference ref([&](double w) { return f.density(Eigen::VectorXd::Constant(1, w)); });
  std::mt19937_64 rng{Catch::rngSeed()};
  // Published schedule (step 0.1, burn-in 1000, thinning 50), one kept state per chain.
  const auto draws = independent_draws(dpb::random_walk_metropolis(dpb::mcmc_schedule{1, 1000, 50}), f, 1, 2000, rng);
  std::vector<double> v;
  for (const auto& w : draws) v.push_back(w(0));
  check_moments(v, ref.mean, ref.variance, ref.fourth_central);
  const double d = dpb_test::ks_statistic(v, ref.cdf), crit = dpb_test::ks_critical(1e-3, v.size());
  CAPTURE(d, crit);
  CHECK(d < crit);
}

TEST_CASE("random-walk Metropolis: 2-D logistic posterior on the disk matches quadrature", "[baselines][sampler][long]") {
  const ball_posterior f = disk_problem(true);
  const dpb_test::disk_reference ref([&](const Eigen::Vector2d& w) { return f.density(w); });
  std::mt19937_64 rng{Catch::rngSeed()};
  check_disk(independent_draws(dpb::random_walk_metropolis(dpb::mcmc_schedule{1, 1000, 50}), f, 2, 2000, rng), ref);
}

TEST_CASE("random-walk Metropolis: one long thinned chain, means within batch-means errors", "[baselines][sampler]") {
  // The kept states of one chain are autocorrelated; the batch-means standard error (40 batches
  // of 100 kept states) accounts for it. |mean − μ| < 4.5 SE: t with 39 dof, two-sided p ≈ 6e-5.
  const ball_posterior f = disk_problem(true);
  const dpb_test::disk_reference ref([&](const Eigen::Vector2d& w) { return f.density(w); }, 1024, 128);
  std::mt19937_64 rng{Catch::rngSeed()};
  dpb::random_walk_metropolis sampler(dpb::mcmc_schedule{4000, 1000, 50});
  ball_posterior target = f;
  const Eigen::MatrixXd w = sampler.sample(target, 2, rng);
  for (int k = 0; k < 2; ++k) {
    Eigen::VectorXd batch(40);
    for (int b = 0; b < 40; ++b) batch(b) = w.row(k).segment(100 * b, 100).mean();
    const double mean = batch.mean();
    const double se = std::sqrt((batch.array() - mean).square().sum() / 39.0 / 40.0);
    CAPTURE(k, mean, ref.mean(k), se, sampler.acceptance_rate());
    CHECK(std::abs(mean - ref.mean(k)) < 4.5 * se);
    // The error must also be small in absolute terms (the chain is not stuck).
    CHECK(se < 0.02);
  }
}

TEST_CASE("adaptive Metropolis: 2-D min(1, e^z) posterior on the disk matches quadrature", "[baselines][sampler][long]") {
  // With the published initial covariance I/10000 the first 1000 steps move ~0.01 each, so the
  // chain is only mixed well after the adaptation has started: burn-in 3000 here (see
  // docs/baselines.md on the published 1000).
  const ball_posterior f = disk_problem(false);
  const dpb_test::disk_reference ref([&](const Eigen::Vector2d& w) { return f.density(w); });
  std::mt19937_64 rng{Catch::rngSeed()};
  const dpb::adaptive_metropolis sampler(dpb::mcmc_schedule{1, 3000, 50}, 1e-4, 1000, 200, false);
  check_disk(independent_draws(sampler, f, 2, 2000, rng), ref);
}

TEST_CASE("adaptive Metropolis, normalised: the direction follows the posterior's angle marginal", "[baselines][sampler][long]") {
  const ball_posterior f = disk_problem(false);
  const dpb_test::disk_reference ref([&](const Eigen::Vector2d& w) { return f.density(w); });
  std::mt19937_64 rng{Catch::rngSeed()};
  const dpb::adaptive_metropolis sampler(dpb::mcmc_schedule{1, 3000, 50});
  REQUIRE(sampler.normalise());
  const auto draws = independent_draws(sampler, f, 2, 2000, rng);
  std::vector<double> angle;
  for (const auto& w : draws) {
    REQUIRE(w.norm() == Approx(1.0).epsilon(1e-14));
    angle.push_back(std::atan2(w(1), w(0)));
  }
  const double d = dpb_test::ks_statistic(angle, ref.angle_cdf), crit = dpb_test::ks_critical(1e-3, angle.size());
  CAPTURE(d, crit);
  CHECK(d < crit);
}

TEST_CASE("samplers: the same seed gives the same samples, another seed others", "[baselines][sampler]") {
  ball_posterior f = disk_problem(true);
  const auto run = [&](auto sampler, std::uint64_t seed) {
    std::mt19937_64 rng{seed};
    return sampler.sample(f, 2, rng);
  };
  const dpb::mcmc_schedule small{20, 100, 5};
  CHECK(run(dpb::random_walk_metropolis(small), 7) == run(dpb::random_walk_metropolis(small), 7));
  CHECK(run(dpb::random_walk_metropolis(small), 7) != run(dpb::random_walk_metropolis(small), 8));
  const dpb::adaptive_metropolis am(small, 1e-4, 50, 10);
  CHECK(run(am, 7) == run(am, 7));
  CHECK(run(am, 7) != run(am, 8));
}

TEST_CASE("samplers: samples stay in the unit ball, also when the posterior presses on its edge", "[baselines][sampler]") {
  // 200 answers ψ = (2, ±0.1, 0): the log-likelihood 200 log σ(2w₁ ± 0.1w₂) still rises with slope
  // ≈ 200·2·σ(−2) ≈ 48 at w₁ = 1, so the posterior piles up against the boundary (E[w₁] ≈ 0.97).
  ball_posterior f;
  f.psi = Eigen::MatrixXd::Zero(3, 200);
  f.psi.row(0).setConstant(2.0);
  for (Eigen::Index i = 0; i < 200; ++i) f.psi(1, i) = i % 2 == 0 ? 0.1 : -0.1;
  std::mt19937_64 rng{Catch::rngSeed()};
  dpb::random_walk_metropolis rwm;
  const Eigen::MatrixXd a = rwm.sample(f, 3, rng);
  REQUIRE(a.cols() == 100);
  CHECK((a.colwise().norm().array() <= 1.0).all());
  CAPTURE(a.row(0).mean());
  CHECK(a.row(0).mean() > 0.9);
  dpb::adaptive_metropolis am(dpb::mcmc_schedule{}, 1e-4, 1000, 200, false);
  f.logistic = false;
  const Eigen::MatrixXd b = am.sample(f, 3, rng);
  CHECK((b.colwise().norm().array() <= 1.0).all());
  dpb::adaptive_metropolis normalised;
  const Eigen::MatrixXd c = normalised.sample(f, 3, rng);
  CHECK(((c.colwise().norm().array() - 1.0).abs() < 1e-14).all());
}

TEST_CASE("samplers: bad settings and broken targets are reported", "[baselines][sampler][errors]") {
  CHECK_THROWS_WITH(dpb::random_walk_metropolis(dpb::mcmc_schedule{0, 10, 1}),
                    Catch::Contains("dpb::random_walk_metropolis") && Catch::Contains("schedule.samples = 0"));
  CHECK_THROWS_WITH(dpb::random_walk_metropolis(dpb::mcmc_schedule{10, -1, 1}), Catch::Contains("schedule.burn_in = -1"));
  CHECK_THROWS_WITH(dpb::adaptive_metropolis(dpb::mcmc_schedule{10, 10, 0}), Catch::Contains("schedule.thin = 0"));
  CHECK_THROWS_WITH(dpb::random_walk_metropolis({}, 0.0), Catch::Contains("step = 0"));
  CHECK_THROWS_WITH(dpb::adaptive_metropolis({}, -1.0), Catch::Contains("initial_variance = -1"));
  CHECK_THROWS_WITH(dpb::adaptive_metropolis({}, 1e-4, -5), Catch::Contains("delay = -5"));
  CHECK_THROWS_WITH(dpb::adaptive_metropolis({}, 1e-4, 10, 0), Catch::Contains("interval = 0"));
  CHECK_THROWS_AS(dpb::random_walk_metropolis(dpb::mcmc_schedule{0, 10, 1}), dpb::invalid_argument);

  std::mt19937_64 rng{1};
  auto nan_target = [](const Eigen::VectorXd& w) { return w.norm() > 0.05 ? std::nan("") : 0.0; };
  dpb::random_walk_metropolis rwm;
  CHECK_THROWS_AS(rwm.sample(nan_target, 2, rng), dpb::numerical_error);
  auto empty_at_start = [](const Eigen::VectorXd&) { return -std::numeric_limits<double>::infinity(); };
  dpb::adaptive_metropolis am;
  CHECK_THROWS_WITH(am.sample(empty_at_start, 2, rng), Catch::Contains("at the start w = 0"));
  CHECK_THROWS_WITH(rwm.sample(empty_at_start, 0, rng), Catch::Contains("d = 0"));
}
