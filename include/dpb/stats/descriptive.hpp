#pragma once
/// \file
/// Sample mean and sample standard deviation, as the summaries and the t-tests use them.

#include <dpb/core/error.hpp>

#include <cmath>
#include <cstddef>
#include <span>

namespace dpb::stats {

/// The arithmetic mean of `x`. Requires at least one value; NaN or ±∞ are rejected.
///
///     std::vector<double> regret{0.12, 0.08, 0.15, 0.11};   // one simple regret per seed
///     double m = dpb::stats::mean(regret), s = dpb::stats::sample_std(regret);
inline double mean(std::span<const double> x) {
  if (x.empty()) dpb::detail::fail("dpb::stats::mean", "x is empty but needs at least 1 value");
  double sum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) dpb::detail::fail("dpb::stats::mean", "x[", i, "] = ", x[i], " must be finite");
    sum += x[i];
  }
  return sum / static_cast<double>(x.size());
}

/// The sample variance Σ(x − x̄)² / (n − 1) (two-pass, so it is exact for constant data).
/// Requires at least two finite values.
inline double sample_variance(std::span<const double> x) {
  if (x.size() < 2) dpb::detail::fail("dpb::stats::sample_variance", "x has ", x.size(), " values but needs at least 2");
  const double m = mean(x);
  double ss = 0.0;
  for (double v : x) ss += (v - m) * (v - m);
  return ss / static_cast<double>(x.size() - 1);
}

/// The sample standard deviation √(sample_variance(x)) (divisor n − 1). Requires n ≥ 2.
inline double sample_std(std::span<const double> x) { return std::sqrt(sample_variance(x)); }

}  // namespace dpb::stats
