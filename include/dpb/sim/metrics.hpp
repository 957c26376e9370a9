#pragma once
/// \file
/// The paper's three metrics (§6 "Evaluation Metrics"): m_CS, m_SR and the regret of eq. (6).

#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/logistic_link.hpp>

#include <Eigen/Core>

#include <cmath>
#include <string_view>

namespace dpb::sim {

/// m_CS = θ̂ᵀθ* / (‖θ̂‖ ‖θ*‖). Defined as 0 when either vector is 0 (a learner that has learned
/// nothing yet, e.g. DPB's θ̂_0 = 0, is not aligned with anything). Requires equal sizes.
inline double cosine_similarity(const Eigen::VectorXd& theta_hat, const Eigen::VectorXd& theta_star) {
  if (theta_hat.size() != theta_star.size())
    dpb::detail::fail("dpb::sim::cosine_similarity", "theta_hat has size ", theta_hat.size(), " but theta_star has ",
                 theta_star.size());
  const double n = theta_hat.norm() * theta_star.norm();
  return n > 0.0 ? theta_hat.dot(theta_star) / n : 0.0;
}

/// The column j of `features` (d×N, a trajectory per column) maximising Φ_jᵀθ; the lowest index
/// wins a tie (so θ = 0 picks trajectory 0). Requires N ≥ 1 and size(θ) = d.
inline Eigen::Index best_trajectory(const Eigen::MatrixXd& features, const Eigen::VectorXd& theta) {
  if (features.cols() == 0 || features.rows() != theta.size())
    dpb::detail::fail("dpb::sim::best_trajectory", "features is ", features.rows(), "x", features.cols(),
                 " but needs >= 1 column and ", theta.size(), " rows (the size of theta)");
  const Eigen::VectorXd value = features.transpose() * theta;
  Eigen::Index best = 0;
  for (Eigen::Index j = 1; j < value.size(); ++j)
    if (value(j) > value(best)) best = j;
  return best;
}

/// m_SR = Φ(ξ*_t)ᵀθ*_t − Φ(ξ̂_t)ᵀθ*_t over the trajectory set `features`: ξ*_t the best trajectory
/// under θ*_t, ξ̂_t the best under θ̂_t (`best_trajectory`). ≥ 0, and 0 for θ̂ ∥ θ*.
inline double simple_regret(const Eigen::MatrixXd& features, const Eigen::VectorXd& theta_hat,
                            const Eigen::VectorXd& theta_star) {
  if (theta_hat.size() != theta_star.size())
    dpb::detail::fail("dpb::sim::simple_regret", "theta_hat has size ", theta_hat.size(), " but theta_star has ",
                 theta_star.size());
  const Eigen::Index star = best_trajectory(features, theta_star);
  const Eigen::Index hat = best_trajectory(features, theta_hat);
  return features.col(star).dot(theta_star) - features.col(hat).dot(theta_star);
}

/// max_{X ∈ 𝒳} |Xᵀθ*| over the candidate set (d×K): the value of the best query X*_t of eq. (6).
inline double best_query_value(const Eigen::MatrixXd& candidates, const Eigen::VectorXd& theta_star) {
  if (candidates.cols() == 0 || candidates.rows() != theta_star.size())
    dpb::detail::fail("dpb::sim::best_query_value", "candidates is ", candidates.rows(), "x", candidates.cols(),
                 " but needs >= 1 column and ", theta_star.size(), " rows (the size of theta_star)");
  return (candidates.transpose() * theta_star).cwiseAbs().maxCoeff();
}

/// One term of the cumulative regret (6): μ(|X*_tᵀθ*_t|) − μ(|X_tᵀθ*_t|), with
/// best = |X*_tᵀθ*_t| from `best_query_value` (μ is increasing, so the arg max of μ(|Xᵀθ*|) is the
/// arg max of |Xᵀθ*|). Non-negative for a query of the pool; a query built outside the pool
/// (Max Regret's) may beat the pool's best and count negative.
template <link_function Link = logistic_link>
double query_regret(double best, const Eigen::VectorXd& x, const Eigen::VectorXd& theta_star, const Link& link = {}) {
  if (x.size() != theta_star.size())
    dpb::detail::fail("dpb::sim::query_regret", "x has size ", x.size(), " but theta_star has ", theta_star.size());
  return link.mean(best) - link.mean(std::abs(x.dot(theta_star)));
}

}  // namespace dpb::sim
