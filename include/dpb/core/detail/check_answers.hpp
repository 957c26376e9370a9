#pragma once
/// \file
/// The checks every learner's `tell` runs on a batch of answers before changing anything.

#include <dpb/core/error.hpp>
#include <dpb/core/query.hpp>

#include <Eigen/Core>

#include <limits>
#include <span>
#include <string_view>

namespace dpb::detail {

/// How far beyond the scale of its pool a query may lie: a learner refuses ‖X‖ above
/// `query_norm_factor` times its scale (max(D, √λ) for DPB, the largest ‖X‖ of the pool for the
/// baselines). Within it V_t's condition number stays below ~10⁶·W/λ·max(D², λ) and every margin
/// Xᵀθ finite, so no accepted answer can make a later call fail; beyond it an answer is almost
/// surely a unit or scaling mistake.
inline constexpr double query_norm_factor = 1e3;

/// Rejects a batch whose sizes differ, that is empty, has a label outside {0, 1}, or a query
/// vector of the wrong dimension, with a non-finite entry or with ‖X‖ > `max_norm`, naming the
/// offending entry.
inline void check_answers(std::string_view where, std::span<const query> queries, std::span<const int> labels,
                          Eigen::Index d, double max_norm = std::numeric_limits<double>::infinity()) {
  if (queries.size() != labels.size())
    fail(where, "labels has ", labels.size(), " entries but queries has ", queries.size());
  if (queries.empty()) fail(where, "queries is empty");
  for (std::size_t i = 0; i < queries.size(); ++i) {
    if (labels[i] != 0 && labels[i] != 1) fail(where, "labels[", i, "] = ", labels[i], " must be 0 or 1");
    if (queries[i].x.size() != d) fail(where, "queries[", i, "].x has ", queries[i].x.size(), " entries but d = ", d);
    if (!queries[i].x.allFinite()) fail(where, "queries[", i, "].x has a non-finite entry");
    if (const double n = queries[i].x.norm(); !(n <= max_norm))
      fail(where, "queries[", i, "].x has norm ", n, ", beyond ", max_norm, " (", query_norm_factor,
           " times the scale of the pool): refused so that V_t and eq. (5) stay well conditioned");
  }
}

}  // namespace dpb::detail
