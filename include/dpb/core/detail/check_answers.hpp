#pragma once
/// \file
/// The checks every learner's `tell` runs on a batch of answers before changing anything.

#include <dpb/core/error.hpp>
#include <dpb/core/query.hpp>

#include <Eigen/Core>

#include <span>
#include <string_view>

namespace dpb::detail {

/// Rejects a batch whose sizes differ, that is empty, has a label outside {0, 1}, or a query
/// vector of the wrong dimension or with a non-finite entry, naming the offending entry.
inline void check_answers(std::string_view where, std::span<const query> queries, std::span<const int> labels,
                          Eigen::Index d) {
  if (queries.size() != labels.size())
    fail(where, "labels has ", labels.size(), " entries but queries has ", queries.size());
  if (queries.empty()) fail(where, "queries is empty");
  for (std::size_t i = 0; i < queries.size(); ++i) {
    if (labels[i] != 0 && labels[i] != 1) fail(where, "labels[", i, "] = ", labels[i], " must be 0 or 1");
    if (queries[i].x.size() != d) fail(where, "queries[", i, "].x has ", queries[i].x.size(), " entries but d = ", d);
    if (!queries[i].x.allFinite()) fail(where, "queries[", i, "].x has a non-finite entry");
  }
}

}  // namespace dpb::detail
