#include <dpb/core/error.hpp>
#include <dpb/sim/results.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace {

// A run of `algorithm` whose round t (1-based) has the metrics (c[t-1], s[t-1], r[t-1]), and a
// linear regret of 10·r[t-1].
dpb::sim::run_result run(const std::string& algorithm, std::uint64_t seed, const std::vector<double>& c,
                         const std::vector<double>& s, const std::vector<double>& r) {
  dpb::sim::run_result out{algorithm, seed, {}};
  for (std::size_t t = 0; t < c.size(); ++t) out.records.push_back({t + 1, c[t], s[t], r[t], 10 * r[t]});
  return out;
}

}  // namespace

TEST_CASE("curves: mean and sample std over seeds of every metric at every round", "[sim][results]") {
  const std::vector<dpb::sim::run_result> runs = {
      run("B", 0, {0.1, 0.5}, {1.0, 2.0}, {3.0, 4.0}),
      run("A", 0, {0.9, 0.8}, {0.5, 0.25}, {1.0, 1.5}),
      run("B", 1, {0.2, 0.5}, {3.0, 2.0}, {5.0, 4.0}),
      run("B", 2, {0.6, 0.5}, {2.0, 2.0}, {1.0, 4.0}),
  };
  // "C" has no runs and is left out; the order is that of the list, not of the runs.
  const auto c = dpb::sim::curves(runs, {"A", "B", "C"});
  REQUIRE(c.size() == 2);
  CHECK(c[0].algorithm == "A");
  CHECK(c[1].algorithm == "B");
  REQUIRE(c[0].rounds.size() == 2);
  REQUIRE(c[1].rounds.size() == 2);

  // One seed: its values, and a spread of 0.
  CHECK(c[0].rounds[1].cosine.mean == 0.8);
  CHECK(c[0].rounds[1].simple_regret.mean == 0.25);
  CHECK(c[0].rounds[1].cumulative_regret.mean == 1.5);
  CHECK(c[0].rounds[1].cosine.std_dev == 0.0);

  // Three seeds, by hand: cosine {0.1, 0.2, 0.6} at round 1 has mean 0.3 and squared deviations
  // 0.04 + 0.01 + 0.09 = 0.14, so std = √(0.14 / 2); simple regret {1, 3, 2}: mean 2, std 1;
  // cumulative regret {3, 5, 1}: mean 3, std 2. Round 2 is the same value three times: std 0.
  const dpb::sim::round_bands& first = c[1].rounds[0];
  CHECK(first.cosine.mean == Approx(0.3).epsilon(1e-15));
  CHECK(first.cosine.std_dev == Approx(std::sqrt(0.07)).epsilon(1e-14));
  CHECK(first.simple_regret.mean == Approx(2.0).epsilon(1e-15));
  CHECK(first.simple_regret.std_dev == Approx(1.0).epsilon(1e-15));
  CHECK(first.cumulative_regret.mean == Approx(3.0).epsilon(1e-15));
  CHECK(first.cumulative_regret.std_dev == Approx(2.0).epsilon(1e-15));
  CHECK(c[1].rounds[1].cosine.std_dev == 0.0);
  CHECK(c[1].rounds[1].cumulative_regret.mean == 4.0);

  // metric_bands names the members in metric_names order.
  CHECK(&(first.*dpb::sim::metric_bands[0]) == &first.cosine);
  CHECK(&(first.*dpb::sim::metric_bands[1]) == &first.simple_regret);
  CHECK(&(first.*dpb::sim::metric_bands[2]) == &first.cumulative_regret);
  CHECK(&(first.*dpb::sim::metric_bands[3]) == &first.linear_regret);
  CHECK(first.linear_regret.mean == Approx(30.0).epsilon(1e-15));
  CHECK(first.linear_regret.std_dev == Approx(20.0).epsilon(1e-15));
}

TEST_CASE("curves: runs of one algorithm with different lengths are rejected", "[sim][results]") {
  const std::vector<dpb::sim::run_result> runs = {run("A", 0, {0.1, 0.2}, {1.0, 1.0}, {1.0, 2.0}),
                                                  run("A", 1, {0.1}, {1.0}, {1.0})};
  CHECK_THROWS_AS(dpb::sim::curves(runs, {"A"}), dpb::invalid_argument);
  CHECK_THROWS_WITH(dpb::sim::curves(runs, {"A"}), Catch::Contains("dpb::sim::curves") && Catch::Contains("seed 1"));
}
