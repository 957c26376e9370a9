#pragma once
/// \file
/// `dpb::resampled_pool`: K fresh random trajectory pairs every round.

#include <dpb/core/pair_pool.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <random>
#include <utility>
#include <vector>

namespace dpb {

/// A `query_pool` that draws K pairs (a ≠ b, uniform) from the trajectory set Φ at construction
/// and again at every `refresh()`, from its own seeded generator, so a run is reproducible.
class resampled_pool {
 public:
  resampled_pool(Eigen::MatrixXd features, Eigen::Index k, std::uint64_t seed)
      : features_(std::move(features)), rng_(seed) {
    detail::check_features("dpb::resampled_pool", features_);
    if (k < 1) detail::fail("dpb::resampled_pool", "k = ", k, " must be >= 1");
    pairs_.resize(static_cast<std::size_t>(k));
    candidates_.resize(features_.rows(), k);
    refresh();
  }

  Eigen::Index dim() const noexcept { return candidates_.rows(); }
  Eigen::Index size() const noexcept { return candidates_.cols(); }
  const Eigen::MatrixXd& candidates() const noexcept { return candidates_; }
  std::optional<trajectory_pair> pair(Eigen::Index j) const { return pairs_.at(static_cast<std::size_t>(j)); }
  const Eigen::MatrixXd& features() const noexcept { return features_; }

  /// Draws a new set of K pairs.
  void refresh() {
    const Eigen::Index n = features_.cols();
    std::uniform_int_distribution<Eigen::Index> first(0, n - 1), second(0, n - 2);
    for (Eigen::Index j = 0; j < candidates_.cols(); ++j) {
      const Eigen::Index a = first(rng_);
      Eigen::Index b = second(rng_);
      if (b >= a) ++b;  // uniform over the n − 1 trajectories other than a
      pairs_[static_cast<std::size_t>(j)] = {a, b};
      candidates_.col(j) = features_.col(a) - features_.col(b);
    }
  }

  /// The generator's state and the current pairs, so a saved learner resumes bit-identically.
  void save_state(std::ostream& out) const {
    out << rng_ << '\n' << pairs_.size();
    for (const auto& p : pairs_) out << ' ' << p.a << ' ' << p.b;
    out << '\n';
  }
  void load_state(std::istream& in) {
    std::mt19937_64 rng;
    std::size_t k = 0;
    if (!(in >> rng >> k) || k != pairs_.size())
      throw format_error("dpb::resampled_pool::load_state: generator state or pair count is corrupt");
    std::vector<trajectory_pair> pairs(k);
    for (auto& p : pairs) {
      if (!(in >> p.a >> p.b)) throw format_error("dpb::resampled_pool::load_state: truncated pair list");
      if (p.a < 0 || p.b < 0 || p.a >= features_.cols() || p.b >= features_.cols() || p.a == p.b)
        throw format_error(detail::message("dpb::resampled_pool::load_state", "pair (", p.a, ", ", p.b,
                                           ") is not two distinct trajectories of [0, ", features_.cols(), ")"));
    }
    rng_ = rng;
    pairs_ = std::move(pairs);
    for (Eigen::Index j = 0; j < candidates_.cols(); ++j) {
      const auto& p = pairs_[static_cast<std::size_t>(j)];
      candidates_.col(j) = features_.col(p.a) - features_.col(p.b);
    }
  }

 private:
  Eigen::MatrixXd features_;
  std::mt19937_64 rng_;
  std::vector<trajectory_pair> pairs_;
  Eigen::MatrixXd candidates_;
};

}  // namespace dpb
