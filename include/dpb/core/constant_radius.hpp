#pragma once
/// \file
/// `dpb::constant_radius`: a fixed width α.

#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>

#include <cmath>

namespace dpb {

/// α_t = α for every t: the simplest `confidence_radius`, and the template for a user's own.
///
///     dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::constant_radius> bandit(
///         dpb::pair_pool::halves(phi), dpb::geometric_discount{0.99}, dpb::constant_radius{0.5});
///     std::vector<dpb::query> batch = bandit.ask(10);   // eq. (4) with α_t = 0.5 in every round
class constant_radius {
 public:
  explicit constant_radius(double alpha = 1.0) : alpha_(alpha) {
    if (!(alpha >= 0.0) || !std::isfinite(alpha))
      detail::fail("dpb::constant_radius", "alpha = ", alpha, " must be finite and >= 0");
  }
  double alpha(const radius_inputs&) const noexcept { return alpha_; }

 private:
  double alpha_;
};

}  // namespace dpb
