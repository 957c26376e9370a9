#include <dpb/baselines/clipped_exponential_likelihood.hpp>
#include <dpb/baselines/detail/likelihood_kernel.hpp>
#include <dpb/baselines/logistic_likelihood.hpp>
#include <dpb/baselines/preference_likelihood.hpp>

#include <catch2/catch.hpp>

#include "../avx2_twin.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <utility>

static_assert(dpb::preference_likelihood<dpb::logistic_likelihood>);
static_assert(dpb::preference_likelihood<dpb::clipped_exponential_likelihood>);
static_assert(!dpb::preference_likelihood<int>);

TEST_CASE("logistic likelihood: log sigma(z) by hand and in the tails", "[baselines][likelihood]") {
  // σ(ln 3) = 3/4, σ(−ln 3) = 1/4, σ(0) = 1/2.
  CHECK(dpb::logistic_likelihood::log_prob(std::log(3.0)) == Approx(std::log(0.75)).epsilon(1e-15));
  CHECK(dpb::logistic_likelihood::log_prob(-std::log(3.0)) == Approx(std::log(0.25)).epsilon(1e-15));
  CHECK(dpb::logistic_likelihood::log_prob(0.0) == Approx(-std::log(2.0)).epsilon(1e-15));
  // Far tails: log σ(−800) = −800 − log(1 + e^{−800}) = −800; log σ(40) = −log(1 + e^{−40}) ≈ −e^{−40}.
  CHECK(dpb::logistic_likelihood::log_prob(-800.0) == -800.0);
  CHECK(dpb::logistic_likelihood::log_prob(40.0) == Approx(-std::exp(-40.0)).epsilon(1e-12));
  CHECK(std::isfinite(dpb::logistic_likelihood::log_prob(-1e300)));
}

TEST_CASE("logistic likelihood: the vectorised sums equal the sum of log_prob", "[baselines][likelihood]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal(0.0, 5.0);
  for (Eigen::Index n : {1, 7, 511, 512, 513, 1500}) {  // across the 512-term chunks of the product
    Eigen::ArrayXd z(n), w(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      z(i) = normal(rng);
      w(i) = std::pow(0.99, double(n - 1 - i));
    }
    z(0) = -700.0;  // one extreme margin: e^{−|z|} underflows to ~0
    double plain = 0.0, weighted = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      plain += dpb::logistic_likelihood::log_prob(z(i));
      weighted += w(i) * dpb::logistic_likelihood::log_prob(z(i));
    }
    CAPTURE(n);
    CHECK(dpb::logistic_likelihood::sum_log_prob(z) == Approx(plain).epsilon(1e-13).margin(1e-12));
    CHECK(dpb::logistic_likelihood::sum_log_prob(z, w) == Approx(weighted).epsilon(1e-13).margin(1e-12));
  }
}

TEST_CASE("clipped exponential likelihood: min(0, z) and its sums", "[baselines][likelihood]") {
  CHECK(dpb::clipped_exponential_likelihood::log_prob(2.5) == 0.0);
  CHECK(dpb::clipped_exponential_likelihood::log_prob(0.0) == 0.0);
  CHECK(dpb::clipped_exponential_likelihood::log_prob(-1.25) == -1.25);
  Eigen::ArrayXd z(4), w(4);
  z << 1.0, -2.0, 0.5, -0.25;
  w << 1.0, 0.5, 0.25, 2.0;
  // Σ min(0, z) = −2 − 0.25; weighted: 0.5·(−2) + 2·(−0.25) = −1.5.
  CHECK(dpb::clipped_exponential_likelihood::sum_log_prob(z) == -2.25);
  CHECK(dpb::clipped_exponential_likelihood::sum_log_prob(z, w) == -1.5);
}

namespace {

/// Σ_s log_prob(ψ_sᵀw) term by term in long double: the reference of the packet kernels.
template <class Likelihood>
long double reference_sum(const Eigen::MatrixXd& psi, const Eigen::VectorXd& w) {
  long double total = 0.0L;
  for (Eigen::Index s = 0; s < psi.cols(); ++s) total += Likelihood::log_prob(psi.col(s).dot(w));
  return total;
}

}  // namespace

TEST_CASE("likelihood kernel: tiled sums equal the sum of log_prob, ragged tiles and long chains of products",
          "[baselines][likelihood]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  // n = 1 … 7 (one ragged tile), 390 (the published run), 4096 + 13 (more than one chunk of 512
  // tiles per lane), d = 1, 4, 9.
  for (const auto& [d, n] : {std::pair{4, 1}, std::pair{4, 7}, std::pair{1, 390}, std::pair{4, 390},
                             std::pair{9, 33}, std::pair{4, 4109}}) {
    Eigen::MatrixXd psi(d, n);
    for (auto& v : psi.reshaped()) v = 2.0 * normal(rng);
    Eigen::VectorXd w(d);
    for (auto& v : w) v = normal(rng);
    w /= 1.5 * w.norm();
    if (n > 7) psi.col(3) = (1e3 / w.squaredNorm()) * w;  // margin 1000, beyond the exp cutoff
    dpb::detail::answer_tiles tiles;
    tiles.assign(psi);
    CAPTURE(d, n);
    const double clipped = dpb::detail::sum_log_likelihood<dpb::detail::margin_term::clipped>(tiles, w.data());
    const double logistic = dpb::detail::sum_log_likelihood<dpb::detail::margin_term::logistic>(tiles, w.data());
    const long double clipped_ref = reference_sum<dpb::clipped_exponential_likelihood>(psi, w);
    const long double logistic_ref = reference_sum<dpb::logistic_likelihood>(psi, w);
    CHECK(std::abs(clipped - clipped_ref) <= 1e-13L * (1.0L + std::abs(clipped_ref)));
    CHECK(std::abs(logistic - logistic_ref) <= 1e-13L * (1.0L + std::abs(logistic_ref)));
    // The margins' sums as the generic path forms them agree too.
    const Eigen::ArrayXd z = (psi.transpose() * w).array();
    CHECK(clipped == Approx(dpb::clipped_exponential_likelihood::sum_log_prob(z)).epsilon(1e-13).margin(1e-13));
    CHECK(logistic == Approx(dpb::logistic_likelihood::sum_log_prob(z)).epsilon(1e-13).margin(1e-13));
  }
}

TEST_CASE("likelihood kernel: a NaN answer gives a NaN sum", "[baselines][likelihood]") {
  Eigen::MatrixXd psi = Eigen::MatrixXd::Ones(4, 19);
  psi(2, 17) = std::numeric_limits<double>::quiet_NaN();  // in the ragged last tile
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(4, 0.25);
  dpb::detail::answer_tiles tiles;
  tiles.assign(psi);
  CHECK(std::isnan(dpb::detail::sum_log_likelihood<dpb::detail::margin_term::clipped>(tiles, w.data())));
  CHECK(std::isnan(dpb::detail::sum_log_likelihood<dpb::detail::margin_term::logistic>(tiles, w.data())));
}

TEST_CASE("likelihood kernel: the AVX2 twin's sums are bit-identical to the portable kernel's",
          "[baselines][likelihood][dispatch]") {
#ifdef DPB_AVX2_DISPATCH
  if (!dpb::test::avx2_twins_run()) return;
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  for (const auto& [d, n] : {std::pair{4, 390}, std::pair{1, 5}, std::pair{7, 4200}}) {
    Eigen::MatrixXd psi(d, n);
    for (auto& v : psi.reshaped()) v = 3.0 * normal(rng);
    psi.col(0).setConstant(1000.0);  // under trial 0's w = (1, …, 1)/√d a margin of 1000√d, beyond the exp cutoff
    dpb::detail::answer_tiles tiles;
    tiles.assign(psi);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd w(d);
      for (auto& v : w) v = normal(rng);
      if (trial == 0) w.setConstant(1.0 / std::sqrt(double(d)));
      CAPTURE(d, n, trial);
      using dpb::detail::margin_term;
      const double c0 = dpb::detail::sum_log_likelihood_portable<margin_term::clipped>(tiles, w.data());
      const double c1 = dpb::detail::sum_log_likelihood_avx2<margin_term::clipped>(tiles, w.data());
      const double l0 = dpb::detail::sum_log_likelihood_portable<margin_term::logistic>(tiles, w.data());
      const double l1 = dpb::detail::sum_log_likelihood_avx2<margin_term::logistic>(tiles, w.data());
      CHECK(std::memcmp(&c0, &c1, sizeof c0) == 0);
      CHECK(std::memcmp(&l0, &l1, sizeof l0) == 0);
    }
  }
#else
  dpb::test::no_avx2_dispatch();
#endif
}
