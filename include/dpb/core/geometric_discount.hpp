#pragma once
/// \file
/// `dpb::geometric_discount`: the paper's weights γ^a (eq. (4)–(5), Definition 2).

#include <dpb/core/error.hpp>

#include <cmath>
#include <cstddef>
#include <limits>

namespace dpb {

/// An observation of age a (0 = the newest) weighs γ^a. Effective memory
/// N(γ) = ⌈ln(1/(1−γ)) / (1−γ)⌉ (Definition 2). Observations older than `horizon()`, where
/// γ^a < 1e-16 (below double precision next to the newest weight 1), are forgotten.
/// Requires γ ∈ (0, 1); γ = 1 is `no_discount`. Models `discount_scheme`.
///
///     dpb::geometric_discount discount{0.99};                 // γ = 0.99
///     std::size_t n = discount.effective_memory();            // N(0.99) = 461
///     dpb::discounted_bandit bandit(dpb::pair_pool::halves(phi), discount);
class geometric_discount {
 public:
  /// γ = 0.99, as in the published experiments.
  geometric_discount() : geometric_discount(0.99) {}
  explicit geometric_discount(double gamma) : gamma_(gamma) {
    if (!(gamma > 0.0 && gamma < 1.0))
      detail::fail("dpb::geometric_discount", "gamma = ", gamma, " must be in (0, 1) (use dpb::no_discount for 1)");
  }

  double gamma() const noexcept { return gamma_; }
  /// The recursive form V ← γV + XXᵀ + (1 − γ)λI uses this factor.
  double decay() const noexcept { return gamma_; }

  double weight(std::size_t age) const noexcept { return age < horizon() ? std::pow(gamma_, double(age)) : 0.0; }

  /// N(γ) of Definition 2.
  std::size_t effective_memory() const noexcept {
    // ln(1/(1−γ)) = −log1p(−γ): exact also for tiny γ, where 1 − γ rounds to 1.
    return static_cast<std::size_t>(std::ceil(-std::log1p(-gamma_) / (1.0 - gamma_)));
  }

  /// Σ_{a<t} γ^a = (1 − γ^t) / (1 − γ), written with expm1/log1p for γ near 1.
  double weight_sum(std::size_t t) const noexcept {
    return -std::expm1(double(t) * std::log(gamma_)) / (1.0 - gamma_);
  }

  /// Σ_{a≥N} γ^a = γ^N / (1 − γ), the factor of Lemma A1's drift bias.
  double tail_weight() const noexcept {
    return std::pow(gamma_, double(effective_memory())) / (1.0 - gamma_);
  }

  /// The first age whose weight γ^a falls below 1e-16.
  std::size_t horizon() const noexcept {
    return static_cast<std::size_t>(std::ceil(std::log(1e-16) / std::log(gamma_)));
  }

 private:
  double gamma_;
};

}  // namespace dpb
