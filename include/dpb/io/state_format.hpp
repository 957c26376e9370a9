#pragma once
/// \file
/// The text format of a saved learner state (docs/formats/state.md), as the two archives a
/// learner's `serialize(Archive&)` is written against: `state_writer` and `state_reader`.
///
/// A state is a sequence of lines `key value...`, opened by `dpb-state <version> <kind>` and
/// closed by `checksum <16 hex digits>` (FNV-1a-64 of every byte before that line) and `end`.
/// Reals are written in C99 hexadecimal floating point, so a state round-trips bit-exactly;
/// vectors carry their length and matrices their shape, so a reader checks every size before
/// it allocates.

#include <dpb/core/error.hpp>
#include <dpb/detail/hash.hpp>
#include <dpb/detail/text.hpp>

#include <Eigen/Core>

#include <charconv>
#include <concepts>
#include <cstdint>
#include <cstdlib>
#include <istream>
#include <iterator>
#include <optional>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace dpb::io {

/// The version this library writes and the only one it reads.
inline constexpr int state_version = 3;

namespace detail {

/// An object with its own fields (`serialize(Archive&)`), or a policy that keeps its state as
/// text (`save_state(std::ostream&)` and `load_state(std::istream&)`, as `resampled_pool`).
template <class T, class Archive>
concept has_serialize = requires(T& t, Archive& a) { t.serialize(a); };
template <class T>
concept has_text_state = requires(T& t, const T& ct, std::ostream& o, std::istream& i) {
  ct.save_state(o);
  t.load_state(i);
};

}  // namespace detail

/// Writes a state in memory and then, with its checksum, to a stream. An archive with
/// `loading = false`: each call writes one field.
class state_writer {
 public:
  static constexpr bool loading = false;

  explicit state_writer(std::string_view kind) { body_ << "dpb-state " << state_version << ' ' << kind << '\n'; }

  /// A field of the state: a bool, an integer, a real, a vector, a matrix, a text or a generator.
  template <class T>
  void value(std::string_view key, const T& v) {
    body_ << prefix_ << key;
    if constexpr (std::same_as<T, bool>) {
      body_ << ' ' << (v ? 1 : 0);
    } else if constexpr (std::integral<T>) {
      body_ << ' ' << v;
    } else if constexpr (std::same_as<T, double>) {
      body_ << ' ' << dpb::detail::hex_float(v);
    } else if constexpr (std::same_as<T, Eigen::VectorXd> || std::same_as<T, Eigen::ArrayXd>) {
      body_ << ' ' << v.size();
      for (Eigen::Index i = 0; i < v.size(); ++i) body_ << ' ' << dpb::detail::hex_float(v(i));
    } else if constexpr (std::same_as<T, Eigen::MatrixXd>) {
      body_ << ' ' << v.rows() << ' ' << v.cols();
      for (Eigen::Index i = 0; i < v.size(); ++i) body_ << ' ' << dpb::detail::hex_float(v(i));
    } else if constexpr (std::same_as<T, std::string>) {
      body_ << ' ' << v.size() << '\n' << v;
    } else if constexpr (std::same_as<T, std::mt19937_64>) {
      std::ostringstream text;
      text << v;
      const std::string s = text.str();
      body_ << ' ' << s.size() << '\n' << s;
    } else {
      static_assert(sizeof(T) == 0, "dpb::io::state_writer: no format for this type");
    }
    body_ << '\n';
  }

  /// A setting the reader must find equal to its own (written like `value`).
  template <class T>
  void check(std::string_view key, const T& v) {
    value(key, v);
  }

  /// A setting that most learners leave unset: written only when set, so the states of those
  /// learners are what they were before the setting existed; the reader takes a missing field
  /// for unset.
  template <class T>
  void optional_check(std::string_view key, const std::optional<T>& v) {
    if (v) value(key, *v);
  }

  /// A part with fields of its own (written under "key."), kept as text, or nothing to keep.
  template <class T>
  void object(std::string_view key, const T& part) {
    if constexpr (detail::has_serialize<T, state_writer>) {
      const std::string outer = prefix_;
      prefix_ += std::string(key) + ".";
      const_cast<T&>(part).serialize(*this);  // a writer only reads what it is given
      prefix_ = outer;
    } else if constexpr (detail::has_text_state<T>) {
      std::ostringstream text;
      part.save_state(text);
      value(key, text.str());
    }
  }

  /// The body, its checksum line and `end`.
  void finish(std::ostream& out) const {
    const std::string body = body_.str();
    out << body << "checksum " << dpb::detail::hex_u64(dpb::detail::fnv1a64(body)) << "\nend\n";
    if (!out) throw format_error("dpb::io::state_writer: writing the state failed");
  }

 private:
  std::ostringstream body_;
  std::string prefix_;
};

/// Reads a state written by `state_writer`: version, kind and checksum first, then each field
/// in order. An archive with `loading = true`. Every fault is a dpb::format_error naming the
/// field; a `check` that differs is a dpb::invalid_argument (a state of another learner).
class state_reader {
 public:
  static constexpr bool loading = true;

  state_reader(std::istream& in, std::string_view kind) {
    all_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    const auto tail = all_.rfind("checksum ");
    if (tail == std::string::npos || all_.size() < 4 || all_.compare(all_.size() - 4, 4, "end\n") != 0)
      fail("the state is truncated (no checksum/end lines)");
    body_ = std::string_view(all_).substr(0, tail);
    const std::string_view sum_line = std::string_view(all_).substr(tail + 9);
    if (sum_line.size() != 16 + 5 || sum_line.substr(16) != "\nend\n" ||
        sum_line.substr(0, 16) != dpb::detail::hex_u64(dpb::detail::fnv1a64(body_)))
      fail("the checksum does not match: the state is corrupt");
    if (word() != "dpb-state") fail("not a dpb state");
    if (const std::string_view version = word(); version != std::to_string(state_version))
      fail("the state has version " + std::string(version) + " but this library reads version " +
           std::to_string(state_version));
    const std::string_view got = word();
    if (got != kind) fail("the state is of a " + std::string(got) + ", not a " + std::string(kind));
  }

  template <class T>
  void value(std::string_view key, T& v) {
    expect(key);
    const std::string name = prefix_ + std::string(key);
    if constexpr (std::same_as<T, bool>) {
      const auto b = integer<int>(name);
      if (b != 0 && b != 1) fail("field '" + name + "' must be 0 or 1");
      v = b == 1;
    } else if constexpr (std::integral<T>) {
      v = integer<T>(name);
    } else if constexpr (std::same_as<T, double>) {
      v = real(name);
    } else if constexpr (std::same_as<T, Eigen::VectorXd> || std::same_as<T, Eigen::ArrayXd>) {
      const auto n = count(name, 1);
      T read(n);
      for (Eigen::Index i = 0; i < n; ++i) read(i) = real(name);
      v = std::move(read);
    } else if constexpr (std::same_as<T, Eigen::MatrixXd>) {
      const auto rows = count(name, 0), cols = count(name, 0);
      if (rows > 0 && cols > Eigen::Index(remaining() / 2) / rows) fail("field '" + name + "' claims too many entries");
      Eigen::MatrixXd read(rows, cols);
      for (Eigen::Index i = 0; i < read.size(); ++i) read(i) = real(name);
      v = std::move(read);
    } else if constexpr (std::same_as<T, std::string>) {
      v = std::string(text(name));
    } else if constexpr (std::same_as<T, std::mt19937_64>) {
      std::istringstream in{std::string(text(name))};
      std::mt19937_64 g;
      if (!(in >> g) || (in >> std::ws, !in.eof())) fail("field '" + name + "' is not a generator state");
      v = g;
    } else {
      static_assert(sizeof(T) == 0, "dpb::io::state_reader: no format for this type");
    }
  }

  /// Reads the field and throws dpb::invalid_argument unless it equals `mine`.
  template <class T>
  void check(std::string_view key, const T& mine) {
    T saved{};
    value(key, saved);
    if (saved != mine)
      throw dpb::invalid_argument(dpb::detail::message("dpb::load", "the state has ", prefix_, key, " = ", saved,
                                                       " but this learner has ", prefix_, key, " = ", mine));
  }

  /// Reads the field if the state has it next (else takes it as unset) and throws
  /// dpb::invalid_argument unless it equals `mine`; see state_writer::optional_check.
  template <class T>
  void optional_check(std::string_view key, const std::optional<T>& mine) {
    std::optional<T> saved;
    if (next_is(key)) {
      T v{};
      value(key, v);
      saved = v;
    }
    if (saved != mine) {
      const auto text = [](const std::optional<T>& o) {
        if (!o) return std::string("unset");
        std::ostringstream out;
        out.precision(17);
        out << *o;
        return out.str();
      };
      throw dpb::invalid_argument(dpb::detail::message("dpb::load", "the state has ", prefix_, key, " = ", text(saved),
                                                       " but this learner has ", prefix_, key, " = ", text(mine)));
    }
  }

  template <class T>
  void object(std::string_view key, T& part) {
    if constexpr (detail::has_serialize<T, state_reader>) {
      const std::string outer = prefix_;
      prefix_ += std::string(key) + ".";
      part.serialize(*this);
      prefix_ = outer;
    } else if constexpr (detail::has_text_state<T>) {
      std::string text;
      value(key, text);
      std::istringstream in(text);
      part.load_state(in);
    }
  }

  /// Refuses anything after the last field.
  void finish() {
    const std::string_view rest = word();
    if (!rest.empty()) fail("unexpected field '" + std::string(rest) + "' at the end of the state");
  }

 private:
  [[noreturn]] static void fail(const std::string& what) { throw format_error("dpb::io::state_reader: " + what); }

  std::size_t remaining() const noexcept { return body_.size() - at_; }

  /// The next space- or newline-separated word; empty at the end.
  std::string_view word() {
    while (at_ < body_.size() && (body_[at_] == ' ' || body_[at_] == '\n')) ++at_;
    const std::size_t begin = at_;
    while (at_ < body_.size() && body_[at_] != ' ' && body_[at_] != '\n') ++at_;
    return body_.substr(begin, at_ - begin);
  }

  /// Whether the next field is `key` (nothing is consumed).
  bool next_is(std::string_view key) {
    const std::size_t at = at_;
    const bool found = word() == prefix_ + std::string(key);
    at_ = at;
    return found;
  }

  void expect(std::string_view key) {
    const std::string name = prefix_ + std::string(key);
    const std::string_view got = word();
    if (got.empty()) fail("the state ends before field '" + name + "'");
    if (got != name) fail("expected field '" + name + "' but found '" + std::string(got) + "'");
  }

  template <class Int>
  Int integer(const std::string& name) {
    const std::string_view w = word();
    Int v{};
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (w.empty() || ec != std::errc{} || end != w.data() + w.size())
      fail("field '" + name + "' has a bad integer '" + std::string(w) + "'");
    return v;
  }

  /// A length of at least `least_bytes_each`-character entries that the rest of the state can hold.
  Eigen::Index count(const std::string& name, std::size_t least_bytes_each) {
    const auto n = integer<long long>(name);
    if (n < 0 || (least_bytes_each > 0 && std::size_t(n) > remaining() / (least_bytes_each + 1)) ||
        std::size_t(n) > remaining())
      fail("field '" + name + "' has length " + std::to_string(n) + ", more than the state holds");
    return Eigen::Index(n);
  }

  double real(const std::string& name) {
    const std::string token(word());
    if (token.empty()) fail("field '" + name + "' is truncated");
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) fail("field '" + name + "' has a bad number '" + token + "'");
    return v;
  }

  std::string_view text(const std::string& name) {
    const auto n = count(name, 0);
    if (at_ >= body_.size() || body_[at_] != '\n') fail("field '" + name + "' is malformed");
    ++at_;
    if (std::size_t(n) > remaining()) fail("field '" + name + "' is truncated");
    const std::string_view v = body_.substr(at_, std::size_t(n));
    at_ += std::size_t(n);
    return v;
  }

  std::string all_;
  std::string_view body_;
  std::size_t at_ = 0;
  std::string prefix_;
};

}  // namespace dpb::io
