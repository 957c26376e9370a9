#pragma once
/// \file
/// The tile kernels of eq. (4): |Xᵀθ̂| and ‖X‖²_{V⁻¹} for eight candidates at a time, portable
/// (vectorised by Eigen) and an AVX2 twin chosen at run time with bit-identical results.

#include <dpb/detail/avx2.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace dpb::detail {

/// Candidates scored together by eq. (4)'s tile kernels, one per vector lane.
inline constexpr int ucb_lanes = 8;

/// Eq. (4) over `tiles` consecutive tiles of `ucb_lanes` candidates starting at `x` (d × lanes
/// per tile, column-major): e = Xᵀθ̂ and q = ‖L⁻¹X‖² (V = LLᵀ) by forward substitution with the
/// candidates in the inner (vector) dimension, so a tile stays in registers and every lane does
/// the same arithmetic (equal candidates get equal scores wherever they sit). `lower` holds the
/// strictly lower rows of L packed (row i at offset i(i − 1)/2), `inv_diag` the reciprocals of
/// its diagonal. A tile where α√q < τ − |e| in every lane, tested in squares as α²q < r·|r| with
/// r = τ − |e|, is passed over; for the others `contend(tile, e, q)` returns the new τ.
/// Returns Σ (e + q), which is not finite if a candidate is not, even one passed over.
/// Requires d ≥ 1; Dim > 0 fixes d at compile time. Vectorised by Eigen for the instruction set
/// compiled for.
template <int Dim, class Contend>
double ucb_scan_portable(Eigen::Index d, const double* x, Eigen::Index tiles, const double* lower,
                         const double* inv_diag, const double* theta, double alpha2, double& tau, Contend&& contend) {
  if constexpr (Dim > 0) d = Dim;
  using lanes = Eigen::Array<double, ucb_lanes, 1>;
  using stride = Eigen::InnerStride<(Dim > 0 ? Dim : Eigen::Dynamic)>;
  Eigen::Array<double, ucb_lanes, (Dim > 0 ? Dim : Eigen::Dynamic)> y(ucb_lanes, d);
  lanes guard = lanes::Zero();
  alignas(64) double e_out[ucb_lanes], q_out[ucb_lanes];
  for (Eigen::Index t = 0; t < tiles; ++t, x += ucb_lanes * d) {
    // coordinate 0 first: the sums start at their first terms, not at zero
    const lanes x0 = Eigen::Map<const lanes, 0, stride>(x, ucb_lanes, 1, stride(d));
    lanes e = theta[0] * x0;
    y.col(0) = x0 * inv_diag[0];
    lanes q = y.col(0).square();
    const double* li = lower;
    for (Eigen::Index i = 1; i < d; li += i, ++i) {
      lanes acc = Eigen::Map<const lanes, 0, stride>(x + i, ucb_lanes, 1, stride(d));
      e += theta[i] * acc;
      for (Eigen::Index k = 0; k < i; ++k) acc -= li[k] * y.col(k);
      acc *= inv_diag[i];
      y.col(i) = acc;
      q += acc.square();
    }
    guard += e + q;
    const lanes r = tau - e.abs();
    // A NaN lane may be passed over here (the maximum may drop it) where the twin lets it
    // contend; either way the guard is not finite and the pool is refused, possibly naming
    // another non-finite candidate. A NaN-aware test costs 9% at d = 4 in an AVX-512 build.
    if ((alpha2 * q - r * r.abs()).maxCoeff() < 0.0) continue;
    lanes::Map(e_out) = e;
    lanes::Map(q_out) = q;
    tau = contend(t, e_out, q_out);
  }
  return guard.sum();
}

#ifdef DPB_AVX2_DISPATCH
/// Coordinate i of the tile's lanes first … first + 3: from the transposed rows for d = 4, else
/// gathered with stride d.
template <int Dim>
__attribute__((target("avx2"), always_inline)) inline avx2_v4 ucb_coordinate_avx2(const double* x, Eigen::Index d,
                                                                                  const avx2_v4* rows, Eigen::Index i,
                                                                                  Eigen::Index first) {
  if constexpr (Dim == 4) return rows[first + i];
  else return avx2_v4{x[first * d + i], x[(first + 1) * d + i], x[(first + 2) * d + i], x[(first + 3) * d + i]};
}

/// `ucb_scan_portable` for a build without AVX2 running on a processor with it: the same
/// operations in the same order on 256-bit registers (no fused multiply-add, so the results are
/// bit-identical to the portable kernel's), selected at run time by `ucb_scan`.
template <int Dim, class Contend>
__attribute__((target("avx2"))) double ucb_scan_avx2(Eigen::Index d, const double* x, Eigen::Index tiles,
                                                     const double* lower, const double* inv_diag,
                                                     const double* theta, double alpha2, double& tau,
                                                     Contend&& contend) {
  if constexpr (Dim > 0) d = Dim;
  avx2_v4 fixed[Dim > 0 ? 2 * Dim : 1];
  std::vector<double> scratch(Dim > 0 ? 0 : std::size_t(8 * d + 4));  // L⁻¹X of a tile, 32-byte aligned below
  void* raw = scratch.data();
  std::size_t space = scratch.size() * sizeof(double);
  avx2_v4* y = Dim > 0 ? fixed : static_cast<avx2_v4*>(std::align(32, std::size_t(8 * d) * sizeof(double), raw, space));
  avx2_v4 guard0 = {}, guard1 = {};
  const __m256d sign = _mm256_set1_pd(-0.0), zero = _mm256_setzero_pd();
  alignas(64) double e_out[ucb_lanes], q_out[ucb_lanes];
  for (Eigen::Index t = 0; t < tiles; ++t, x += ucb_lanes * d) {
    avx2_v4 rows[Dim == 4 ? 8 : 1];  // d = 4: coordinate i of lanes 0–3 in rows[i], of lanes 4–7 in rows[4 + i]
    if constexpr (Dim == 4) {
      transpose4_avx2(x, rows);
      transpose4_avx2(x + 16, rows + 4);
    }
    // coordinate 0 first: the sums start at their first terms, as in the portable kernel
    avx2_v4 a0 = ucb_coordinate_avx2<Dim>(x, d, rows, 0, 0), a1 = ucb_coordinate_avx2<Dim>(x, d, rows, 0, 4);
    avx2_v4 e0 = theta[0] * a0, e1 = theta[0] * a1;
    y[0] = a0 * inv_diag[0];
    y[1] = a1 * inv_diag[0];
    avx2_v4 q0 = y[0] * y[0], q1 = y[1] * y[1];
    const double* li = lower;
    for (Eigen::Index i = 1; i < d; li += i, ++i) {
      a0 = ucb_coordinate_avx2<Dim>(x, d, rows, i, 0);
      a1 = ucb_coordinate_avx2<Dim>(x, d, rows, i, 4);
      e0 += theta[i] * a0;
      e1 += theta[i] * a1;
      for (Eigen::Index k = 0; k < i; ++k) {
        a0 -= li[k] * y[2 * k];
        a1 -= li[k] * y[2 * k + 1];
      }
      a0 *= inv_diag[i];
      a1 *= inv_diag[i];
      y[2 * i] = a0;
      y[2 * i + 1] = a1;
      q0 += a0 * a0;
      q1 += a1 * a1;
    }
    guard0 += e0 + q0;
    guard1 += e1 + q1;
    // |v| by clearing the sign bit, as the portable kernel's abs(); the test reads the sign of m only
    const avx2_v4 r0 = tau - _mm256_andnot_pd(sign, e0), r1 = tau - _mm256_andnot_pd(sign, e1);
    const avx2_v4 m0 = alpha2 * q0 - r0 * _mm256_andnot_pd(sign, r0), m1 = alpha2 * q1 - r1 * _mm256_andnot_pd(sign, r1);
    if (_mm256_movemask_pd(_mm256_and_pd(_mm256_cmp_pd(m0, zero, _CMP_LT_OQ), _mm256_cmp_pd(m1, zero, _CMP_LT_OQ))) == 0xF)
      continue;
    for (int l = 0; l < 4; ++l) {
      e_out[l] = e0[l];
      e_out[l + 4] = e1[l];
      q_out[l] = q0[l];
      q_out[l + 4] = q1[l];
    }
    tau = contend(t, e_out, q_out);
  }
  double guard = 0.0;
  for (int l = 0; l < 4; ++l) guard += guard0[l] + guard1[l];
  return guard;
}
#endif

/// `ucb_scan_portable`, or its AVX2 twin when the build lacks AVX2 and the processor has it.
template <int Dim, class Contend>
double ucb_scan(Eigen::Index d, const double* x, Eigen::Index tiles, const double* lower, const double* inv_diag,
                const double* theta, double alpha2, double& tau, Contend&& contend) {
#ifdef DPB_AVX2_DISPATCH
  if (use_avx2()) return ucb_scan_avx2<Dim>(d, x, tiles, lower, inv_diag, theta, alpha2, tau, contend);
#endif
  return ucb_scan_portable<Dim>(d, x, tiles, lower, inv_diag, theta, alpha2, tau, contend);
}

}  // namespace dpb::detail
