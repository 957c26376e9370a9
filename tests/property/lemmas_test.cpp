// Property 3: the two lemmas of Appendix A on their own — Lemma A2 (self-normalised deviation of
// the discounted noise sum) and Lemma A1 (drift bias) — and the steps (A1)–(A5) that connect them
// to Theorem 1: the mean-value matrix G with c_μ V_t ≤ G for the constrained MLE, the KKT form
// of eq. (5) that replaces the gradient identity, and the indexing of V_t and θ̂_t.
// proofs/theorem1.md numbers the steps; proofs/README.md maps the TEST_CASEs to them.

#include "harness.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>

namespace {

using namespace dpb_property;

constexpr double test_beta = 0.001;

struct a2_config {
  Eigen::Index d;
  double gamma;
  std::size_t T;
  double lambda = 1.0, delta = 0.1, D = 1.0;
};

struct a2_outcome {
  bool paper_violated = false;        ///< ∃t: ‖S_t‖_{V_t⁻¹} ≥ √(2 ln(1/δ) + ln det(V_t/λ)) — (A8) as printed
  bool two_matrix_uniform = false;    ///< ∃t: ‖S_t‖_{Ṽ_t⁻¹} ≥ σ √(2 ln(1/δ) + ln det(Ṽ_t/λ))
  bool two_matrix_at_T = false;       ///< the same at the single time t = T
  bool one_matrix_sigma = false;      ///< ∃t: ‖S_t‖_{V_t⁻¹} ≥ σ √(2 ln(1/δ) + ln det(Ṽ_t/λ))
  double paper_max = 0.0, two_matrix_max = 0.0, one_matrix_sigma_max = 0.0;
};

/// One run of the discounted noise sum S_t = Σ_{s≤t} γ^{t−s} η_s X_s with X_s uniform directions,
/// norms uniform in [D/2, D], and η_s = ±σ with probability 1/2 each (σ-sub-Gaussian, the widest
/// noise of that scale).
a2_outcome run_a2(const a2_config& c, double sigma, std::mt19937_64& rng) {
  a2_outcome out;
  Eigen::MatrixXd v = c.lambda * Eigen::MatrixXd::Identity(c.d, c.d);
  squared_weight_design tilde(c.d, c.lambda, c.gamma);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(c.d);
  std::uniform_real_distribution<double> norm(0.5 * c.D, c.D);
  std::bernoulli_distribution coin(0.5);
  const double log_delta = 2.0 * std::log(1.0 / c.delta);
  for (std::size_t t = 1; t <= c.T; ++t) {
    const Eigen::VectorXd x = norm(rng) * random_direction(c.d, rng);
    const double eta = coin(rng) ? sigma : -sigma;
    v *= c.gamma;
    v.diagonal().array() += (1.0 - c.gamma) * c.lambda;
    v.noalias() += x * x.transpose();
    tilde.add(x);
    s = c.gamma * s + eta * x;
    const Eigen::LLT<Eigen::MatrixXd> llt_v(v), llt_tilde(tilde.matrix());
    const double in_v = inv_norm(llt_v, s), in_tilde = inv_norm(llt_tilde, s);
    const double paper = in_v / std::sqrt(log_delta + log_det_over(v, c.lambda));
    const double tilde_bound = sigma * std::sqrt(log_delta + tilde.log_det_over_lambda());
    const double two = in_tilde / tilde_bound, one = in_v / tilde_bound;
    out.paper_max = std::max(out.paper_max, paper);
    out.two_matrix_max = std::max(out.two_matrix_max, two);
    out.one_matrix_sigma_max = std::max(out.one_matrix_sigma_max, one);
    if (t == c.T) out.two_matrix_at_T = two >= 1.0;
  }
  out.paper_violated = out.paper_max >= 1.0;
  out.two_matrix_uniform = out.two_matrix_max >= 1.0;
  out.one_matrix_sigma = out.one_matrix_sigma_max >= 1.0;
  return out;
}

}  // namespace

TEST_CASE("Lemma A2: the one-matrix self-normalised bound (A8) holds uniformly in t but the uniform two-matrix bound does not",
          "[property][lemma_a2]") {
  // σ = 1 (η = ±1) is the widest reading of (A8), which states no σ; the preference model's noise
  // R − μ(Xᵀθ) has range 1, so σ = 1/2 there and (A8) holds with a factor 2 to spare.
  const a2_config configs[] = {{4, 0.95, 1000}, {4, 0.99, 3000}, {2, 0.9, 1000}};
  const std::size_t runs = 400;
  for (const auto& c : configs) {
    std::size_t paper = 0, two_uniform = 0, two_at_T = 0, one_sigma = 0;
    std::vector<double> paper_max, two_max;
    for (std::size_t i = 0; i < runs; ++i) {
      std::mt19937_64 rng(run_seed(Catch::rngSeed() + 301 + std::uint64_t(1000 * c.gamma), i));
      const a2_outcome r = run_a2(c, 1.0, rng);
      paper += r.paper_violated;
      two_uniform += r.two_matrix_uniform;
      two_at_T += r.two_matrix_at_T;
      one_sigma += r.one_matrix_sigma;
      paper_max.push_back(r.paper_max);
      two_max.push_back(r.two_matrix_max);
    }
    std::ostringstream report;
    report << "d = " << c.d << ", gamma = " << c.gamma << ", T = " << c.T << ", " << runs << " runs, sigma = 1: (A8) as printed violated in "
           << paper << " runs (per-run max of |S_t|_{V^-1} / bound: median " << quantile(paper_max, 0.5) << ", max "
           << quantile(paper_max, 1.0) << "); two-matrix bound sigma sqrt(2 ln 1/delta + ln det(Vtilde/lambda)) at t = T violated in "
           << two_at_T << " runs, uniformly over t <= T in " << two_uniform << " runs (per-run max median "
           << quantile(two_max, 0.5) << "); |S_t|_{V^-1} against the two-matrix bound: " << one_sigma << " runs";
    INFO(report.str());
    // (A8) as printed, uniformly in t: H0 P(violation) ≤ δ not rejected.
    CHECK(clopper_pearson(paper, runs, test_beta).lower <= c.delta);
    // The proved pointwise statement (Abbasi-Yadkori et al. for the fixed-t martingale, matrix Ṽ_t).
    CHECK(clopper_pearson(two_at_T, runs, test_beta).lower <= c.delta);
    // The chain the corrected Theorem 1 uses: ‖S‖_{V⁻¹} ≤ ‖S‖_{Ṽ⁻¹} since Ṽ_t ≤ V_t.
    CHECK(clopper_pearson(one_sigma, runs, test_beta).lower <= c.delta);
    // Can fail: the same harness rejects the two-matrix bound read uniformly over t ≤ T.
    CHECK(clopper_pearson(two_uniform, runs, test_beta).lower > c.delta);
    WARN(report.str());
  }
}

TEST_CASE("Lemma A2 under the preference model's own noise scale (sigma = 1/2)",
          "[property][lemma_a2]") {
  const a2_config c{4, 0.95, 1000};
  const std::size_t runs = 400;
  std::size_t paper = 0;
  std::vector<double> paper_max;
  for (std::size_t i = 0; i < runs; ++i) {
    std::mt19937_64 rng(run_seed(Catch::rngSeed() + 311, i));
    const a2_outcome r = run_a2(c, 0.5, rng);
    paper += r.paper_violated;
    paper_max.push_back(r.paper_max);
  }
  INFO("sigma = 1/2: (A8) violated in " << paper << " of " << runs << " runs; per-run max ratio median "
       << quantile(paper_max, 0.5) << ", max " << quantile(paper_max, 1.0));
  CHECK(clopper_pearson(paper, runs, test_beta).lower <= c.delta);
  WARN("sigma = 1/2: (A8) violated in " << paper << " of " << runs << " runs; per-run max ratio median "
       << quantile(paper_max, 0.5) << ", max " << quantile(paper_max, 1.0));
}

TEST_CASE("Lemma A2 as printed (for all t >= 0) fails over a long horizon: the discounted sum renews",
          "[property][lemma_a2]") {
  // (A8) claims P(∃ t ≥ 0: ‖S_{t}‖_{V_t⁻¹} ≥ √(2 ln(1/δ) + ln det(V_t/λ))) ≤ δ. For fixed γ < 1 the
  // pair (S_t, V_t) forgets its past, the bound stays below √(2 ln(1/δ) + d ln(1 + D²/(dλ(1−γ)))),
  // and ‖S_t‖²_{V⁻¹} reaches σ²/(1−γ) when the noise keeps one sign for long enough, so whenever
  // σ²/(1−γ) exceeds the bound's square the event recurs and its probability tends to 1 as the
  // horizon grows. Here d = 1, X_s = 1, η_s = ±1, γ = 0.95, λ = 1 (σ²/(1−γ) = 20 > 2 ln 10 + ln 21
  // = 7.65), over T = 200000 rounds. The finite-horizon statement (t ≤ T of the earlier cases, or a
  // union bound over t ≤ T) is what Theorem 1 can use.
  const double gamma = 0.95, lambda = 1.0, delta = 0.1;
  const std::size_t T = 200000, runs = 200;
  std::size_t violated = 0;
  std::vector<double> first;
  for (std::size_t i = 0; i < runs; ++i) {
    std::mt19937_64 rng(run_seed(Catch::rngSeed() + 312, i));
    std::bernoulli_distribution coin(0.5);
    double s = 0.0, v = lambda;
    for (std::size_t t = 1; t <= T; ++t) {
      s = gamma * s + (coin(rng) ? 1.0 : -1.0);
      v = gamma * v + 1.0 + (1.0 - gamma) * lambda;
      if (s * s / v >= 2.0 * std::log(1.0 / delta) + std::log(v / lambda)) {
        ++violated;
        first.push_back(double(t));
        break;
      }
    }
  }
  std::ostringstream report;
  report << "(A8) over t <= " << T << " with gamma = 0.95, d = 1, sigma = 1: violated in " << violated << " of " << runs
         << " runs";
  if (!first.empty()) report << " (median round of the first violation " << quantile(first, 0.5) << ")";
  INFO(report.str());
  CHECK(clopper_pearson(violated, runs, test_beta).lower > delta);
  WARN(report.str());
}

namespace {

/// ‖B_t‖_{V_t⁻¹} of Lemma A1 for observations X_1..X_t (columns), parameters θ*_s, weights γ^{t−s}:
/// B_t = Σ_{s ≤ t−N} γ^{t−s} (μ(X_sᵀθ*_t) − μ(X_sᵀθ*_s)) X_s, V_t = Σ_{s ≤ t} γ^{t−s} X_sX_sᵀ + λI.
template <class Link>
double drift_bias_norm(const Link& link, const Eigen::MatrixXd& x, const std::vector<Eigen::VectorXd>& theta,
                       double gamma, double lambda, std::size_t n) {
  const auto t = std::size_t(x.cols());
  const Eigen::Index d = x.rows();
  Eigen::MatrixXd v = lambda * Eigen::MatrixXd::Identity(d, d);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(d);
  for (std::size_t s = 1; s <= t; ++s) {
    const double w = std::pow(gamma, double(t - s));
    const Eigen::VectorXd xs = x.col(Eigen::Index(s - 1));
    v.noalias() += w * xs * xs.transpose();
    if (s + n <= t) b += w * (link.mean(xs.dot(theta[t - 1])) - link.mean(xs.dot(theta[s - 1]))) * xs;
  }
  return inv_norm(Eigen::LLT<Eigen::MatrixXd>(v), b);
}

}  // namespace

TEST_CASE("Lemma A1: the drift bias is below 2 k_mu S D^2 gamma^N / (sqrt(lambda)(1-gamma)), hence below (A7)",
          "[property][lemma_a1]") {
  // Deterministic inequality: checked on random drifts (θ*_s anywhere in the ball, changing at
  // random rounds, the last N rounds constant as t ∈ 𝒯(γ) requires) and must hold in every trial.
  const double gammas[] = {0.5, 0.8, 0.9, 0.95};
  const double lambdas[] = {0.1, 1.0, 10.0};
  std::size_t trials = 0, violations_tight = 0, violations_paper = 0;
  double max_tight = 0.0;
  std::mt19937_64 rng(run_seed(Catch::rngSeed() + 321, 0));
  for (double gamma : gammas)
    for (double lambda : lambdas)
      for (int rep = 0; rep < 40; ++rep) {
        const random_drift r = random_drift::draw(gamma, 1 + rep % 4, rng);
        const double S = r.S, D = r.D;
        const std::size_t n = r.n;
        const Eigen::MatrixXd& x = r.x;
        const std::vector<Eigen::VectorXd>& theta = r.theta;
        const double tail = dpb::geometric_discount(gamma).tail_weight();
        const double bias = drift_bias_norm(dpb::logistic_link{}, x, theta, gamma, lambda, n);
        const double tight = 2.0 * 0.25 * S * D * D * tail / std::sqrt(lambda);
        const double paper = 2.0 * S * D * D * tail / std::sqrt(lambda);
        ++trials;
        violations_tight += bias > tight * (1.0 + 1e-12);
        violations_paper += bias > paper * (1.0 + 1e-12);
        max_tight = std::max(max_tight, bias / tight);
      }
  INFO(trials << " random trials: largest |B_t|_{V^-1} / (2 k_mu S D^2 tail / sqrt(lambda)) = " << max_tight);
  CHECK(violations_tight == 0);
  CHECK(violations_paper == 0);
  WARN(trials << " random trials: largest |B_t|_{V^-1} / (2 k_mu S D^2 tail / sqrt(lambda)) = " << max_tight);

  // Near-attainment, so the check has teeth: X_s = D e₁, θ*_s = −S e₁ up to t − N, +S e₁ after,
  // with S·D small (μ(SD) − μ(−SD) ≈ 2 k_μ S D) and λ ≫ D²/(1 − γ) (so ‖·‖_{V⁻¹} ≈ ‖·‖/√λ). The
  // ratio comes within 1% of 1, so no coefficient below 0.99 · 2 k_μ = 0.495 would hold: Theorem 1's
  // coefficient 1 (before 1/c_μ) is safe, (A7)'s 2 is 4× loose, and halving the tight one fails.
  const double gamma = 0.9, S = 0.01, D = 0.1, lambda = 1e4;
  const std::size_t n = dpb::geometric_discount(gamma).effective_memory(), t = 20 * n;
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(1, Eigen::Index(t));
  x.row(0).setConstant(D);
  std::vector<Eigen::VectorXd> theta(t, Eigen::VectorXd::Constant(1, S));
  for (std::size_t s = 0; s + n < t; ++s) theta[s] = Eigen::VectorXd::Constant(1, -S);
  const double tail = dpb::geometric_discount(gamma).tail_weight();
  const double ratio = drift_bias_norm(dpb::logistic_link{}, x, theta, gamma, lambda, n) /
                       (2.0 * 0.25 * S * D * D * tail / std::sqrt(lambda));
  CAPTURE(ratio);
  CHECK(ratio <= 1.0);
  CHECK(ratio >= 0.99);
  // Probit: the same construction against 2 φ(0) S D² tail / √λ.
  const double ratio_probit = drift_bias_norm(dpb::probit_link{}, x, theta, gamma, lambda, n) /
                              (2.0 * 0.3989422804014327 * S * D * D * tail / std::sqrt(lambda));
  CAPTURE(ratio_probit);
  CHECK(ratio_probit <= 1.0);
  CHECK(ratio_probit >= 0.99);
  WARN("near-attaining drift: |B_t|_{V^-1} / tight bound = " << ratio << " (logistic), " << ratio_probit << " (probit)");
}

namespace {

/// G(θ*, θ) = ∫₀¹ J(uθ* + (1−u)θ) du of (A1), exactly: per observation the integral of μ̇ along
/// the segment is the secant slope (μ(b) − μ(a))/(b − a), a = Xᵀθ, b = Xᵀθ*.
template <class Link, class X, class W>
Eigen::MatrixXd mean_value_matrix(const Link& link, const X& x, const W& w, const Eigen::VectorXd& theta_star,
                                  const Eigen::VectorXd& theta, double lambda) {
  const Eigen::Index d = x.rows();
  Eigen::MatrixXd g = lambda * Eigen::MatrixXd::Identity(d, d);
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    const double a = x.col(s).dot(theta), b = x.col(s).dot(theta_star);
    const double secant = std::abs(b - a) > 1e-6 ? (link.mean(b) - link.mean(a)) / (b - a) : link.slope(0.5 * (a + b));
    g.noalias() += w(s) * secant * x.col(s) * x.col(s).transpose();
  }
  return g;
}

double min_eigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

}  // namespace

TEST_CASE("Steps (A1)-(A5): c_mu V <= G holds for the constrained MLE, fails for the unconstrained one and the KKT route bounds the error",
          "[property][theorem1][mle]") {
  // Few observations and a small λ, so the unconstrained minimiser of eq. (5) often leaves the
  // ball ‖θ‖ ≤ S: d = 3, S = 1, D = 2, λ = 0.05, γ = 0.9, t ∈ [5, 40], θ* on the sphere.
  const Eigen::Index d = 3;
  const double S = 1.0, D = 2.0, lambda = 0.05, gamma = 0.9;
  const double c_mu = dpb::logistic_link::min_slope(S * D);
  const dpb::discounted_mle<dpb::logistic_link> constrained({}, lambda, S), unconstrained({}, lambda, 1e12);
  std::size_t cases = 0, on_boundary = 0, fail_constrained = 0, fail_unconstrained = 0, fail_kkt = 0, fail_route = 0;
  double worst_unconstrained = 0.0, largest_gradient_gap = 0.0, worst_route = 0.0;
  for (std::size_t i = 0; i < 300; ++i) {
    std::mt19937_64 rng(run_seed(Catch::rngSeed() + 331, i));
    const auto t = Eigen::Index(5 + i % 36);
    const Eigen::VectorXd theta_star = S * random_direction(d, rng);
    Eigen::MatrixXd x(d, t);
    Eigen::VectorXd r(t), w(t);
    for (Eigen::Index s = 0; s < t; ++s) {
      x.col(s) = D * random_direction(d, rng);
      r(s) = draw_label(dpb::logistic_link{}, x.col(s), theta_star, rng);
      w(s) = std::pow(gamma, double(t - 1 - s));  // age t − 1 − s: the newest (s = t − 1) weighs 1
    }
    Eigen::MatrixXd v = lambda * Eigen::MatrixXd::Identity(d, d);
    for (Eigen::Index s = 0; s < t; ++s) v.noalias() += w(s) * x.col(s) * x.col(s).transpose();
    const dpb::mle_result fit = constrained.solve(x, r, w, Eigen::VectorXd::Zero(d));
    const dpb::mle_result free_fit = unconstrained.solve(x, r, w, Eigen::VectorXd::Zero(d));
    ++cases;
    on_boundary += fit.on_boundary;
    const double scale = v.norm();

    // (A2) with c_μ V ≤ G: holds for θ̂ in the ball (the segment stays in the ball).
    const double e_con = min_eigenvalue(mean_value_matrix(dpb::logistic_link{}, x, w, theta_star, fit.theta, lambda) - c_mu * v);
    fail_constrained += e_con < -1e-12 * scale;
    // ... and can fail once θ̂ leaves it.
    if (free_fit.theta.norm() > S) {
      const double e_free =
          min_eigenvalue(mean_value_matrix(dpb::logistic_link{}, x, w, theta_star, free_fit.theta, lambda) - c_mu * v);
      if (e_free < -1e-12 * scale) {
        ++fail_unconstrained;
        worst_unconstrained = std::min(worst_unconstrained, e_free / scale);
      }
    }
    // (A3) uses g(θ̂) = Σ w X R. For the constrained θ̂ the KKT conditions give instead
    // g(θ̂) + νθ̂ = Σ w X R (g the gradient of (A1) without the labels).
    Eigen::VectorXd g_hat = lambda * fit.theta, target = Eigen::VectorXd::Zero(d), g_star = lambda * theta_star;
    for (Eigen::Index s = 0; s < t; ++s) {
      g_hat += w(s) * dpb::logistic_link::mean(x.col(s).dot(fit.theta)) * x.col(s);
      g_star += w(s) * dpb::logistic_link::mean(x.col(s).dot(theta_star)) * x.col(s);
      target += w(s) * r(s) * x.col(s);
    }
    fail_kkt += (g_hat + fit.multiplier * fit.theta - target).norm() > 1e-8 * (1.0 + target.norm());
    largest_gradient_gap = std::max(largest_gradient_gap, (g_hat - target).norm());
    // The replacement for (A3)–(A4): from the variational inequality ⟨∇L(θ̂), θ* − θ̂⟩ ≥ 0 and
    // ⟨g(θ*) − g(θ̂), θ* − θ̂⟩ = ‖θ* − θ̂‖²_G ≥ c_μ ‖θ* − θ̂‖²_V, the error obeys
    // ‖θ̂ − θ*‖_V ≤ (1/c_μ) ‖g(θ*) − Σ w X R‖_{V⁻¹}.
    const double lhs = m_norm(v, fit.theta - theta_star);
    const double rhs = inv_norm(Eigen::LLT<Eigen::MatrixXd>(v), g_star - target) / c_mu;
    fail_route += lhs > rhs * (1.0 + 1e-10) + 1e-12;
    worst_route = std::max(worst_route, lhs / rhs);
  }
  std::ostringstream report;
  report << cases << " cases, " << on_boundary << " with the constraint active; c_mu V <= G failed for the constrained MLE in "
             << fail_constrained << ", for the unconstrained MLE (outside the ball) in " << fail_unconstrained
             << " (most negative eigenvalue / |V| = " << worst_unconstrained << "); largest |g(theta_hat) - sum w X R| = "
             << largest_gradient_gap << " (the gradient identity of (A3) is off by nu theta_hat); "
             << "largest |theta_hat - theta*|_V / ((1/c_mu)|g(theta*) - sum w X R|_{V^-1}) = " << worst_route;
  INFO(report.str());
  REQUIRE(on_boundary > 10);           // the constrained case really occurs
  CHECK(fail_constrained == 0);
  CHECK(fail_kkt == 0);
  CHECK(fail_route == 0);
  CHECK(fail_unconstrained > 0);       // the gap the projection step of related work closes
  CHECK(largest_gradient_gap > 1e-3);  // (A3)'s identity does not hold for the constrained MLE
  WARN(report.str());
}

TEST_CASE("Indexing: V_t and theta_hat_t both cover the first t observations with weight gamma^(t-s)",
          "[property][theorem1][indexing]") {
  // Eq. (5) weighs observation s of t by γ^{t−s} (newest 1); the appendix writes g_{t−1} with
  // γ^{t−1−s} over s ≤ t − 1 next to θ̂_t and V_t. The library uses one convention for both: check
  // V_t against a long-double sum and θ̂_t against the KKT conditions of eq. (5) over t observations.
  std::mt19937_64 rng(run_seed(Catch::rngSeed() + 341, 0));
  const Eigen::Index d = 3;
  const double gamma = 0.8, lambda = 0.7;
  const Eigen::MatrixXd pool = random_pool(d, 40, 1.0, rng);
  dpb::bandit_options opt;
  opt.lambda = lambda;
  opt.D = 1.0;
  // Eq. (5) over every answer, none through the Taylor model of old answers (whose effect on θ̂
  // has its own test in tests/core): this test is about the indexing of eq. (5) itself.
  opt.exact_answers = dpb::geometric_discount(gamma).horizon();
  dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::theorem1_radius, dpb::fixed_pool> bandit(
      dpb::fixed_pool(pool), dpb::geometric_discount(gamma), {}, opt);
  const Eigen::VectorXd theta_star = random_direction(d, rng);
  std::vector<Eigen::VectorXd> xs;
  std::vector<int> rs;
  for (int t = 1; t <= 60; ++t) {
    const dpb::query q = bandit.ask(1).front();
    const int label = draw_label(dpb::logistic_link{}, q.x, theta_star, rng);
    bandit.tell(q, label);
    xs.push_back(q.x);
    rs.push_back(label);
    Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> v =
        Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>::Identity(d, d) * (long double)lambda;
    Eigen::VectorXd g = lambda * bandit.theta_hat(), target = Eigen::VectorXd::Zero(d);
    for (int s = 1; s <= t; ++s) {
      const long double w = std::pow((long double)gamma, (long double)(t - s));
      const Eigen::Matrix<long double, Eigen::Dynamic, 1> xl = xs[std::size_t(s - 1)].cast<long double>();
      v += w * xl * xl.transpose();
      g += double(w) * dpb::logistic_link::mean(xs[std::size_t(s - 1)].dot(bandit.theta_hat())) * xs[std::size_t(s - 1)];
      target += double(w) * rs[std::size_t(s - 1)] * xs[std::size_t(s - 1)];
    }
    CAPTURE(t);
    CHECK((bandit.design() - v.cast<double>()).norm() <= 1e-12 * v.cast<double>().norm());
    CHECK((g + bandit.multiplier() * bandit.theta_hat() - target).norm() <= 1e-8 * (1.0 + target.norm()));
  }
}
