#pragma once
/// \file
/// `dpb::scaled<R>`: c times another radius.

#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>

#include <cmath>
#include <utility>

namespace dpb {

/// c · α_t of the radius R. The published experiments used scaled<theorem1_radius>{{}, 0.5}:
/// Theorem 1's width is conservative (docs/theory.md shows by how much). Models `confidence_radius`,
/// and `design_aware_radius` when R does.
///
///     using half_width = dpb::scaled<dpb::theorem1_radius>;   // the published width: 0.5 · α_t
///     dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, half_width> bandit(
///         dpb::pair_pool::halves(phi), dpb::geometric_discount{0.99}, half_width{{}, 0.5});
template <confidence_radius R>
class scaled {
 public:
  explicit scaled(R radius = R{}, double factor = 1.0) : radius_(std::move(radius)), factor_(factor) {
    if (!(factor >= 0.0) || !std::isfinite(factor))
      detail::fail("dpb::scaled", "factor = ", factor, " must be finite and >= 0");
  }
  double alpha(const radius_inputs& in) const { return factor_ * radius_.alpha(in); }
  /// c times R's width at the learner's design (when R reads it).
  double alpha(const radius_inputs& in, const design_statistics& s) const
    requires design_aware_radius<R>
  {
    return factor_ * radius_.alpha(in, s);
  }
  double factor() const noexcept { return factor_; }
  const R& base() const noexcept { return radius_; }

 private:
  R radius_;
  double factor_;
};

}  // namespace dpb
