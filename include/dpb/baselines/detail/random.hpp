#pragma once
/// \file
/// Library-independent random draws for the baselines, on those of dpb/detail/random.hpp
/// (uniform_index, random_subset): the same numbers from the same seed on every standard library.

#include <dpb/detail/random.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace dpb::detail {

/// Fills `v` with independent standard normal draws.
inline void fill_standard_normal(Eigen::VectorXd& v, std::mt19937_64& rng) {
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = standard_normal(rng);
}

}  // namespace dpb::detail
