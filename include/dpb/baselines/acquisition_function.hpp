#pragma once
/// \file
/// The `acquisition_function` concept and `dpb::scored_candidates`, what an acquisition returns.

#include <dpb/baselines/posterior_samples.hpp>
#include <dpb/core/concepts.hpp>
#include <dpb/core/query.hpp>

#include <Eigen/Core>

#include <concepts>
#include <optional>
#include <random>
#include <vector>

namespace dpb {

/// The candidates an acquisition scored, larger score = more wanted.
///
/// Either the pool's own candidates (`x` empty; then `score` has one entry per pool column) or a
/// candidate set the acquisition built itself (Max Regret's pairs of optimal trajectories): `x`
/// d×C, with `index[j]` the pool column behind candidate j or `query::off_pool`, and `pair[j]`
/// the trajectories to show.
///
///     // in an acquisition's score(pool, post, b, rng): one score per pool column, x left empty
///     dpb::scored_candidates out;
///     out.score = (pool.candidates().transpose() * post.w.col(0)).cwiseAbs();   // |ψᵀw_0|
///     return out;                                                              // out.from_pool() is true
struct scored_candidates {
  Eigen::VectorXd score;
  Eigen::MatrixXd x;
  std::vector<Eigen::Index> index;
  std::vector<std::optional<trajectory_pair>> pair;

  /// True when the scores refer to the pool's candidates.
  bool from_pool() const noexcept { return x.cols() == 0; }
};

/// Scores candidate queries given posterior samples of w.
/// Requires: `score(pool, posterior, b, rng)` returns `scored_candidates` with no NaN score and at
/// least b candidates (b ≤ K is guaranteed by the caller), using no randomness but `rng`.
/// Scores of the pool's candidates must not depend on the candidates' order other than through
/// their values. A batch rule then picks b of them.
/// Models: volume_removal, mutual_information, max_regret (for a `trajectory_pool`),
/// random_acquisition, thompson_sampling.
template <class A, class Pool>
concept acquisition_function =
    query_pool<Pool> &&
    requires(A& a, const Pool& pool, const posterior_samples& post, Eigen::Index b, std::mt19937_64& rng) {
      { a.score(pool, post, b, rng) } -> std::same_as<scored_candidates>;
    };

}  // namespace dpb
