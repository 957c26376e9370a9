#pragma once
/// \file
/// `dpb::fixed_pool`: a fixed candidate set given as a d×K matrix.

#include <dpb/core/error.hpp>
#include <dpb/core/query.hpp>

#include <Eigen/Core>

#include <optional>
#include <utility>

namespace dpb {

/// The simplest model of `query_pool`: K fixed candidate query vectors, one per column.
/// Also the template for a user's own pool.
///
///     Eigen::MatrixXd x = Eigen::MatrixXd::Random(4, 200);   // K = 200 query vectors X_j, d = 4
///     dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::theorem1_radius,
///                            dpb::fixed_pool> bandit(dpb::fixed_pool{x});
///     std::vector<dpb::query> batch = bandit.ask(10);        // each q.pair empty: no trajectories behind X
class fixed_pool {
 public:
  explicit fixed_pool(Eigen::MatrixXd candidates) : candidates_(std::move(candidates)) {
    if (candidates_.cols() == 0 || candidates_.rows() == 0)
      detail::fail("dpb::fixed_pool", "candidates is ", candidates_.rows(), "x", candidates_.cols(),
                   " but the pool must not be empty");
    detail::require_finite("dpb::fixed_pool", "candidates", candidates_);
  }

  Eigen::Index dim() const noexcept { return candidates_.rows(); }
  Eigen::Index size() const noexcept { return candidates_.cols(); }
  const Eigen::MatrixXd& candidates() const noexcept { return candidates_; }
  std::optional<trajectory_pair> pair(Eigen::Index) const noexcept { return std::nullopt; }
  void refresh() noexcept {}

 private:
  Eigen::MatrixXd candidates_;
};

}  // namespace dpb
