#pragma once
/// \file
/// Reproducible randomness for simulations: derived seeds and library-independent draws.

#include <dpb/core/error.hpp>
#include <dpb/detail/hash.hpp>
#include <dpb/detail/random.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <string_view>

namespace dpb::sim {

/// splitmix64's output for the state after one step from `x`: mix(x + increment), a bijection of
/// 64-bit words whose outputs for consecutive inputs look independent (Steele, Lea, Flood 2014).
constexpr std::uint64_t splitmix64(std::uint64_t x) noexcept {
  return dpb::detail::splitmix64_mix(x + dpb::detail::splitmix64_increment);
}

/// The seed of the generator named `label` (e.g. "user/figure2/driver") for run `seed`:
/// splitmix64(FNV-1a-64(label) ⊕ splitmix64(seed)). It depends on nothing else (not on the thread
/// that computes it, nor on which other cells run), which is what makes every cell of a sweep
/// reproducible on its own.
constexpr std::uint64_t derive_seed(std::string_view label, std::uint64_t seed) noexcept {
  return splitmix64(dpb::detail::fnv1a64(label) ^ splitmix64(seed));
}

/// A uniform double in [0, 1) from the top 53 bits of one 64-bit draw, the same on every standard
/// library (std::uniform_real_distribution is not specified bit for bit).
using dpb::detail::uniform01;

/// A standard normal draw (Box–Muller on `uniform01`), library-independent like `uniform01`.
using dpb::detail::standard_normal;

/// A uniformly distributed point of the unit sphere in ℝᵈ (a normalised standard normal vector).
/// Requires d ≥ 1.
template <class Generator>
Eigen::VectorXd random_unit_vector(Eigen::Index d, Generator& rng) {
  if (d < 1) dpb::detail::fail("dpb::sim::random_unit_vector", "d = ", d, " must be >= 1");
  Eigen::VectorXd v(d);
  do {
    for (Eigen::Index i = 0; i < d; ++i) v(i) = standard_normal(rng);
  } while (v.norm() == 0.0);
  return v / v.norm();
}

}  // namespace dpb::sim
