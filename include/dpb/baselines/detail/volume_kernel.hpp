#pragma once
/// \file
/// The volume-removal scores of `dpb::volume_removal` in one pass per candidate tile: the margins,
/// 1 − e^{−|z|} and the two per-candidate sums are formed in registers with the candidates in the
/// vector lanes, so nothing is written to memory between the stages; its AVX2 twin gives
/// bit-identical scores (detail/tile_kernel.hpp).

#include <dpb/baselines/detail/packet_exp.hpp>
#include <dpb/baselines/detail/tile_kernel.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace dpb::detail {

/// Scores candidates [j0, j0 + tile_lanes) of x (d×K) under the samples w (d×M), packet
/// type V: with g_m = 1 − e^{−|z_m|} the two sums of `volume_removal` are (Σg ± Σ g sign z)/2,
/// so the score is max(0, (Σg − |Σ g sign z|)/2). `xt` is scratch for the tile's transpose.
/// Dim > 0 fixes d at compile time.
template <class V, int Dim>
[[gnu::always_inline]] inline void volume_tile(Eigen::Index d, Eigen::Index samples, const double* w,
                                               const double* x, Eigen::Index k, Eigen::Index j0, double* xt,
                                               double* score) {
  if constexpr (Dim > 0) d = Dim;
  constexpr int packets = tile_lanes / packet_traits<V>::lanes;
  using bits = typename packet_traits<V>::bits;
  constexpr std::uint64_t sign_bit = std::uint64_t{1} << 63;
  const Eigen::Index valid = std::min<Eigen::Index>(tile_lanes, k - j0);
  load_tile(d, x, k, j0, xt, [](Eigen::Index) { return 0.0; });  // padded lanes score 0 margins

  const V zero{};
  V total[packets], tilt[packets];
  for (int p = 0; p < packets; ++p) total[p] = tilt[p] = zero;
  for (Eigen::Index m = 0; m < samples; ++m) {
    V z[packets];
    tile_margins<V, Dim>(d, w + m * d, xt, z);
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
  alignas(64) double total_out[tile_lanes], tilt_out[tile_lanes];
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
  std::vector<double> xt(static_cast<std::size_t>(d * tile_lanes));
  for (Eigen::Index j0 = 0; j0 < k; j0 += tile_lanes) {
    if (d == 4) volume_tile<tile_packet, 4>(d, samples, w, x, k, j0, xt.data(), score);
    else volume_tile<tile_packet, 0>(d, samples, w, x, k, j0, xt.data(), score);
  }
}

#ifdef DPB_AVX2_DISPATCH
/// `volume_scores_portable` on 256-bit registers, for a build without AVX2 running on a processor
/// with it: the same operations per lane, so bit-identical scores.
__attribute__((target("avx2"))) inline void volume_scores_avx2(Eigen::Index d, Eigen::Index samples,
                                                               const double* w, const double* x, Eigen::Index k,
                                                               double* score) {
  std::vector<double> xt(static_cast<std::size_t>(d * tile_lanes));
  for (Eigen::Index j0 = 0; j0 < k; j0 += tile_lanes) {
    if (d == 4) volume_tile<tile_packet_avx2, 4>(d, samples, w, x, k, j0, xt.data(), score);
    else volume_tile<tile_packet_avx2, 0>(d, samples, w, x, k, j0, xt.data(), score);
  }
}
#endif

/// `volume_scores_portable`, or its AVX2 twin when the build lacks AVX2 and the processor has it
/// (`use_avx2()` says which).
inline void volume_scores(Eigen::Index d, Eigen::Index samples, const double* w, const double* x, Eigen::Index k,
                          double* score) {
#ifdef DPB_AVX2_DISPATCH
  if (use_avx2()) return volume_scores_avx2(d, samples, w, x, k, score);
#endif
  volume_scores_portable(d, samples, w, x, k, score);
}

}  // namespace dpb::detail
