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
///
///     std::mt19937_64 rng{7};
///     std::vector<Eigen::Index> best = dpb::top_b{}.select(x, score, /*b=*/10, rng);   // x: d×C, score: C
///     dpb::bayesian_learner<dpb::volume_removal, dpb::top_b> learner(dpb::pair_pool::halves(phi), /*seed=*/7);
struct top_b {
  std::vector<Eigen::Index> select(const Eigen::MatrixXd& x, const Eigen::VectorXd& score, Eigen::Index b,
                                   std::mt19937_64& /*rng*/) const {
    detail::check_batch_input("dpb::top_b::select", x, score, b);
    return detail::top_indices(score, b);
  }
};

}  // namespace dpb
