#pragma once
/// \file
/// `dpb::design_matrix`: the discounted V_t of eq. (4) with its Cholesky factor.

#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/observation_history.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <utility>

namespace dpb {

/// V_t = Σ_{a<t} w(a) X_{t−a} X_{t−a}ᵀ + λI, eq. (4), kept with its Cholesky factor V = LLᵀ.
///
/// For weights decay()^a the update is recursive and keeps the λI term exact:
/// V ← λI + decay·(V − λI) + XXᵀ, minus decay^horizon · X_old X_oldᵀ when an observation
/// reaches the horizon (the sliding window's exact removal). For other schemes V is summed
/// anew from the history.
///
///     dpb::observation_history history(4);                                     // d = 4
///     dpb::design_matrix<dpb::geometric_discount> v(4, /*lambda=*/1.0, dpb::geometric_discount{0.99});
///     history.push(x, 1.0);                                                    // x: the newest answered X
///     v.add(x, /*expired=*/nullptr, history);                                  // V ← γV + xxᵀ + (1 − γ)λI
///     double width = std::sqrt(x.dot(v.cholesky().solve(x)));                 // ‖x‖_{V⁻¹} of eq. (4)
template <discount_scheme Discount>
class design_matrix {
 public:
  design_matrix(Eigen::Index d, double lambda, Discount discount)
      : discount_(std::move(discount)), lambda_(lambda),
        v_(lambda * Eigen::MatrixXd::Identity(d, d)), llt_(v_) {}

  /// Adds the newest observation x; `expired` is the one that just reached the horizon, if any.
  /// `history` already holds x as its newest entry (used by schemes without decay()).
  void add(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::VectorXd* expired,
           const observation_history& history) {
    if constexpr (geometric_discount_scheme<Discount>) {
      const double g = discount_.decay();
      if (g != 1.0) {
        v_ *= g;
        v_.diagonal().array() += (1.0 - g) * lambda_;
      }
      v_.noalias() += x * x.transpose();
      if (expired != nullptr) {
        const double w = std::pow(g, double(discount_.horizon()));
        v_.noalias() -= w * (*expired) * expired->transpose();
      }
    } else {
      (void)x;
      (void)expired;
      v_ = lambda_ * Eigen::MatrixXd::Identity(v_.rows(), v_.cols());
      for (Eigen::Index a = 0; a < history.size(); ++a)
        v_.noalias() += discount_.weight(std::size_t(a)) * history.query(a) * history.query(a).transpose();
    }
    stale_ = true;
  }

  const Eigen::MatrixXd& matrix() const noexcept { return v_; }

  /// The Cholesky factor of V_t (recomputed once after a batch of updates).
  const Eigen::LLT<Eigen::MatrixXd>& cholesky() const {
    if (stale_) {
      llt_.compute(v_);
      if (llt_.info() != Eigen::Success)
        throw numerical_error("dpb::design_matrix: V_t is not positive definite");
      stale_ = false;
    }
    return llt_;
  }

  /// Restores V exactly (loading a saved state).
  void assign(Eigen::MatrixXd v) {
    v_ = std::move(v);
    stale_ = true;
  }

 private:
  Discount discount_;
  double lambda_;
  Eigen::MatrixXd v_;
  mutable Eigen::LLT<Eigen::MatrixXd> llt_;
  mutable bool stale_ = false;
};

}  // namespace dpb
