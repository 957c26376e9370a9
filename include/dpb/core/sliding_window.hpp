#pragma once
/// \file
/// `dpb::sliding_window`: the last W observations weigh 1, older ones 0.

#include <dpb/core/error.hpp>

#include <algorithm>
#include <cstddef>

namespace dpb {

/// A hard window: weight(a) = 1 for a < W, else 0. N = W (θ* must hold still for W rounds), and
/// nothing older than W enters the estimate, so the drift-bias term vanishes (tail_weight() = 0).
/// Models `discount_scheme`.
///
///     dpb::preference_bandit<dpb::logistic_link, dpb::sliding_window> bandit(
///         dpb::pair_pool::halves(phi), dpb::sliding_window{200});   // only the last W = 200 answers count
class sliding_window {
 public:
  explicit sliding_window(std::size_t window) : window_(window) {
    if (window == 0) detail::fail("dpb::sliding_window", "W = 0 must be >= 1");
  }

  std::size_t window() const noexcept { return window_; }
  static constexpr double decay() noexcept { return 1.0; }
  double weight(std::size_t age) const noexcept { return age < window_ ? 1.0 : 0.0; }
  std::size_t effective_memory() const noexcept { return window_; }
  double weight_sum(std::size_t t) const noexcept { return double(std::min(t, window_)); }
  static constexpr double tail_weight() noexcept { return 0.0; }
  std::size_t horizon() const noexcept { return window_; }

 private:
  std::size_t window_;
};

}  // namespace dpb
