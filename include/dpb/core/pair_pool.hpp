#pragma once
/// \file
/// `dpb::pair_pool`: candidates X = Φ(ξ_a) − Φ(ξ_b) built from a trajectory set and index pairs.

#include <dpb/core/error.hpp>
#include <dpb/core/query.hpp>

#include <Eigen/Core>

#include <optional>
#include <utility>
#include <vector>

namespace dpb {

namespace detail {

inline void check_features(std::string_view who, const Eigen::MatrixXd& features) {
  if (features.rows() == 0 || features.cols() < 2)
    fail(who, "features is ", features.rows(), "x", features.cols(),
         " but needs d >= 1 rows and at least 2 trajectories (columns)");
  require_finite(who, "features", features);
}

inline void check_pair(std::string_view who, const trajectory_pair& p, Eigen::Index j, Eigen::Index n) {
  if (p.a < 0 || p.a >= n || p.b < 0 || p.b >= n)
    fail(who, "pair ", j, " = (", p.a, ", ", p.b, ") must index trajectories in [0, ", n, ")");
  if (p.a == p.b) fail(who, "pair ", j, " = (", p.a, ", ", p.b, ") compares a trajectory with itself");
}

}  // namespace detail

/// A `query_pool` over a trajectory set: Φ is d×N (one trajectory's features per column) and
/// candidate j is X_j = Φ_{a_j} − Φ_{b_j}, eq. (3). Keeps the pairs so a learner can say which
/// two trajectories to demonstrate, and keeps Φ for simple regret and Max Regret.
///
///     // phi: Φ, d×N, one trajectory per column
///     dpb::pair_pool pool(phi, {{0, 1}, {0, 2}, {1, 2}});       // X_0 = Φ_0 − Φ_1, X_1 = Φ_0 − Φ_2, ...
///     dpb::discounted_bandit bandit(dpb::pair_pool::halves(phi));   // the paper's pools: i against i + N/2
///     std::optional<dpb::trajectory_pair> shown = bandit.ask(10).front().pair;   // the two to demonstrate
class pair_pool {
 public:
  pair_pool(Eigen::MatrixXd features, std::vector<trajectory_pair> pairs)
      : features_(std::move(features)), pairs_(std::move(pairs)) {
    detail::check_features("dpb::pair_pool", features_);
    if (pairs_.empty()) detail::fail("dpb::pair_pool", "pairs is empty but the pool must not be empty");
    candidates_.resize(features_.rows(), static_cast<Eigen::Index>(pairs_.size()));
    for (Eigen::Index j = 0; j < candidates_.cols(); ++j) {
      const auto& p = pairs_[static_cast<std::size_t>(j)];
      detail::check_pair("dpb::pair_pool", p, j, features_.cols());
      candidates_.col(j) = features_.col(p.a) - features_.col(p.b);
    }
  }

  /// The paper's pools: N trajectories (N even), pair i is trajectory i against i + N/2.
  static pair_pool halves(Eigen::MatrixXd features) {
    const Eigen::Index n = features.cols();
    if (n < 2 || n % 2 != 0)
      detail::fail("dpb::pair_pool::halves", "features has ", n, " columns but needs an even number >= 2");
    std::vector<trajectory_pair> pairs;
    pairs.reserve(static_cast<std::size_t>(n / 2));
    for (Eigen::Index i = 0; i < n / 2; ++i) pairs.push_back({i, i + n / 2});
    return pair_pool(std::move(features), std::move(pairs));
  }

  Eigen::Index dim() const noexcept { return candidates_.rows(); }
  Eigen::Index size() const noexcept { return candidates_.cols(); }
  const Eigen::MatrixXd& candidates() const noexcept { return candidates_; }
  std::optional<trajectory_pair> pair(Eigen::Index j) const { return pairs_.at(static_cast<std::size_t>(j)); }
  void refresh() noexcept {}

  /// Φ, d×N: the trajectory set behind the pool.
  const Eigen::MatrixXd& features() const noexcept { return features_; }
  const std::vector<trajectory_pair>& pairs() const noexcept { return pairs_; }

 private:
  Eigen::MatrixXd features_;
  std::vector<trajectory_pair> pairs_;
  Eigen::MatrixXd candidates_;
};

}  // namespace dpb
