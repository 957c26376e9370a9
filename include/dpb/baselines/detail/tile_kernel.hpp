#pragma once
/// \file
/// What the baselines' packet kernels share (information, volume removal, the likelihood sums,
/// Max Regret's reward extremes): tiles of eight candidates, answers or trajectories with one per
/// vector lane, the packet type of the build and its AVX2 twin, and the pieces that load a tile.
///
/// Every kernel does the same operations in the same order in every lane, and a tile is eight
/// lanes whatever the packet width (four packets of two doubles with SSE2, two of four with
/// AVX2), so a kernel compiled for SSE2 and its twin compiled with `target("avx2")` (which does
/// not enable fused multiply-add) round identically: the twin is chosen at run time by
/// `use_avx2()` with bit-identical results.

#include <dpb/baselines/detail/packet_exp.hpp>
#include <dpb/detail/avx2.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstring>

namespace dpb::detail {

/// Lanes per tile.
inline constexpr int tile_lanes = 8;

/// Factors per partial product Π(1 + e) of a lane before its logarithm is taken: 512 factors in
/// [1, 2] stay below 2^512, and the product's relative rounding error is at most ~512 ulps, below
/// 1e-13 after the logarithm.
inline constexpr Eigen::Index log_chunk = 512;

/// The packet of the portable kernels: the widest vector of doubles the build compiles for (a
/// plain double without GCC/Clang vector extensions).
#if defined(__GNUC__)
#if defined(__AVX512F__)
typedef double tile_packet __attribute__((vector_size(64)));
#elif defined(__AVX__)
typedef double tile_packet __attribute__((vector_size(32)));
#else
typedef double tile_packet __attribute__((vector_size(16)));
#endif
#else
using tile_packet = double;
#endif

#ifdef DPB_AVX2_DISPATCH
/// The packet of the AVX2 twins.
using tile_packet_avx2 = avx2_v4;
#endif

/// Columns [j0, j0 + tile_lanes) of x (d×n, column-major) into xt (d × tile_lanes, lanes
/// innermost): xt[i·8 + l] = x(i, j0 + l). Lanes past n get `pad(i)`.
template <class Pad>
inline void load_tile(Eigen::Index d, const double* x, Eigen::Index n, Eigen::Index j0, double* xt, Pad&& pad) {
  for (Eigen::Index i = 0; i < d; ++i)
    for (int l = 0; l < tile_lanes; ++l) xt[i * tile_lanes + l] = j0 + l < n ? x[(j0 + l) * d + i] : pad(i);
}

/// The lane numbers 0 … 7 of a tile as its packets of type V.
template <class V>
[[gnu::always_inline]] inline void lane_numbers(V (&out)[tile_lanes / packet_traits<V>::lanes]) {
  constexpr int width = packet_traits<V>::lanes;
  alignas(64) constexpr double numbers[tile_lanes] = {0, 1, 2, 3, 4, 5, 6, 7};
  for (int p = 0; p < tile_lanes / width; ++p) std::memcpy(&out[p], numbers + p * width, sizeof(V));
}

/// The margins z = Σ_i w_i x_i of a tile (xt as `load_tile` lays it out) in packets of V, summed
/// in order of i from 0. Dim > 0 fixes d at compile time.
template <class V, int Dim>
[[gnu::always_inline]] inline void tile_margins(Eigen::Index d, const double* w, const double* xt,
                                                V (&z)[tile_lanes / packet_traits<V>::lanes]) {
  if constexpr (Dim > 0) d = Dim;
  constexpr int width = packet_traits<V>::lanes;
  constexpr int packets = tile_lanes / width;
  for (int p = 0; p < packets; ++p) z[p] = V{};
  for (Eigen::Index i = 0; i < d; ++i) {
    const double wi = w[i];
    for (int p = 0; p < packets; ++p) {
      V xi;
      std::memcpy(&xi, xt + i * tile_lanes + p * width, sizeof(V));
      z[p] += wi * xi;
    }
  }
}

/// Whether any lane of a comparison result is set (a plain bool for a plain-double packet).
template <class Mask>
[[gnu::always_inline]] inline bool any_lane(const Mask& m) {
  if constexpr (sizeof(Mask) == sizeof(bool)) {
    return bool(m);
  } else {
    bool any = false;
    for (std::size_t l = 0; l < sizeof(Mask) / sizeof(m[0]); ++l) any |= m[l] != 0;
    return any;
  }
}

}  // namespace dpb::detail
