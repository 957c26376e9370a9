#pragma once
/// \file
/// The Bonferroni correction for a family of m tests.

#include <dpb/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace dpb::stats {

/// The Bonferroni-adjusted p-value min(1, m·p) of one of `family_size` = m tests; rejecting
/// where it is below α keeps the family-wise error rate at most α.
/// Requires p in [0, 1] and m ≥ 1.
///
///     double p = dpb::stats::welch_t_test(dpb_regret, greedy_regret).p;
///     bool significant = dpb::stats::bonferroni(p, /*family_size=*/6) < 0.05;   // DPB against 6 baselines
inline double bonferroni(double p, std::size_t family_size) {
  if (!(p >= 0.0 && p <= 1.0)) dpb::detail::fail("dpb::stats::bonferroni", "p = ", p, " must be in [0, 1]");
  if (family_size < 1) dpb::detail::fail("dpb::stats::bonferroni", "family_size = 0 must be >= 1");
  return std::min(1.0, p * static_cast<double>(family_size));
}

}  // namespace dpb::stats
