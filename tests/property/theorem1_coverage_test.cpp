// Properties 1 and 2: Theorem 1's confidence bound ‖θ̂_t − θ*_t‖_{V_t} ≤ α_t, for every
// t ∈ 𝒯(γ) of a run, on synthetic piecewise-constant drift, judged over many independent runs by
// an exact binomial (Clopper–Pearson) test; and the same harness detecting violations when the
// radius is shrunk or the estimator ignores drift. proofs/theorem1.md, proofs/README.md.
//
// Set-up shared by the runs (Assumptions 1–2): d = 4, a fixed pool of K = 100 random vectors with
// ‖X‖ ≤ D = 1 (one of norm exactly 1), S = 1, θ*_t on the sphere ‖θ*‖ = S with B_T = 3 changes
// at evenly spaced rounds to fresh uniform directions, T = 600, γ = 0.95 (N(γ) = 60, so every
// segment of 150 rounds holds 90 rounds of 𝒯(γ)), λ = 1, δ = 0.1. The bandit chooses its own
// queries (ask(1), eq. (4)); labels are drawn from the link with θ*_t. Run i uses the generator
// seeded with run_seed(Catch::rngSeed() + test constant, i).

#include "harness.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <sstream>

namespace {

using namespace dpb_property;

struct config {
  Eigen::Index d = 4;
  Eigen::Index k = 100;
  double D = 1.0, S = 1.0, lambda = 1.0, delta = 0.1, gamma = 0.95;
  std::size_t T = 600, changes = 3;
};

struct run_outcome {
  bool violated = false;            ///< some t ∈ 𝒯(γ) with ‖θ̂_t − θ*_t‖_{V_t} > α_t (the bandit's radius)
  bool violated_corrected = false;  ///< the same against the radius the proof supports (below)
  double max_ratio = 0.0;           ///< max over t ∈ 𝒯(γ) of ‖θ̂_t − θ*_t‖_{V_t} / α_t
  double max_ratio_corrected = 0.0;
  std::vector<double> ratios;  ///< every ‖θ̂_t − θ*_t‖_{V_t} / α_t, t ∈ 𝒯(γ)
};

/// The radius proofs/theorem1.md derives (Theorem 1′): noise term with σ = 1/2 and the
/// squared-weight matrix Ṽ_t, drift term with the link's Lipschitz constant k_μ:
/// α′_t = (1/c_μ)[ ½ √(2 ln(1/δ) + ln det(Ṽ_t/λ)) + √λ S + 2 k_μ S D² γ^N/((1−γ)√λ) ].
double corrected_radius(const config& c, double c_mu, double k_mu, double log_det_tilde, double tail) {
  return (0.5 * std::sqrt(2.0 * std::log(1.0 / c.delta) + log_det_tilde) + std::sqrt(c.lambda) * c.S +
          2.0 * k_mu * c.S * c.D * c.D * tail / std::sqrt(c.lambda)) /
         c_mu;
}

/// One run: T rounds of ask(1) / label / tell, checking the bound at every t ∈ 𝒯(γ) (index set
/// with memory `n_index`). `k_mu` > 0 also checks the corrected radius (geometric weights only).
template <class Bandit, class Link>
run_outcome run(Bandit& bandit, const Link& link, const config& c, const drift_schedule& drift, std::size_t n_index,
                std::optional<double> k_mu, std::mt19937_64& rng) {
  run_outcome out;
  squared_weight_design tilde(c.d, c.lambda, c.gamma);
  const double tail = dpb::geometric_discount(c.gamma).tail_weight();
  for (std::size_t t = 1; t <= c.T; ++t) {
    const dpb::query q = bandit.ask(1).front();
    const int label = draw_label(link, q.x, drift.at(t), rng);
    bandit.tell(q, label);
    tilde.add(q.x);
    if (!drift.in_index_set(t, n_index)) continue;
    const double error = m_norm(bandit.design(), bandit.theta_hat() - drift.at(t));
    const double ratio = error / bandit.alpha();
    out.ratios.push_back(ratio);
    out.max_ratio = std::max(out.max_ratio, ratio);
    if (ratio > 1.0) out.violated = true;
    if (k_mu) {
      const double corrected = error / corrected_radius(c, bandit.c_mu(), *k_mu, tilde.log_det_over_lambda(), tail);
      out.max_ratio_corrected = std::max(out.max_ratio_corrected, corrected);
      if (corrected > 1.0) out.violated_corrected = true;
    }
  }
  return out;
}

template <class Link, class Radius>
using fixed_pool_bandit = dpb::preference_bandit<Link, dpb::geometric_discount, Radius, dpb::fixed_pool>;

std::string describe(const char* what, std::size_t k, std::size_t n, const std::vector<double>& pooled,
                     const std::vector<double>& per_run_max) {
  std::ostringstream s;
  const auto cp = clopper_pearson(k, n, 0.05);
  s << what << ": " << k << " of " << n << " runs violated the bound somewhere in T(gamma); violation rate in ["
    << cp.lower << ", " << cp.upper << "] (95% Clopper-Pearson, one-sided each). Tightness |theta_hat - theta*|_V / alpha over "
    << pooled.size() << " (run, t): median " << quantile(pooled, 0.5) << ", q90 " << quantile(pooled, 0.9) << ", q99 "
    << quantile(pooled, 0.99) << ", max " << quantile(pooled, 1.0) << "; per-run max: median "
    << quantile(per_run_max, 0.5) << ", q90 " << quantile(per_run_max, 0.9);
  return s.str();
}

constexpr double test_beta = 0.001;  // the binomial tests' own error probability

}  // namespace

TEST_CASE("Theorem 1: the confidence bound holds for all t in T(gamma) in at least 1 - delta of the runs (logistic)",
          "[property][theorem1][coverage]") {
  const config c;
  const std::size_t runs = 200;
  const double k_mu = 0.25;  // sup μ̇ of the logistic link
  std::size_t violations = 0, violations_corrected = 0;
  std::vector<double> pooled, per_run_max, per_run_max_corrected;
  for (std::size_t i = 0; i < runs; ++i) {
    std::mt19937_64 rng(run_seed(Catch::rngSeed() + 101, i));
    const Eigen::MatrixXd pool = random_pool(c.d, c.k, c.D, rng);
    const drift_schedule drift = make_drift(c.d, c.T, c.changes, c.S, rng);
    fixed_pool_bandit<dpb::logistic_link, dpb::theorem1_radius> bandit(dpb::fixed_pool(pool),
                                                                     dpb::geometric_discount(c.gamma), {}, options_of(c));
    const run_outcome r = run(bandit, dpb::logistic_link{}, c, drift, bandit.effective_memory(), k_mu, rng);
    violations += r.violated;
    violations_corrected += r.violated_corrected;
    pooled.insert(pooled.end(), r.ratios.begin(), r.ratios.end());
    per_run_max.push_back(r.max_ratio);
    per_run_max_corrected.push_back(r.max_ratio_corrected);
  }
  std::ostringstream corrected;
  corrected << "; corrected radius alpha'_t (proofs/theorem1.md): " << violations_corrected << " of " << runs
            << " runs violated, per-run max of |theta_hat - theta*|_V / alpha'_t: median "
            << quantile(per_run_max_corrected, 0.5) << ", max " << quantile(per_run_max_corrected, 1.0);
  const std::string report =
      describe("exact alpha_t of Theorem 1", violations, runs, pooled, per_run_max) + corrected.str();
  INFO(report);
  // H0: P(violation) ≤ δ. Fail only if the exact binomial test rejects H0 at level 0.001.
  CHECK(clopper_pearson(violations, runs, test_beta).lower <= c.delta);
  CHECK(clopper_pearson(violations_corrected, runs, test_beta).lower <= c.delta);
  WARN(report);
}

TEST_CASE("Theorem 1: the confidence bound also holds with the probit link (c_mu = phi(S D), k_mu = phi(0))",
          "[property][theorem1][coverage]") {
  const config c;
  const std::size_t runs = 60;
  const double k_mu = 0.3989422804014327;  // φ(0) = 1/√(2π)
  std::size_t violations = 0, violations_corrected = 0;
  std::vector<double> pooled, per_run_max;
  for (std::size_t i = 0; i < runs; ++i) {
    std::mt19937_64 rng(run_seed(Catch::rngSeed() + 102, i));
    const Eigen::MatrixXd pool = random_pool(c.d, c.k, c.D, rng);
    const drift_schedule drift = make_drift(c.d, c.T, c.changes, c.S, rng);
    fixed_pool_bandit<dpb::probit_link, dpb::theorem1_radius> bandit(dpb::fixed_pool(pool), dpb::geometric_discount(c.gamma),
                                                                   {}, options_of(c));
    const run_outcome r = run(bandit, dpb::probit_link{}, c, drift, bandit.effective_memory(), k_mu, rng);
    violations += r.violated;
    violations_corrected += r.violated_corrected;
    pooled.insert(pooled.end(), r.ratios.begin(), r.ratios.end());
    per_run_max.push_back(r.max_ratio);
  }
  const std::string report = describe("probit link, exact alpha_t", violations, runs, pooled, per_run_max);
  INFO(report << "; corrected radius violated in " << violations_corrected << " runs");
  CHECK(clopper_pearson(violations, runs, test_beta).lower <= c.delta);
  CHECK(clopper_pearson(violations_corrected, runs, test_beta).lower <= c.delta);
  WARN(report);
}

TEST_CASE("Theorem 1 harness can fail: a radius shrunk to 0.01 alpha_t is violated in more than delta of the runs",
          "[property][theorem1][can_fail]") {
  const config c;
  const std::size_t runs = 30;
  std::size_t violations = 0;
  std::vector<double> pooled, per_run_max;
  for (std::size_t i = 0; i < runs; ++i) {
    std::mt19937_64 rng(run_seed(Catch::rngSeed() + 103, i));
    const Eigen::MatrixXd pool = random_pool(c.d, c.k, c.D, rng);
    const drift_schedule drift = make_drift(c.d, c.T, c.changes, c.S, rng);
    fixed_pool_bandit<dpb::logistic_link, dpb::scaled<dpb::theorem1_radius>> bandit(
        dpb::fixed_pool(pool), dpb::geometric_discount(c.gamma), dpb::scaled<dpb::theorem1_radius>({}, 0.01), options_of(c));
    const run_outcome r = run(bandit, dpb::logistic_link{}, c, drift, bandit.effective_memory(), std::nullopt, rng);
    violations += r.violated;
    pooled.insert(pooled.end(), r.ratios.begin(), r.ratios.end());
    per_run_max.push_back(r.max_ratio);
  }
  const std::string report = describe("0.01 alpha_t", violations, runs, pooled, per_run_max);
  INFO(report);
  // The harness must reject "P(violation) ≤ δ" at level 0.001.
  CHECK(clopper_pearson(violations, runs, test_beta).lower > c.delta);
  WARN(report);
}

TEST_CASE("Theorem 1 harness can fail: the drift-ignoring estimator (no_discount) violates its static radius",
          "[property][theorem1][can_fail]") {
  // d = 2, T = 1500, one change at t = 751 from θ₁ to θ₂ = −θ₁ (‖θ‖ = S): the undiscounted MLE
  // keeps averaging the old segment, so just after the change its error in V_t-norm exceeds the
  // radius that Theorem 1 gives without drift (tail weight 0). Checked on 𝒯(γ) of the discounted
  // learner (γ = 0.95, N = 60), i.e. from t = 811 on.
  config c;
  c.d = 2;
  c.T = 1500;
  const std::size_t runs = 20;
  const std::size_t n_index = dpb::geometric_discount(c.gamma).effective_memory();
  std::size_t violations = 0;
  std::vector<double> pooled, per_run_max;
  for (std::size_t i = 0; i < runs; ++i) {
    std::mt19937_64 rng(run_seed(Catch::rngSeed() + 104, i));
    const Eigen::MatrixXd pool = random_pool(c.d, c.k, c.D, rng);
    drift_schedule drift;
    drift.change_rounds = {c.T / 2 + 1};
    const Eigen::VectorXd theta = c.S * random_direction(c.d, rng);
    drift.thetas = {theta, -theta};
    dpb::preference_bandit<dpb::logistic_link, dpb::no_discount, dpb::theorem1_radius, dpb::fixed_pool> bandit(
        dpb::fixed_pool(pool), {}, {}, options_of(c));
    const run_outcome r = run(bandit, dpb::logistic_link{}, c, drift, n_index, std::nullopt, rng);
    violations += r.violated;
    pooled.insert(pooled.end(), r.ratios.begin(), r.ratios.end());
    per_run_max.push_back(r.max_ratio);
  }
  const std::string report = describe("no_discount with its static alpha_t", violations, runs, pooled, per_run_max);
  INFO(report);
  CHECK(clopper_pearson(violations, runs, test_beta).lower > c.delta);
  WARN(report);
}
