#pragma once
/// \file
/// The mutual-information scores of `dpb::mutual_information` in one pass per candidate tile:
/// the margins, e^{−|z|}, and the three per-candidate sums are formed in registers, with the
/// candidates in the vector lanes, so nothing is written to memory between the stages and every
/// lane does the same arithmetic whatever the packet width. A build without AVX2 running on a
/// processor with it takes an AVX2 twin chosen at run time; the twin rounds exactly as the
/// portable kernel (same operations, no fused multiply-add), so the scores are bit-identical.

#include <dpb/baselines/detail/packet_exp.hpp>
#include <dpb/baselines/detail/tile_kernel.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <vector>

namespace dpb::detail {

/// The information in bits of one candidate from its sums over the M samples (see
/// `mutual_information`): `log_terms` = Σ log(1 + e_m), `spread` = Σ |z_m| q_m, `lean` =
/// Σ sign(z_m)(1/2 − q_m). A value below 0 by rounding is reported as 0; NaN stays NaN.
inline double information_bits(double log_terms, double spread, double lean, double m, double log_m) {
  const auto xlogx = [](double v) { return v > 0.0 ? v * std::log(v) : 0.0; };
  const double plogp = -(log_terms + spread);
  const double s_a = 0.5 * m + lean;
  const double s_b = m - s_a;
  const double nats = log_m + (plogp - xlogx(s_a) - xlogx(s_b)) / m;
  const double info = nats / std::numbers::ln2;
  return info < 0.0 ? 0.0 : info;
}

/// Scores candidates [j0, j0 + lanes) (columns of x, d×K) under the samples w (d×M), packet type V.
/// `xt` is scratch for the tile's transpose (d × tile_lanes doubles). Dim > 0 fixes d at
/// compile time.
template <class V, int Dim>
[[gnu::always_inline]] inline void information_tile(Eigen::Index d, Eigen::Index samples, const double* w,
                                                    const double* x, Eigen::Index k, Eigen::Index j0, double* xt,
                                                    double* score) {
  if constexpr (Dim > 0) d = Dim;
  constexpr int packets = tile_lanes / packet_traits<V>::lanes;
  using bits = typename packet_traits<V>::bits;
  constexpr std::uint64_t sign_bit = std::uint64_t{1} << 63;
  const Eigen::Index valid = std::min<Eigen::Index>(tile_lanes, k - j0);
  load_tile(d, x, k, j0, xt, [](Eigen::Index) { return 0.0; });  // padded lanes score 0 margins

  const V zero{};
  V spread[packets], lean[packets], product[packets];
  alignas(64) double log_terms[tile_lanes] = {};
  for (int p = 0; p < packets; ++p) spread[p] = lean[p] = zero;
  for (Eigen::Index m0 = 0; m0 < samples; m0 += log_chunk) {
    const Eigen::Index m1 = std::min(samples, m0 + log_chunk);
    for (int p = 0; p < packets; ++p) product[p] = zero + 1.0;
    for (Eigen::Index m = m0; m < m1; ++m) {
      V z[packets];
      tile_margins<V, Dim>(d, w + m * d, xt, z);
      for (int p = 0; p < packets; ++p) {
        // With e = e^{−|z|}: q = e/(1 + e) is the less likely answer's probability. |z| and
        // sign(z)·(1/2 − q) by the sign bit (z = −0 gives −0 in lean: the same sums).
        const bits z_bits = __builtin_bit_cast(bits, z[p]);
        const bits sign = z_bits & sign_bit;
        const V abs_z = __builtin_bit_cast(V, z_bits ^ sign);
        V e;
        exp_neg_packet(abs_z, e);
        const V one_e = e + 1.0;
        const V q = e / one_e;
        product[p] *= one_e;
        spread[p] += abs_z * q;
        const V half_q = 0.5 - q;
        lean[p] += __builtin_bit_cast(V, __builtin_bit_cast(bits, half_q) ^ sign);
      }
    }
    alignas(64) double prod[tile_lanes];
    std::memcpy(prod, product, sizeof prod);
    for (int l = 0; l < tile_lanes; ++l) log_terms[l] += std::log(prod[l]);
  }
  alignas(64) double spread_out[tile_lanes], lean_out[tile_lanes];
  std::memcpy(spread_out, spread, sizeof spread_out);
  std::memcpy(lean_out, lean, sizeof lean_out);
  const double m = static_cast<double>(samples);
  const double log_m = std::log(m);
  for (Eigen::Index l = 0; l < valid; ++l)
    score[j0 + l] = information_bits(log_terms[l], spread_out[l], lean_out[l], m, log_m);
}

/// Scores all K candidates (x, d×K column-major) under the M samples (w, d×M column-major)
/// into score[0..K), with the packet width of the build (d = 4, the paper's, fixed at compile
/// time). Requires d ≥ 1, M ≥ 1.
inline void information_scores_portable(Eigen::Index d, Eigen::Index samples, const double* w, const double* x,
                                        Eigen::Index k, double* score) {
  std::vector<double> xt(static_cast<std::size_t>(d * tile_lanes));
  for (Eigen::Index j0 = 0; j0 < k; j0 += tile_lanes) {
    if (d == 4) information_tile<tile_packet, 4>(d, samples, w, x, k, j0, xt.data(), score);
    else information_tile<tile_packet, 0>(d, samples, w, x, k, j0, xt.data(), score);
  }
}

#ifdef DPB_AVX2_DISPATCH
/// `information_scores_portable` on 256-bit registers, for a build without AVX2 running on a
/// processor with it: the same operations per lane, so bit-identical scores.
__attribute__((target("avx2"))) inline void information_scores_avx2(Eigen::Index d, Eigen::Index samples,
                                                                    const double* w, const double* x,
                                                                    Eigen::Index k, double* score) {
  std::vector<double> xt(static_cast<std::size_t>(d * tile_lanes));
  for (Eigen::Index j0 = 0; j0 < k; j0 += tile_lanes) {
    if (d == 4) information_tile<tile_packet_avx2, 4>(d, samples, w, x, k, j0, xt.data(), score);
    else information_tile<tile_packet_avx2, 0>(d, samples, w, x, k, j0, xt.data(), score);
  }
}
#endif

/// `information_scores_portable`, or its AVX2 twin when the build lacks AVX2 and the processor has it.
inline void information_scores(Eigen::Index d, Eigen::Index samples, const double* w, const double* x,
                               Eigen::Index k, double* score) {
#ifdef DPB_AVX2_DISPATCH
  if (use_avx2()) return information_scores_avx2(d, samples, w, x, k, score);
#endif
  information_scores_portable(d, samples, w, x, k, score);
}

}  // namespace dpb::detail
