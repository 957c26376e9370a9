#pragma once
/// \file
/// The hash functions dpb uses for checksums, cache keys and derived seeds: FNV-1a-64 and the
/// splitmix64 mixer. One definition each, so every file format and every derived seed agrees.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace dpb::detail {

/// The offset basis and prime of 64-bit FNV-1a (Fowler, Noll, Vo).
inline constexpr std::uint64_t fnv1a64_basis = 14695981039346656037ULL;
inline constexpr std::uint64_t fnv1a64_prime = 1099511628211ULL;

/// 64-bit FNV-1a of `bytes`, continuing from `h` (the basis for a fresh hash), so a hash over
/// several pieces is `fnv1a64(b, fnv1a64(a))`.
constexpr std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = fnv1a64_basis) noexcept {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= fnv1a64_prime;
  }
  return h;
}

/// 64-bit FNV-1a of `n` raw bytes at `data`, continuing from `h`.
inline std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = fnv1a64_basis) noexcept {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= bytes[i];
    h *= fnv1a64_prime;
  }
  return h;
}

/// The golden-ratio increment of Vigna's splitmix64 generator.
inline constexpr std::uint64_t splitmix64_increment = 0x9E3779B97F4A7C15ULL;

/// The output function of splitmix64 (Steele, Lea, Flood 2014; Vigna's reference code): a
/// bijection of 64-bit words whose output bits each depend on every input bit.
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace dpb::detail
