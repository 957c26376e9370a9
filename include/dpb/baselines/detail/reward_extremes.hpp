#pragma once
/// \file
/// Each posterior sample's best and worst reward over a trajectory set, for `dpb::max_regret`:
/// the rewards w_mᵀΦ(ξ) are formed tile by tile with the trajectories in the vector lanes and
/// folded into per-sample, per-lane running extremes in registers, so the M×N rewards are never
/// stored. A build without AVX2 running on a processor with it takes an AVX2 twin that does the
/// same operations per lane, so the extremes and their indices are identical.

#include <dpb/baselines/detail/tile_kernel.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

namespace dpb::detail {

/// The extremes of one sample's rewards: the largest, the lowest trajectory index attaining it,
/// and the smallest. `nan` is set when a reward is NaN.
struct reward_extreme {
  double top;
  Eigen::Index best;
  double bottom;
  bool nan;
};

/// For each sample m (column of w, d×M) the extremes of w_mᵀφ_j over the columns j of phi (d×N,
/// N ≥ 1), packet type V. Lane l of tile t holds trajectory 8t + l; a lane keeps its first
/// strict maximum, so across lanes the lowest index among equal maxima is the first attaining one.
/// Dim > 0 fixes d at compile time.
template <class V, int Dim>
[[gnu::always_inline]] inline void reward_extremes_tiles(Eigen::Index d, Eigen::Index samples, const double* w,
                                                         const double* phi, Eigen::Index n,
                                                         std::vector<reward_extreme>& out) {
  if constexpr (Dim > 0) d = Dim;
  constexpr int packets = tile_lanes / packet_traits<V>::lanes;
  const V zero{};
  using mask = decltype(zero < zero);  // the lanewise comparison result
  V lane_index[packets];
  lane_numbers(lane_index);

  // Per sample and lane: the running maximum, its trajectory index and the running minimum.
  const auto m_count = static_cast<std::size_t>(samples);
  std::vector<double> hi(m_count * tile_lanes, -std::numeric_limits<double>::infinity());
  std::vector<double> lo(m_count * tile_lanes, std::numeric_limits<double>::infinity());
  std::vector<double> at(m_count * tile_lanes, 0.0);
  // Trajectories go through in blocks of `block` tiles, transposed once into xt (tile t of the
  // block at t·d·8, lanes innermost); each sample then runs over the block with its extremes in
  // registers.
  constexpr Eigen::Index block = 64;
  std::vector<double> xt(static_cast<std::size_t>(block * d * tile_lanes));
  mask nan{};
  for (Eigen::Index b0 = 0; b0 < n; b0 += block * tile_lanes) {
    const Eigen::Index tiles = std::min<Eigen::Index>(block, (n - b0 + tile_lanes - 1) / tile_lanes);
    // Lanes past the last trajectory repeat it: the same rewards, so no extreme changes, and on
    // a tie the real trajectory's lower index wins.
    for (Eigen::Index t = 0; t < tiles; ++t)
      load_tile(d, phi, n, b0 + t * tile_lanes, xt.data() + t * d * tile_lanes,
                [&](Eigen::Index i) { return phi[(n - 1) * d + i]; });
    for (std::size_t m = 0; m < m_count; ++m) {
      const double* wm = w + static_cast<Eigen::Index>(m) * d;
      const std::size_t k = m * tile_lanes;
      V h[packets], a[packets], b[packets];
      std::memcpy(h, hi.data() + k, sizeof h);
      std::memcpy(a, at.data() + k, sizeof a);
      std::memcpy(b, lo.data() + k, sizeof b);
      for (Eigen::Index t = 0; t < tiles; ++t) {
        const double* x = xt.data() + t * d * tile_lanes;
        const Eigen::Index j0 = b0 + t * tile_lanes;
        V rs[packets];
        tile_margins<V, Dim>(d, wm, x, rs);
        for (int p = 0; p < packets; ++p) {
          const V r = rs[p];
          nan |= r != r;
          const mask up = r > h[p];
          h[p] = up ? r : h[p];
          a[p] = up ? lane_index[p] + double(j0) : a[p];
          b[p] = r < b[p] ? r : b[p];
        }
      }
      std::memcpy(hi.data() + k, h, sizeof h);
      std::memcpy(at.data() + k, a, sizeof a);
      std::memcpy(lo.data() + k, b, sizeof b);
    }
  }
  const bool any_nan = any_lane(nan);
  out.resize(m_count);
  for (std::size_t m = 0; m < m_count; ++m) {
    const double* h = hi.data() + m * tile_lanes;
    const double* a = at.data() + m * tile_lanes;
    const double* b = lo.data() + m * tile_lanes;
    reward_extreme e{-std::numeric_limits<double>::infinity(), 0, std::numeric_limits<double>::infinity(), any_nan};
    for (int l = 0; l < tile_lanes; ++l) {
      const auto index = static_cast<Eigen::Index>(a[l]);
      if (h[l] > e.top || (h[l] == e.top && index < e.best)) {
        e.top = h[l];
        e.best = index;
      }
      e.bottom = std::min(e.bottom, b[l]);
    }
    out[m] = e;
  }
}

/// `reward_extremes_tiles` with the widest packet of the build (d = 4, the paper's, fixed at
/// compile time).
inline void reward_extremes_portable(Eigen::Index d, Eigen::Index samples, const double* w, const double* phi,
                                     Eigen::Index n, std::vector<reward_extreme>& out) {
  if (d == 4) reward_extremes_tiles<tile_packet, 4>(d, samples, w, phi, n, out);
  else reward_extremes_tiles<tile_packet, 0>(d, samples, w, phi, n, out);
}

#ifdef DPB_AVX2_DISPATCH
/// `reward_extremes_portable` on 256-bit registers, for a build without AVX2 running on a
/// processor with it: the same operations per lane, so the same extremes.
__attribute__((target("avx2"))) inline void reward_extremes_avx2(Eigen::Index d, Eigen::Index samples,
                                                                 const double* w, const double* phi, Eigen::Index n,
                                                                 std::vector<reward_extreme>& out) {
  if (d == 4) reward_extremes_tiles<tile_packet_avx2, 4>(d, samples, w, phi, n, out);
  else reward_extremes_tiles<tile_packet_avx2, 0>(d, samples, w, phi, n, out);
}
#endif

/// The extremes of every sample's rewards: the portable kernel, or its AVX2 twin when the build
/// lacks AVX2 and the processor has it (`use_avx2()` says which).
inline void reward_extremes(Eigen::Index d, Eigen::Index samples, const double* w, const double* phi, Eigen::Index n,
                            std::vector<reward_extreme>& out) {
#ifdef DPB_AVX2_DISPATCH
  if (use_avx2()) return reward_extremes_avx2(d, samples, w, phi, n, out);
#endif
  reward_extremes_portable(d, samples, w, phi, n, out);
}

}  // namespace dpb::detail
