#pragma once
/// \file
/// Numbers as text that reads back exactly: the shortest round-trip decimal and C99 hexadecimal
/// floating point. Every file dpb writes formats its reals through these.

#include <array>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <string>
#include <system_error>

namespace dpb::detail {

/// The shortest decimal that reads back as exactly `x` (std::to_chars); "nan", "inf", "-inf"
/// for the non-finite values.
inline std::string shortest_decimal(double x) {
  std::array<char, 32> buffer{};
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  if (ec != std::errc{}) return std::string("?");  // cannot happen: 32 characters hold any double
  return std::string(buffer.data(), end);
}

/// `x` in C99 hexadecimal floating point (printf's %a), bit-exact and locale-independent.
inline std::string hex_float(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", x);
  return buffer;
}

/// `x` as 16 lower-case hexadecimal digits.
inline std::string hex_u64(std::uint64_t x) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(x));
  return buffer;
}

}  // namespace dpb::detail
