// tosser::rollout against dpb_test::plain_rollout, a rollout on a new mjData each, bit for bit,
// over a sample run on two threads as a trajectory set is: whatever mjData a rollout runs on,
// whatever ran on it before and whatever runs beside it must not change a bit of what it records.
// About 4 s of CPU (2 s on two idle cores), in its own executable labelled `slow`;
// tosser_test.cpp checks the same after a failed rollout and for interleaved models.

#include <dpb/detail/parallel.hpp>
#include <dpb/env/tosser.hpp>
#include <dpb/env/trajectory_store.hpp>

#include "tosser_support.hpp"

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using dpb::env::tosser;

/// What the comparison of one trajectory found.
enum class verdict : unsigned char { same, rollout_differs, features_differ, set_differs };

/// Compares, for items 0 … n − 1 of the set `seed` of `env`, on two threads:
/// - env.trajectory(item_seed): its rollout against the plain rollout of the same inputs, every
///   recorded vector, and its Φ against tosser::features of the plain rollout;
/// - for the first `in_set` items, column i of generate_trajectory_features(env, in_set, seed,
///   2 threads) against the same Φ (the set's path adds only the threads around trajectory()).
/// Φ of the plain rollout comes from tosser::features, the function every path shares: what is
/// under test is the rollout, and Φ₂'s sum is bit-exact only in Eigen's order of summation.
/// Returns one verdict per item.
std::vector<verdict> compare(const tosser& env, Eigen::Index n, Eigen::Index in_set, std::uint64_t seed) {
  const Eigen::MatrixXd set = dpb::env::generate_trajectory_features(env, in_set, seed, 2, false);
  std::vector<verdict> found(static_cast<std::size_t>(n), verdict::same);
  dpb::detail::parallel_for(static_cast<std::size_t>(n), 2, [&](std::size_t k) {
    const auto i = static_cast<Eigen::Index>(k);
    const dpb::env::tosser_trajectory t = env.trajectory(dpb::env::item_seed(seed, i));
    const dpb::env::tosser_rollout plain = dpb_test::plain_rollout(env, t.initial_positions, t.controls);
    const Eigen::VectorXd phi = tosser::features(plain);
    if (!dpb_test::same_bits(t.rollout, plain))
      found[k] = verdict::rollout_differs;
    else if (!dpb_test::same_bits(Eigen::VectorXd(t.features), phi))
      found[k] = verdict::features_differ;
    else if (i < in_set && !dpb_test::same_bits(Eigen::VectorXd(set.col(i)), phi))
      found[k] = verdict::set_differs;
  });
  return found;
}

/// Checks that every verdict is `same`, naming the first item that is not and what differed.
void check_all_same(const std::vector<verdict>& found) {
  std::size_t differing = 0;
  std::string first;
  for (std::size_t k = 0; k < found.size(); ++k) {
    if (found[k] == verdict::same) continue;
    if (differing++ == 0)
      first = "first differing item " + std::to_string(k) + ": " +
              (found[k] == verdict::rollout_differs   ? "the recorded states"
               : found[k] == verdict::features_differ ? "trajectory().features"
                                                      : "the set's column");
  }
  INFO(differing << " of " << found.size() << " items differ; " << first);
  CHECK(differing == 0);
}

}  // namespace

TEST_CASE("tosser: rollouts are bit-identical to plain ones on a new mjData over 500 trajectories",
          "[env][tosser]") {
  const tosser env;
  check_all_same(compare(env, 500, 100, static_cast<std::uint64_t>(Catch::rngSeed())));
}

TEST_CASE("tosser published: rollouts are bit-identical to plain ones on a new mjData over 100 trajectories",
          "[env][tosser][published]") {
  // The published model runs MuJoCo's PGS solver, whose warm start also reads efc_force.
  const tosser env = tosser::published();
  check_all_same(compare(env, 100, 50, static_cast<std::uint64_t>(Catch::rngSeed())));
}
