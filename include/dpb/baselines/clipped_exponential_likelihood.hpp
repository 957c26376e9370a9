#pragma once
/// \file
/// `dpb::clipped_exponential_likelihood`: ℓ(z) = min(1, e^z), the batch-active-learning model.

#include <Eigen/Core>

#include <algorithm>

namespace dpb {

/// log ℓ(z) = min(0, z) for the margin z = y ψᵀw: an answer that agrees with w (z ≥ 0) costs
/// nothing, one that contradicts it costs its margin. Not a normalised probability of the answer
/// (ℓ(z) + ℓ(−z) = 1 + e^{−|z|}); the published Greedy, Medoid, DPP and Random baselines used it.
/// Models `preference_likelihood`.
///
///     double cost = dpb::clipped_exponential_likelihood::log_prob(-0.3);   // an answer against w: −0.3
///     dpb::bayesian_learner<dpb::volume_removal, dpb::top_b, dpb::adaptive_metropolis,
///                           dpb::clipped_exponential_likelihood>
///         greedy(dpb::pair_pool::halves(phi), /*seed=*/7);   // = dpb::greedy_learner
struct clipped_exponential_likelihood {
  static double log_prob(double z) noexcept { return std::min(0.0, z); }

  /// Σ_i min(0, z_i).
  static double sum_log_prob(const Eigen::ArrayXd& z) { return z.min(0.0).sum(); }

  /// Σ_i weights_i min(0, z_i).
  static double sum_log_prob(const Eigen::ArrayXd& z, const Eigen::ArrayXd& weights) {
    return (weights * z.min(0.0)).sum();
  }
};

}  // namespace dpb
