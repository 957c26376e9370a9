#pragma once
/// \file
/// Welch's two-sample t-test and the paired t-test, two-sided, on `boost::math::students_t`
/// (Boost 1.74 has neither test ready-made).

#include <dpb/core/error.hpp>
#include <dpb/stats/descriptive.hpp>

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace dpb::stats {

/// The outcome of a t-test: the statistic t, its degrees of freedom and the two-sided p-value
/// P(|T_df| ≥ |t|).
///
///     dpb::stats::t_test_result r = dpb::stats::welch_t_test(dpb_regret, greedy_regret);
///     std::printf("t(%.1f) = %.2f, p = %.3g\n", r.df, r.t, r.p);
struct t_test_result {
  double t = 0.0;
  double df = 0.0;
  double p = 1.0;
};

namespace detail {

/// Two-sided p-value of t for `df` degrees of freedom. A zero standard error is handled by the
/// caller passing t = 0 (no difference: p = 1) or t = ±∞ (a difference without spread: p = 0).
inline double two_sided_p(double t, double df) {
  if (t == 0.0) return 1.0;
  if (std::isinf(t)) return 0.0;
  const boost::math::students_t dist(df);
  return std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(dist, std::fabs(t))));
}

/// t = difference / standard error, with the degenerate zero-error cases made explicit.
inline double t_statistic(double difference, double standard_error) {
  if (standard_error > 0.0) return difference / standard_error;
  if (difference == 0.0) return 0.0;
  return std::copysign(std::numeric_limits<double>::infinity(), difference);
}

}  // namespace detail

/// Welch's unequal-variance two-sample t-test of H₀: E[a] = E[b]:
/// t = (ā − b̄) / √(s_a²/n_a + s_b²/n_b), degrees of freedom by Welch–Satterthwaite,
/// ν = (s_a²/n_a + s_b²/n_b)² / ((s_a²/n_a)²/(n_a − 1) + (s_b²/n_b)²/(n_b − 1)).
/// Requires n_a, n_b ≥ 2 and finite values. When both samples are constant, ν is taken as
/// n_a + n_b − 2 and p is 1 for equal means, 0 otherwise.
///
///     std::vector<double> dpb_regret{0.12, 0.08, 0.15, 0.11}, greedy_regret{0.21, 0.17, 0.25};
///     dpb::stats::t_test_result r = dpb::stats::welch_t_test(dpb_regret, greedy_regret);
///     bool differs = r.p < 0.05;
inline t_test_result welch_t_test(std::span<const double> a, std::span<const double> b) {
  if (a.size() < 2 || b.size() < 2)
    dpb::detail::fail("dpb::stats::welch_t_test", "samples have ", a.size(), " and ", b.size(),
                      " values but each needs at least 2");
  const double va = sample_variance(a) / static_cast<double>(a.size());
  const double vb = sample_variance(b) / static_cast<double>(b.size());
  const double se2 = va + vb;
  t_test_result r;
  r.t = detail::t_statistic(mean(a) - mean(b), std::sqrt(se2));
  r.df = se2 > 0.0 ? se2 * se2 /
                         (va * va / static_cast<double>(a.size() - 1) + vb * vb / static_cast<double>(b.size() - 1))
                   : static_cast<double>(a.size() + b.size() - 2);
  r.p = detail::two_sided_p(r.t, r.df);
  return r;
}

/// The paired t-test of H₀: E[a − b] = 0 on the differences d_i = a_i − b_i:
/// t = d̄ / (s_d / √n), n − 1 degrees of freedom. Requires equal sizes n ≥ 2 and finite values.
/// Constant differences give p = 1 when they are zero and p = 0 otherwise.
///
///     // dpb_regret[i], greedy_regret[i]: both learners on seed i (the same person and pool)
///     dpb::stats::t_test_result r = dpb::stats::paired_t_test(dpb_regret, greedy_regret);
///     bool dpb_lower = r.t < 0 && r.p < 0.05;
inline t_test_result paired_t_test(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size())
    dpb::detail::fail("dpb::stats::paired_t_test", "samples have ", a.size(), " and ", b.size(),
                      " values but a paired test needs equal sizes");
  if (a.size() < 2)
    dpb::detail::fail("dpb::stats::paired_t_test", "samples have ", a.size(), " values but need at least 2");
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const double n = static_cast<double>(d.size());
  t_test_result r;
  r.t = detail::t_statistic(mean(d), std::sqrt(sample_variance(d) / n));
  r.df = n - 1.0;
  r.p = detail::two_sided_p(r.t, r.df);
  return r;
}

}  // namespace dpb::stats
