#pragma once
/// \file
/// `dpb::no_discount`: every observation weighs 1 (γ = 1, a static preference).

#include <cstddef>
#include <limits>

namespace dpb {

/// γ = 1: the static learner. Nothing is forgotten, N(γ) is infinite (represented by the
/// largest std::size_t) and there is no drift-bias term (tail_weight() = 0). Also the template
/// for a user's own scheme. Models `discount_scheme`.
///
///     // V_t = Σ X Xᵀ + λI and eq. (5) over every answer, each of weight 1
///     dpb::preference_bandit<dpb::logistic_link, dpb::no_discount> bandit(dpb::pair_pool::halves(phi));
struct no_discount {
  static constexpr double decay() noexcept { return 1.0; }
  static constexpr double weight(std::size_t) noexcept { return 1.0; }
  static constexpr std::size_t effective_memory() noexcept { return std::numeric_limits<std::size_t>::max(); }
  static constexpr double weight_sum(std::size_t t) noexcept { return double(t); }
  static constexpr double tail_weight() noexcept { return 0.0; }
  static constexpr std::size_t horizon() noexcept { return std::numeric_limits<std::size_t>::max(); }
};

}  // namespace dpb
