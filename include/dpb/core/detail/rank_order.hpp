#pragma once
/// \file
/// The tie rule that every ranking in dpb follows.

#include <Eigen/Core>

namespace dpb::detail {

/// The strict order of every ranking in dpb: the higher score first, equal scores to the lower index.
constexpr bool ranks_before(double score_l, Eigen::Index index_l, double score_r, Eigen::Index index_r) noexcept {
  return score_l > score_r || (score_l == score_r && index_l < index_r);
}

}  // namespace dpb::detail
