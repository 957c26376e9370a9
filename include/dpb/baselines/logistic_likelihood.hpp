#pragma once
/// \file
/// `dpb::logistic_likelihood`: ℓ(z) = σ(z), the Bradley–Terry answer model of eq. (3).

#include <dpb/baselines/detail/exp.hpp>
#include <dpb/baselines/detail/log_product.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace dpb {

/// log ℓ(z) = log σ(z) = −log(1 + e^{−z}) for the margin z = y ψᵀw: the same answer model as
/// DPB's logistic link. The published Information and Max Regret baselines used it.
/// Models `preference_likelihood`.
///
///     double lp = dpb::logistic_likelihood::log_prob(0.8);   // log σ(0.8) ≈ −0.37
///     dpb::bayesian_learner<dpb::mutual_information, dpb::top_b, dpb::random_walk_metropolis,
///                           dpb::logistic_likelihood>
///         information(dpb::pair_pool::halves(phi), /*seed=*/7);   // = dpb::information_learner
struct logistic_likelihood {
  /// log σ(z) = −(max(−z, 0) + log1p(e^{−|z|})), exact for every finite z.
  static double log_prob(double z) noexcept { return -(std::max(-z, 0.0) + std::log1p(std::exp(-std::abs(z)))); }

  /// Σ_i log σ(z_i): one vectorised exp per answer and one log per 512 answers
  /// (Σ log(1 + e_i) = log Π (1 + e_i) with e_i = e^{−|z_i|} ∈ (0, 1]); absolute error ~1e-13.
  static double sum_log_prob(const Eigen::ArrayXd& z) {
    Eigen::ArrayXd e;
    detail::exp_neg_abs(z, e);
    return -((-z).max(0.0).sum() + detail::sum_log1p_unit(e));
  }

  /// Σ_i weights_i log σ(z_i), vectorised. log(1 + e) with e = e^{−|z|} ∈ (0, 1] is used instead
  /// of log1p(e) (which Eigen does not vectorise for double): its absolute error is below one
  /// ulp of 1 for every e, which is all a sum of log-likelihoods needs.
  static double sum_log_prob(const Eigen::ArrayXd& z, const Eigen::ArrayXd& weights) {
    Eigen::ArrayXd e;
    detail::exp_neg_abs(z, e);
    return -(weights * ((-z).max(0.0) + (1.0 + e).log())).sum();
  }
};

}  // namespace dpb
