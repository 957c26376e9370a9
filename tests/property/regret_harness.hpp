#pragma once
/// \file
/// Shared pieces of the Theorem 2 property tests: the drift of the regret tests, one regret run
/// with the steps (A10)–(A15) measured on it, the bound of proofs/theorem2.md with its constants
/// computed, and a paired bootstrap of log–log slopes.

#include "harness.hpp"

#include <cmath>
#include <vector>

namespace dpb_property {

/// d = 2, K = 100 random candidates with ‖X‖ ≤ D = 1, S = 1, λ = 1, δ = 0.1. B_T = 2 changes at
/// T/3 and 2T/3; θ* turns by 90° at each (θ₃ = −θ₁): every change makes the old best query the
/// worst direction, and an undiscounted learner that averages the three segments is left with
/// θ₂'s direction for the whole last third.
struct regret_config {
  Eigen::Index d = 2;
  Eigen::Index k = 100;
  double D = 1.0, S = 1.0, lambda = 1.0, delta = 0.1;
  std::size_t changes = 2;
};

inline drift_schedule quarter_turns(const regret_config& c, std::size_t T, double phase) {
  drift_schedule drift;
  for (std::size_t k = 1; k <= c.changes; ++k) drift.change_rounds.push_back(k * T / (c.changes + 1) + 1);
  for (std::size_t k = 0; k <= c.changes; ++k) {
    Eigen::VectorXd theta(2);
    const double angle = phase + double(k) * 1.5707963267948966;
    theta << std::cos(angle), std::sin(angle);
    drift.thetas.push_back(c.S * theta);
  }
  return drift;
}

inline double gamma_of(const regret_config& c, std::size_t T) { return 1.0 - 1.0 / std::sqrt(double(c.d) * double(T)); }

struct regret_run {
  double regret = 0.0;   ///< R_T of eq. (6)
  double sum_prior = 0.0;  ///< Σ_t ‖X_t‖²_{V_{t−1}⁻¹} (the query scored against the design it was chosen with)
  double sum_post = 0.0;   ///< Σ_t ‖X_t‖²_{V_t⁻¹}
  double log_det = 0.0;    ///< ln det(V_T / λ)
  double decomposition = 0.0;  ///< (A12): r_max · #spoilt rounds + 2 k_μ Σ_good α_{t−1} ‖X_t‖_{V_{t−1}⁻¹}
  std::size_t spoilt = 0;      ///< rounds whose choice the drift may spoil (no Theorem 1 event)
  bool event = true;           ///< ‖θ̂_{t−1} − θ*_t‖_{V_{t−1}} ≤ α_{t−1} at every good round
  bool a10 = true;             ///< on the event, |X*ᵀθ*| − |X_tᵀθ*| ≤ 2 α_{t−1} ‖X_t‖_{V_{t−1}⁻¹} at every good round
  double max_ratio = 0.0;      ///< max over good rounds of ‖θ̂_{t−1} − θ*_t‖_{V_{t−1}} / α_{t−1}
};

template <class Bandit>
inline regret_run run_regret(Bandit& bandit, const Eigen::MatrixXd& pool, const drift_schedule& drift, std::size_t T, std::size_t n,
               std::mt19937_64& rng) {
  regret_run out;
  const double r_max = dpb::logistic_link::mean(bandit.options().S * bandit.D()) - 0.5;
  for (std::size_t t = 1; t <= T; ++t) {
    const Eigen::VectorXd& theta = drift.at(t);
    const Eigen::MatrixXd v_before = bandit.design();
    const Eigen::LLT<Eigen::MatrixXd> before(v_before);
    const double alpha_before = bandit.alpha();
    const Eigen::VectorXd theta_before = bandit.theta_hat();
    const dpb::query q = bandit.ask(1).front();
    const double best = (pool.transpose() * theta).cwiseAbs().maxCoeff();
    const double gap = best - std::abs(q.x.dot(theta));
    out.regret += dpb::logistic_link::mean(best) - dpb::logistic_link::mean(std::abs(q.x.dot(theta)));
    const double width = inv_norm(before, q.x);
    out.sum_prior += width * width;
    if (drift.regret_good(t, n)) {
      out.decomposition += 2.0 * 0.25 * alpha_before * width;
      const double error = m_norm(v_before, theta_before - theta);
      out.max_ratio = std::max(out.max_ratio, error / alpha_before);
      if (error <= alpha_before) {
        if (gap > 2.0 * alpha_before * width * (1.0 + 1e-12) + 1e-12) out.a10 = false;
      } else {
        out.event = false;
      }
    } else {
      ++out.spoilt;
      out.decomposition += r_max;
    }
    bandit.tell(q, draw_label(dpb::logistic_link{}, q.x, theta, rng));
    const double post = inv_norm(Eigen::LLT<Eigen::MatrixXd>(bandit.design()), q.x);
    out.sum_post += post * post;
  }
  out.log_det = log_det_over(bandit.design(), bandit.options().lambda);
  return out;
}

/// Theorem 2's bound with the constants of proofs/theorem2.md (the corrected chain):
/// R_T ≤ r_max B_T N(γ) + 2 k_μ α_T √(T (1 + D²/λ) [d ln(1 + D²(1−γ^T)/(dλ(1−γ))) + dT ln(1/γ)]).
struct theorem2_bound {
  double spoilt_term, learning_term, total, paper_learning_term;
};
inline theorem2_bound bound_of(const regret_config& c, std::size_t T, double alpha_T) {
  const double gamma = gamma_of(c, T);
  const dpb::geometric_discount disc(gamma);
  const double r_max = dpb::logistic_link::mean(c.S * c.D) - 0.5;
  const double d = double(c.d);
  const double log_det = d * std::log1p(c.D * c.D * disc.weight_sum(T) / (d * c.lambda));
  const double forgetting = d * double(T) * -std::log(gamma);
  theorem2_bound b{};
  b.spoilt_term = r_max * double(c.changes) * double(disc.effective_memory());
  b.learning_term = 2.0 * 0.25 * alpha_T * std::sqrt(double(T) * (1.0 + c.D * c.D / c.lambda) * (log_det + forgetting));
  b.total = b.spoilt_term + b.learning_term;
  // (A16) as printed: the factor (1 + D/λ), d ln(1 + D²/(dλ(1−γ))) and no dT ln(1/γ) term.
  b.paper_learning_term = 2.0 * alpha_T *
                          std::sqrt(double(T) * (1.0 + c.D / c.lambda) * d * std::log1p(c.D * c.D / (d * c.lambda * (1.0 - gamma))));
  return b;
}

/// Paired bootstrap over seeds of (slope of a, slope of b, slope of b − slope of a).
struct slope_intervals {
  double a_lo, a_hi, b_lo, b_hi, diff_lo;
};
inline slope_intervals paired_bootstrap(const std::vector<double>& x, const std::vector<std::vector<double>>& a,
                                 const std::vector<std::vector<double>>& b, std::mt19937_64& rng) {
  const std::size_t seeds = a.front().size(), resamples = 4000;
  std::uniform_int_distribution<std::size_t> pick(0, seeds - 1);
  std::vector<double> sa, sb, sd;
  std::vector<std::size_t> idx(seeds);
  for (std::size_t r = 0; r < resamples; ++r) {
    for (auto& i : idx) i = pick(rng);
    std::vector<double> ya(x.size(), 0.0), yb(x.size(), 0.0);
    for (std::size_t g = 0; g < x.size(); ++g)
      for (std::size_t i : idx) ya[g] += a[g][i], yb[g] += b[g][i];
    sa.push_back(loglog_slope(x, ya));
    sb.push_back(loglog_slope(x, yb));
    sd.push_back(sb.back() - sa.back());
  }
  return {quantile(sa, 0.025), quantile(sa, 0.975), quantile(sb, 0.025), quantile(sb, 0.975), quantile(sd, 0.025)};
}

inline std::vector<double> means(const std::vector<std::vector<double>>& v) {
  std::vector<double> out;
  for (const auto& row : v) out.push_back(mean(row));
  return out;
}

}  // namespace dpb_property
