#pragma once
/// \file
/// Run-time AVX2 twins of the hot loops. A build for x86-64 GCC/Clang without AVX2 (and without
/// fused multiply-add, which the portable loops could then contract) defines `DPB_AVX2_DISPATCH`;
/// its kernels then have a twin compiled with `target("avx2")`, which does not enable fused
/// multiply-add either, so a twin that does the same operations in the same order in every lane
/// rounds exactly as the portable kernel. `use_avx2()` chooses between them.

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__AVX2__) && !defined(__FMA__)
#define DPB_AVX2_DISPATCH 1
#include <immintrin.h>
#endif

namespace dpb::detail {

#ifdef DPB_AVX2_DISPATCH
/// Four doubles in one AVX register (GCC/Clang vector extension).
typedef double avx2_v4 __attribute__((vector_size(32)));

/// Whether the kernels take their AVX2 twins on this processor.
inline bool use_avx2() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}

/// rows[i] = coordinate i of the four four-dimensional vectors stored one after another at x:
/// the 4×4 block transposed in registers (unaligned loads).
__attribute__((target("avx2"), always_inline)) inline void transpose4_avx2(const double* x, avx2_v4* rows) {
  const __m256d c0 = _mm256_loadu_pd(x), c1 = _mm256_loadu_pd(x + 4), c2 = _mm256_loadu_pd(x + 8),
                c3 = _mm256_loadu_pd(x + 12);
  const __m256d lo01 = _mm256_unpacklo_pd(c0, c1), hi01 = _mm256_unpackhi_pd(c0, c1);  // x0 x0 x2 x2, x1 x1 x3 x3
  const __m256d lo23 = _mm256_unpacklo_pd(c2, c3), hi23 = _mm256_unpackhi_pd(c2, c3);
  rows[0] = _mm256_permute2f128_pd(lo01, lo23, 0x20);
  rows[1] = _mm256_permute2f128_pd(hi01, hi23, 0x20);
  rows[2] = _mm256_permute2f128_pd(lo01, lo23, 0x31);
  rows[3] = _mm256_permute2f128_pd(hi01, hi23, 0x31);
}
#else
/// Whether the kernels take AVX2 twins: never in a build that has no dispatch.
inline bool use_avx2() { return false; }
#endif

}  // namespace dpb::detail
