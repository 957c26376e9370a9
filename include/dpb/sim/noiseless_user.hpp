#pragma once
/// \file
/// `dpb::sim::noiseless_user`: a person who always prefers the better trajectory.

#include <dpb/core/error.hpp>

#include <Eigen/Core>

namespace dpb::sim {

/// Answers A (label 1) exactly when Xᵀθ*_t > 0, i.e. Φ_Aᵀθ* > Φ_Bᵀθ*; a tie (Xᵀθ* = 0) is
/// answered B. The limit of `simulated_user` as ‖θ*‖ → ∞. Models `user_model`.
struct noiseless_user {
  /// Requires x and theta of equal size.
  int answer(const Eigen::VectorXd& x, const Eigen::VectorXd& theta) const {
    if (x.size() != theta.size())
      dpb::detail::fail("dpb::sim::noiseless_user::answer", "x has size ", x.size(), " but theta has ", theta.size());
    return x.dot(theta) > 0.0 ? 1 : 0;
  }
};

}  // namespace dpb::sim
