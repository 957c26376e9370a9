#pragma once
/// \file
/// The exceptions dpb throws, and the checks every public entry point runs on its input.
/// A message reads `who: what = value must be ...`, e.g.
/// `dpb::preference_bandit::ask: b = 0 must be in [1, K = 20000]`.

#include <Eigen/Core>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dpb {

/// An argument or option outside its valid range. Derives from std::invalid_argument.
class invalid_argument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A saved state or cache file that is truncated, corrupt or of another version.
class format_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A numerical method that failed where no documented fallback exists.
class numerical_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

/// Streams every part into one message.
template <class... Parts>
std::string message(std::string_view who, const Parts&... parts) {
  std::ostringstream out;
  out.precision(17);
  out << who << ": ";
  (out << ... << parts);
  return out.str();
}

template <class... Parts>
[[noreturn]] void fail(std::string_view who, const Parts&... parts) {
  throw dpb::invalid_argument(message(who, parts...));
}

/// Throws dpb::format_error: saved data that cannot be what it claims (a loader's check).
template <class... Parts>
[[noreturn]] void fail_format(std::string_view who, const Parts&... parts) {
  throw dpb::format_error(message(who, parts...));
}

/// Rejects a matrix or vector with a NaN or infinite entry, naming the first one.
template <class Derived>
void require_finite(std::string_view who, std::string_view name, const Eigen::DenseBase<Derived>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j)))
        fail(who, name, "(", i, ", ", j, ") = ", m(i, j), " must be finite");
}

}  // namespace detail
}  // namespace dpb
