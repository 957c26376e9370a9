#include <dpb/baselines/acquisition_function.hpp>
#include <dpb/baselines/detail/information_kernel.hpp>
#include <dpb/baselines/detail/reward_extremes.hpp>
#include <dpb/baselines/detail/volume_kernel.hpp>
#include <dpb/baselines/max_regret.hpp>
#include <dpb/baselines/mutual_information.hpp>
#include <dpb/baselines/random_acquisition.hpp>
#include <dpb/baselines/thompson_sampling.hpp>
#include <dpb/baselines/volume_removal.hpp>
#include <dpb/core/fixed_pool.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/resampled_pool.hpp>

#include <catch2/catch.hpp>

#include "../avx2_twin.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <tuple>
#include <vector>

static_assert(dpb::acquisition_function<dpb::volume_removal, dpb::fixed_pool>);
static_assert(dpb::acquisition_function<dpb::mutual_information, dpb::pair_pool>);
static_assert(dpb::acquisition_function<dpb::random_acquisition, dpb::resampled_pool>);
static_assert(dpb::acquisition_function<dpb::thompson_sampling, dpb::fixed_pool>);
static_assert(dpb::acquisition_function<dpb::max_regret, dpb::pair_pool>);
static_assert(dpb::acquisition_function<dpb::max_regret, dpb::resampled_pool>);
// Max Regret needs the trajectory set: a plain candidate pool does not qualify.
static_assert(!dpb::acquisition_function<dpb::max_regret, dpb::fixed_pool>);
static_assert(!dpb::acquisition_function<int, dpb::fixed_pool>);

namespace {

dpb::posterior_samples samples(Eigen::MatrixXd w) {
  dpb::posterior_samples p;
  p.log_density = Eigen::VectorXd::Zero(w.cols());
  p.w = std::move(w);
  return p;
}

// The two Max Regret cases below share one problem. Trajectories ξ0 = (1, 0), ξ1 = (0, 1),
// ξ2 = (0.6, 0.6), ξ3 = (0.2, 0.1), paired (ξ0, ξ1) and (ξ2, ξ3); samples w1 = (1, 0), w2 = (0, 1),
// w3 = (0.6, 0.8), w4 = (−0.6, −0.8) with relative densities p = (1, 1/2, 1, 1/4), from log
// densities (0, −ln2, 0, −ln4).
struct max_regret_problem {
  Eigen::MatrixXd phi{{1.0, 0.0, 0.6, 0.2},
                      {0.0, 1.0, 0.6, 0.1}};
  dpb::pair_pool pool{phi, {{0, 1}, {2, 3}}};
  dpb::posterior_samples post = weighted_samples();

  static dpb::posterior_samples weighted_samples() {
    dpb::posterior_samples p;
    p.w.resize(2, 4);
    p.w << 1.0, 0.0, 0.6, -0.6,
           0.0, 1.0, 0.8, -0.8;
    p.log_density.resize(4);
    p.log_density << 0.0, -std::log(2.0), 0.0, -std::log(4.0);
    return p;
  }
};
}  // namespace

TEST_CASE("volume removal: hand-computed values on three samples and four candidates", "[baselines][acquisition]") {
  // Samples w1 = (1, 0), w2 = (0, 1), w3 = (0.6, 0.8); margins z_m = ψᵀw_m.
  Eigen::MatrixXd w(2, 3);
  w << 1.0, 0.0, 0.6,
       0.0, 1.0, 0.8;
  const double l2 = std::log(2.0), l3 = std::log(3.0), l4 = std::log(4.0);
  Eigen::MatrixXd x(2, 4);
  x << l2, l2, -l3, 0.0,
       -l4, l4, l3, 0.0;
  // a = (ln2, −ln4): z = (ln2, −ln4, 0.6 ln2 − 1.6 ln2 = −ln2).
  //    up = 1 − 1/2 = 1/2; down = (1 − 1/4) + (1 − 1/2) = 5/4  →  vr = 1/2.
  // b = (ln2, ln4): every z > 0 → down = 0 → vr = 0.
  // c = (−ln3, ln3): z = (−ln3, ln3, 0.2 ln3). up = (1 − 1/3) + (1 − 3^{−0.2}); down = 2/3 → vr = 2/3.
  // d = 0: every term is 0 → vr = 0.
  std::mt19937_64 rng{1};
  const auto s = dpb::volume_removal{}.score(dpb::fixed_pool(x), samples(w), 1, rng);
  REQUIRE(s.from_pool());
  REQUIRE(s.score.size() == 4);
  CHECK(s.score(0) == Approx(0.5).epsilon(1e-14));
  CHECK(s.score(1) == Approx(0.0).margin(1e-15));
  CHECK(s.score(2) == Approx(2.0 / 3.0).epsilon(1e-14));
  CHECK(s.score(3) == Approx(0.0).margin(1e-15));
}

TEST_CASE("volume removal: blocked scores equal the formula on a large pool", "[baselines][acquisition]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(3, 1000), w(3, 17);  // several blocks of 128 and a ragged last one
  for (auto& v : x.reshaped()) v = normal(rng);
  for (auto& v : w.reshaped()) v = 0.5 * normal(rng);
  const auto s = dpb::volume_removal{}.score(dpb::fixed_pool(x), samples(w), 1, rng);
  for (Eigen::Index j = 0; j < x.cols(); j += 37) {
    double up = 0.0, down = 0.0;
    for (Eigen::Index m = 0; m < w.cols(); ++m) {
      const double z = x.col(j).dot(w.col(m));
      up += 1.0 - std::exp(-std::max(z, 0.0));
      down += 1.0 - std::exp(-std::max(-z, 0.0));
    }
    CAPTURE(j);
    CHECK(s.score(j) == Approx(std::min(up, down)).epsilon(1e-12).margin(1e-13));
  }
}

TEST_CASE("mutual information: hand-computed values with two samples", "[baselines][acquisition]") {
  // w1 = (1, 0), w2 = (0, 1), M = 2; σ(ln 3) = 3/4.
  Eigen::MatrixXd w(2, 2);
  w << 1.0, 0.0,
       0.0, 1.0;
  const double l3 = std::log(3.0);
  Eigen::MatrixXd x(2, 4);
  x << l3, l3, 0.0, l3,
       -l3, l3, 0.0, 0.0;
  std::mt19937_64 rng{1};
  const auto s = dpb::mutual_information{}.score(dpb::fixed_pool(x), samples(w), 1, rng);
  // (ln3, −ln3): p_A = (3/4, 1/4), p_B = (1/4, 3/4), S_A = S_B = 1. Each sample contributes
  //   3/4 log₂(2·(3/4)/1) + 1/4 log₂(2·(1/4)/1) = 3/4 (log₂3 − 1) − 1/4 = 3/4 log₂3 − 1,
  // and the mean over the two samples is the same: I = 3/4 log₂3 − 1 = 1 − H(1/4) ≈ 0.1887.
  CHECK(s.score(0) == Approx(0.75 * std::log2(3.0) - 1.0).epsilon(1e-13));
  // (ln3, ln3): both samples predict 3/4, so S_A = 3/2 and every log₂(2p/S) = log₂ 1 = 0.
  CHECK(s.score(1) == Approx(0.0).margin(1e-14));
  // 0: p = 1/2 everywhere, S_a = 1, log₂(2·(1/2)/1) = 0.
  CHECK(s.score(2) == Approx(0.0).margin(1e-14));
  // (ln3, 0): p_A = (3/4, 1/2), p_B = (1/4, 1/2), S_A = 5/4, S_B = 3/4:
  //   I = 1/2 [3/4 log₂(6/5) + 1/4 log₂(2/3) + 1/2 log₂(4/5) + 1/2 log₂(4/3)].
  const double expected =
      0.5 * (0.75 * std::log2(6.0 / 5.0) + 0.25 * std::log2(2.0 / 3.0) + 0.5 * std::log2(0.8) + 0.5 * std::log2(4.0 / 3.0));
  CHECK(s.score(3) == Approx(expected).epsilon(1e-13));
}

TEST_CASE("mutual information: equals H(answer) − H(answer | w), also for extreme margins", "[baselines][acquisition]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(2, 300), w(2, 9);
  for (auto& v : x.reshaped()) v = 3.0 * normal(rng);
  for (auto& v : w.reshaped()) v = normal(rng);
  x.col(0) << 900.0, 0.0;  // margins of ±900: probabilities exactly 0 and 1
  x.col(1) << 0.0, -40.0;
  const auto s = dpb::mutual_information{}.score(dpb::fixed_pool(x), samples(w), 1, rng);
  const auto h = [](double p) {  // binary entropy in bits, with 0 log 0 = 0
    const auto t = [](double v) { return v > 0.0 ? -v * std::log2(v) : 0.0; };
    return t(p) + t(1.0 - p);
  };
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    double mean_p = 0.0, mean_h = 0.0;
    for (Eigen::Index m = 0; m < w.cols(); ++m) {
      const double z = x.col(j).dot(w.col(m));
      const double p = z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z));
      mean_p += p / double(w.cols());
      mean_h += h(p) / double(w.cols());
    }
    CAPTURE(j);
    CHECK(s.score(j) == Approx(h(mean_p) - mean_h).epsilon(0.0).margin(1e-12));
  }
}

TEST_CASE("mutual information: chunked products and ragged tiles match the formula with many samples",
          "[baselines][acquisition]") {
  // M = 1100 samples: three partial products Π(1 + e) of at most 512 factors; K = 21 candidates:
  // two full tiles of 8 and a ragged one of 5.
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(3, 21), w(3, 1100);
  for (auto& v : x.reshaped()) v = 2.0 * normal(rng);
  for (auto& v : w.reshaped()) v = normal(rng);
  x.col(20) << 300.0, -200.0, 100.0;  // margins in the hundreds: e^{−|z|} near or below the cutoff
  const auto s = dpb::mutual_information{}.score(dpb::fixed_pool(x), samples(w), 1, rng);
  REQUIRE(s.score.size() == x.cols());
  const double m = static_cast<double>(w.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    // I = H(mean p) − mean H(p) in bits, from the probabilities term by term.
    const auto t = [](double v) { return v > 0.0 ? -v * std::log2(v) : 0.0; };
    double mean_p = 0.0, mean_h = 0.0;
    for (Eigen::Index k = 0; k < w.cols(); ++k) {
      const double z = x.col(j).dot(w.col(k));
      const double p = z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z));
      mean_p += p / m;
      mean_h += (t(p) + t(1.0 - p)) / m;
    }
    const double expected = t(mean_p) + t(1.0 - mean_p) - mean_h;
    CAPTURE(j, expected);
    CHECK(s.score(j) == Approx(std::max(0.0, expected)).epsilon(0.0).margin(1e-12));
  }
}

TEST_CASE("mutual information: a NaN posterior sample gives NaN scores, not 0", "[baselines][acquisition]") {
  // The pool rejects non-finite candidates; a broken sample must still not pass as "no information".
  Eigen::MatrixXd w(2, 3);
  w << 1.0, 0.0, std::numeric_limits<double>::quiet_NaN(),
       0.0, 1.0, 0.8;
  const Eigen::MatrixXd x = Eigen::MatrixXd::Constant(2, 10, 0.5);
  std::mt19937_64 rng{1};
  const auto s = dpb::mutual_information{}.score(dpb::fixed_pool(x), samples(w), 1, rng);
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    CAPTURE(j);
    CHECK(std::isnan(s.score(j)));
  }
}

namespace {
/// |a − b| in units in the last place of b (b > 0 normal).
double ulps_from(double a, double b) { return std::abs(a - b) / (std::nextafter(b, 2.0 * b + 1.0) - b); }
}  // namespace

TEST_CASE("information kernel: the packet e^{-a} is within 2 ulp of std::exp", "[baselines][acquisition][exp]") {
  // The documented bound is 1 ulp of the exact e^{−a}; std::exp (glibc) is within 1 ulp too, so
  // the two may differ by 2 ulp. Above the 708 cutoff the packet result is exactly 0.
  std::mt19937_64 rng{Catch::rngSeed()};
  std::uniform_real_distribution<double> wide(0.0, 708.0), narrow(0.0, 1.0);
  using packet = dpb::detail::tile_packet;
  constexpr int lanes = dpb::detail::packet_traits<packet>::lanes;
  double worst = 0.0, worst_at = 0.0;
  const auto check = [&](const double (&a)[lanes]) {
    packet va, ve;
    std::memcpy(&va, a, sizeof va);
    dpb::detail::exp_neg_packet(va, ve);
    double e[lanes];
    std::memcpy(e, &ve, sizeof e);
    for (int l = 0; l < lanes; ++l) {
      double scalar = 0.0;
      dpb::detail::exp_neg_packet(a[l], scalar);  // the same method on a plain double
      const double ref = std::exp(-a[l]);
      const double u = ulps_from(e[l], ref), us = ulps_from(scalar, ref);
      if (std::max(u, us) > worst) worst = std::max(u, us), worst_at = a[l];
    }
  };
  double a[lanes];
  for (int i = 0; i < 200000; ++i) {
    for (int l = 0; l < lanes; ++l) a[l] = (i % 2 == 0 ? wide(rng) : narrow(rng));
    check(a);
  }
  // Around the reduction's switch points n ln2 ± ln2/2 and at the ends of the range.
  for (int n = 0; n <= 1021; ++n)
    for (double off : {-0.5, -0.5 + 1e-12, 0.0, 0.5 - 1e-12, 0.5}) {
      const double v = std::clamp((n + off) * std::numbers::ln2, 0.0, 708.0);
      for (int l = 0; l < lanes; ++l) a[l] = v;
      check(a);
    }
  CAPTURE(worst, worst_at);
  CHECK(worst <= 2.0);

  double e = -1.0;
  dpb::detail::exp_neg_packet(0.0, e);
  CHECK(e == 1.0);  // exact at 0
  for (double big : {708.0000001, 745.0, 746.0, 1e6, std::numeric_limits<double>::infinity()}) {
    dpb::detail::exp_neg_packet(big, e);
    CAPTURE(big);
    CHECK(e == 0.0);
    CHECK(std::exp(-big) < 3.4e-308);  // the absolute error of returning 0
  }
  dpb::detail::exp_neg_packet(std::numeric_limits<double>::quiet_NaN(), e);
  CHECK(std::isnan(e));
}

#ifdef DPB_AVX2_DISPATCH
namespace {

/// Runs a candidate-scoring kernel's portable form and its AVX2 twin (both (d, M, w, x, K,
/// score)) on random problems, margins beyond the exp cutoff and a zero candidate included, and
/// checks that the scores agree bit for bit.
template <class Portable, class Avx2>
void check_twin_scores(Portable&& portable_scores, Avx2&& avx2_scores) {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  for (const auto& [d, k, m] : {std::tuple{4, 203, 100}, std::tuple{1, 9, 1}, std::tuple{7, 64, 1300}}) {
    Eigen::MatrixXd x(d, k), w(d, m);
    for (auto& v : x.reshaped()) v = 3.0 * normal(rng);
    for (auto& v : w.reshaped()) v = normal(rng);
    x.col(0).setConstant(1000.0);  // under sample 0 = (1, …, 1)/√d a margin of 1000√d, beyond the exp cutoff
    w.col(0).setConstant(1.0 / std::sqrt(double(d)));
    x.col(1).setZero();
    Eigen::VectorXd portable(k), avx2(k);
    portable_scores(d, m, w.data(), x.data(), k, portable.data());
    avx2_scores(d, m, w.data(), x.data(), k, avx2.data());
    CAPTURE(d, k, m);
    CHECK(std::memcmp(portable.data(), avx2.data(), sizeof(double) * std::size_t(k)) == 0);
    CHECK((portable.array() == avx2.array()).all());
  }
}

}  // namespace
#endif

TEST_CASE("information kernel: the AVX2 twin's scores are bit-identical to the portable kernel's",
          "[baselines][acquisition][dispatch]") {
#ifdef DPB_AVX2_DISPATCH
  if (!dpb::test::avx2_twins_run()) return;
  check_twin_scores(dpb::detail::information_scores_portable, dpb::detail::information_scores_avx2);
#else
  dpb::test::no_avx2_dispatch();
#endif
}

TEST_CASE("volume kernel: the AVX2 twin's scores are bit-identical to the portable kernel's",
          "[baselines][acquisition][dispatch]") {
#ifdef DPB_AVX2_DISPATCH
  if (!dpb::test::avx2_twins_run()) return;
  check_twin_scores(dpb::detail::volume_scores_portable, dpb::detail::volume_scores_avx2);
#else
  dpb::test::no_avx2_dispatch();
#endif
}

TEST_CASE("volume removal: ragged tiles, margins beyond the exp cutoff and a NaN sample", "[baselines][acquisition]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(5, 21), w(5, 9);  // two full tiles of 8 and a ragged one of 5
  for (auto& v : x.reshaped()) v = 2.0 * normal(rng);
  for (auto& v : w.reshaped()) v = normal(rng);
  x.col(3) *= 1e4;  // |z| far beyond 708: e^{-|z|} is 0
  const auto s = dpb::volume_removal{}.score(dpb::fixed_pool(x), samples(w), 1, rng);
  REQUIRE(s.score.size() == x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    double up = 0.0, down = 0.0;
    for (Eigen::Index m = 0; m < w.cols(); ++m) {
      const double z = x.col(j).dot(w.col(m));
      up += 1.0 - std::exp(-std::max(z, 0.0));
      down += 1.0 - std::exp(-std::max(-z, 0.0));
    }
    CAPTURE(j);
    CHECK(s.score(j) == Approx(std::min(up, down)).epsilon(1e-12).margin(1e-13));
  }
  w(2, 4) = std::numeric_limits<double>::quiet_NaN();
  const auto nan = dpb::volume_removal{}.score(dpb::fixed_pool(x), samples(w), 1, rng);
  CHECK(nan.score.array().isNaN().all());
}

TEST_CASE("reward extremes: each sample's best (lowest index on ties) and worst reward, exactly", "[baselines][acquisition]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  for (const auto& [d, n, m] : {std::tuple{4, 203, 100}, std::tuple{1, 5, 3}, std::tuple{7, 64, 9}}) {
    Eigen::MatrixXd phi(d, n), w(d, m);
    for (auto& v : phi.reshaped()) v = normal(rng);
    for (auto& v : w.reshaped()) v = normal(rng);
    phi.col(n - 1) = phi.col(n / 2) = phi.col(1);  // equal rewards in three tiles' lanes
    if (n > 8) phi.col(8) = phi.col(7);  // a tie whose lower index (7) sits in the higher lane
    std::vector<dpb::detail::reward_extreme> got;
    dpb::detail::reward_extremes(d, m, w.data(), phi.data(), n, got);
    REQUIRE(got.size() == std::size_t(m));
    for (Eigen::Index s = 0; s < m; ++s) {
      double top = -std::numeric_limits<double>::infinity(), bottom = std::numeric_limits<double>::infinity();
      Eigen::Index best = -1;
      for (Eigen::Index j = 0; j < n; ++j) {
        double r = 0.0;  // the kernel's order: Σ_i in order of i
        for (Eigen::Index i = 0; i < d; ++i) r += w(i, s) * phi(i, j);
        if (r > top) {
          top = r;
          best = j;
        }
        bottom = std::min(bottom, r);
      }
      CAPTURE(d, n, m, s);
      CHECK(got[std::size_t(s)].top == top);
      CHECK(got[std::size_t(s)].best == best);
      CHECK(got[std::size_t(s)].bottom == bottom);
      CHECK_FALSE(got[std::size_t(s)].nan);
    }
    // Sample 0's best trajectory copied in front of it: the lower index wins.
    Eigen::MatrixXd twice = phi;
    const Eigen::Index b0 = got[0].best;
    if (b0 > 0) {
      twice.col(0) = phi.col(b0);
      std::vector<dpb::detail::reward_extreme> again;
      dpb::detail::reward_extremes(d, m, w.data(), twice.data(), n, again);
      CHECK(again[0].best == 0);
      CHECK(again[0].top == got[0].top);
    }
  }
  Eigen::MatrixXd phi = Eigen::MatrixXd::Ones(3, 11), w = Eigen::MatrixXd::Ones(3, 2);
  phi(1, 9) = std::numeric_limits<double>::quiet_NaN();  // in the ragged last tile
  std::vector<dpb::detail::reward_extreme> got;
  dpb::detail::reward_extremes(3, 2, w.data(), phi.data(), 11, got);
  CHECK(got[0].nan);
}

TEST_CASE("reward extremes: the AVX2 twin finds the same extremes as the portable kernel",
          "[baselines][acquisition][dispatch]") {
#ifdef DPB_AVX2_DISPATCH
  if (!dpb::test::avx2_twins_run()) return;
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  for (const auto& [d, n, m] : {std::tuple{4, 40000, 100}, std::tuple{1, 9, 1}, std::tuple{7, 61, 13}}) {
    Eigen::MatrixXd phi(d, n), w(d, m);
    for (auto& v : phi.reshaped()) v = normal(rng);
    for (auto& v : w.reshaped()) v = normal(rng);
    std::vector<dpb::detail::reward_extreme> portable, avx2;
    dpb::detail::reward_extremes_portable(d, m, w.data(), phi.data(), n, portable);
    dpb::detail::reward_extremes_avx2(d, m, w.data(), phi.data(), n, avx2);
    for (Eigen::Index s = 0; s < m; ++s) {
      CAPTURE(d, n, m, s);
      CHECK(std::memcmp(&portable[std::size_t(s)].top, &avx2[std::size_t(s)].top, sizeof(double)) == 0);
      CHECK(std::memcmp(&portable[std::size_t(s)].bottom, &avx2[std::size_t(s)].bottom, sizeof(double)) == 0);
      CHECK(portable[std::size_t(s)].best == avx2[std::size_t(s)].best);
    }
  }
#else
  dpb::test::no_avx2_dispatch();
#endif
}

TEST_CASE("max regret: hand-computed objectives with the reward-range scale", "[baselines][acquisition]") {
  const max_regret_problem problem;
  const Eigen::MatrixXd& phi = problem.phi;
  // Rewards of the samples over ξ0..ξ3:
  //   w1: (1, 0, 0.6, 0.2)          best ξ0 = 1,     worst 0      → scale 1
  //   w2: (0, 1, 0.6, 0.1)          best ξ1 = 1,     worst 0      → scale 1
  //   w3: (0.6, 0.8, 0.84, 0.2)     best ξ2 = 0.84,  worst 0.2    → scale 0.64
  //   w4: (−0.6, −0.8, −0.84, −0.2) best ξ3 = −0.2,  worst −0.84  → scale 0.64 (own optimum < 0)
  std::mt19937_64 rng{1};
  const auto s = dpb::max_regret{}.score(problem.pool, problem.post, 2, rng);
  REQUIRE_FALSE(s.from_pool());
  REQUIRE(s.score.size() == 6);  // all four optima differ: every pair of samples
  // Objective p_m p_n (ρ(m, n) + ρ(n, m)), ρ(m, n) = (r_m(ξ_m) − r_m(ξ_n)) / scale_m:
  //   {ξ0, ξ1}: 1·½·((1 − 0)/1 + (1 − 0)/1)                 = 1
  //   {ξ0, ξ2}: 1·1·((1 − 0.6)/1 + (0.84 − 0.6)/0.64)        = 0.4 + 0.375    = 0.775
  //   {ξ0, ξ3}: 1·¼·((1 − 0.2)/1 + (−0.2 + 0.6)/0.64)        = ¼ (0.8 + 0.625) = 0.35625
  //   {ξ1, ξ2}: ½·1·((1 − 0.6)/1 + (0.84 − 0.8)/0.64)        = ½ (0.4 + 0.0625) = 0.23125
  //   {ξ1, ξ3}: ½·¼·((1 − 0.1)/1 + (−0.2 + 0.8)/0.64)        = ⅛ (0.9 + 0.9375) = 0.2296875
  //   {ξ2, ξ3}: 1·¼·((0.84 − 0.2)/0.64 + (−0.2 + 0.84)/0.64) = ¼ (1 + 1)        = 0.5
  const std::vector<std::pair<dpb::trajectory_pair, double>> expected = {
      {{0, 1}, 1.0}, {{0, 2}, 0.775}, {{0, 3}, 0.35625}, {{1, 2}, 0.23125}, {{1, 3}, 0.2296875}, {{2, 3}, 0.5}};
  for (const auto& [pair, value] : expected) {
    bool found = false;
    for (Eigen::Index j = 0; j < s.score.size(); ++j) {
      if (!(s.pair[std::size_t(j)] == std::optional<dpb::trajectory_pair>(pair))) continue;
      found = true;
      CAPTURE(pair.a, pair.b);
      CHECK(s.score(j) == Approx(value).epsilon(1e-13));
      CHECK(s.index[std::size_t(j)] == dpb::query::off_pool);
      CHECK(s.x.col(j).isApprox(phi.col(pair.a) - phi.col(pair.b)));
    }
    CHECK(found);
  }
}

TEST_CASE("max regret: the published code's objective, the sum of the plain reward ratios", "[baselines][acquisition]") {
  const max_regret_problem problem;
  std::mt19937_64 rng{1};
  const auto s = dpb::max_regret{dpb::regret_scale::published_ratio}.score(problem.pool, problem.post, 2, rng);
  // p_m p_n (R(m, n) + R(n, m)) with R(m, n) = r_m(ξ_n) / r_m(ξ_m); every sample's optimum is
  // non-zero (w4's is −0.2), so all six pairs count:
  //   {ξ0, ξ1}: ½ (0/1 + 0/1)                     = 0
  //   {ξ0, ξ2}: 1 (0.6/1 + 0.6/0.84)              = 0.6 + 5/7
  //   {ξ0, ξ3}: ¼ (0.2/1 + (−0.6)/(−0.2))         = ¼ · 3.2 = 0.8
  //   {ξ1, ξ2}: ½ (0.6/1 + 0.8/0.84)              = ½ (0.6 + 20/21)
  //   {ξ1, ξ3}: ⅛ (0.1/1 + (−0.8)/(−0.2))         = ⅛ · 4.1 = 0.5125
  //   {ξ2, ξ3}: ¼ (0.2/0.84 + (−0.84)/(−0.2))     = ¼ (5/21 + 4.2)
  REQUIRE(s.score.size() == 6);
  const std::vector<std::pair<dpb::trajectory_pair, double>> expected = {
      {{0, 1}, 0.0},
      {{0, 2}, 0.6 + 5.0 / 7.0},
      {{0, 3}, 0.8},
      {{1, 2}, 0.5 * (0.6 + 20.0 / 21.0)},
      {{1, 3}, 0.5125},
      {{2, 3}, 0.25 * (5.0 / 21.0 + 4.2)}};
  for (Eigen::Index j = 0; j < 6; ++j) {
    CAPTURE(j);
    REQUIRE(s.pair[std::size_t(j)].has_value());
    CHECK(*s.pair[std::size_t(j)] == expected[std::size_t(j)].first);  // std::map order of the pairs
    CHECK(s.score(j) == Approx(expected[std::size_t(j)].second).margin(1e-13));
  }
}

TEST_CASE("max regret: own-optimum scale leaves out samples whose optimum has reward <= 0", "[baselines][acquisition]") {
  const max_regret_problem problem;
  std::mt19937_64 rng{1};
  const auto s = dpb::max_regret{dpb::regret_scale::own_optimum}.score(problem.pool, problem.post, 2, rng);
  // w4's best reward is −0.2 ≤ 0, its ratio undefined: only the pairs of w1, w2, w3 remain, with
  // ρ(m, n) = 1 − r_m(ξ_n) / r_m(ξ_m):
  //   {ξ0, ξ1}: ½ ((1 − 0/1) + (1 − 0/1))             = 1
  //   {ξ0, ξ2}: 1 ((1 − 0.6/1) + (1 − 0.6/0.84))      = 0.4 + 2/7
  //   {ξ1, ξ2}: ½ ((1 − 0.6/1) + (1 − 0.8/0.84))      = ½ (0.4 + 1/21)
  REQUIRE(s.score.size() == 3);
  const std::vector<std::pair<dpb::trajectory_pair, double>> expected = {
      {{0, 1}, 1.0}, {{0, 2}, 0.4 + 2.0 / 7.0}, {{1, 2}, 0.5 * (0.4 + 1.0 / 21.0)}};
  for (Eigen::Index j = 0; j < 3; ++j) {
    CAPTURE(j);
    REQUIRE(s.pair[std::size_t(j)].has_value());
    CHECK(*s.pair[std::size_t(j)] == expected[std::size_t(j)].first);  // std::map order of the pairs
    CHECK(s.score(j) == Approx(expected[std::size_t(j)].second).epsilon(1e-13));
  }
}

TEST_CASE("max regret: too few distinct optima are filled with random pool candidates", "[baselines][acquisition]") {
  Eigen::MatrixXd phi(2, 6);
  phi << 1.0, 0.0, 0.2, 0.3, -1.0, 0.1,
         0.0, 1.0, 0.1, 0.2, 0.5, -0.3;
  const auto pool = dpb::pair_pool::halves(phi);  // pairs (0,3), (1,4), (2,5)
  Eigen::MatrixXd w(2, 3);  // all three samples prefer ξ0
  w << 1.0, 0.9, 0.8,
       0.0, 0.1, -0.2;
  std::mt19937_64 rng{Catch::rngSeed()};
  const auto s = dpb::max_regret{}.score(pool, samples(w), 2, rng);
  REQUIRE(s.score.size() == 2);
  for (Eigen::Index j = 0; j < 2; ++j) {
    CHECK(s.score(j) == 0.0);
    const Eigen::Index k = s.index[std::size_t(j)];
    REQUIRE(k >= 0);
    REQUIRE(k < pool.size());
    CHECK(s.x.col(j) == pool.candidates().col(k));
    CHECK(s.pair[std::size_t(j)] == pool.pair(k));
  }
  CHECK(s.index[0] != s.index[1]);
}

TEST_CASE("random acquisition with top-b: every candidate equally likely", "[baselines][acquisition]") {
  // K = 5, b = 2: each candidate is in the batch with probability 2/5; over T = 20000 batches its
  // count is Binomial(T, 0.4), sd = sqrt(T·0.4·0.6) ≈ 69.3. Tolerance 5 sd (two-sided p ≈ 6e-7 each).
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(3, 5);
  const dpb::fixed_pool pool(x);
  std::mt19937_64 rng{Catch::rngSeed()};
  const dpb::posterior_samples post;
  std::vector<int> count(5, 0);
  const int trials = 20000;
  for (int t = 0; t < trials; ++t) {
    const auto s = dpb::random_acquisition{}.score(pool, post, 2, rng);
    REQUIRE(s.score.size() == 5);
    REQUIRE((s.score.array() >= 0.0).all());
    REQUIRE((s.score.array() < 1.0).all());
    Eigen::Index first = 0, second = 1;
    if (s.score(second) > s.score(first)) std::swap(first, second);
    for (Eigen::Index j = 2; j < 5; ++j) {
      if (s.score(j) > s.score(first)) {
        second = first;
        first = j;
      } else if (s.score(j) > s.score(second)) {
        second = j;
      }
    }
    ++count[std::size_t(first)];
    ++count[std::size_t(second)];
  }
  const double sd = std::sqrt(trials * 0.4 * 0.6);
  for (int j = 0; j < 5; ++j) {
    CAPTURE(j, count[std::size_t(j)]);
    CHECK(std::abs(count[std::size_t(j)] - trials * 0.4) < 5.0 * sd);
  }
}

TEST_CASE("thompson sampling: |x^T w| under one uniformly drawn sample", "[baselines][acquisition]") {
  Eigen::MatrixXd w(2, 2);
  w << 1.0, 0.0,
       0.0, 1.0;
  Eigen::MatrixXd x(2, 3);
  x << 0.5, -2.0, 1.0,
       -3.0, 0.25, 1.0;
  // Under w1 the scores are |x₁| = (0.5, 2, 1); under w2 |x₂| = (3, 0.25, 1).
  const Eigen::Vector3d under_first(0.5, 2.0, 1.0), under_second(3.0, 0.25, 1.0);
  std::mt19937_64 rng{Catch::rngSeed()};
  int first = 0;
  const int trials = 4000;
  for (int t = 0; t < trials; ++t) {
    const auto s = dpb::thompson_sampling{}.score(dpb::fixed_pool(x), samples(w), 1, rng);
    const bool a = s.score.isApprox(under_first), b = s.score.isApprox(under_second);
    REQUIRE(a != b);
    first += a;
  }
  // Binomial(4000, 1/2): sd ≈ 31.6; 5 sd.
  CAPTURE(first);
  CHECK(std::abs(first - trials / 2) < 5.0 * std::sqrt(trials * 0.25));
}

TEST_CASE("acquisitions reject a posterior that does not fit the pool", "[baselines][acquisition][errors]") {
  const dpb::fixed_pool pool(Eigen::MatrixXd::Random(3, 4));
  std::mt19937_64 rng{1};
  CHECK_THROWS_WITH(dpb::volume_removal{}.score(pool, samples(Eigen::MatrixXd::Zero(2, 5)), 1, rng),
                    Catch::Contains("dpb::volume_removal::score") && Catch::Contains("2 rows") &&
                        Catch::Contains("d = 3"));
  CHECK_THROWS_AS(dpb::mutual_information{}.score(pool, samples(Eigen::MatrixXd::Zero(3, 0)), 1, rng),
                  dpb::invalid_argument);
  dpb::posterior_samples bad = samples(Eigen::MatrixXd::Zero(3, 5));
  bad.log_density.resize(4);
  CHECK_THROWS_WITH(dpb::thompson_sampling{}.score(pool, bad, 1, rng),
                    Catch::Contains("log_density has 4 entries") && Catch::Contains("5 samples"));
}
