#pragma once
/// \file
/// Library-independent random draws for the baselines, on those of dpb/detail/random.hpp: the
/// same numbers from the same seed on every standard library.

#include <dpb/detail/random.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace dpb::detail {

/// A uniform integer in [0, n) without modulo bias: draws above the largest multiple of n
/// are rejected. Requires n ≥ 1.
inline std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t max = std::mt19937_64::max();
  const std::uint64_t limit = max - (max % n + 1) % n;  // draws in [0, limit] are kept
  std::uint64_t r = rng();
  while (r > limit) r = rng();
  return r % n;
}

/// `b` distinct indices of [0, n), uniformly over the ordered b-subsets (a partial Fisher–Yates
/// shuffle). Requires 0 ≤ b ≤ n.
inline std::vector<Eigen::Index> random_subset(Eigen::Index n, Eigen::Index b, std::mt19937_64& rng) {
  std::vector<Eigen::Index> all(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
  for (Eigen::Index i = 0; i < b; ++i) {
    const auto j = i + static_cast<Eigen::Index>(uniform_index(rng, static_cast<std::uint64_t>(n - i)));
    std::swap(all[static_cast<std::size_t>(i)], all[static_cast<std::size_t>(j)]);
  }
  all.resize(static_cast<std::size_t>(b));
  return all;
}

/// Fills `v` with independent standard normal draws.
inline void fill_standard_normal(Eigen::VectorXd& v, std::mt19937_64& rng) {
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = standard_normal(rng);
}

}  // namespace dpb::detail
