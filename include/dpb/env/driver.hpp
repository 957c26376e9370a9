#pragma once
/// \file
/// `dpb::env::driver`: the Driver environment of the paper (§6) — a car on a three-lane road next
/// to another car, with the four features lane, speed, heading and distance to the other car.
/// Its own dynamics, no external simulator. Documented in docs/env/driver.md.

#include <dpb/core/error.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/env/environment.hpp>
#include <dpb/env/trajectory_store.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <string_view>

namespace dpb::env {

/// One car's states after each step: column k = (x, y, θ, v) after step k + 1 (k = 0 … 49).
using driver_states = Eigen::Matrix<double, 4, 50>;

/// The robot car's controls: column s = (u₀ steer, u₁ acceleration), held for the 10 steps of
/// segment s (steps 10s … 10s + 9).
using driver_controls = Eigen::Matrix<double, 2, 5>;

/// Both cars' states over one rollout.
struct driver_rollout {
  driver_states robot;  ///< the car whose behaviour is being learned
  driver_states other;  ///< the other car, on its fixed schedule
};

/// Everything about one trajectory of a set: its random controls, the rollout and Φ.
struct driver_trajectory {
  driver_controls controls;
  driver_rollout rollout;
  Eigen::Vector4d features;
};

/// The Driver environment (paper §6; dynamics and features as in the batch active preference
/// learning experiments the paper takes it from). Models `environment`.
///
/// Car dynamics, state s = (x, y, θ, v), controls u = (u₀, u₁), integrated by forward Euler
/// s ← s + dt·f(s, u) with dt = 0.1 and no clipping inside the dynamics:
///   ẋ = v cos θ,  ẏ = v sin θ,  θ̇ = v u₀,  v̇ = u₁ − v  (friction 1).
/// Three lanes centred at x = −0.17, 0, 0.17. The robot starts at (0, −0.3, π/2, 0.4); the other
/// car starts at (0.17, 0, π/2, 0.41) and drives u = (0, 0.41) for steps 0–9, (1, 0.41) for
/// 10–19, (−1, 0.41) for 20–29, (0, 0.533) for 30–49. A trajectory is 50 steps; the robot's
/// controls are 5 segments of 10 steps, each (u₀, u₁) uniform on [−1, 1]².
///
/// Features, means over the 50 robot states s_k (and the other car's h_k at the same step):
///   Φ₀ lane    = mean exp(−30 min_c (x − c)²) over the lane centres c (1 on a lane centre),
///   Φ₁ speed   = mean (v − 1)²,
///   Φ₂ heading = mean sin θ (1 when driving straight up the road),
///   Φ₃ other   = mean exp(−(7(x − x_h)² + 3(y − y_h)²)) (1 on top of the other car).
/// The features are not rescaled.
class driver {
 public:
  static constexpr std::string_view name = "driver";
  static constexpr Eigen::Index steps = 50;          ///< steps per trajectory
  static constexpr Eigen::Index segments = 5;        ///< control segments per trajectory
  static constexpr Eigen::Index segment_steps = 10;  ///< steps per control segment
  static constexpr double dt = 0.1;                  ///< Euler time step
  static constexpr double friction = 1.0;            ///< v̇ = u₁ − friction·v
  static constexpr double lane_width = 0.17;
  static constexpr std::array<double, 3> lane_centres = {-0.17, 0.0, 0.17};
  /// Bounds of each sampled control, u₀ and u₁ alike.
  static constexpr double control_min = -1.0, control_max = 1.0;
  /// Trajectories in the paper's set: 40,000, paired into K = 20,000 queries.
  static constexpr Eigen::Index paper_set_size = 40000;
  /// Names of Φ₀ … Φ₃, for tables and plots.
  static constexpr std::array<std::string_view, 4> feature_names = {"lane", "speed", "heading", "other_car"};

  driver() {
    Eigen::Vector4d h = other_start();
    for (Eigen::Index k = 0; k < steps; ++k) {
      h = step(h, other_control(k));
      other_.col(k) = h;
    }
  }

  /// The robot car's initial state (x, y, θ, v) = (0, −0.3, π/2, 0.4).
  static Eigen::Vector4d robot_start() noexcept { return {0.0, -0.3, std::numbers::pi / 2, 0.4}; }
  /// The other car's initial state (0.17, 0, π/2, 0.41).
  static Eigen::Vector4d other_start() noexcept { return {0.17, 0.0, std::numbers::pi / 2, 0.41}; }

  /// The other car's control during step k (0 ≤ k < 50): its fixed schedule.
  static Eigen::Vector2d other_control(Eigen::Index k) {
    if (k < 0 || k >= steps) dpb::detail::fail("dpb::env::driver::other_control", "k = ", k, " must be in [0, 50)");
    if (k < 10) return {0.0, 0.41};
    if (k < 20) return {1.0, 0.41};
    if (k < 30) return {-1.0, 0.41};
    return {0.0, 0.533};
  }

  /// One forward-Euler step of the car dynamics: s + dt·f(s, u), f as in the class comment.
  static Eigen::Vector4d step(const Eigen::Vector4d& s, const Eigen::Vector2d& u) noexcept {
    const double v = s(3);
    return {s(0) + dt * v * std::cos(s(2)), s(1) + dt * v * std::sin(s(2)), s(2) + dt * v * u(0),
            s(3) + dt * (u(1) - friction * v)};
  }

  /// d = 4.
  Eigen::Index dim() const noexcept { return 4; }

  /// Every constant that shapes the features, with the sampler: the cache key of a trajectory set.
  std::string parameters() const {
    std::ostringstream p;
    p << "driver features v1; euler dt=" << number(dt) << " friction=" << number(friction) << " steps=" << steps
      << "; robot start=" << state_text(robot_start()) << "; controls " << segments << 'x' << segment_steps
      << " steps, (u0,u1)~U[" << number(control_min) << ',' << number(control_max)
      << ")^2 via uniform_real(mt19937_64(item_seed)), u0 then u1 per segment; other start="
      << state_text(other_start()) << " schedule";
    for (const Eigen::Index k : {0, 10, 20, 30}) {
      const Eigen::Vector2d u = other_control(k);
      p << " (" << number(u(0)) << ',' << number(u(1)) << ")x" << (k == 30 ? 20 : 10);
    }
    p << "; lanes";
    for (const double c : lane_centres) p << ' ' << number(c);
    p << "; features mean of exp(-30 min_c (x-c)^2), (v-1)^2, sin(theta), exp(-(7dx^2+3dy^2))";
    return p.str();
  }

  /// Both cars' 50 states for the robot controls `controls` (2×5: column s = (u₀, u₁) of segment
  /// s). Any finite controls are accepted (the dynamics do not clip); sampled ones lie in [−1, 1].
  driver_rollout rollout(const Eigen::Ref<const Eigen::MatrixXd>& controls) const {
    constexpr std::string_view who = "dpb::env::driver::rollout";
    if (controls.rows() != 2) dpb::detail::fail(who, "controls has ", controls.rows(), " rows but needs 2 (u0, u1)");
    if (controls.cols() != segments)
      dpb::detail::fail(who, "controls has ", controls.cols(), " columns but needs ", segments, " (one per segment)");
    dpb::detail::require_finite(who, "controls", controls);
    driver_rollout r;
    r.other = other_;
    Eigen::Vector4d s = robot_start();
    for (Eigen::Index k = 0; k < steps; ++k) {
      s = step(s, controls.col(k / segment_steps));
      r.robot.col(k) = s;
    }
    return r;
  }

  /// Φ of a rollout: the four means of the class comment. Requires finite states.
  Eigen::Vector4d features(const driver_rollout& r) const {
    constexpr std::string_view who = "dpb::env::driver::features";
    dpb::detail::require_finite(who, "rollout.robot", r.robot);
    dpb::detail::require_finite(who, "rollout.other", r.other);
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (Eigen::Index k = 0; k < steps; ++k) {
      const double x = r.robot(0, k), y = r.robot(1, k), theta = r.robot(2, k), v = r.robot(3, k);
      double nearest = std::numeric_limits<double>::infinity();
      for (const double c : lane_centres) nearest = std::min(nearest, (x - c) * (x - c));
      const double dx = x - r.other(0, k), dy = y - r.other(1, k);
      sum(0) += std::exp(-30.0 * nearest);
      sum(1) += (v - 1.0) * (v - 1.0);
      sum(2) += std::sin(theta);
      sum(3) += std::exp(-(7.0 * dx * dx + 3.0 * dy * dy));
    }
    return sum / static_cast<double>(steps);
  }

  /// Random robot controls: for each segment in order, u₀ then u₁, each uniform_real(rng, −1, 1).
  /// Requires: a generator of full 64-bit words (see uniform_real).
  template <std::uniform_random_bit_generator G>
  driver_controls sample_controls(G& rng) const {
    driver_controls u;
    for (Eigen::Index s = 0; s < segments; ++s) {
      u(0, s) = uniform_real(rng, control_min, control_max);
      u(1, s) = uniform_real(rng, control_min, control_max);
    }
    return u;
  }

  /// The trajectory of an item seed: controls from std::mt19937_64(item_seed), its rollout and Φ.
  driver_trajectory trajectory(std::uint64_t item_seed) const {
    std::mt19937_64 rng(item_seed);
    driver_trajectory t;
    t.controls = sample_controls(rng);
    t.rollout = rollout(t.controls);
    t.features = features(t.rollout);
    return t;
  }

  /// Φ of the trajectory of an item seed (= trajectory(item_seed).features). Const, thread-safe.
  Eigen::VectorXd sample_features(std::uint64_t item_seed) const { return trajectory(item_seed).features; }

  /// The other car's 50 states (the same in every rollout).
  const driver_states& other_states() const noexcept { return other_; }

 private:
  /// The shortest text that reads back as exactly x.
  static std::string number(double x) { return dpb::detail::shortest_decimal(x); }
  static std::string state_text(const Eigen::Vector4d& s) {
    std::ostringstream t;
    t << '(' << number(s(0)) << ',' << number(s(1)) << ',' << number(s(2)) << ',' << number(s(3)) << ')';
    return t.str();
  }

  driver_states other_;
};

static_assert(environment<driver>);

}  // namespace dpb::env
