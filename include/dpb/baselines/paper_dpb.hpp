#pragma once
/// \file
/// DPB as the paper's experiments ran it (§6, the settings of the published code), next to the six
/// baselines of paper_baselines.hpp: the composition `dpb::paper_dpb` and `dpb::make_paper_dpb`,
/// which builds it from a pool with the published settings.

#include <dpb/core/geometric_discount.hpp>
#include <dpb/core/logistic_link.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/preference_bandit.hpp>
#include <dpb/core/scaled.hpp>
#include <dpb/core/theorem1_radius.hpp>

#include <cstdint>
#include <optional>
#include <utility>

namespace dpb {

/// The paper's DPB: logistic link, geometric discount γ, the width c·α_t of Theorem 1
/// (`scaled<theorem1_radius>`), queries from a pair pool (X = Φ_A − Φ_B).
using paper_dpb = preference_bandit<logistic_link, geometric_discount, scaled<theorem1_radius>, pair_pool>;

/// The settings of `paper_dpb`; the defaults are the published code's values.
struct paper_dpb_settings {
  double gamma = 0.99;       ///< γ ∈ (0, 1) of the geometric discount
  double lambda = 1.0;       ///< λ > 0, the regulariser of eq. (5)
  double delta = 0.7;        ///< δ ∈ (0, 1) of Theorem 1
  double S = 1.0;            ///< S > 0, the bound ‖θ*‖ ≤ S and the constraint of eq. (5)
  double D = 1.4;            ///< D > 0, the bound ‖X‖ ≤ D in α_t
  double c_mu = 0.2;         ///< c_μ > 0 of Definition 1, in α_t
  double alpha_scale = 0.5;  ///< the width is alpha_scale · α_t: half of Theorem 1's
  /// Two behaviours of the published experiment code that the paper's text does not describe,
  /// off by default (docs/reproduction.md, "Paper, published code and dpb"): a random first
  /// batch drawn from this seed (`bandit_options::first_batch_seed`), and θ̂ rescaled to unit
  /// norm after every solve (`bandit_options::normalise_theta`).
  std::optional<std::uint64_t> first_batch_seed = std::nullopt;
  bool normalise_theta = false;
};

/// The bandit options of `settings` (λ, δ, S, D, c_μ, the first batch and θ̂'s rescaling), for a
/// DPB with the published settings and a radius of one's own.
inline bandit_options paper_dpb_options(const paper_dpb_settings& settings) {
  bandit_options options;
  options.lambda = settings.lambda;
  options.delta = settings.delta;
  options.S = settings.S;
  options.D = settings.D;
  options.c_mu = settings.c_mu;
  options.first_batch_seed = settings.first_batch_seed;
  options.normalise_theta = settings.normalise_theta;
  return options;
}

/// `paper_dpb` on `pool` with `settings` (by default the published ones: γ = 0.99, λ = 1,
/// δ = 0.7, S = 1, D = 1.4, c_μ = 0.2, width 0.5·α_t). Throws dpb::invalid_argument, as
/// preference_bandit's constructor does, for a setting outside its range.
///
///   dpb::paper_dpb learner = dpb::make_paper_dpb(dpb::pair_pool::halves(phi));  // Φ, d×N
///   const std::vector<dpb::query> queries = learner.ask(10);  // the top 10 by eq. (4)
///   learner.tell(queries, labels);                            // labels[i] = 1: A preferred
///   const Eigen::VectorXd& theta_hat = learner.theta_hat();
inline paper_dpb make_paper_dpb(pair_pool pool, const paper_dpb_settings& settings = {}) {
  return paper_dpb(std::move(pool), geometric_discount{settings.gamma},
                   scaled<theorem1_radius>{theorem1_radius{}, settings.alpha_scale}, paper_dpb_options(settings));
}

}  // namespace dpb
