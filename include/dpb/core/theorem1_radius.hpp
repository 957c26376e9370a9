#pragma once
/// \file
/// `dpb::theorem1_radius`: α_t as Theorem 1 prints it.

#include <dpb/core/concepts.hpp>

#include <cmath>

namespace dpb {

/// α_t = (1/c_μ) √(2 ln(1/δ) + d ln(1 + D² Σ_{a<t} w(a) / (dλ)))
///       + √λ S / c_μ + S D² (Σ_{a≥N} w(a)) / (c_μ √λ).
/// For geometric weights Σ_{a<t} w(a) = (1 − γ^t)/(1 − γ) and Σ_{a≥N} w(a) = γ^N/(1 − γ), which
/// is Theorem 1's formula term by term. (Lemma A1 bounds the drift bias by twice the last term
/// before the 1/c_μ of (A6) is applied, so the printed drift term is half of what the lemma
/// supports; proofs/theorem1.md shows the printed term still holds for both shipped links.)
/// Models `confidence_radius`.
///
///     dpb::radius_inputs in{.t = 300, .d = 4, .lambda = 1, .delta = 0.7, .S = 1, .D = 1.4,
///                           .c_mu = 0.2, .weight_sum = g.weight_sum(300), .tail_weight = g.tail_weight()};
///     double alpha = dpb::theorem1_radius{}.alpha(in);   // g: a dpb::geometric_discount
struct theorem1_radius {
  static double alpha(const radius_inputs& in) {
    const double d = double(in.d);
    const double log_det = d * std::log1p(in.D * in.D * in.weight_sum / (d * in.lambda));
    const double noise = std::sqrt(2.0 * std::log(1.0 / in.delta) + log_det) / in.c_mu;
    const double prior = std::sqrt(in.lambda) * in.S / in.c_mu;
    const double drift = in.S * in.D * in.D * in.tail_weight / (in.c_mu * std::sqrt(in.lambda));
    return noise + prior + drift;
  }
};

}  // namespace dpb
