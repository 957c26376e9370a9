#pragma once
/// \file
/// The volume-removal scores of `dpb::volume_removal` in one pass per candidate tile: the margins,
/// 1 − e^{−|z|} and the two per-candidate sums are formed in registers with the candidates in the
/// vector lanes, as the information kernel does (detail/information_kernel.hpp), so nothing is
/// written to memory between the stages. A build without AVX2 running on a processor with it
/// takes an AVX2 twin chosen at run time that rounds exactly as the portable kernel.

#include <dpb/baselines/detail/information_kernel.hpp>
#include <dpb/baselines/detail/packet_exp.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

namespace dpb::detail {

/// Scores candidates [j0, j0 + information_lanes) of x (d×K) under the samples w (d×M), packet
/// type V: with g_m = 1 − e^{−|z_m|} the two sums of `volume_removal` are (Σg ± Σ g sign z)/2,
/// so the score is max(0, (Σg − |Σ g sign z|)/2). `xt` is scratch for the tile's transpose.
/// Dim > 0 fixes d at compile time.
template <class V, int Dim>
[[gnu::always_inline]] inline void volume_tile(Eigen::Index d, Eigen::Index samples, const double* w,
                                               const double* x, Eigen::Index k, Eigen::Index j0, double* xt,
                                               double* score) {
  if constexpr (Dim > 0) d = Dim;
  constexpr int width = packet_traits<V>::lanes;
  constexpr int packets = information_lanes / width;
  using bits = typename packet_traits<V>::bits;
  constexpr std::uint64_t sign_bit = std::uint64_t{1} << 63;
  const Eigen::Index valid = std::min<Eigen::Index>(information_lanes, k - j0);
  for (Eigen::Index i = 0; i < d; ++i)
    for (int l = 0; l < information_lanes; ++l)
      xt[i * information_lanes + l] = l < valid ? x[(j0 + l) * d + i] : 0.0;  // padded lanes score 0 margins

  const V zero{};
  V total[packets], tilt[packets];
  for (int p = 0; p < packets; ++p) total[p] = tilt[p] = zero;
  for (Eigen::Index m = 0; m < samples; ++m) {
    V z[packets];
    for (int p = 0; p < packets; ++p) z[p] = zero;
    for (Eigen::Index i = 0; i < d; ++i) {
      const double wi = w[m * d + i];
      for (int p = 0; p < packets; ++p) {
        V xi;
        std::memcpy(&xi, xt + i * information_lanes + p * width, sizeof(V));
        z[p] += wi * xi;
      }
    }
    for (int p = 0; p < packets; ++p) {
      // g sign z by z's sign bit (g = 0 at z = ±0, so the sign there does not matter).
      const bits z_bits = __builtin_bit_cast(bits, z[p]);
      const bits sign = z_bits & sign_bit;
      V e;
      exp_neg_packet(__builtin_bit_cast(V, z_bits ^ sign), e);
      const V gain = 1.0 - e;
      total[p] += gain;
      tilt[p] += __builtin_bit_cast(V, __builtin_bit_cast(bits, gain) ^ sign);
    }
  }
  alignas(64) double total_out[information_lanes], tilt_out[information_lanes];
  std::memcpy(total_out, total, sizeof total_out);
  std::memcpy(tilt_out, tilt, sizeof tilt_out);
  for (Eigen::Index l = 0; l < valid; ++l) {
    const double s = 0.5 * (total_out[l] - std::abs(tilt_out[l]));
    score[j0 + l] = s < 0.0 ? 0.0 : s;  // a rounding residue below 0 is 0; NaN stays NaN
  }
}

/// Scores all K candidates (x, d×K column-major) under the M samples (w, d×M column-major) into
/// score[0..K), with the packet width of the build (d = 4, the paper's, fixed at compile time).
/// Requires d ≥ 1, M ≥ 1.
inline void volume_scores_portable(Eigen::Index d, Eigen::Index samples, const double* w, const double* x,
                                   Eigen::Index k, double* score) {
  std::vector<double> xt(static_cast<std::size_t>(d * information_lanes));
  for (Eigen::Index j0 = 0; j0 < k; j0 += information_lanes) {
    if (d == 4) volume_tile<information_packet, 4>(d, samples, w, x, k, j0, xt.data(), score);
    else volume_tile<information_packet, 0>(d, samples, w, x, k, j0, xt.data(), score);
  }
}

#ifdef DPB_INFORMATION_AVX2_DISPATCH
#define DPB_VOLUME_AVX2_DISPATCH 1
/// `volume_scores_portable` on 256-bit registers, for a build without AVX2 running on a processor
/// with it: the same operations per lane, so bit-identical scores.
__attribute__((target("avx2"))) inline void volume_scores_avx2(Eigen::Index d, Eigen::Index samples,
                                                               const double* w, const double* x, Eigen::Index k,
                                                               double* score) {
  std::vector<double> xt(static_cast<std::size_t>(d * information_lanes));
  for (Eigen::Index j0 = 0; j0 < k; j0 += information_lanes) {
    if (d == 4) volume_tile<information_packet_avx2, 4>(d, samples, w, x, k, j0, xt.data(), score);
    else volume_tile<information_packet_avx2, 0>(d, samples, w, x, k, j0, xt.data(), score);
  }
}
#endif

/// `volume_scores_portable`, or its AVX2 twin when the build lacks AVX2 and the processor has it
/// (`information_uses_avx2()` says which).
inline void volume_scores(Eigen::Index d, Eigen::Index samples, const double* w, const double* x, Eigen::Index k,
                          double* score) {
#ifdef DPB_VOLUME_AVX2_DISPATCH
  if (information_uses_avx2()) return volume_scores_avx2(d, samples, w, x, k, score);
#endif
  volume_scores_portable(d, samples, w, x, k, score);
}

}  // namespace dpb::detail
