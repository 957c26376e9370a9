#pragma once
/// \file
/// `dpb::detail::measure_design`: the `design_statistics` of a learner's answers.

#include <dpb/core/bandit_options.hpp>
#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/observation_history.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstddef>

namespace dpb::detail {

/// The `design_statistics` of the answers kept in `history` (oldest first) under `discount`,
/// with V_t = `v`, regulariser λ and bound S on ‖θ*‖. O(n d² + d³) for n kept answers; with
/// weights decay^a = 1 (geometric schemes of decay 1) the squared-weight design is V_t itself and
/// is not re-summed. Changes nothing (it factors V_t itself), so concurrent calls are safe.
template <discount_scheme Discount, link_function Link>
design_statistics measure_design(const observation_history& history, const Discount& discount,
                                 const Eigen::MatrixXd& v, double lambda, const Link& link, double S) {
  const Eigen::Index d = v.rows(), n = history.size();
  const std::size_t memory = discount.effective_memory();
  const Eigen::Index old = memory >= std::size_t(n) ? 0 : n - Eigen::Index(memory);  // answers of age ≥ N
  bool unit_weights = false;  // every kept answer weighs 1
  if constexpr (geometric_discount_scheme<Discount>) unit_weights = discount.decay() == 1.0;
  Eigen::VectorXd w;  // w(age) of each kept answer, oldest first
  if (!unit_weights || old > 0) {
    w.resize(n);
    if constexpr (geometric_discount_scheme<Discount>) {  // decay^age by recurrence, as V_t is built
      double weight = 1.0;
      for (Eigen::Index s = n - 1; s >= 0; --s, weight *= discount.decay()) w(s) = weight;
    } else {
      for (Eigen::Index s = 0; s < n; ++s) w(s) = discount.weight(std::size_t(n - 1 - s));
    }
  }
  const auto x = history.queries();
  const Eigen::LLT<Eigen::MatrixXd> v_llt(v);
  if (v_llt.info() != Eigen::Success) throw numerical_error("dpb: the design V_t is not positive definite");

  design_statistics out;
  Eigen::MatrixXd squared;
  if (unit_weights) {
    squared = v;  // Ṽ_t = V_t
  } else {
    squared = lambda * Eigen::MatrixXd::Identity(d, d);
    squared.selfadjointView<Eigen::Lower>().rankUpdate(x * w.asDiagonal());
    squared.triangularView<Eigen::StrictlyUpper>() = squared.transpose();
  }
  const Eigen::LLT<Eigen::MatrixXd> w_llt(squared / lambda);
  if (w_llt.info() != Eigen::Success) throw numerical_error("dpb: the squared-weight design Ṽ_t is not positive definite");
  out.log_det_squared = 2.0 * w_llt.matrixLLT().diagonal().array().log().sum();
  out.min_eigenvalue = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(v, Eigen::EigenvaluesOnly).eigenvalues()(0);

  if (old > 0) {
    const Eigen::MatrixXd xo = x.leftCols(old) * w.head(old).cwiseSqrt().asDiagonal();
    Eigen::MatrixXd v_old = Eigen::MatrixXd::Zero(d, d);
    v_old.selfadjointView<Eigen::Lower>().rankUpdate(xo);  // V^old = xo xoᵀ
    v_old.triangularView<Eigen::StrictlyUpper>() = v_old.transpose();
    // ρ = λ_max(L⁻¹ V^old L⁻ᵀ) with V_t = L Lᵀ
    const Eigen::MatrixXd y = v_llt.matrixL().solve(v_old);
    const Eigen::MatrixXd m = v_llt.matrixL().solve(y.transpose());
    out.old_share = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues()(d - 1);
    for (Eigen::Index s = 0; s < old; ++s) {
      const double range = 2.0 * link.mean(S * x.col(s).norm()) - 1.0;  // μ(r) − μ(−r), as μ(−r) = 1 − μ(r)
      out.old_range += w(s) * range * range;
    }
  }
  return out;
}

}  // namespace dpb::detail
