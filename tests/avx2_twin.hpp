#pragma once
/// What the AVX2-twin tests share: whether the twins run here, and what a build without run-time
/// dispatch reports. A twin test reads
///
///     #ifdef DPB_AVX2_DISPATCH
///       if (!dpb::test::avx2_twins_run()) return;
///       ... compare the portable kernel with its twin ...
///     #else
///       dpb::test::no_avx2_dispatch();
///     #endif

#include <dpb/detail/avx2.hpp>

#include <catch2/catch.hpp>

namespace dpb::test {

/// Whether this processor takes the AVX2 twins, so that they can be compared with the portable
/// kernels; says so with a WARN when it does not.
inline bool avx2_twins_run() {
  if (dpb::detail::use_avx2()) return true;
  WARN("this processor has no AVX2: only the portable kernels run here");
  return false;
}

/// A twin test in a build that has AVX2 itself or is not x86-64 GCC/Clang: nothing to compare.
inline void no_avx2_dispatch() {
  SUCCEED("this build has no run-time AVX2 dispatch (it has AVX2 or is not x86-64 GCC/Clang)");
}

}  // namespace dpb::test
