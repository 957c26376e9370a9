#pragma once
/// \file
/// e^{−a} for a ≥ 0, written once for a plain double and for GCC/Clang vector-extension packets,
/// from additions, multiplications and one bit shift only, so every lane of every packet width
/// rounds the same way: kernels compiled for SSE2 and for AVX2 get bit-identical results.

#include <cstddef>
#include <cstdint>

namespace dpb::detail {

/// The unsigned integer type as wide as a packet of `bytes` bytes.
template <std::size_t bytes>
struct packet_bits;
template <>
struct packet_bits<8> {
  using type = std::uint64_t;
};
#if defined(__GNUC__)
template <>
struct packet_bits<16> {
  typedef std::uint64_t type __attribute__((vector_size(16)));
};
template <>
struct packet_bits<32> {
  typedef std::uint64_t type __attribute__((vector_size(32)));
};
template <>
struct packet_bits<64> {
  typedef std::uint64_t type __attribute__((vector_size(64)));
};
#endif

/// The lane count and the same-width unsigned integer type of a packet `V` (a double, or a
/// vector-extension packet of 2, 4 or 8 doubles).
template <class V>
struct packet_traits {
  static constexpr int lanes = static_cast<int>(sizeof(V) / sizeof(double));
  using bits = typename packet_bits<sizeof(V)>::type;
};

/// Above this a, e^{−a} < 3.4e-308 is returned as 0 (2^n of the reduction stays normal).
inline constexpr double exp_neg_cutoff = 708.0;

/// out = e^{−a} lanewise for a ≥ 0 (a NaN lane gives NaN, a = +∞ gives 0).
///
/// Method: x = −a = n ln2 + r with n = round(x/ln2) (by the 1.5·2⁵² rounding trick) and
/// |r| ≤ ln2/2, ln2 split Cody–Waite style into c1 = 22713/2¹⁵ (n·c1 exact for |n| < 2¹⁰) and
/// c2 (|c1 + c2 − ln2| < 2.4e-23); e^r − 1 = r + r²·s(r) with s a degree-9 polynomial by Horner
/// (approximation error below 1.6e-17 relative, 0.07 ulp); then 1 + (e^r − 1) is rounded once
/// and scaled exactly by 2^n built in the exponent bits.
///
/// Error: for a ≤ 708 the result is within 1 ulp of e^{−a} (the last addition's half ulp, the
/// term r²·s(r) carrying at most a few ulps of a number below 0.06, the reduction's error below
/// 1e-19 relative); for a > 708 it is 0, an absolute error below e^{−708} < 3.4e-308.
/// No fused multiply-add is written; a compiler that contracts (-ffp-contract with FMA
/// hardware) changes the last bit in some lanes but not the bound. Needs round-to-nearest and
/// no -ffast-math (the rounding trick must not be folded away).
template <class V>
[[gnu::always_inline]] inline void exp_neg_packet(const V& a, V& out) {
  using bits = typename packet_traits<V>::bits;
  const V zero{};
  const V x = zero - (a > exp_neg_cutoff ? zero + exp_neg_cutoff : a);
  constexpr double log2e = 1.4426950408889634074;
  constexpr double shifter = 0x1.8p52;  // adding it rounds |v| < 2^51 to an integer in the low bits
  constexpr double c1 = 22713.0 / 32768.0, c2 = 1.42860682030941723212e-6;
  const V n = (x * log2e + shifter) - shifter;
  const V r = (x - n * c1) - n * c2;
  // s(r) ≈ (e^r − 1 − r)/r², degree 9: the Chebyshev fit on [−ln2/2, ln2/2] (mpmath.chebyfit at 50
  // digits), coefficients rounded to double; 1 + r + r²s(r) is then within 1.6e-17 relative of e^r
  // (0.07 ulp), checked on a 4001-point grid in 50-digit arithmetic.
  V s = zero + 2.5100375832561234e-08;
  s = s * r + 2.7620075879983367e-07;
  s = s * r + 2.7557268480310024e-06;
  s = s * r + 2.4801521322368692e-05;
  s = s * r + 0.00019841269863040545;
  s = s * r + 0.0013888888917196719;
  s = s * r + 0.008333333333330065;
  s = s * r + 0.041666666666624164;
  s = s * r + 0.16666666666666669;
  s = s * r + 0.5000000000000001;
  const V expm1_r = r + (r * r) * s;
  // n + 1023 + 1.5·2⁵² holds n + 1023 ∈ [2, 1023] in its low mantissa bits; shifting them into
  // the exponent field (and the rest out) gives the bits of 2^n.
  const V biased = n + (shifter + 1023.0);
  const bits scale_bits = __builtin_bit_cast(bits, biased) << 52;
  const V scaled = (expm1_r + 1.0) * __builtin_bit_cast(V, scale_bits);
  out = a > exp_neg_cutoff ? zero : scaled;
}

}  // namespace dpb::detail
