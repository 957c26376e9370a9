#pragma once
/// \file
/// `dpb::bandit_options`: the constants of Algorithm 1 that are not policies, and their checks.

#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

namespace dpb {

/// The constants of Algorithm 1 that are not policies.
struct bandit_options {
  double lambda = 1.0;          ///< λ > 0, the regulariser of eq. (5) and V_0 = λI
  double delta = 0.1;           ///< δ ∈ (0, 1), Theorem 1 holds with probability 1 − δ
  double S = 1.0;               ///< S > 0, the bound ‖θ*‖ ≤ S and the constraint of eq. (5)
  std::optional<double> D = std::nullopt;     ///< D > 0, the bound ‖X‖ ≤ D; default: the largest ‖X‖ of the pool
  std::optional<double> c_mu = std::nullopt;  ///< c_μ > 0 of Definition 1; default: the link's min_slope(S·D)
  /// Eq. (5) sums the newest `exact_answers` answers one by one. An older answer, whose weight is
  /// then below γ^exact_answers, enters as the second-order Taylor model of its term at the θ̂ of
  /// the round it aged out, discounted on from there; so `tell` costs O(exact_answers · d²)
  /// however long the learner runs. Needs a discount with decay γ < 1. Default for such a
  /// discount: the first age a with γ^a < 10⁻⁴ (917 for γ = 0.99, 2·N(γ) = 922), so the modelled
  /// answers hold less than 10⁻⁴ of the weight; every answer otherwise. A value at or beyond the
  /// discount's horizon sums every answer that carries weight. docs/theory.md bounds the effect
  /// on θ̂.
  std::optional<std::size_t> exact_answers = std::nullopt;
  /// When set, the first batch (before any answer) is b distinct uniformly random candidates
  /// (score 0) drawn by std::mt19937_64 from this seed, as every baseline's first batch is,
  /// instead of eq. (4) at θ̂ = 0. The published experiment code starts DPB so; the paper's text
  /// does not say (docs/reproduction.md, "Paper, published code and dpb").
  std::optional<std::uint64_t> first_batch_seed = std::nullopt;
  /// When true, θ̂ is rescaled to unit norm after every solve of eq. (5) (unless it is 0), and
  /// that unit vector is what `theta_hat()` returns and what eq. (4) ranks with, as the published
  /// experiment code does. The solve itself still starts from, and ages answers at, the solution
  /// of eq. (5). m_CS and m_SR do not change with the norm; eq. (4)'s balance of |Xᵀθ̂| against
  /// α_t ‖X‖_{V⁻¹} does.
  bool normalise_theta = false;
};

namespace detail {

/// `exact_answers` for "every answer": a discount without decay keeps every weight.
inline constexpr Eigen::Index every_answer = std::numeric_limits<Eigen::Index>::max();

/// `o` if every option is in range; else dpb::invalid_argument naming `who`, the option and its value.
inline bandit_options validated(std::string_view who, const bandit_options& o) {
  constexpr double tiny = std::numeric_limits<double>::min();  // the smallest normal double
  if (!(o.lambda > 0.0) || !std::isfinite(o.lambda)) fail(who, "lambda = ", o.lambda, " must be finite and > 0");
  if (o.lambda < tiny) fail(who, "lambda = ", o.lambda, " must be at least ", tiny, " (not subnormal)");
  if (!(o.delta > 0.0 && o.delta < 1.0)) fail(who, "delta = ", o.delta, " must be in (0, 1)");
  if (o.delta < tiny) fail(who, "delta = ", o.delta, " must be at least ", tiny, " (not subnormal)");
  if (!(o.S > 0.0) || !std::isfinite(o.S)) fail(who, "S = ", o.S, " must be finite and > 0");
  if (o.D && (!(*o.D > 0.0) || !std::isfinite(*o.D))) fail(who, "D = ", *o.D, " must be finite and > 0");
  if (o.c_mu && (!(*o.c_mu > 0.0) || !std::isfinite(*o.c_mu)))
    fail(who, "c_mu = ", *o.c_mu, " must be finite and > 0");
  if (o.exact_answers && *o.exact_answers < 1)
    fail(who, "exact_answers = ", *o.exact_answers, " must be >= 1");
  return o;
}

/// The factor of the weights, 1 for a discount that is not geometric.
template <discount_scheme Discount>
double decay_of(const Discount& discount) {
  if constexpr (geometric_discount_scheme<Discount>) return discount.decay();
  else return 1.0;
}

/// The newest answers eq. (5) sums one by one (`bandit_options::exact_answers`); by default
/// the first age a at which decay^a < 10⁻⁴.
template <discount_scheme Discount>
Eigen::Index exact_window(std::string_view who, const Discount& discount, const bandit_options& o) {
  const double decay = decay_of(discount);
  if (!(decay < 1.0)) {
    if (o.exact_answers)
      fail(who, "exact_answers = ", *o.exact_answers,
           " needs a discount with decay < 1 (this one keeps every weight, so a model of old answers would never fade)");
    return every_answer;
  }
  const std::size_t n = o.exact_answers ? *o.exact_answers
                                        : static_cast<std::size_t>(std::ceil(std::log(1e-4) / std::log(decay)));
  return n >= std::size_t(every_answer) ? every_answer : Eigen::Index(n);
}

/// The checks of the constants a bandit derives from its options and pool (`in` at round 0):
/// D and c_μ finite and > 0, c_μ at most the link's largest slope `top_slope` = μ̇(0), and α_t
/// finite at the first round and at the discount's horizon. dpb::invalid_argument naming `who`.
template <confidence_radius Radius, discount_scheme Discount>
void check_constants(std::string_view who, radius_inputs in, double top_slope, const Radius& radius,
                     const Discount& discount) {
  if (!(in.D > 0.0) || !std::isfinite(in.D))
    fail(who, "D = ", in.D, " must be finite and > 0 (the largest ‖X‖ of the pool when not given)");
  if (!(in.c_mu > 0.0) || !std::isfinite(in.c_mu))
    fail(who, "c_mu = ", in.c_mu, " must be finite and > 0 (S·D = ", in.S * in.D, ")");
  if (in.c_mu > top_slope)
    fail(who, "c_mu = ", in.c_mu, " must be at most the link's largest slope mu'(0) = ", top_slope,
         " (c_mu is a lower bound on the slope)");
  for (const std::size_t t : {std::size_t(1), discount.horizon()}) {
    in.t = t;
    in.weight_sum = discount.weight_sum(t);
    if (const double a = radius.alpha(in); !std::isfinite(a) || a < 0.0)
      fail(who, "the radius at round ", t, " is ", a, " with lambda = ", in.lambda, ", delta = ", in.delta,
           ", S = ", in.S, ", D = ", in.D, ", c_mu = ", in.c_mu, ": the options leave the range where alpha_t is finite");
  }
}

}  // namespace detail
}  // namespace dpb
