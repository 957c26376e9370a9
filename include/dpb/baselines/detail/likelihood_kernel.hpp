#pragma once
/// \file
/// The unweighted log-likelihood Σ_i log ℓ(ψ_iᵀw) of a posterior's answers in one pass, for the
/// likelihoods that have a packet form: the answers are laid out once per posterior update in
/// tiles of eight with the answers in the vector lanes (`answer_tiles`), so each of the sampler's
/// thousands of evaluations forms the margins, e^{−|z|} and the per-lane sums in registers with
/// no allocation. Every lane does the same arithmetic whatever the packet width, and a build
/// without AVX2 running on a processor with it takes an AVX2 twin that rounds exactly as the
/// portable kernel (no fused multiply-add), so the sums are bit-identical on both.

#include <dpb/baselines/clipped_exponential_likelihood.hpp>
#include <dpb/baselines/detail/packet_exp.hpp>
#include <dpb/baselines/detail/tile_kernel.hpp>
#include <dpb/baselines/logistic_likelihood.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace dpb::detail {

/// The per-answer term log ℓ(z) a kernel evaluates.
enum class margin_term {
  clipped,   ///< min(0, z): `clipped_exponential_likelihood`
  logistic,  ///< log σ(z) = −(max(−z, 0) + log(1 + e^{−|z|})): `logistic_likelihood`
};

/// Which kernel evaluates a likelihood's sums; `available` is false for a likelihood without one
/// (it keeps its own `sum_log_prob` over the margins).
template <class Likelihood>
struct likelihood_kernel_of {
  static constexpr bool available = false;
};
template <>
struct likelihood_kernel_of<clipped_exponential_likelihood> {
  static constexpr bool available = true;
  static constexpr margin_term term = margin_term::clipped;
};
template <>
struct likelihood_kernel_of<logistic_likelihood> {
  static constexpr bool available = true;
  static constexpr margin_term term = margin_term::logistic;
};

/// The answers ψ_i (columns of a d×n matrix) in tiles of `tile_lanes`: entry i of answer
/// 8t + l at data[(t·d + i)·8 + l]; the lanes past n in the last tile hold 0 and are masked.
struct answer_tiles {
  Eigen::Index d = 0;
  Eigen::Index n = 0;
  std::vector<double> data;

  template <class Psi>
  void assign(const Psi& psi) {
    d = psi.rows();
    n = psi.cols();
    const Eigen::Index tiles = (n + tile_lanes - 1) / tile_lanes;
    data.assign(static_cast<std::size_t>(tiles * d * tile_lanes), 0.0);
    for (Eigen::Index s = 0; s < n; ++s)
      for (Eigen::Index i = 0; i < d; ++i)
        data[static_cast<std::size_t>(((s / tile_lanes) * d + i) * tile_lanes + s % tile_lanes)] =
            psi(i, s);
  }
};

/// Σ_i log ℓ(ψ_iᵀw) over the answers of `a` (w has a.d entries) with packet type V. Lane l sums
/// answers l, l + 8, …; the lanes' sums are added in lane order at the end. For the logistic
/// term each lane multiplies its factors 1 + e^{−|z|} ∈ [1, 2] over 512 tiles and takes one log
/// per chunk (relative rounding ≤ ~512 ulps per product, below 1e-13 absolute after the log).
/// Dim > 0 fixes d = a.d at compile time.
template <margin_term Term, class V, int Dim>
[[gnu::always_inline]] inline double sum_log_likelihood_tiles(const answer_tiles& a, const double* w) {
  constexpr int width = packet_traits<V>::lanes;
  constexpr int packets = tile_lanes / width;
  static_assert(packets * width == tile_lanes);
  using bits = typename packet_traits<V>::bits;
  constexpr std::uint64_t sign_bit = std::uint64_t{1} << 63;
  const Eigen::Index d = Dim > 0 ? Dim : a.d, tiles = (a.n + tile_lanes - 1) / tile_lanes;
  const Eigen::Index ragged = a.n % tile_lanes;  // valid lanes of the last tile, 0 if it is full
  const V zero{};
  V lane_index[packets];
  lane_numbers(lane_index);

  V sum[packets], product[packets];
  alignas(64) double log_terms[tile_lanes] = {};
  for (int p = 0; p < packets; ++p) {
    sum[p] = zero;
    product[p] = zero + 1.0;
  }
  const double* x = a.data.data();
  for (Eigen::Index t = 0; t < tiles; ++t, x += d * tile_lanes) {
    V z[packets];
    tile_margins<V, Dim>(d, w, x, z);
    const bool masked = ragged != 0 && t == tiles - 1;
    for (int p = 0; p < packets; ++p) {
      if constexpr (Term == margin_term::clipped) {
        sum[p] += z[p] >= zero ? zero : z[p];  // a padded lane has z = 0 and adds 0; NaN stays NaN
      } else {
        const bits z_bits = __builtin_bit_cast(bits, z[p]);
        const V abs_z = __builtin_bit_cast(V, z_bits & ~sign_bit);
        V e;
        exp_neg_packet(abs_z, e);
        V factor = e + 1.0, hinge = z[p] < zero ? abs_z : zero;
        if (masked) factor = lane_index[p] < double(ragged) ? factor : zero + 1.0;
        sum[p] += hinge;  // a padded lane has z = 0: hinge 0
        product[p] *= factor;
      }
    }
    if constexpr (Term == margin_term::logistic) {
      if ((t + 1) % log_chunk == 0 || t == tiles - 1) {
        alignas(64) double prod[tile_lanes];
        std::memcpy(prod, product, sizeof prod);
        for (int l = 0; l < tile_lanes; ++l) log_terms[l] += std::log(prod[l]);
        for (int p = 0; p < packets; ++p) product[p] = zero + 1.0;
      }
    }
  }
  alignas(64) double lanes[tile_lanes];
  std::memcpy(lanes, sum, sizeof lanes);
  double total = 0.0;
  for (int l = 0; l < tile_lanes; ++l) total += lanes[l] + log_terms[l];
  return Term == margin_term::logistic ? -total : total;
}

/// `sum_log_likelihood_tiles` with the widest packet of the build (d = 4, the paper's, fixed at
/// compile time).
template <margin_term Term>
double sum_log_likelihood_portable(const answer_tiles& a, const double* w) {
  if (a.d == 4) return sum_log_likelihood_tiles<Term, tile_packet, 4>(a, w);
  return sum_log_likelihood_tiles<Term, tile_packet, 0>(a, w);
}

#ifdef DPB_AVX2_DISPATCH
/// `sum_log_likelihood_portable` on 256-bit registers, for a build without AVX2 running on a
/// processor with it: the same operations per lane, so bit-identical sums.
template <margin_term Term>
__attribute__((target("avx2"))) double sum_log_likelihood_avx2(const answer_tiles& a, const double* w) {
  if (a.d == 4) return sum_log_likelihood_tiles<Term, tile_packet_avx2, 4>(a, w);
  return sum_log_likelihood_tiles<Term, tile_packet_avx2, 0>(a, w);
}
#endif

/// Σ_i log ℓ(ψ_iᵀw): the portable kernel, or its AVX2 twin when the build lacks AVX2 and the
/// processor has it (`use_avx2()` says which).
template <margin_term Term>
double sum_log_likelihood(const answer_tiles& a, const double* w) {
#ifdef DPB_AVX2_DISPATCH
  if (use_avx2()) return sum_log_likelihood_avx2<Term>(a, w);
#endif
  return sum_log_likelihood_portable<Term>(a, w);
}

}  // namespace dpb::detail
