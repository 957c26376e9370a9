#pragma once
/// \file
/// `dpb::probit_link`: the Thurstone model, μ(x) = Φ(x), the standard normal CDF.

#include <boost/math/constants/constants.hpp>
#include <boost/math/special_functions/erf.hpp>

#include <cmath>

namespace dpb {

/// The probit (Thurstone) link: μ = Φ, μ̇ = φ, m(x) = ∫_{−∞}^x Φ = xΦ(x) + φ(x).
/// Φ uses Boost.Math's erfc, accurate in both tails. Models `link_function`.
///
///     double p = dpb::probit_link::mean(0.8);            // P(A ≻ B) = Φ(0.8) ≈ 0.79
///     dpb::preference_bandit<dpb::probit_link> bandit(dpb::pair_pool::halves(phi), dpb::geometric_discount{0.99});
struct probit_link {
  /// Φ(x) = erfc(−x/√2) / 2.
  static double mean(double x) { return 0.5 * boost::math::erfc(-x * boost::math::constants::one_div_root_two<double>()); }
  /// φ(x) = e^{−x²/2} / √(2π).
  static double slope(double x) noexcept {
    return std::exp(-0.5 * x * x) * boost::math::constants::one_div_root_two_pi<double>();
  }
  /// m(x) = xΦ(x) + φ(x) for x ≥ 0; for x < 0 the equivalent φ(x) − |x|Φ(x) written with the
  /// scaled complementary error function avoids subtracting two nearly equal terms.
  static double potential(double x) {
    if (x >= 0) return x * mean(x) + slope(x);
    // m(x) = φ(x) [1 − |x| Φ(x)/φ(x)], and Φ(x)/φ(x) = √(π/2) erfcx(|x|/√2).
    const double u = -x * boost::math::constants::one_div_root_two<double>();
    const double mills = std::sqrt(boost::math::constants::half_pi<double>()) * erfcx(u);
    return slope(x) * (1.0 - (-x) * mills);
  }
  /// inf_{|x| ≤ r} φ(x) = φ(r).
  static double min_slope(double r) noexcept { return slope(r); }

 private:
  /// e^{u²} erfc(u) for u ≥ 0, without overflow: direct for moderate u, a continued fraction beyond.
  static double erfcx(double u) {
    if (u < 25.0) return std::exp(u * u) * boost::math::erfc(u);
    // Laplace continued fraction: erfcx(u) = (1/√π) · 1/(u + (1/2)/(u + 1/(u + (3/2)/(u + ...)))).
    double f = u;
    for (int k = 40; k >= 1; --k) f = u + 0.5 * k / f;
    return boost::math::constants::one_div_root_pi<double>() / f;
  }
};

}  // namespace dpb
