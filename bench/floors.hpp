#pragma once
// Arithmetic floors for `bench/compare --scaling`: loops that do nothing but the arithmetic a
// kernel cannot avoid, at the machine's throughput, so the kernel's time can be set against them.
//
//  - `muladd_floor`: n multiply–adds (a multiply and an add, not fused in the default build, as
//    dpb's kernels write them) in independent register-resident chains, in the build's own vectors (SSE2 in the
//    default build) or in AVX2 ones (`target("avx2")`, what the run-time dispatched twins of
//    dpb's kernels use). Nothing is loaded or stored, so it is the multiply–add throughput alone.
//  - `exp_floor`: e^{−a} for n arguments by dpb's packet exp (baselines/detail/packet_exp.hpp)
//    on AVX2 packets, optionally followed by the division e/(1 + e) (the Information kernel's
//    per-margin work), or by glibc's scalar exp; the arguments cycle through an L1-resident
//    buffer, so it is the evaluations' throughput alone.

#include <dpb/baselines/detail/packet_exp.hpp>
#include <dpb/baselines/detail/tile_kernel.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace dpb_bench {

/// Independent chains of the multiply–add loop: enough to cover the latency of a multiply then
/// an add on two pipes of each, few enough (with the two constants) for 16 vector registers.
inline constexpr int muladd_chains = 12;

/// The widest vector of doubles the build compiles for (the baselines' kernels' packet).
using own_packet = dpb::detail::tile_packet;

#if defined(__x86_64__)
#define DPB_BENCH_AVX2_FLOORS 1
/// Four doubles in one AVX register: the floors' AVX2 loops.
typedef double avx2_packet __attribute__((vector_size(32)));
/// Whether this processor runs the AVX2 loops.
inline bool has_avx2() { return __builtin_cpu_supports("avx2"); }
#else
/// Whether this processor runs the AVX2 loops: there are none off x86-64.
inline bool has_avx2() { return false; }
#endif

namespace detail {

/// `rounds` rounds of acc_j ← acc_j·m + c over the chains (m < 1, so every chain settles near
/// c/(1 − m) and stays normal); returns the sum of the lanes.
template <class V, std::size_t... J>
[[gnu::always_inline]] inline double muladd_chains_run(std::int64_t rounds, double m, double c,
                                                       std::index_sequence<J...>) {
  const V mv = V{} + m, cv = V{} + c;
  V acc[] = {(V{} + double(J))...};
  for (std::int64_t r = 0; r < rounds; ++r) ((acc[J] = acc[J] * mv + cv), ...);
  V sum = (acc[J] + ...);
  double s = 0.0;
  for (std::size_t l = 0; l < sizeof(V) / sizeof(double); ++l) s += sum[l];
  return s;
}

[[gnu::noinline]] inline double muladd_own(std::int64_t rounds, double m, double c) {
  return muladd_chains_run<own_packet>(rounds, m, c, std::make_index_sequence<muladd_chains>{});
}

#ifdef DPB_BENCH_AVX2_FLOORS
[[gnu::noinline]] __attribute__((target("avx2"))) inline double muladd_avx2(std::int64_t rounds, double m,
                                                                             double c) {
  return muladd_chains_run<avx2_packet>(rounds, m, c, std::make_index_sequence<muladd_chains>{});
}
#endif

/// Σ over `count` arguments (rounded up to a multiple of 16) of e^{−a}, or of e/(1 + e) with
/// e = e^{−a} when `Ratio`, by dpb's packet exp on AVX2 packets; a holds n (a multiple of 16).
#ifdef DPB_BENCH_AVX2_FLOORS
template <bool Ratio>
[[gnu::noinline]] __attribute__((target("avx2"))) double exp_avx2(const double* a, std::int64_t n,
                                                                   std::int64_t count) {
  avx2_packet acc[4] = {};
  for (std::int64_t done = 0; done < count;)
    for (std::int64_t i = 0; i < n && done < count; i += 16, done += 16)
      for (int p = 0; p < 4; ++p) {
        avx2_packet x, e;
        __builtin_memcpy(&x, a + i + 4 * p, sizeof x);
        dpb::detail::exp_neg_packet(x, e);
        if constexpr (Ratio)
          acc[p] += e / (e + 1.0);
        else
          acc[p] += e;
      }
  const avx2_packet sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
  return sum[0] + sum[1] + sum[2] + sum[3];
}
#endif

/// The same sum of e^{−a} (count rounded up to a multiple of 4) by glibc's scalar exp.
[[gnu::noinline]] inline double exp_libm(const double* a, std::int64_t n, std::int64_t count) {
  double acc[4] = {};
  for (std::int64_t done = 0; done < count;)
    for (std::int64_t i = 0; i < n && done < count; i += 4, done += 4)
      for (int p = 0; p < 4; ++p) acc[p] += std::exp(-a[i + p]);
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

}  // namespace detail

/// Which instruction set a floor loop runs in.
enum class floor_isa { own = 0, avx2 = 1 };

/// Times `count` multiply–adds of the register-resident loop (rounded up to whole rounds of
/// the chains) in the build's own vectors or in AVX2 ones; skipped without AVX2.
inline void muladd_floor(benchmark::State& state, std::int64_t count, floor_isa isa) {
  const bool avx2 = isa == floor_isa::avx2;
  if (avx2 && !has_avx2()) {
    state.SkipWithError("no AVX2 on this processor");
    return;
  }
  const std::int64_t lanes = std::int64_t((avx2 ? 32 : sizeof(own_packet)) / sizeof(double));
  const std::int64_t rounds = (count + muladd_chains * lanes - 1) / (muladd_chains * lanes);
  volatile double m = 0.999999, c = 1e-6;  // not constants, so the loop is not folded
  std::int64_t n = rounds;
  for (auto _ : state) {
    benchmark::DoNotOptimize(n);  // the loop is a pure function of n: keep it from being hoisted
#ifdef DPB_BENCH_AVX2_FLOORS
    benchmark::DoNotOptimize(avx2 ? detail::muladd_avx2(n, m, c) : detail::muladd_own(n, m, c));
#else
    benchmark::DoNotOptimize(detail::muladd_own(n, m, c));
#endif
  }
  state.SetItemsProcessed(state.iterations() * rounds * muladd_chains * lanes);
  state.SetLabel(avx2 ? "avx2" : "build's own, " + std::to_string(lanes) + " lanes");
}

/// What `exp_floor` evaluates per argument.
enum class exp_work { packet_exp, packet_exp_ratio, libm_exp };

/// Times `count` evaluations of `work` (rounded up to a multiple of 16) over arguments in
/// [0, 4), the range of the baselines' margins |z|; the packet forms are skipped without AVX2.
inline void exp_floor(benchmark::State& state, std::int64_t count, exp_work work) {
  if (work != exp_work::libm_exp && !has_avx2()) {
    state.SkipWithError("no AVX2 on this processor");
    return;
  }
  std::vector<double> a(2048);  // 16 KiB: stays in L1
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  for (auto& v : a) v = u(rng);
  const std::int64_t n = std::int64_t(a.size());
  std::int64_t evaluations = count;
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluations);  // the loop is a pure function of it: keep it from being hoisted
#ifdef DPB_BENCH_AVX2_FLOORS
    benchmark::DoNotOptimize(work == exp_work::libm_exp ? detail::exp_libm(a.data(), n, evaluations)
                             : work == exp_work::packet_exp_ratio
                                 ? detail::exp_avx2<true>(a.data(), n, evaluations)
                                 : detail::exp_avx2<false>(a.data(), n, evaluations));
#else
    benchmark::DoNotOptimize(detail::exp_libm(a.data(), n, evaluations));
#endif
  }
  state.SetItemsProcessed(state.iterations() * count);
}

}  // namespace dpb_bench
