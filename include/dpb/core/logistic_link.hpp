#pragma once
/// \file
/// `dpb::logistic_link`: the paper's link, μ(x) = 1 / (1 + e^{−x}), eq. (3).

#include <dpb/detail/avx2.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <utility>

namespace dpb {

#ifdef DPB_AVX2_DISPATCH
namespace detail {
/// `logistic_link`'s batch `mean_and_slope` after its exponentials (e = e^{−|z|} in `slope`), four
/// entries at a time: mean = (z ≥ 0 ? 1 : e) / (1 + e), slope = e / ((1 + e)(1 + e)), the
/// operations of the portable expressions, so the same bits.
__attribute__((target("avx2"))) inline void logistic_finish_avx2(const double* z, Eigen::Index n, double* mean,
                                                                 double* slope) {
  Eigen::Index s = 0;
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  for (; s + 4 <= n; s += 4) {
    const __m256d e = _mm256_loadu_pd(slope + s), d = _mm256_add_pd(one, e);
    const __m256d top = _mm256_blendv_pd(e, one, _mm256_cmp_pd(_mm256_loadu_pd(z + s), zero, _CMP_GE_OQ));
    _mm256_storeu_pd(mean + s, _mm256_div_pd(top, d));
    _mm256_storeu_pd(slope + s, _mm256_div_pd(e, _mm256_mul_pd(d, d)));
  }
  for (; s < n; ++s) {
    const double e = slope[s], d = 1.0 + e;
    mean[s] = (z[s] >= 0.0 ? 1.0 : e) / d;
    slope[s] = e / (d * d);
  }
}
}  // namespace detail
#endif

/// The logistic (Bradley–Terry) link of eq. (3). Every function is evaluated in a form that
/// neither overflows nor loses the small tail: μ via e^{−|x|}, m(x) = ln(1 + eˣ) via log1p.
/// Models `link_function`.
///
///     double p = dpb::logistic_link::mean(0.8);          // P(A ≻ B) for Xᵀθ = 0.8: ≈ 0.69
///     double c_mu = dpb::logistic_link::min_slope(1.4);  // c_μ for S·D = 1.4: ≈ 0.16
///     dpb::preference_bandit<dpb::logistic_link> bandit(dpb::pair_pool::halves(phi));   // the default link
struct logistic_link {
  /// μ(x) = 1 / (1 + e^{−x}).
  static double mean(double x) noexcept {
    const double e = std::exp(-std::abs(x));
    return x >= 0 ? 1.0 / (1.0 + e) : e / (1.0 + e);
  }
  /// μ̇(x) = μ(x) μ(−x) = e^{−|x|} / (1 + e^{−|x|})².
  static double slope(double x) noexcept {
    const double e = std::exp(-std::abs(x));
    return e / ((1.0 + e) * (1.0 + e));
  }
  /// (μ(x), μ̇(x)) from one exponential.
  static std::pair<double, double> mean_and_slope(double x) noexcept {
    const double e = std::exp(-std::abs(x)), inv = 1.0 / (1.0 + e);
    return {x >= 0 ? inv : e * inv, e * inv * inv};
  }
  /// m(x) = ln(1 + eˣ) = max(x, 0) + log1p(e^{−|x|}), the potential of eq. (5).
  static double potential(double x) noexcept { return std::max(x, 0.0) + std::log1p(std::exp(-std::abs(x))); }

  /// μ and μ̇ of every entry of z at once, in the same stable form: what the estimator of
  /// eq. (5) evaluates at every observation in each Newton step. No allocation once `mean`
  /// and `slope` have the size of z.
  template <class Derived>
  static void mean_and_slope(const Eigen::ArrayBase<Derived>& z, Eigen::ArrayXd& mean, Eigen::ArrayXd& slope) {
    slope.resize(z.size());
    for (Eigen::Index s = 0; s < z.size(); ++s) slope(s) = std::exp(-std::abs(z(s)));  // e^{−|z|}
#ifdef DPB_AVX2_DISPATCH
    if constexpr (requires { z.derived().data(); z.derived().innerStride(); }) {
      if (z.derived().innerStride() == 1 && detail::use_avx2()) {
        mean.resize(z.size());
        return detail::logistic_finish_avx2(z.derived().data(), z.size(), mean.data(), slope.data());
      }
    }
#endif
    mean = (z >= 0.0).select(1.0, slope) / (1.0 + slope);
    slope /= (1.0 + slope).square();
  }
  /// m of every entry of z at once, vectorised.
  template <class Derived>
  static Eigen::ArrayXd potential(const Eigen::ArrayBase<Derived>& z) {
    return z.max(0.0) + (-z.abs()).exp().log1p();
  }
  /// inf_{|x| ≤ r} μ̇(x) = μ̇(r): c_μ of Definition 1 with r = S·D.
  static double min_slope(double r) noexcept { return slope(r); }
};

}  // namespace dpb
