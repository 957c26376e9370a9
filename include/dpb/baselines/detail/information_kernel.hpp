#pragma once
/// \file
/// The mutual-information scores of `dpb::mutual_information` in one pass per candidate tile:
/// the margins, e^{−|z|}, and the three per-candidate sums are formed in registers, with the
/// candidates in the vector lanes, so nothing is written to memory between the stages and every
/// lane does the same arithmetic whatever the packet width. A build without AVX2 running on a
/// processor with it takes an AVX2 twin chosen at run time; the twin rounds exactly as the
/// portable kernel (same operations, no fused multiply-add), so the scores are bit-identical.

#include <dpb/baselines/detail/packet_exp.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <vector>

namespace dpb::detail {

/// Candidates scored together by the information kernel (the lanes of one tile).
inline constexpr int information_lanes = 8;

/// Samples per partial product Π(1 + e): 512 factors in [1, 2] stay below 2^512, and the
/// product's relative rounding error is at most ~512 ulps, below 1e-13 after the logarithm.
inline constexpr Eigen::Index information_log_chunk = 512;

/// The packet of the portable kernel: the widest vector of doubles the build compiles for (a
/// plain double without GCC/Clang vector extensions).
#if defined(__GNUC__)
#if defined(__AVX512F__)
typedef double information_packet __attribute__((vector_size(64)));
#elif defined(__AVX__)
typedef double information_packet __attribute__((vector_size(32)));
#else
typedef double information_packet __attribute__((vector_size(16)));
#endif
#else
using information_packet = double;
#endif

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
/// `xt` is scratch for the tile's transpose (d × information_lanes doubles). Dim > 0 fixes d at
/// compile time.
template <class V, int Dim>
[[gnu::always_inline]] inline void information_tile(Eigen::Index d, Eigen::Index samples, const double* w,
                                                    const double* x, Eigen::Index k, Eigen::Index j0, double* xt,
                                                    double* score) {
  if constexpr (Dim > 0) d = Dim;
  constexpr int width = packet_traits<V>::lanes;
  constexpr int packets = information_lanes / width;
  static_assert(packets * width == information_lanes);
  using bits = typename packet_traits<V>::bits;
  constexpr std::uint64_t sign_bit = std::uint64_t{1} << 63;
  const Eigen::Index valid = std::min<Eigen::Index>(information_lanes, k - j0);
  for (Eigen::Index i = 0; i < d; ++i)
    for (int l = 0; l < information_lanes; ++l)
      xt[i * information_lanes + l] = l < valid ? x[(j0 + l) * d + i] : 0.0;  // padded lanes score 0 margins

  const V zero{};
  V spread[packets], lean[packets], product[packets];
  alignas(64) double log_terms[information_lanes] = {};
  for (int p = 0; p < packets; ++p) spread[p] = lean[p] = zero;
  for (Eigen::Index m0 = 0; m0 < samples; m0 += information_log_chunk) {
    const Eigen::Index m1 = std::min(samples, m0 + information_log_chunk);
    for (int p = 0; p < packets; ++p) product[p] = zero + 1.0;
    for (Eigen::Index m = m0; m < m1; ++m) {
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
    alignas(64) double prod[information_lanes];
    std::memcpy(prod, product, sizeof prod);
    for (int l = 0; l < information_lanes; ++l) log_terms[l] += std::log(prod[l]);
  }
  alignas(64) double spread_out[information_lanes], lean_out[information_lanes];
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
  std::vector<double> xt(static_cast<std::size_t>(d * information_lanes));
  for (Eigen::Index j0 = 0; j0 < k; j0 += information_lanes) {
    if (d == 4) information_tile<information_packet, 4>(d, samples, w, x, k, j0, xt.data(), score);
    else information_tile<information_packet, 0>(d, samples, w, x, k, j0, xt.data(), score);
  }
}

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX2__)
#define DPB_INFORMATION_AVX2_DISPATCH 1
/// Four doubles in one AVX register.
typedef double information_packet_avx2 __attribute__((vector_size(32)));

/// `information_scores_portable` on 256-bit registers, for a build without AVX2 running on a
/// processor with it: the same operations per lane, so bit-identical scores.
__attribute__((target("avx2"))) inline void information_scores_avx2(Eigen::Index d, Eigen::Index samples,
                                                                    const double* w, const double* x,
                                                                    Eigen::Index k, double* score) {
  std::vector<double> xt(static_cast<std::size_t>(d * information_lanes));
  for (Eigen::Index j0 = 0; j0 < k; j0 += information_lanes) {
    if (d == 4) information_tile<information_packet_avx2, 4>(d, samples, w, x, k, j0, xt.data(), score);
    else information_tile<information_packet_avx2, 0>(d, samples, w, x, k, j0, xt.data(), score);
  }
}

/// Whether `information_scores` takes the AVX2 twin on this processor.
inline bool information_uses_avx2() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}
#else
/// Whether `information_scores` takes an AVX2 twin: never in a build that has no dispatch.
inline bool information_uses_avx2() { return false; }
#endif

/// `information_scores_portable`, or its AVX2 twin when the build lacks AVX2 and the processor has it.
inline void information_scores(Eigen::Index d, Eigen::Index samples, const double* w, const double* x,
                               Eigen::Index k, double* score) {
#ifdef DPB_INFORMATION_AVX2_DISPATCH
  if (information_uses_avx2()) return information_scores_avx2(d, samples, w, x, k, score);
#endif
  information_scores_portable(d, samples, w, x, k, score);
}

}  // namespace dpb::detail
