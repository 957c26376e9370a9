// The design radius α★_t of proofs/design_radius.md: its formula, the statistics the bandit hands
// it, its coverage on the drift scenarios of the Theorem 1 tests (and on more where its terms
// behave differently), its width against Theorem 1's α_t, and a harness that must fail when it
// is shrunk. Run i of a test uses the generator seeded with run_seed(Catch::rngSeed() + test
// constant, i).

#include "harness.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace dpb_property;

constexpr double test_beta = 0.001;  // the binomial tests' own error probability

struct config {
  Eigen::Index d = 4;
  Eigen::Index k = 100;
  double D = 1.0, S = 1.0, lambda = 1.0, delta = 0.1, gamma = 0.95;
  std::size_t T = 600, changes = 3, batch = 1;
};

/// The statistics of proofs/design_radius.md summed in long double over every answer given
/// (oldest first), with weights w(a) of the discount and memory N: nothing the library computed.
struct reference_statistics {
  long double log_det = 0, min_eigenvalue = 0, old_share = 0, old_range = 0;
};

template <class Discount, class Link>
reference_statistics reference(const std::vector<Eigen::VectorXd>& answers, const Discount& discount, double lambda,
                               double S, const Link& link) {
  using matrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const Eigen::Index d = answers.front().size();
  const std::size_t n = answers.size(), memory = discount.effective_memory();
  matrix v = matrix::Identity(d, d) * (long double)lambda, w = v, old = matrix::Zero(d, d);
  reference_statistics out;
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t age = n - 1 - s;
    const long double weight = discount.weight(age);
    const Eigen::Matrix<long double, Eigen::Dynamic, 1> x = answers[s].cast<long double>();
    v += weight * x * x.transpose();
    w += weight * weight * x * x.transpose();
    if (age >= memory) {
      old += weight * x * x.transpose();
      const double r = S * answers[s].norm();
      const long double range = (long double)link.mean(r) - (long double)link.mean(-r);
      out.old_range += weight * range * range;
    }
  }
  const Eigen::SelfAdjointEigenSolver<matrix> ev(v);
  out.min_eigenvalue = ev.eigenvalues()(0);
  const Eigen::LLT<matrix> llt_w(w / (long double)lambda);
  out.log_det = 2 * llt_w.matrixLLT().diagonal().array().log().sum();
  // λ_max(V^{-1/2} V^old V^{-1/2}) through the eigendecomposition of V (a different route from
  // the library's Cholesky solve).
  const matrix root_inv = ev.eigenvectors() * ev.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
                          ev.eigenvectors().transpose();
  out.old_share = Eigen::SelfAdjointEigenSolver<matrix>(root_inv * old * root_inv).eigenvalues()(d - 1);
  return out;
}

/// A discount scheme without decay(): weight 1 for the 5 newest answers, 0.5 up to age 50, then 0.
struct two_level {
  double weight(std::size_t age) const noexcept { return age < 5 ? 1.0 : age < 50 ? 0.5 : 0.0; }
  std::size_t effective_memory() const noexcept { return 5; }
  double weight_sum(std::size_t t) const noexcept { return double(std::min<std::size_t>(t, 5)) + 0.5 * double(std::min<std::size_t>(t, 50) - std::min<std::size_t>(t, 5)); }
  double tail_weight() const noexcept { return 0.5 * 45.0; }
  std::size_t horizon() const noexcept { return 50; }
};
static_assert(dpb::discount_scheme<two_level> && !dpb::geometric_discount_scheme<two_level>);

/// What one coverage run measured at the rounds t ∈ 𝒯(γ) after each batch.
struct coverage_run {
  bool violated_union = false;  ///< some t with error > α★_t built for all rounds t ≤ T at once (δ/T)
  bool violated_each = false;   ///< the same against α★_t for each round on its own (δ)
  bool violated_theorem1 = false;
  bool above_worst_case = false;     ///< α★_t(in, stats) > α★_t(in) at some t (must never happen)
  bool alpha_mismatch = false;       ///< the bandit's alpha() differs from the radius evaluated here (every 25th t)
  std::vector<double> error_union;   ///< error / α★_t (δ/T)
  std::vector<double> error_each;    ///< error / α★_t (δ)
  std::vector<double> error_theorem1;  ///< error / α_t of Theorem 1
  std::vector<double> width_each;    ///< α★_t (δ) / α_t
  std::vector<double> width_union;   ///< α★_t (δ/T) / α_t
  std::vector<std::size_t> rounds;   ///< t of each entry
  double max_error_union = 0.0, max_error_each = 0.0;
};

/// T rounds of ask(b) / labels / tell on the drift, the bound checked at every batch end in 𝒯(γ)
/// with memory `n_index`. The bandit's radius is design_radius{T} scaled by `factor`.
template <class Bandit, class Link>
coverage_run run(Bandit& bandit, const Link& link, const config& c, const drift_schedule& drift, std::size_t n_index,
                 double factor, std::mt19937_64& rng) {
  coverage_run out;
  const dpb::design_radius each(1), all(c.T);
  std::size_t t = 0;
  while (t < c.T) {
    const std::vector<dpb::query> batch = bandit.ask(Eigen::Index(c.batch));
    std::vector<int> labels;
    for (const dpb::query& q : batch) labels.push_back(draw_label(link, q.x, drift.at(++t), rng));
    bandit.tell(batch, labels);
    if (!drift.in_index_set(t, n_index)) continue;
    // The batch's answers came from θ*_{t−b+1..t}; 𝒯(γ) makes them all θ*_t.
    const double error = m_norm(bandit.design(), bandit.theta_hat() - drift.at(t));
    const dpb::radius_inputs in = bandit.radius_in();
    const dpb::design_statistics s = bandit.design_statistics();
    const double a_each = each.alpha(in, s), a_all = all.alpha(in, s), a_th1 = dpb::theorem1_radius{}.alpha(in);
    if (a_each > each.alpha(in) * (1 + 1e-12) || a_all > all.alpha(in) * (1 + 1e-12)) out.above_worst_case = true;
    if (t % 25 == 0 && std::abs(bandit.alpha() - factor * a_all) > 1e-12 * a_all) out.alpha_mismatch = true;
    out.error_union.push_back(error / (factor * a_all));
    out.error_each.push_back(error / (factor * a_each));
    out.error_theorem1.push_back(error / a_th1);
    out.width_each.push_back(a_each / a_th1);
    out.width_union.push_back(a_all / a_th1);
    out.rounds.push_back(t);
    out.max_error_union = std::max(out.max_error_union, out.error_union.back());
    out.max_error_each = std::max(out.max_error_each, out.error_each.back());
    if (out.error_union.back() > 1.0) out.violated_union = true;
    if (out.error_each.back() > 1.0) out.violated_each = true;
    if (out.error_theorem1.back() > 1.0) out.violated_theorem1 = true;
  }
  return out;
}

/// Many runs of one scenario, pooled.
struct coverage_summary {
  std::size_t runs = 0, violated_union = 0, violated_each = 0, violated_theorem1 = 0, above_worst_case = 0,
              alpha_mismatch = 0;
  std::vector<double> error_union, error_each, width_each, width_union, per_run_max_union, per_run_max_each;
  std::map<std::size_t, std::vector<double>> width_each_at;  ///< α★_t/α_t by round t

  void add(const coverage_run& r) {
    ++runs;
    violated_union += r.violated_union;
    violated_each += r.violated_each;
    violated_theorem1 += r.violated_theorem1;
    above_worst_case += r.above_worst_case;
    alpha_mismatch += r.alpha_mismatch;
    error_union.insert(error_union.end(), r.error_union.begin(), r.error_union.end());
    error_each.insert(error_each.end(), r.error_each.begin(), r.error_each.end());
    width_each.insert(width_each.end(), r.width_each.begin(), r.width_each.end());
    width_union.insert(width_union.end(), r.width_union.begin(), r.width_union.end());
    per_run_max_union.push_back(r.max_error_union);
    per_run_max_each.push_back(r.max_error_each);
    for (std::size_t i = 0; i < r.rounds.size(); ++i) width_each_at[r.rounds[i]].push_back(r.width_each[i]);
  }

  std::string report(const std::string& what, const std::vector<std::size_t>& along) const {
    std::ostringstream s;
    const auto cp_u = clopper_pearson(violated_union, runs, 0.05), cp_e = clopper_pearson(violated_each, runs, 0.05);
    s << what << ": " << runs << " runs. Violations somewhere in T(gamma): design radius for all t <= T (delta/T) "
      << violated_union << " (rate <= " << cp_u.upper << ", 95%), for each t (delta) " << violated_each << " (rate <= "
      << cp_e.upper << "), Theorem 1 " << violated_theorem1 << ". error / alpha* (delta/T): median "
      << quantile(error_union, 0.5) << ", q99 " << quantile(error_union, 0.99) << ", max " << quantile(error_union, 1.0)
      << "; error / alpha* (delta): median " << quantile(error_each, 0.5) << ", q99 " << quantile(error_each, 0.99)
      << ", max " << quantile(error_each, 1.0) << ", per-run max median " << quantile(per_run_max_each, 0.5)
      << ". Width alpha*/alpha_t (Theorem 1): for each t min " << quantile(width_each, 0.0) << ", median "
      << quantile(width_each, 0.5) << ", max " << quantile(width_each, 1.0) << "; for all t <= T min "
      << quantile(width_union, 0.0) << ", median " << quantile(width_union, 0.5) << ", max "
      << quantile(width_union, 1.0) << ". Along t (median over runs, for each t):";
    for (const std::size_t t : along)
      if (const auto it = width_each_at.find(t); it != width_each_at.end()) s << " t=" << t << ": " << quantile(it->second, 0.5);
    return s.str();
  }
};

template <class Link>
using design_bandit_of = dpb::preference_bandit<Link, dpb::geometric_discount, dpb::scaled<dpb::design_radius>, dpb::fixed_pool>;

template <class Link>
design_bandit_of<Link> design_bandit(const Eigen::MatrixXd& pool, const config& c, double factor = 1.0,
                                     std::optional<double> c_mu = std::nullopt) {
  dpb::bandit_options o = options_of(c);
  o.c_mu = c_mu;
  return design_bandit_of<Link>(dpb::fixed_pool(pool), dpb::geometric_discount(c.gamma),
                                dpb::scaled<dpb::design_radius>(dpb::design_radius(c.T), factor), o);
}

/// `runs` runs of the drift harness with the bandit on `factor` · design_radius{T}, run i seeded
/// with run_seed(Catch::rngSeed() + seed, i), pooled.
template <class Link>
coverage_summary coverage_runs(const config& c, std::size_t runs, std::uint64_t seed, double factor = 1.0) {
  coverage_summary sum;
  for (std::size_t i = 0; i < runs; ++i) {
    std::mt19937_64 rng(run_seed(Catch::rngSeed() + seed, i));
    const Eigen::MatrixXd pool = random_pool(c.d, c.k, c.D, rng);
    const drift_schedule drift = make_drift(c.d, c.T, c.changes, c.S, rng);
    auto bandit = design_bandit<Link>(pool, c, factor);
    sum.add(run(bandit, Link{}, c, drift, bandit.effective_memory(), factor, rng));
  }
  return sum;
}

void check_coverage(const coverage_summary& s, double delta) {
  CHECK(s.above_worst_case == 0);
  CHECK(s.alpha_mismatch == 0);
  // H0: P(violation) ≤ δ; fail only if the exact binomial test rejects it at level 0.001.
  CHECK(clopper_pearson(s.violated_union, s.runs, test_beta).lower <= delta);
  CHECK(clopper_pearson(s.violated_each, s.runs, test_beta).lower <= delta);
}

}  // namespace

TEST_CASE("Design radius: alpha(in, s) is the formula of proofs/design_radius.md and alpha(in) its worst case",
          "[property][design_radius]") {
  const dpb::radius_inputs in{.t = 300, .d = 4, .lambda = 2.0, .delta = 0.05, .S = 1.5, .D = 1.2, .c_mu = 0.15,
                              .weight_sum = 19.5, .tail_weight = 0.8};
  const dpb::design_statistics s{.log_det_squared = 7.25, .min_eigenvalue = 3.5, .old_share = 0.3, .old_range = 0.09};
  for (const std::size_t rounds : {std::size_t(1), std::size_t(600)}) {
    const long double noise = 0.5L * std::sqrt(2.0L * std::log((long double)rounds / 0.05L) + 7.25L);
    const long double prior = 2.0L * 1.5L / std::sqrt(3.5L);
    const long double drift = std::sqrt(0.3L * 0.09L);
    const long double ref = (noise + prior + drift) / 0.15L;
    CHECK(std::abs(dpb::design_radius(rounds).alpha(in, s) - double(ref)) <= 1e-14 * double(ref));
    const long double worst_noise =
        0.5L * std::sqrt(2.0L * std::log((long double)rounds / 0.05L) + 4.0L * std::log1p(1.44L * 19.5L / 8.0L));
    const long double worst = (worst_noise + std::sqrt(2.0L) * 1.5L + std::sqrt(std::min(1.0L, 1.44L * 0.8L / 2.0L) * 0.8L)) / 0.15L;
    CHECK(std::abs(dpb::design_radius(rounds).alpha(in) - double(worst)) <= 1e-14 * double(worst));
  }
  // A scaled design radius still reads the design; scaled Theorem 1 does not.
  static_assert(dpb::design_aware_radius<dpb::design_radius>);
  static_assert(dpb::design_aware_radius<dpb::scaled<dpb::design_radius>>);
  static_assert(!dpb::design_aware_radius<dpb::scaled<dpb::theorem1_radius>>);
  static_assert(!dpb::design_aware_radius<dpb::theorem1_radius>);
  CHECK(dpb::scaled<dpb::design_radius>(dpb::design_radius(600), 0.5).alpha(in, s) == 0.5 * dpb::design_radius(600).alpha(in, s));
  CHECK_THROWS_WITH(dpb::design_radius(0), Catch::Matchers::Contains("rounds = 0"));
}

TEST_CASE("Design radius, step 4: the drift bias is below sqrt(rho_t R_t) and below Lemma A1's tight bound, and attains it",
          "[property][design_radius][drift]") {
  // Deterministic inequalities: on random drifts (θ*_s anywhere in the ball, changing at random
  // rounds, constant over the last N rounds as t ∈ 𝒯(γ) requires), with the bias
  // B_t = Σ_a γ^a (μ(X_aᵀθ*_t) − μ(X_aᵀθ*_{t−a})) X_a, every trial must satisfy both.
  std::mt19937_64 rng(run_seed(Catch::rngSeed() + 507, 0));
  std::size_t trials = 0, above_design = 0, above_lemma = 0;
  double max_ratio = 0.0, max_gain = 0.0, min_gain = 1e300;
  for (const double gamma : {0.5, 0.8, 0.9, 0.95})
    for (const double lambda : {0.1, 1.0, 10.0})
      for (int rep = 0; rep < 40; ++rep) {
        const random_drift r = random_drift::draw(gamma, 1 + rep % 4, rng);
        const Eigen::Index d = r.x.rows();
        const double S = r.S, D = r.D;
        const std::size_t n = r.n, t = r.t;
        const Eigen::MatrixXd& x = r.x;
        const std::vector<Eigen::VectorXd>& theta = r.theta;
        Eigen::MatrixXd v = lambda * Eigen::MatrixXd::Identity(d, d), old = Eigen::MatrixXd::Zero(d, d);
        Eigen::VectorXd bias = Eigen::VectorXd::Zero(d);
        double range = 0.0, tail = 0.0;
        for (std::size_t s = 0; s < t; ++s) {
          const std::size_t age = t - 1 - s;
          const double w = std::pow(gamma, double(age));
          v += w * x.col(Eigen::Index(s)) * x.col(Eigen::Index(s)).transpose();
          bias += w * (dpb::logistic_link::mean(x.col(Eigen::Index(s)).dot(theta.back())) -
                       dpb::logistic_link::mean(x.col(Eigen::Index(s)).dot(theta[s]))) * x.col(Eigen::Index(s));
          if (age >= n) {
            old += w * x.col(Eigen::Index(s)) * x.col(Eigen::Index(s)).transpose();
            const double r = 2.0 * dpb::logistic_link::mean(S * x.col(Eigen::Index(s)).norm()) - 1.0;
            range += w * r * r;
            tail += w;
          }
        }
        const Eigen::LLT<Eigen::MatrixXd> llt(v);
        const Eigen::MatrixXd y = llt.matrixL().solve(old);
        const double rho = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
                               Eigen::MatrixXd(llt.matrixL().solve(y.transpose())), Eigen::EigenvaluesOnly)
                               .eigenvalues()(d - 1);
        const double norm = inv_norm(llt, bias), design = std::sqrt(rho * range);
        const double lemma = 2.0 * 0.25 * S * D * D * tail / std::sqrt(lambda);  // Lemma A1, k_μ = 1/4, finite t
        ++trials;
        above_design += norm > design * (1.0 + 1e-12);
        above_lemma += design > lemma * (1.0 + 1e-12);
        max_ratio = std::max(max_ratio, norm / design);
        max_gain = std::max(max_gain, design / lemma);
        min_gain = std::min(min_gain, design / lemma);
      }
  std::ostringstream report;
  report << trials << " random drifts: largest |B_t|_{V^-1} / sqrt(rho R) = " << max_ratio
         << "; sqrt(rho R) / (2 k_mu S D^2 tail / sqrt(lambda)) from " << min_gain << " to " << max_gain;
  INFO(report.str());
  CHECK(above_design == 0);
  CHECK(above_lemma == 0);

  // Attainment: X_s = D (d = 1), θ* = −S up to t − N and +S after. Then B_t, V_t and V^old_t are
  // scalars and ‖B_t‖_{V⁻¹} = √(ρ_t R_t) exactly, at any S, D, λ: the bias from the link, V_t and
  // the statistics from a bandit told these answers.
  for (const double S : {0.3, 1.0}) {
    const double gamma = 0.95, D = 1.4;
    const std::size_t n = dpb::geometric_discount(gamma).effective_memory(), t = 3 * n;
    dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::design_radius, dpb::fixed_pool> bandit(
        dpb::fixed_pool(Eigen::MatrixXd::Constant(1, 1, D)), dpb::geometric_discount(gamma), dpb::design_radius{},
        {.S = S});
    double bias = 0.0;
    for (std::size_t s = 1; s <= t; ++s) {
      const double theta_s = s + n <= t ? -S : S;  // the rounds of age ≥ N had −S
      bandit.tell(bandit.ask(1).front(), s % 2 == 0 ? 1 : 0);
      const double w = std::pow(gamma, double(t - s));
      bias += w * (dpb::logistic_link::mean(D * S) - dpb::logistic_link::mean(D * theta_s)) * D;
    }
    const dpb::design_statistics st = bandit.design_statistics();
    const double ratio = (std::abs(bias) / std::sqrt(bandit.design()(0, 0))) / std::sqrt(st.old_share * st.old_range);
    CAPTURE(S, ratio, st.old_share, st.old_range);
    CHECK(std::abs(ratio - 1.0) <= 1e-10);
  }
  WARN(report.str());
}

TEST_CASE("Design radius: why the score keeps the norm |X|_{V^-1}: G >= c V does not give G^-1 W G^-1 <= c^-2 V^-1 W V^-1",
          "[property][design_radius]") {
  // The V⁻¹WV⁻¹ norm of Russac et al. would need the curvature comparison below, which Step 4's
  // c_μ V ⪯ G does not give: M ↦ M⁻¹WM⁻¹ is not monotone. V = I, c = 1, G = [[3, 2], [2, 3]] ⪰ I
  // (eigenvalues 1 and 5), W = diag(1, 0): V⁻¹WV⁻¹ − G⁻¹WG⁻¹ has the eigenvalue below 0.
  Eigen::Matrix2d g, w;
  g << 3, 2, 2, 3;
  w << 1, 0, 0, 0;
  const Eigen::Matrix2d v = Eigen::Matrix2d::Identity();
  CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(g - v).eigenvalues().minCoeff() >= -1e-15);
  const Eigen::Matrix2d gi = g.llt().solve(Eigen::Matrix2d::Identity());
  const Eigen::Matrix2d difference = w - gi * w * gi;
  CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(difference).eigenvalues().minCoeff() < -0.1);
  // For X = e₂ the V⁻¹WV⁻¹ width is 0 and the G⁻¹WG⁻¹ width 0.4: no constant relates them.
  const Eigen::Vector2d e2(0, 1);
  CHECK(e2.dot(w * e2) == 0.0);
  CHECK(std::sqrt(e2.dot(gi * w * gi * e2)) == Approx(0.4).epsilon(1e-12));
}

TEST_CASE("Design radius: a saved and loaded bandit continues identically, and a refused tell changes nothing",
          "[property][design_radius]") {
  std::mt19937_64 rng(run_seed(Catch::rngSeed() + 508, 0));
  const Eigen::MatrixXd pool = random_pool(4, 60, 1.0, rng);
  const Eigen::VectorXd theta = random_direction(4, rng);
  using bandit_type =
      dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::design_radius, dpb::fixed_pool>;
  const auto make = [&] { return bandit_type(dpb::fixed_pool(pool), dpb::geometric_discount(0.9), dpb::design_radius(400)); };
  bandit_type a = make();
  for (int round = 0; round < 30; ++round) {
    const std::vector<dpb::query> batch = a.ask(5);
    std::vector<int> labels;
    for (const dpb::query& q : batch) labels.push_back(draw_label(dpb::logistic_link{}, q.x, theta, rng));
    a.tell(batch, labels);
  }
  std::stringstream state;
  dpb::save(a, state);
  bandit_type b = make();
  dpb::load(b, state);
  CHECK(b.alpha() == a.alpha());
  const double before = a.alpha();
  std::vector<dpb::query> bad = a.ask(2);
  bad[1].x(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS(a.tell(bad, std::vector<int>{1, 0}));
  CHECK(a.alpha() == before);
  for (int round = 0; round < 20; ++round) {
    const std::vector<dpb::query> qa = a.ask(5), qb = b.ask(5);
    std::vector<int> labels;
    for (std::size_t i = 0; i < qa.size(); ++i) {
      REQUIRE(qa[i].index == qb[i].index);
      REQUIRE(qa[i].score == qb[i].score);
      labels.push_back(draw_label(dpb::logistic_link{}, qa[i].x, theta, rng));
    }
    a.tell(qa, labels);
    b.tell(qb, labels);
  }
  CHECK(a.alpha() == b.alpha());
  CHECK(a.theta_hat() == b.theta_hat());
}

TEST_CASE("Design radius: the bandit hands it the statistics of every answer, summed in long double",
          "[property][design_radius]") {
  std::mt19937_64 rng(run_seed(Catch::rngSeed() + 501, 0));
  const Eigen::Index d = 3;
  const Eigen::MatrixXd pool = random_pool(d, 40, 1.3, rng);
  const Eigen::VectorXd theta = random_direction(d, rng);
  const auto compare = [&](auto& bandit, const auto& discount, std::size_t T, bool expect_old) {
    std::vector<Eigen::VectorXd> answers;
    std::size_t checked = 0, with_old = 0;
    for (std::size_t t = 1; t <= T; ++t) {
      const dpb::query q = bandit.ask(1).front();
      bandit.tell(q, draw_label(dpb::logistic_link{}, q.x, theta, rng));
      answers.push_back(q.x);
      if (t % 37 != 0 && t != T) continue;
      const dpb::design_statistics s = bandit.design_statistics();
      const reference_statistics r = reference(answers, discount, 1.0, 1.0, dpb::logistic_link{});
      CHECK(std::abs(s.log_det_squared - double(r.log_det)) <= 1e-10 * std::max(1.0, double(r.log_det)));
      CHECK(std::abs(s.min_eigenvalue - double(r.min_eigenvalue)) <= 1e-10 * double(r.min_eigenvalue));
      CHECK(std::abs(s.old_share - double(r.old_share)) <= 1e-10);
      CHECK(std::abs(s.old_range - double(r.old_range)) <= 1e-10 * std::max(1e-6, double(r.old_range)));
      CHECK(s.old_share <= 1.0 + 1e-12);
      ++checked;
      with_old += s.old_range > 0.0;
    }
    CHECK(checked > 5);
    CHECK((with_old > 0) == expect_old);
  };
  SECTION("geometric discount: answers beyond N(gamma) = 60 and beyond the horizon (T = 1500)") {
    const dpb::geometric_discount g(0.95);
    dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::design_radius, dpb::fixed_pool> bandit(
        dpb::fixed_pool(pool), g, dpb::design_radius{});
    compare(bandit, g, 1500, true);
    CHECK(std::size_t(bandit.history().size()) < 1500);  // the oldest answers left at the horizon
  }
  SECTION("sliding window: the squared-weight design is V, nothing older than N") {
    const dpb::sliding_window w(50);
    dpb::preference_bandit<dpb::logistic_link, dpb::sliding_window, dpb::design_radius, dpb::fixed_pool> bandit(
        dpb::fixed_pool(pool), w, dpb::design_radius{});
    compare(bandit, w, 300, false);
  }
  SECTION("a discount without decay(): two weights, re-summed") {
    const two_level discount;
    dpb::preference_bandit<dpb::logistic_link, two_level, dpb::design_radius, dpb::fixed_pool> bandit(
        dpb::fixed_pool(pool), discount, dpb::design_radius{});
    compare(bandit, discount, 200, true);
  }
  SECTION("no discount: the squared-weight design is V") {
    dpb::preference_bandit<dpb::logistic_link, dpb::no_discount, dpb::design_radius, dpb::fixed_pool> bandit(
        dpb::fixed_pool(pool), dpb::no_discount{}, dpb::design_radius{});
    compare(bandit, dpb::no_discount{}, 200, false);
  }
}

TEST_CASE("Design radius: the bound holds for all t in T(gamma) in at least 1 - delta of the runs (logistic)",
          "[property][design_radius][coverage]") {
  const config c;
  const coverage_summary sum = coverage_runs<dpb::logistic_link>(c, 200, 502);
  const std::string report = sum.report("logistic, d = 4, gamma = 0.95, T = 600, 3 changes", {1, 10, 60, 150, 300, 600});
  INFO(report);
  check_coverage(sum, c.delta);
  // The target: at most half of Theorem 1's width at the same δ once V_t has seen every
  // direction; before (t < d), λ_min(V_t) = λ and the prior term is Theorem 1's √λ S
  // (proofs/design_radius.md §4). Measured ≤ ½ from t = d on; checked from t = 2d, where the
  // largest ratio (0.453) leaves room for other seeds' designs.
  std::ostringstream early;
  early << "largest alpha*/alpha_t at t = 1..8:";
  for (std::size_t t = 1; t <= 8; ++t) early << ' ' << quantile(sum.width_each_at.at(t), 1.0);
  INFO(early.str());
  for (const auto& [t, widths] : sum.width_each_at)
    if (t >= 2 * std::size_t(c.d)) CHECK(quantile(widths, 1.0) <= 0.5);
  // Valid at every t ≤ T at once, which Theorem 1 is not proved to be, and still narrower.
  CHECK(quantile(sum.width_union, 1.0) < 1.0);
  WARN(report << "; " << early.str());
}

TEST_CASE("Design radius: the bound also holds with the probit link", "[property][design_radius][coverage]") {
  const config c;
  const coverage_summary sum = coverage_runs<dpb::probit_link>(c, 60, 503);
  const std::string report = sum.report("probit, d = 4, gamma = 0.95, T = 600, 3 changes", {1, 60, 600});
  INFO(report);
  check_coverage(sum, c.delta);
  WARN(report);
}

TEST_CASE("Design radius: the bound holds at the published gamma and D, in batches of 10, with a drift term in play",
          "[property][design_radius][coverage]") {
  // γ = 0.99 (N = 461), ‖X‖ ≤ D = 1.4, b = 10 answers per round as published, T = 1200 with one
  // change at 601: from t = 1061 on the 600 answers of the old θ* are all older than N, so the
  // drift term (ρ_t R_t) is the largest it gets in these tests. c_μ = μ̇(S D) = 0.159 (Definition 1).
  config c;
  c.gamma = 0.99;
  c.D = 1.4;
  c.T = 1200;
  c.changes = 1;
  c.batch = 10;
  const coverage_summary sum = coverage_runs<dpb::logistic_link>(c, 100, 504);
  const std::string report =
      sum.report("logistic, gamma = 0.99, D = 1.4, b = 10, T = 1200, 1 change", {10, 100, 300, 600, 1070, 1200});
  INFO(report);
  check_coverage(sum, c.delta);
  WARN(report);
}

TEST_CASE("Design radius: the width at the published settings is below half of Theorem 1's at every round",
          "[property][design_radius][tightness]") {
  // The published constants (γ = 0.99, λ = 1, δ = 0.7, S = 1, D = 1.4, c_μ = 0.2; d = 4, b = 10,
  // T = 600) on a drifting person; both radii evaluated on the same design after every batch, the
  // design radius for one round (δ) and for the 60 asks of the run at once (δ/60, as the
  // reproduction builds it).
  config c;
  c.gamma = 0.99;
  c.D = 1.4;
  c.delta = 0.7;
  c.changes = 1;
  c.batch = 10;
  std::vector<double> each, all, noise, prior, drift_term, total, theorem1;
  std::map<std::size_t, std::vector<double>> at;
  for (std::size_t i = 0; i < 20; ++i) {
    std::mt19937_64 rng(run_seed(Catch::rngSeed() + 505, i));
    const Eigen::MatrixXd pool = random_pool(c.d, c.k, c.D, rng);
    const drift_schedule drift = make_drift(c.d, c.T, c.changes, c.S, rng);
    auto bandit = design_bandit<dpb::logistic_link>(pool, c, 1.0, 0.2);
    std::size_t t = 0;
    while (t < c.T) {
      const std::vector<dpb::query> batch = bandit.ask(10);
      std::vector<int> labels;
      for (const dpb::query& q : batch) labels.push_back(draw_label(dpb::logistic_link{}, q.x, drift.at(++t), rng));
      bandit.tell(batch, labels);
      const dpb::radius_inputs in = bandit.radius_in();
      const double th1 = dpb::theorem1_radius{}.alpha(in);
      each.push_back(dpb::design_radius(1).alpha(in, bandit.design_statistics()) / th1);
      all.push_back(dpb::design_radius(c.T / c.batch).alpha(in, bandit.design_statistics()) / th1);
      at[t].push_back(each.back());
      if (t == c.T) {  // the three terms of α★_t (δ) over c_μ, against Theorem 1's at the same t
        const dpb::design_statistics s = bandit.design_statistics();
        noise.push_back(0.5 * std::sqrt(2.0 * std::log(1.0 / in.delta) + s.log_det_squared) / in.c_mu);
        prior.push_back(in.lambda * in.S / std::sqrt(s.min_eigenvalue) / in.c_mu);
        drift_term.push_back(std::sqrt(s.old_share * s.old_range) / in.c_mu);
        total.push_back(dpb::design_radius(1).alpha(in, s));
        theorem1.push_back(th1);
      }
    }
  }
  std::ostringstream report;
  report << "published settings, 20 runs: alpha*/alpha_t for each t: min " << quantile(each, 0.0) << ", median "
         << quantile(each, 0.5) << ", max " << quantile(each, 1.0) << "; at every batch's ask at once (delta/60): min "
         << quantile(all, 0.0) << ", median " << quantile(all, 0.5) << ", max " << quantile(all, 1.0) << ". Along t:";
  for (const std::size_t t : {10, 50, 100, 200, 300, 460, 600}) report << " t=" << t << ": " << quantile(at[t], 0.5);
  report << ". At t = 600 (means): alpha* = " << mean(total) << " = noise " << mean(noise) << " + prior " << mean(prior)
         << " + drift " << mean(drift_term) << "; Theorem 1 alpha_t = " << mean(theorem1);
  INFO(report.str());
  for (std::size_t i = 0; i < total.size(); ++i) CHECK(std::abs(noise[i] + prior[i] + drift_term[i] - total[i]) <= 1e-12 * total[i]);
  CHECK(quantile(each, 1.0) <= 0.5);
  CHECK(quantile(all, 1.0) < 1.0);
  WARN(report.str());
}

TEST_CASE("Design radius harness can fail: the radius shrunk to 0.1 alpha* is violated in more than delta of the runs",
          "[property][design_radius][can_fail]") {
  const config c;
  const coverage_summary sum = coverage_runs<dpb::logistic_link>(c, 30, 506, 0.1);
  const std::string report = sum.report("0.1 alpha*", {600});
  INFO(report);
  CHECK(sum.alpha_mismatch == 0);
  CHECK(clopper_pearson(sum.violated_union, sum.runs, test_beta).lower > c.delta);
  WARN(report);
}
