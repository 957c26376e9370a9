#include <dpb/core/link.hpp>

#include <boost/math/distributions/normal.hpp>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

// References in long double, written from the definitions (not from the code under test).
namespace {
long double ref_mean(long double x) { return 1.0L / (1.0L + std::exp(-x)); }
long double ref_potential(long double x) {  // ln(1 + eˣ); long double's range covers |x| ≤ 800
  return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
}
double rel(double got, long double want) {
  return want == 0 ? std::abs(got) : double(std::abs((got - want) / want));
}
}  // namespace

TEST_CASE("logistic link: mu, slope and potential against long double references", "[core][link]") {
  for (double x = -800.0; x <= 800.0; x += 0.37) {
    CAPTURE(x);
    const long double e = std::exp(-std::abs((long double)x));
    const long double slope = e / ((1 + e) * (1 + e));
    // Relative accuracy where the double result is a normal number (e^{−700} ≈ 1e−304);
    // beyond, the value has underflowed and only an absolute bound makes sense.
    if (std::abs(x) <= 700) {
      CHECK(rel(dpb::logistic_link::mean(x), ref_mean(x)) <= 1e-14);
      CHECK(rel(dpb::logistic_link::slope(x), slope) <= 1e-13);
      CHECK(rel(dpb::logistic_link::potential(x), ref_potential(x)) <= 1e-14);
    } else {
      CHECK(std::abs(dpb::logistic_link::mean(x) - double(ref_mean(x))) <= 1e-300);
      CHECK(dpb::logistic_link::slope(x) <= 1e-300);
      CHECK(std::abs(dpb::logistic_link::potential(x) - double(ref_potential(x))) <= 1e-14 * std::max(1.0, x));
    }
    CHECK(std::isfinite(dpb::logistic_link::potential(x)));
    CHECK(std::isfinite(dpb::logistic_link::mean(x)));
  }
  CHECK(dpb::logistic_link::mean(800.0) == 1.0);
  CHECK(dpb::logistic_link::mean(-800.0) == Approx(0.0).margin(1e-300));
  CHECK(dpb::logistic_link::potential(800.0) == 800.0);
}

TEST_CASE("logistic link: symmetry, m' = mu and c_mu", "[core][link]") {
  for (double x = -30.0; x <= 30.0; x += 0.5) {
    CAPTURE(x);
    CHECK(dpb::logistic_link::mean(x) + dpb::logistic_link::mean(-x) == Approx(1.0).epsilon(1e-15));
    const double h = 1e-5;  // central difference: error O(h²) ≈ 1e-10
    const double derivative = (dpb::logistic_link::potential(x + h) - dpb::logistic_link::potential(x - h)) / (2 * h);
    CHECK(derivative == Approx(dpb::logistic_link::mean(x)).margin(1e-9));
  }
  // c_μ = inf over |x| ≤ 1.4 of μ̇ = μ̇(1.4) = σ(1.4)σ(−1.4); by hand e^{−1.4} = 0.2465970,
  // σ(1.4) = 1/1.2465970 = 0.8021839, and 0.8021839 · 0.1978161 = 0.1586850.
  CHECK(dpb::logistic_link::min_slope(1.4) == Approx(0.1586850).epsilon(1e-6));
  for (double r = 0.0; r <= 10.0; r += 0.25)
    for (double x = -r; x <= r; x += r / 16 + 1e-3) CHECK(dpb::logistic_link::slope(x) >= dpb::logistic_link::min_slope(r));
}

TEST_CASE("probit link: against Boost.Math's normal distribution", "[core][link]") {
  const boost::math::normal_distribution<double> normal;
  for (double x = -37.0; x <= 37.0; x += 0.13) {
    CAPTURE(x);
    // Φ and φ have relative condition number ≈ x² in x, so rounding x/√2 alone costs x²·ε.
    const double tolerance = 4e-16 * (1 + x * x);
    CHECK(rel(dpb::probit_link::mean(x), boost::math::cdf(normal, x)) <= tolerance);
    CHECK(rel(dpb::probit_link::slope(x), boost::math::pdf(normal, x)) <= tolerance);
  }
  // m(x) = ∫_{−∞}^x Φ: compare with m(x) = xΦ(x) + φ(x) in long double where it does not cancel,
  // and with m' = Φ everywhere (central differences).
  for (double x = -8.0; x <= 8.0; x += 0.25) {
    CAPTURE(x);
    const long double X = x;
    const long double Phi = 0.5L * std::erfc(-X / std::sqrt(2.0L));
    const long double phi = std::exp(-X * X / 2) / std::sqrt(2.0L * 3.14159265358979323846264338327950288L);
    CHECK(rel(dpb::probit_link::potential(x), X * Phi + phi) <= 1e-9);
    const double h = 1e-5;
    CHECK((dpb::probit_link::potential(x + h) - dpb::probit_link::potential(x - h)) / (2 * h) ==
          Approx(dpb::probit_link::mean(x)).margin(1e-8));
  }
  // Far tail: with Mills' ratio Φ(x)/φ(x) ~ 1/u − 1/u³ + 3/u⁵ − 15/u⁷ + 105/u⁹ (u = |x|),
  // m = φ − uΦ ~ φ/u² (1 − 3/u² + 15/u⁴ − 105/u⁶); the omitted term bounds the relative error.
  for (double x : {-10.0, -15.0, -25.0, -30.0}) {
    CAPTURE(x);
    const double approx = boost::math::pdf(normal, x) / (x * x) * (1 - 3 / (x * x) + 15 / (x * x * x * x));
    CHECK(rel(dpb::probit_link::potential(x), approx) <= 105 / std::pow(x, 6) + 1e-9);
    CHECK(dpb::probit_link::potential(x) > 0.0);
  }
  CHECK(dpb::probit_link::min_slope(2.0) == Approx(boost::math::pdf(normal, 2.0)));
}

TEST_CASE("logistic link: the batch mean and slope equal the scalar ones bit for bit", "[core][link][dispatch]") {
  // Runs whichever form this processor takes (the AVX2 twin where it has AVX2): each entry must
  // be the batch form's μ = (z ≥ 0 ? 1 : e)/(1 + e), μ̇ = e/((1 + e)(1 + e)) with e = e^{−|z|},
  // evaluated here one entry at a time.
  Eigen::ArrayXd z(23);
  for (Eigen::Index s = 0; s < z.size(); ++s) z(s) = (double(s) - 11.0) * 0.37;
  z(0) = 0.0;
  z(1) = -0.0;
  z(2) = 800.0;
  z(3) = -745.0;
  z(4) = std::numeric_limits<double>::quiet_NaN();
  Eigen::ArrayXd mean, slope;
  dpb::logistic_link::mean_and_slope(z, mean, slope);
  REQUIRE(mean.size() == z.size());
  REQUIRE(slope.size() == z.size());
  for (Eigen::Index s = 0; s < z.size(); ++s) {
    const double e = std::exp(-std::abs(z(s))), d = 1.0 + e;
    const double want_mean = (z(s) >= 0.0 ? 1.0 : e) / d, want_slope = e / (d * d);
    CAPTURE(s, z(s));
    if (std::isnan(z(s))) {
      CHECK(std::isnan(mean(s)));
      CHECK(std::isnan(slope(s)));
      continue;
    }
    CHECK(std::memcmp(&mean(s), &want_mean, sizeof(double)) == 0);
    CHECK(std::memcmp(&slope(s), &want_slope, sizeof(double)) == 0);
    CHECK(mean(s) == Approx(double(ref_mean(z(s)))).epsilon(1e-15));
  }
#ifdef DPB_AVX2_DISPATCH
  if (dpb::detail::use_avx2()) {
    Eigen::ArrayXd m2(z.size()), s2(z.size());
    for (Eigen::Index s = 0; s < z.size(); ++s) s2(s) = std::exp(-std::abs(z(s)));
    dpb::detail::logistic_finish_avx2(z.data(), z.size(), m2.data(), s2.data());
    const Eigen::ArrayXd e = (-z.abs()).unaryExpr([](double v) { return std::exp(v); });
    const Eigen::ArrayXd m1 = (z >= 0.0).select(1.0, e) / (1.0 + e), s1 = e / (1.0 + e).square();
    CHECK(std::memcmp(m1.data(), m2.data(), std::size_t(z.size()) * sizeof(double)) == 0);  // NaN in the same places
    CHECK(std::memcmp(s1.data(), s2.data(), std::size_t(z.size()) * sizeof(double)) == 0);
  }
#endif
}
