#pragma once
/// \file
/// `dpb::sim::static_scenario`: θ* never changes (the paper's §7.3 sanity check).

#include <dpb/core/error.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <string_view>
#include <utility>
#include <vector>

namespace dpb::sim {

/// θ*_t = θ for every round t ≤ T. Models `scenario`; the simplest model, and the template for a
/// user's own. Requires θ finite and non-zero, T ≥ 1.
class static_scenario {
 public:
  static constexpr std::string_view name = "static";

  static_scenario(Eigen::VectorXd theta, std::size_t rounds) : theta_(std::move(theta)), rounds_(rounds) {
    if (theta_.size() == 0 || !theta_.allFinite() || theta_.norm() == 0.0)
      dpb::detail::fail("dpb::sim::static_scenario", "theta (size ", theta_.size(), ") must be finite and non-zero");
    if (rounds_ < 1) dpb::detail::fail("dpb::sim::static_scenario", "rounds = 0 must be >= 1");
  }

  const Eigen::VectorXd& theta(std::size_t) const noexcept { return theta_; }
  std::size_t rounds() const noexcept { return rounds_; }
  std::vector<std::size_t> change_points() const { return {}; }
  Eigen::Index dim() const noexcept { return theta_.size(); }

 private:
  Eigen::VectorXd theta_;
  std::size_t rounds_;
};

}  // namespace dpb::sim
