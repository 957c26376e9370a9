#pragma once
/// \file
/// `dpb::sim::abrupt_scenario`: θ* jumps between a few parameters at given rounds (the paper's §7.2).

#include <dpb/core/error.hpp>
#include <dpb/sim/random.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

namespace dpb::sim {

/// Piecewise-constant θ*: θ*_t = θ_k for c_{k−1} < t ≤ c_k (c_0 = 0, c_P = T), with the P − 1
/// change points c_1 < … < c_{P−1} < T. The paper's Figure 3 has P = 3 parameters and changes
/// after rounds 100 and 200. Models `scenario`.
/// Requires P ≥ 1 finite non-zero parameters of one size, P − 1 strictly increasing change points
/// in [1, T).
class abrupt_scenario {
 public:
  static constexpr std::string_view name = "abrupt";

  abrupt_scenario(std::vector<Eigen::VectorXd> thetas, std::vector<std::size_t> change_points, std::size_t rounds)
      : thetas_(std::move(thetas)), changes_(std::move(change_points)), rounds_(rounds) {
    constexpr std::string_view who = "dpb::sim::abrupt_scenario";
    if (thetas_.empty()) dpb::detail::fail(who, "thetas is empty but needs at least 1 parameter");
    if (changes_.size() + 1 != thetas_.size())
      dpb::detail::fail(who, "change_points has ", changes_.size(), " entries but ", thetas_.size(),
                   " parameters need ", thetas_.size() - 1);
    for (std::size_t k = 0; k < thetas_.size(); ++k)
      if (thetas_[k].size() != thetas_[0].size() || thetas_[k].size() == 0 || !thetas_[k].allFinite() ||
          thetas_[k].norm() == 0.0)
        dpb::detail::fail(who, "thetas[", k, "] (size ", thetas_[k].size(), ") must be finite, non-zero and of size ",
                     thetas_[0].size());
    for (std::size_t k = 0; k < changes_.size(); ++k)
      if (changes_[k] < 1 || changes_[k] >= rounds_ || (k > 0 && changes_[k] <= changes_[k - 1]))
        dpb::detail::fail(who, "change_points[", k, "] = ", changes_[k], " must be increasing and in [1, rounds = ",
                     rounds_, ")");
  }

  /// The paper's abrupt scenario, with the jump sizes given: θ_1 uniform on the unit sphere; each
  /// next θ_{k+1} = cos φ_k θ_k + sin φ_k u_k, u_k a uniformly random unit vector orthogonal to θ_k
  /// and φ_k = 2 asin(j_k / 2), so that every θ_k has unit norm and ‖θ_{k+1} − θ_k‖ = j_k exactly.
  /// The paper reports jumps 1.267 and 1.775 for Driver. Requires d ≥ 2 and 0 < j_k ≤ 2.
  template <class Generator>
  static abrupt_scenario random(Eigen::Index d, Generator& rng, std::span<const double> jumps,
                                std::vector<std::size_t> change_points, std::size_t rounds) {
    constexpr std::string_view who = "dpb::sim::abrupt_scenario::random";
    if (d < 2) dpb::detail::fail(who, "d = ", d, " must be >= 2 for a jump of a unit vector");
    std::vector<Eigen::VectorXd> thetas{random_unit_vector(d, rng)};
    for (std::size_t k = 0; k < jumps.size(); ++k) {
      if (!(jumps[k] > 0.0 && jumps[k] <= 2.0))
        dpb::detail::fail(who, "jumps[", k, "] = ", jumps[k], " must be in (0, 2]");
      const Eigen::VectorXd& from = thetas.back();
      Eigen::VectorXd u;
      do {  // a random direction with the component along `from` removed
        u = random_unit_vector(d, rng);
        u -= u.dot(from) * from;
      } while (u.norm() < 1e-8);
      u.normalize();
      const double phi = 2.0 * std::asin(jumps[k] / 2.0);
      thetas.push_back(std::cos(phi) * from + std::sin(phi) * u);
    }
    return abrupt_scenario(std::move(thetas), std::move(change_points), rounds);
  }

  const Eigen::VectorXd& theta(std::size_t t) const noexcept {
    std::size_t k = 0;
    while (k < changes_.size() && t > changes_[k]) ++k;
    return thetas_[k];
  }
  std::size_t rounds() const noexcept { return rounds_; }
  std::vector<std::size_t> change_points() const { return changes_; }
  Eigen::Index dim() const noexcept { return thetas_.front().size(); }

  /// The parameters θ_1, …, θ_P in order.
  const std::vector<Eigen::VectorXd>& thetas() const noexcept { return thetas_; }

 private:
  std::vector<Eigen::VectorXd> thetas_;
  std::vector<std::size_t> changes_;
  std::size_t rounds_;
};

}  // namespace dpb::sim
