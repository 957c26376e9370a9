#pragma once
/// \file
/// Ranking helpers shared by the batch rules: the n best scores with a deterministic tie-break.

#include <dpb/core/detail/rank_order.hpp>
#include <dpb/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <vector>

namespace dpb::detail {

/// The indices of the `n` largest entries of `score`, best first; equal scores go to the lower
/// index. Requires 0 ≤ n ≤ score.size() and no NaN in `score`.
inline std::vector<Eigen::Index> top_indices(const Eigen::Ref<const Eigen::VectorXd>& score, Eigen::Index n) {
  std::vector<Eigen::Index> idx(static_cast<std::size_t>(score.size()));
  for (Eigen::Index i = 0; i < score.size(); ++i) idx[static_cast<std::size_t>(i)] = i;
  const auto better = [&](Eigen::Index l, Eigen::Index r) { return ranks_before(score(l), l, score(r), r); };
  std::partial_sort(idx.begin(), idx.begin() + n, idx.end(), better);
  idx.resize(static_cast<std::size_t>(n));
  return idx;
}

/// The checks every batch rule runs on its input: one score per candidate, none NaN, and
/// 1 ≤ b ≤ C.
inline void check_batch_input(std::string_view who, const Eigen::MatrixXd& x, const Eigen::VectorXd& score,
                              Eigen::Index b) {
  if (score.size() != x.cols())
    fail(who, "score has ", score.size(), " entries but there are ", x.cols(), " candidates");
  if (b < 1 || b > x.cols()) fail(who, "b = ", b, " must be in [1, C = ", x.cols(), "]");
  for (Eigen::Index j = 0; j < score.size(); ++j)
    if (std::isnan(score(j))) fail(who, "score(", j, ") is NaN");
}

}  // namespace dpb::detail
