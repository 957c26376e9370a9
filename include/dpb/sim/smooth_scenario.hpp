#pragma once
/// \file
/// `dpb::sim::smooth_scenario`: θ* walks in equal steps from θ₁* to θ₂* (the paper's §7.1).

#include <dpb/core/error.hpp>
#include <dpb/sim/random.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <string_view>
#include <utility>
#include <vector>

namespace dpb::sim {

/// The paper's smooth preference change (§7.1): `points` = P parameters on the segment from θ₁*
/// to θ₂*, p_k = normalise(θ₁* + k/(P−1)·(θ₂* − θ₁*)), k = 0, …, P−1; θ*_t = p_k for the k-th
/// block of `hold` rounds, and the last point p_{P−1} = θ₂*/‖θ₂*‖ is held for `tail` rounds.
/// With the paper's P = 10, hold = 30, tail = 120: nine changes (after rounds 30, 60, …, 270) and
/// T = 9·30 + 120 = 390 rounds. Models `scenario`.
/// Requires θ₁*, θ₂* of equal size, finite, with no point of the segment at 0 (θ₂* ≠ −cθ₁*),
/// P ≥ 2, hold ≥ 1, tail ≥ 1.
class smooth_scenario {
 public:
  static constexpr std::string_view name = "smooth";

  smooth_scenario(const Eigen::VectorXd& theta1, const Eigen::VectorXd& theta2, std::size_t points = 10,
                  std::size_t hold = 30, std::size_t tail = 120)
      : hold_(hold), tail_(tail) {
    constexpr std::string_view who = "dpb::sim::smooth_scenario";
    if (theta1.size() == 0 || theta1.size() != theta2.size())
      dpb::detail::fail(who, "theta1 has size ", theta1.size(), " and theta2 ", theta2.size(),
                        "; they must agree and be >= 1");
    if (!theta1.allFinite() || !theta2.allFinite()) dpb::detail::fail(who, "theta1 and theta2 must be finite");
    if (points < 2) dpb::detail::fail(who, "points = ", points, " must be >= 2");
    if (hold < 1) dpb::detail::fail(who, "hold = 0 must be >= 1");
    if (tail < 1) dpb::detail::fail(who, "tail = 0 must be >= 1");
    points_.reserve(points);
    for (std::size_t k = 0; k < points; ++k) {
      const double s = static_cast<double>(k) / static_cast<double>(points - 1);
      Eigen::VectorXd p = (1.0 - s) * theta1 + s * theta2;
      if (!(p.norm() > 0.0)) dpb::detail::fail(who, "point ", k, " of the segment is 0, so it has no direction");
      points_.push_back(p / p.norm());
    }
  }

  /// θ₁*, θ₂* drawn independently and uniformly on the unit sphere of ℝᵈ from `rng`
  /// (in that order), then the constructor above.
  template <class Generator>
  static smooth_scenario random(Eigen::Index d, Generator& rng, std::size_t points = 10, std::size_t hold = 30,
                                std::size_t tail = 120) {
    Eigen::VectorXd theta1 = random_unit_vector(d, rng);
    Eigen::VectorXd theta2 = random_unit_vector(d, rng);
    return smooth_scenario(theta1, theta2, points, hold, tail);
  }

  const Eigen::VectorXd& theta(std::size_t t) const noexcept {
    const std::size_t k = t == 0 ? 0 : (t - 1) / hold_;
    return points_[k < points_.size() ? k : points_.size() - 1];
  }
  std::size_t rounds() const noexcept { return (points_.size() - 1) * hold_ + tail_; }
  std::vector<std::size_t> change_points() const {
    std::vector<std::size_t> c;
    for (std::size_t k = 1; k < points_.size(); ++k) c.push_back(k * hold_);
    return c;
  }
  Eigen::Index dim() const noexcept { return points_.front().size(); }

  /// The P unit-norm parameters p_0 = θ₁*/‖θ₁*‖, …, p_{P−1} = θ₂*/‖θ₂*‖.
  const std::vector<Eigen::VectorXd>& points() const noexcept { return points_; }

 private:
  std::vector<Eigen::VectorXd> points_;
  std::size_t hold_;
  std::size_t tail_;
};

}  // namespace dpb::sim
