#pragma once
/// \file
/// Library-independent random draws: the same numbers from the same seed on every standard
/// library (the algorithms of std::*_distribution are not specified bit for bit).

#include <dpb/detail/hash.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace dpb::detail {

/// Vigna's splitmix64 generator: state += increment, output mix(state). Models
/// std::uniform_random_bit_generator with full 64-bit words.
struct splitmix64 {
  using result_type = std::uint64_t;
  std::uint64_t state = 0;

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }
  constexpr result_type operator()() noexcept { return splitmix64_mix(state += splitmix64_increment); }
};

/// A uniform double in [0, 1) from the top 53 bits of one 64-bit draw.
/// Requires: `rng()` returns 64 random bits (std::mt19937_64, splitmix64).
template <class Generator>
double uniform01(Generator& rng) {
  return static_cast<double>(static_cast<std::uint64_t>(rng()) >> 11) * 0x1.0p-53;
}

/// A standard normal draw by Box–Muller (the cosine branch) on two `uniform01` draws.
template <class Generator>
double standard_normal(Generator& rng) {
  const double u1 = 1.0 - uniform01(rng);  // in (0, 1], so the logarithm stays finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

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

}  // namespace dpb::detail
