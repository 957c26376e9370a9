// Property 4, the slow part: the log–log slope of Theorem 2's regret over a geometric grid of
// horizons with γ = 1 − (dT)^{−1/2}, with a paired bootstrap interval over seeds, against
// no_discount on the same drift. proofs/theorem2.md §3; proofs/README.md.

#include "regret_harness.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>

using namespace dpb_property;

TEST_CASE("Theorem 2: regret with gamma = 1 - (dT)^(-1/2) grows sublinearly and no_discount grows visibly faster",
          "[property][theorem2][regret][slow]") {
  // The exact Theorem 1 width keeps the bandit exploring at every horizon we can afford (α_T ≈ 27
  // while |Xᵀθ| ≤ 1 and ‖X‖_{V⁻¹} ≈ √(d(1 − γ)) ≈ 0.1–0.25), so its regret is nearly linear there
  // (slope 0.89 over T = 500…2000, dpb_property_theorem2); the rate the theorem's argument predicts
  // shows only once α_t ‖X‖_{V⁻¹} is comparable to the gaps, T in the millions. The slope
  // is therefore measured with the width scaled<theorem1_radius>{0.2}: 0.2 is above every per-run
  // maximum of ‖θ̂ − θ*‖_V / α_t measured by the coverage tests, and the event that this width
  // covers θ*_t at every good round is checked on these runs too (proofs/theorem2.md).
  const regret_config c;
  const std::vector<std::size_t> grid = {500, 1000, 2000, 4000, 8000};
  const std::size_t seeds = 8;
  const double width = 0.2;
  std::vector<double> x(grid.begin(), grid.end());
  std::vector<std::vector<double>> dpb_regret(grid.size()), static_regret(grid.size());
  std::size_t event_failures = 0, a10_failures = 0, decomposition_failures = 0, runs = 0;
  std::vector<double> max_ratios;  // per run, against the exact α_t (the width's ratio / 0.2)
  for (std::size_t i = 0; i < seeds; ++i) {
    std::mt19937_64 setup(run_seed(Catch::rngSeed() + 401, i));
    const Eigen::MatrixXd pool = random_pool(c.d, c.k, c.D, setup);
    const double phase = std::uniform_real_distribution<double>(0.0, 6.283185307179586)(setup);
    for (std::size_t g = 0; g < grid.size(); ++g) {
      const std::size_t T = grid[g];
      const drift_schedule drift = quarter_turns(c, T, phase);
      const double gamma = gamma_of(c, T);
      const std::size_t n = dpb::geometric_discount(gamma).effective_memory();
      {
        std::mt19937_64 rng(run_seed(Catch::rngSeed() + 402 + T, i));
        dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::scaled<dpb::theorem1_radius>, dpb::fixed_pool>
            bandit(dpb::fixed_pool(pool), dpb::geometric_discount(gamma), dpb::scaled<dpb::theorem1_radius>({}, width),
                   options_of(c));
        const regret_run r = run_regret(bandit, pool, drift, T, n, rng);
        dpb_regret[g].push_back(r.regret);
        max_ratios.push_back(r.max_ratio * width);
        ++runs;
        event_failures += !r.event;
        a10_failures += r.event && !r.a10;
        decomposition_failures += r.event && r.regret > r.decomposition;
      }
      {
        std::mt19937_64 rng(run_seed(Catch::rngSeed() + 402 + T, i));  // the same label stream
        dpb::preference_bandit<dpb::logistic_link, dpb::no_discount, dpb::scaled<dpb::theorem1_radius>, dpb::fixed_pool>
            bandit(dpb::fixed_pool(pool), {}, dpb::scaled<dpb::theorem1_radius>({}, width), options_of(c));
        static_regret[g].push_back(run_regret(bandit, pool, drift, T, n, rng).regret);
      }
    }
  }
  std::mt19937_64 boot(run_seed(Catch::rngSeed() + 403, 0));
  const auto ci = paired_bootstrap(x, dpb_regret, static_regret, boot);
  const auto m_dpb = means(dpb_regret), m_static = means(static_regret);
  std::ostringstream report;
  report << seeds << " seeds, T = 500..8000, width 0.2 alpha_t. Mean R_T (DPB / no_discount):";
  for (std::size_t g = 0; g < grid.size(); ++g) report << " T=" << grid[g] << ": " << m_dpb[g] << " / " << m_static[g] << ";";
  report << " log-log slope DPB " << loglog_slope(x, m_dpb) << " [" << ci.a_lo << ", " << ci.a_hi << "], no_discount "
         << loglog_slope(x, m_static) << " [" << ci.b_lo << ", " << ci.b_hi << "] (95% paired bootstrap over seeds); "
         << "difference lower 2.5% " << ci.diff_lo << ". Event (0.2 alpha covers theta* at good rounds) failed in "
         << event_failures << " of " << runs << " runs; (A10) failed on the event in " << a10_failures
         << "; R_T above the (A12) decomposition on the event in " << decomposition_failures
         << ". Per-run max of |theta_hat_{t-1} - theta*_t|_V / alpha_{t-1} (exact alpha): median " << quantile(max_ratios, 0.5)
         << ", q90 " << quantile(max_ratios, 0.9) << ", max " << quantile(max_ratios, 1.0);
  INFO(report.str());
  CHECK(ci.a_hi < 1.0);        // sublinear: the whole 95% interval is below 1
  CHECK(ci.diff_lo > 0.0);     // no_discount's slope is larger, with 95% confidence
  CHECK(a10_failures == 0);    // (A9)–(A10) are deterministic given the event
  CHECK(decomposition_failures == 0);
  // The width 0.2 α_t must itself be a confidence radius here for the argument to apply.
  CHECK(clopper_pearson(event_failures, runs, 0.001).lower <= c.delta);
  WARN(report.str());
}


TEST_CASE("Theorem 2 with the design radius at full width: regret grows sublinearly, against Theorem 1 at full and half width",
          "[property][theorem2][regret][design_radius][slow]") {
  // The same drift, horizons up to 4000, γ = 1 − (dT)^{−1/2} and label streams as above. DPB with
  // design_radius{T} (valid at every round t ≤ T at once, proofs/design_radius.md) at full width,
  // next to Theorem 1's α_t at full width and at the published 0.5 width (no theorem covers it).
  const regret_config c;
  const std::vector<std::size_t> grid = {500, 1000, 2000, 4000};
  const std::size_t seeds = 8;
  std::vector<double> x(grid.begin(), grid.end());
  std::vector<std::vector<double>> design(grid.size()), full(grid.size()), half(grid.size());
  std::size_t event_failures = 0, a10_failures = 0, decomposition_failures = 0, runs = 0;
  std::vector<double> max_ratios;
  using design_bandit = dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::design_radius, dpb::fixed_pool>;
  using theorem1_bandit =
      dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::scaled<dpb::theorem1_radius>, dpb::fixed_pool>;
  for (std::size_t i = 0; i < seeds; ++i) {
    std::mt19937_64 setup(run_seed(Catch::rngSeed() + 401, i));
    const Eigen::MatrixXd pool = random_pool(c.d, c.k, c.D, setup);
    const double phase = std::uniform_real_distribution<double>(0.0, 6.283185307179586)(setup);
    for (std::size_t g = 0; g < grid.size(); ++g) {
      const std::size_t T = grid[g];
      const drift_schedule drift = quarter_turns(c, T, phase);
      const double gamma = gamma_of(c, T);
      const std::size_t n = dpb::geometric_discount(gamma).effective_memory();
      {
        std::mt19937_64 rng(run_seed(Catch::rngSeed() + 402 + T, i));
        design_bandit bandit(dpb::fixed_pool(pool), dpb::geometric_discount(gamma), dpb::design_radius(T), options_of(c));
        const regret_run r = run_regret(bandit, pool, drift, T, n, rng);
        design[g].push_back(r.regret);
        max_ratios.push_back(r.max_ratio);
        ++runs;
        event_failures += !r.event;
        a10_failures += r.event && !r.a10;
        decomposition_failures += r.event && r.regret > r.decomposition;
      }
      for (const double width : {1.0, 0.5}) {
        std::mt19937_64 rng(run_seed(Catch::rngSeed() + 402 + T, i));
        theorem1_bandit bandit(dpb::fixed_pool(pool), dpb::geometric_discount(gamma),
                               dpb::scaled<dpb::theorem1_radius>({}, width), options_of(c));
        (width == 1.0 ? full : half)[g].push_back(run_regret(bandit, pool, drift, T, n, rng).regret);
      }
    }
  }
  std::mt19937_64 boot(run_seed(Catch::rngSeed() + 404, 0));
  const auto ci_half = paired_bootstrap(x, design, half, boot);
  const auto ci_full = paired_bootstrap(x, design, full, boot);
  const auto m_design = means(design), m_full = means(full), m_half = means(half);
  std::ostringstream report;
  report << seeds << " seeds, T = 500..4000. Mean R_T (design radius / Theorem 1 full / Theorem 1 0.5):";
  for (std::size_t g = 0; g < grid.size(); ++g)
    report << " T=" << grid[g] << ": " << m_design[g] << " / " << m_full[g] << " / " << m_half[g] << ";";
  report << " log-log slope: design radius " << loglog_slope(x, m_design) << " [" << ci_half.a_lo << ", " << ci_half.a_hi
         << "], Theorem 1 full " << loglog_slope(x, m_full) << " [" << ci_full.b_lo << ", " << ci_full.b_hi
         << "], Theorem 1 0.5 " << loglog_slope(x, m_half) << " [" << ci_half.b_lo << ", " << ci_half.b_hi
         << "] (95% paired bootstrap over seeds). Event (the design radius covers theta* at good rounds) failed in "
         << event_failures << " of " << runs << " runs; (A10) failed on the event in " << a10_failures
         << "; R_T above the (A12) decomposition on the event in " << decomposition_failures
         << ". Per-run max of |theta_hat_{t-1} - theta*_t|_V / alpha*_{t-1}: median " << quantile(max_ratios, 0.5)
         << ", max " << quantile(max_ratios, 1.0);
  INFO(report.str());
  CHECK(ci_half.a_hi < 1.0);  // sublinear with a valid radius at full width
  CHECK(a10_failures == 0);
  CHECK(decomposition_failures == 0);
  CHECK(clopper_pearson(event_failures, runs, 0.001).lower <= c.delta);
  WARN(report.str());
}
