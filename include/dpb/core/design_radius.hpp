#pragma once
/// \file
/// `dpb::design_radius`: a valid α_t computed from the learner's design (proofs/design_radius.md).

#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace dpb {

/// α★_t = (1/c_μ) [ ½ √(2 ln(n/δ) + ln det(Ṽ_t/λ)) + λS / √λ_min(V_t) + √(ρ_t · R_t) ]
/// with the `design_statistics` Ṽ_t (squared-weight design), λ_min(V_t), ρ_t (`old_share`) and
/// R_t (`old_range`). proofs/design_radius.md proves ‖θ̂_t − θ*_t‖_{V_t} ≤ α★_t with probability
/// ≥ 1 − δ at each round t whose last N(γ) rounds saw no change of θ* (Definition 2), and at every
/// such round t ≤ n at once when built with `rounds` = n (a union bound: δ/n per round). The
/// score of eq. (4) is unchanged: the norm is still ‖X‖_{V_t⁻¹}. At the published settings it
/// is 0.28–0.37 of Theorem 1's α_t (median 0.29) at a fixed round (docs/theory.md).
/// Like Theorem 1 it covers only rounds whose last N(γ) rounds saw no change of θ*.
/// Models `design_aware_radius`; `alpha(in)` alone is the same bound with every statistic at its
/// worst case (ln det(Ṽ_t/λ) ≤ d ln(1 + D² W_t/(dλ)) with W_t = Σ_{a<t} w(a), λ_min ≥ λ, ρ_t ≤ min(1, D² Σ_{a≥N} w(a)/λ),
/// R_t ≤ Σ_{a≥N} w(a)).
///
///     using valid = dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::design_radius>;
///     valid bandit(dpb::pair_pool::halves(phi), dpb::geometric_discount{0.99},
///                  dpb::design_radius{/*rounds=*/600});            // valid at every round t ≤ 600 at once
///     std::vector<dpb::query> batch = bandit.ask(10);              // eq. (4) with α★_t at full width
class design_radius {
 public:
  /// The bound at each round on its own, as Theorem 1.
  design_radius() = default;
  /// `rounds` ≥ 1: the number of rounds the bound must hold at simultaneously.
  explicit design_radius(std::size_t rounds) : rounds_(rounds) {
    if (rounds < 1) detail::fail("dpb::design_radius", "rounds = ", rounds, " must be >= 1");
  }

  /// α★_t at the learner's design.
  double alpha(const radius_inputs& in, const design_statistics& s) const {
    const double noise = 0.5 * std::sqrt(2.0 * std::log(double(rounds_) / in.delta) + s.log_det_squared);
    const double prior = in.lambda * in.S / std::sqrt(s.min_eigenvalue);
    const double drift = std::sqrt(s.old_share * s.old_range);
    return (noise + prior + drift) / in.c_mu;
  }

  /// α★_t for the worst design the inputs allow (≥ `alpha(in, s)` for every design with ‖X‖ ≤ D).
  double alpha(const radius_inputs& in) const {
    const double d = double(in.d);
    design_statistics worst;
    worst.log_det_squared = d * std::log1p(in.D * in.D * in.weight_sum / (d * in.lambda));
    worst.min_eigenvalue = in.lambda;
    worst.old_share = std::min(1.0, in.D * in.D * in.tail_weight / in.lambda);  // ρ ≤ tr V^old / λ_min(V)
    worst.old_range = in.tail_weight;
    return alpha(in, worst);
  }

  std::size_t rounds() const noexcept { return rounds_; }

 private:
  std::size_t rounds_ = 1;
};

}  // namespace dpb
