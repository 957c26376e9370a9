#include <dpb/core/discount.hpp>
#include <dpb/core/fixed_pool.hpp>
#include <dpb/core/link.hpp>
#include <dpb/core/preference_bandit.hpp>
#include <dpb/core/radius.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <vector>

TEST_CASE("theorem1 radius equals Theorem 1's formula term by term", "[core][radius]") {
  for (double gamma : {0.9, 0.99, 0.999}) {
    for (std::size_t t : {std::size_t{1}, std::size_t{10}, std::size_t{390}, std::size_t{100000}}) {
      CAPTURE(gamma, t);
      const dpb::geometric_discount g{gamma};
      const dpb::radius_inputs in{t, 4, 1.0, 0.7, 1.0, 1.4, 0.2, g.weight_sum(t), g.tail_weight()};
      // Theorem 1 as printed, in long double:
      // α_t = (1/c) √(2 ln(1/δ) + d ln(1 + D²(1−γᵗ)/(dλ(1−γ)))) + √λ S/c + S D² γ^N/(c √λ (1−γ)).
      const long double G = gamma, c = 0.2L, D = 1.4L, S = 1.0L, lam = 1.0L, d = 4, delta = 0.7L;
      const long double N = std::ceil(std::log(1 / (1 - G)) / (1 - G));
      const long double want = std::sqrt(2 * std::log(1 / delta) +
                                         d * std::log(1 + D * D * (1 - std::pow(G, (long double)t)) / (d * lam * (1 - G)))) / c +
                               std::sqrt(lam) * S / c + S * D * D * std::pow(G, N) / (c * std::sqrt(lam) * (1 - G));
      CHECK(dpb::theorem1_radius{}.alpha(in) == Approx(double(want)).epsilon(1e-12));
    }
  }
}

TEST_CASE("constant and scaled radii", "[core][radius]") {
  const dpb::radius_inputs in{10, 4, 1.0, 0.1, 1.0, 1.0, 0.25, 10.0, 0.0};
  CHECK(dpb::constant_radius{2.5}.alpha(in) == 2.5);
  CHECK(dpb::scaled<dpb::theorem1_radius>{{}, 0.5}.alpha(in) == Approx(0.5 * dpb::theorem1_radius{}.alpha(in)));
  CHECK(dpb::scaled<dpb::constant_radius>{dpb::constant_radius{3.0}, 2.0}.alpha(in) == 6.0);
  CHECK_THROWS_WITH(dpb::constant_radius{-1.0}, Catch::Contains("alpha = -1"));
  CHECK_THROWS_WITH((dpb::scaled<dpb::theorem1_radius>{{}, std::nan("")}), Catch::Contains("factor = nan"));
}

namespace {

/// Two bandits on the same answers, one with design_radius{50}, one with Theorem 1's radius: at
/// every round α★_t is finite, positive and at most α_t (proofs/design_radius.md, Theorem 3 (3)).
template <class Discount>
void design_within_theorem1(Discount discount, int rounds) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(3, 40);
  for (auto& e : x.reshaped()) e = 0.5 * normal(rng);
  using pool = dpb::fixed_pool;
  dpb::preference_bandit<dpb::logistic_link, Discount, dpb::design_radius, pool> design(pool(x), discount,
                                                                                       dpb::design_radius{50});
  dpb::preference_bandit<dpb::logistic_link, Discount, dpb::theorem1_radius, pool> theorem1(pool(x), discount);
  for (int t = 0; t < rounds; ++t) {
    const std::vector<dpb::query> batch = design.ask(3);
    std::vector<int> labels;
    for (const dpb::query& q : batch) labels.push_back(q.x(0) + 0.3 * normal(rng) > 0.0 ? 1 : 0);
    design.tell(batch, labels);
    theorem1.tell(batch, labels);
    const double a = design.alpha(), b = theorem1.alpha();
    CAPTURE(t, a, b);
    REQUIRE(std::isfinite(a));
    REQUIRE(a > 0.0);
    REQUIRE(a <= b);
    REQUIRE(a <= design.radius().alpha(design.radius_in()));  // never above its own worst case
  }
}

}  // namespace

TEST_CASE("design radius in a bandit: finite, below Theorem 1's on the same answers, past the horizon",
          "[core][radius]") {
  design_within_theorem1(dpb::geometric_discount{0.8}, 120);  // 360 answers, past the horizon of 0.8
  design_within_theorem1(dpb::sliding_window{20}, 40);
  design_within_theorem1(dpb::no_discount{}, 40);
  CHECK_THROWS_WITH(dpb::design_radius{0}, Catch::Contains("rounds = 0 must be >= 1"));
}
