#pragma once
/// \file
/// The ranking of eq. (4): every candidate of a pool scored by the tile kernels into a bounded
/// heap of the b best.

#include <dpb/core/detail/rank_order.hpp>
#include <dpb/core/detail/ucb_kernels.hpp>
#include <dpb/core/error.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string_view>
#include <vector>

namespace dpb::detail {

/// One candidate's score by eq. (4) and its exploitation term |Xᵀθ̂|.
struct ucb_score {
  double score;
  double exploit;
  Eigen::Index index;
};

/// The b best candidates by eq. (4), |Xᵀθ| + α ‖X‖_{V⁻¹}, with V = LLᵀ. Keeps its scratch, so a
/// learner that asks repeatedly allocates nothing per candidate.
class ucb_top_b {
 public:
  /// The b best columns of x (d×K), best first by `ranks_before`. Requires 1 ≤ b ≤ K and
  /// x.rows() = d of `llt`; throws dpb::invalid_argument naming `who` for a non-finite score.
  ///
  /// A tile that cannot beat τ, the worst kept score lowered by a relative 1e-10 (far above
  /// rounding, so no candidate that would enter is lost), costs no square root; in the others
  /// only the lanes that may enter get their exact score. The last, partial tile is zero-padded
  /// so it goes through the same arithmetic.
  const std::vector<ucb_score>& select(std::string_view who, const Eigen::MatrixXd& x,
                                       const Eigen::LLT<Eigen::MatrixXd>& llt, const Eigen::VectorXd& theta,
                                       double alpha, Eigen::Index b) {
    factor(llt);
    top_.clear();
    switch (x.rows()) {  // the dimension fixed at compile time where it is small
      case 1: score_all<1>(who, x, llt, theta, alpha, b); break;
      case 2: score_all<2>(who, x, llt, theta, alpha, b); break;
      case 3: score_all<3>(who, x, llt, theta, alpha, b); break;
      case 4: score_all<4>(who, x, llt, theta, alpha, b); break;
      case 5: score_all<5>(who, x, llt, theta, alpha, b); break;
      case 6: score_all<6>(who, x, llt, theta, alpha, b); break;
      case 7: score_all<7>(who, x, llt, theta, alpha, b); break;
      case 8: score_all<8>(who, x, llt, theta, alpha, b); break;
      default: score_all<0>(who, x, llt, theta, alpha, b); break;
    }
    std::sort_heap(top_.begin(), top_.end(), better);
    return top_;
  }

 private:
  static bool better(const ucb_score& l, const ucb_score& r) noexcept {
    return ranks_before(l.score, l.index, r.score, r.index);
  }

  /// V = LLᵀ as the tile kernels read it: the strictly lower rows of L packed (row i at offset
  /// i(i − 1)/2) and the reciprocals of its diagonal.
  void factor(const Eigen::LLT<Eigen::MatrixXd>& llt) {
    const Eigen::MatrixXd& l = llt.matrixLLT();  // L in the lower triangle
    const Eigen::Index d = l.rows();
    lower_.resize(std::size_t(d * (d - 1) / 2));
    inv_diag_.resize(std::size_t(d));
    for (Eigen::Index i = 0; i < d; ++i) {
      inv_diag_[std::size_t(i)] = 1.0 / l(i, i);
      for (Eigen::Index k = 0; k < i; ++k) lower_[std::size_t(i * (i - 1) / 2 + k)] = l(i, k);
    }
  }

  template <int Dim>
  void score_all(std::string_view who, const Eigen::MatrixXd& x, const Eigen::LLT<Eigen::MatrixXd>& llt,
                 const Eigen::VectorXd& theta, double alpha, Eigen::Index b) {
    constexpr Eigen::Index w = ucb_lanes;
    const Eigen::Index d = x.rows(), k = x.cols(), full = k / w;
    const double alpha2 = alpha * alpha;
    double tau = -std::numeric_limits<double>::infinity(), guard = 0.0;
    auto scan = [&](const double* first, Eigen::Index tiles, Eigen::Index j0, Eigen::Index n) {
      auto contend = [&](Eigen::Index t, const double* e, const double* q) {
        for (Eigen::Index l = 0; l < std::min(w, n - t * w); ++l) {
          const double exploit = std::abs(e[l]), r = tau - exploit;
          if (alpha2 * q[l] < r * std::abs(r)) continue;  // this lane cannot enter
          const double s = exploit + alpha * std::sqrt(q[l]);
          if (!std::isfinite(s)) non_finite(who, j0 + t * w + l, s);
          offer(b, {s, exploit, j0 + t * w + l});
          if (static_cast<Eigen::Index>(top_.size()) == b) tau = top_.front().score * (1.0 - 1e-10);
        }
        return tau;
      };
      guard += ucb_scan<Dim>(d, first, tiles, lower_.data(), inv_diag_.data(), theta.data(), alpha2, tau, contend);
    };
    scan(x.data(), full, 0, full * w);
    if (full * w < k) {
      tail_.setZero(d, w);
      tail_.leftCols(k - full * w) = x.rightCols(k - full * w);
      scan(tail_.data(), 1, full * w, k - full * w);
    }
    if (!std::isfinite(guard)) {  // a non-finite candidate, or only a sum that overflowed
      const auto l = llt.matrixL();
      for (Eigen::Index j = 0; j < k; ++j) {
        const double s = std::abs(x.col(j).dot(theta)) + alpha * l.solve(x.col(j)).norm();
        if (!std::isfinite(s)) non_finite(who, j, s);
      }
    }
  }

  [[noreturn]] static void non_finite(std::string_view who, Eigen::Index j, double s) {
    fail(who, "candidate ", j, " has score ", s, " (non-finite entries in the pool?)");
  }

  /// Keeps the b best offers in a heap whose top is the worst kept.
  void offer(Eigen::Index b, ucb_score s) {
    if (static_cast<Eigen::Index>(top_.size()) < b) {
      top_.push_back(s);
      std::push_heap(top_.begin(), top_.end(), better);
    } else if (better(s, top_.front())) {
      std::pop_heap(top_.begin(), top_.end(), better);
      top_.back() = s;
      std::push_heap(top_.begin(), top_.end(), better);
    }
  }

  std::vector<ucb_score> top_;
  std::vector<double> lower_;
  std::vector<double> inv_diag_;
  Eigen::MatrixXd tail_;
};

}  // namespace dpb::detail
