#pragma once
/// \file
/// The text format of a saved learner state (docs/state-format.md).
///
/// A state is a sequence of lines `key value...`, opened by `dpb-state <version> <kind>` and
/// closed by `checksum <16 hex digits>` (FNV-1a 64 of every byte before that line) and `end`.
/// Reals are written in C99 hexadecimal floating point, so a state round-trips bit-exactly.

#include <dpb/core/error.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>

namespace dpb::io {

/// The version this library writes and the only one it reads.
inline constexpr int state_version = 2;

namespace detail {

inline std::uint64_t fnv1a(std::string_view bytes) noexcept {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

inline std::string hex_real(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", v);
  return buffer;
}

}  // namespace detail

/// Builds a state in memory and writes it with its checksum.
class state_writer {
 public:
  explicit state_writer(std::string_view kind) { body_ << "dpb-state " << state_version << ' ' << kind << '\n'; }

  template <class Int>
  void field(std::string_view key, Int value) {
    body_ << key << ' ' << static_cast<long long>(value) << '\n';
  }
  void real(std::string_view key, double value) { body_ << key << ' ' << detail::hex_real(value) << '\n'; }
  template <class Derived>
  void reals(std::string_view key, const Eigen::DenseBase<Derived>& values) {
    body_ << key;
    for (Eigen::Index i = 0; i < values.size(); ++i) body_ << ' ' << detail::hex_real(values.derived().coeff(i));
    body_ << '\n';
  }
  /// A block of free text (e.g. a policy's own state), stored with its length.
  void text(std::string_view key, const std::string& value) {
    body_ << key << ' ' << value.size() << '\n' << value << '\n';
  }

  void finish(std::ostream& out) const {
    const std::string body = body_.str();
    char sum[32];
    std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(detail::fnv1a(body)));
    out << body << "checksum " << sum << "\nend\n";
    if (!out) throw format_error("dpb::io::state_writer: writing the state failed");
  }

 private:
  std::ostringstream body_;
};

/// Reads a state written by `state_writer`, checking version, kind, checksum and every field.
class state_reader {
 public:
  state_reader(std::istream& in, std::string_view kind) {
    const std::string all{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    const auto tail = all.rfind("checksum ");
    if (tail == std::string::npos || all.compare(all.size() >= 4 ? all.size() - 4 : 0, 4, "end\n") != 0)
      fail("the state is truncated (no checksum/end lines)");
    const std::string body = all.substr(0, tail);
    unsigned long long sum = 0;
    if (std::sscanf(all.c_str() + tail, "checksum %llx", &sum) != 1 || sum != detail::fnv1a(body))
      fail("the checksum does not match: the state is corrupt");
    in_.str(body);
    std::string magic, got_kind;
    int version = 0;
    if (!(in_ >> magic >> version >> got_kind) || magic != "dpb-state") fail("not a dpb state");
    if (version != state_version)
      fail("the state has version " + std::to_string(version) + " but this library reads version " +
           std::to_string(state_version));
    if (got_kind != kind) fail("the state is of a " + got_kind + ", not a " + std::string(kind));
  }

  long long integer(std::string_view key) {
    expect(key);
    long long v = 0;
    if (!(in_ >> v)) fail("field '" + std::string(key) + "' is not an integer");
    return v;
  }
  double real(std::string_view key) {
    expect(key);
    return next_real(key);
  }
  Eigen::VectorXd reals(std::string_view key, Eigen::Index n) {
    expect(key);
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v(i) = next_real(key);
    return v;
  }
  std::string text(std::string_view key) {
    const auto n = integer(key);
    if (n < 0 || in_.get() != '\n') fail("field '" + std::string(key) + "' is malformed");
    std::string v(static_cast<std::size_t>(n), '\0');
    if (!in_.read(v.data(), n)) fail("field '" + std::string(key) + "' is truncated");
    return v;
  }
  void finish() {
    std::string rest;
    if (in_ >> rest) fail("unexpected field '" + rest + "' at the end of the state");
  }

 private:
  [[noreturn]] static void fail(const std::string& what) { throw format_error("dpb::io::state_reader: " + what); }
  void expect(std::string_view key) {
    std::string got;
    if (!(in_ >> got)) fail("the state ends before field '" + std::string(key) + "'");
    if (got != key) fail("expected field '" + std::string(key) + "' but found '" + got + "'");
  }
  double next_real(std::string_view key) {
    std::string token;
    if (!(in_ >> token)) fail("field '" + std::string(key) + "' is truncated");
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) fail("field '" + std::string(key) + "' has a bad number '" + token + "'");
    return v;
  }

  std::istringstream in_;
};

}  // namespace dpb::io
