#pragma once
/// \file
/// `dpb::top_b`: the b best-scored candidates.

#include <dpb/baselines/detail/ranking.hpp>

#include <Eigen/Core>

#include <random>
#include <vector>

namespace dpb {

/// The b candidates of largest score, best first; equal scores go to the lower index
/// (`detail::ranks_before`, the order DPB's own bounded heap of eq. (4) scores keeps too). The
/// batch rule of the Greedy, Information, Max Regret and Random baselines.
/// Models `batch_rule`.
struct top_b {
  std::vector<Eigen::Index> select(const Eigen::MatrixXd& x, const Eigen::VectorXd& score, Eigen::Index b,
                                   std::mt19937_64& /*rng*/) const {
    detail::check_batch_input("dpb::top_b::select", x, score, b);
    return detail::top_indices(score, b);
  }
};

}  // namespace dpb
