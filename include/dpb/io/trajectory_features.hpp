#pragma once
/// \file
/// A user's own trajectory set: the features of trajectories recorded outside dpb (on a real
/// robot, say), read from a CSV or NumPy `.npy` file into Φ (d×N, one column per trajectory, as
/// dpb::pair_pool takes it). The format is chosen by the extension, case-insensitively:
///
/// - `.csv`: a header line of d column names (comma separated, each non-empty after trimming
///   spaces and tabs, all distinct, no quotes), then one line per trajectory holding d numbers.
///   A cell may carry spaces or tabs around its number; the rest of the cell must parse whole as
///   a double with std::from_chars (so `1e-3`, `-0.5`, `.5` are numbers; `+1`, `0x1p3` and a
///   quoted number are not), and lie in the range of a double (`1e400` and `1e-400` are refused,
///   not rounded to ±Inf or 0). Lines end in LF or CRLF; a leading UTF-8 byte-order mark is
///   skipped; blank lines may follow the last row but not come between rows.
/// - `.npy` (NumPy format versions 1.0, 2.0 and 3.0): a 2-D array of shape (N, d) with dtype
///   `'<f8'` or `'<f4'` (float32 is widened exactly), C or Fortran order, no bytes after the data.
///   The header dict must have exactly the keys `descr`, `fortran_order` and `shape`.
///
/// Every value must be finite, and there must be at least one trajectory. Anything else is refused
/// with dpb::io::trajectory_features_error (a dpb::invalid_argument) whose message names the file
/// and, where it applies, the data row (1-based; for a CSV also its line) and the column (1-based
/// and its name); nothing is skipped or clamped. docs/formats/trajectory-features.md has examples.

#include <dpb/core/error.hpp>
#include <dpb/io/detail/file.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_set>
#include <utility>
#include <vector>

namespace dpb::io {

/// A trajectory-feature file that is missing, unreadable or not what the format says, or whose
/// features do not have the dimension expected. Derives from dpb::invalid_argument.
class trajectory_features_error : public dpb::invalid_argument {
 public:
  using dpb::invalid_argument::invalid_argument;
};

namespace detail {

/// What a trajectory-feature file holds: the column names and Φ (d×N).
struct trajectory_feature_table {
  std::vector<std::string> names;
  Eigen::MatrixXd features;
};

/// Throws trajectory_features_error with the message `who: file: parts...`.
template <class... Parts>
[[noreturn]] void fail_features(std::string_view who, const std::filesystem::path& file, const Parts&... parts) {
  throw trajectory_features_error(dpb::detail::message(who, file.string(), ": ", parts...));
}

/// `s` without the spaces and tabs around it.
inline std::string_view trim_blanks(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// The cells of one CSV line (split at every comma; no quoting).
inline std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  for (;;) {
    const std::size_t comma = line.find(',');
    cells.push_back(line.substr(0, comma));
    if (comma == std::string_view::npos) return cells;
    line.remove_prefix(comma + 1);
  }
}

/// `row r (line l), column c ("name")`: where a CSV cell is.
inline std::string csv_place(std::size_t row, std::size_t line, std::size_t column, std::string_view name) {
  return "row " + std::to_string(row) + " (line " + std::to_string(line) + "), column " + std::to_string(column) +
         " (\"" + std::string(name) + "\")";
}

/// Parses the bytes of a CSV trajectory-feature file (the format in this file's comment).
inline trajectory_feature_table parse_features_csv(std::string_view text, const std::filesystem::path& file,
                                                   std::string_view who) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte-order mark (Excel writes one)
  std::vector<std::string_view> lines;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    std::string_view line = text.substr(at, end - at);
    if (line.ends_with('\r')) line.remove_suffix(1);
    lines.push_back(line);
    at = end + 1;
  }
  const auto blank = [](std::string_view line) { return trim_blanks(line).empty(); };
  while (!lines.empty() && blank(lines.back())) lines.pop_back();  // blank lines after the last row
  if (lines.empty()) fail_features(who, file, "is empty (a CSV needs a header line and at least one data row)");

  trajectory_feature_table table;
  std::unordered_set<std::string_view> seen;
  for (const std::string_view cell : split_cells(lines.front())) {
    const std::size_t column = table.names.size() + 1;
    const std::string_view name = trim_blanks(cell);
    if (name.empty()) fail_features(who, file, "line 1 (header): the name of column ", column, " is empty");
    if (name.find('"') != std::string_view::npos)
      fail_features(who, file, "line 1 (header): the name of column ", column, " (", name,
                    ") is quoted; quoted CSV fields are not supported");
    if (!seen.insert(name).second)
      fail_features(who, file, "line 1 (header): column ", column, " repeats the name \"", name, "\"");
    table.names.emplace_back(name);
  }
  const std::size_t d = table.names.size();
  const std::size_t n = lines.size() - 1;
  if (n == 0) fail_features(who, file, "has a header line but no data rows");

  std::vector<double> values;  // row after row: exactly the column-major layout of Φ (d×N)
  values.reserve(d * n);
  for (std::size_t row = 1; row <= n; ++row) {
    const std::size_t line = row + 1;
    if (blank(lines[line - 1]))
      fail_features(who, file, "row ", row, " (line ", line, ") is blank; blank lines may only follow the last row");
    const std::vector<std::string_view> cells = split_cells(lines[line - 1]);
    if (cells.size() < d)
      fail_features(who, file, "row ", row, " (line ", line, ") has ", cells.size(), " cells but the header names ", d,
                    " columns: column ", cells.size() + 1, " (\"", table.names[cells.size()], "\") is missing");
    if (cells.size() > d)
      fail_features(who, file, "row ", row, " (line ", line, ") has ", cells.size(), " cells but the header names ", d,
                    " columns: column ", d + 1, " has no name");
    for (std::size_t c = 0; c < d; ++c) {
      const std::string_view cell = trim_blanks(cells[c]);
      if (cell.empty()) fail_features(who, file, csv_place(row, line, c + 1, table.names[c]), " is empty");
      double x = 0;
      const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), x);
      if (error == std::errc::invalid_argument || end != cell.data() + cell.size())
        fail_features(who, file, csv_place(row, line, c + 1, table.names[c]), ": \"", cell, "\" is not a number");
      if (error != std::errc{})
        fail_features(who, file, csv_place(row, line, c + 1, table.names[c]), ": \"", cell,
                      "\" is out of the range of a double (too large, or too small to be told from 0)");
      if (!std::isfinite(x))
        fail_features(who, file, csv_place(row, line, c + 1, table.names[c]), ": \"", cell,
                      "\" is not finite (NaN and infinities are refused)");
      values.push_back(x);
    }
  }
  table.features = Eigen::Map<const Eigen::MatrixXd>(values.data(), static_cast<Eigen::Index>(d),
                                                     static_cast<Eigen::Index>(n));
  return table;
}

/// The magic string that opens every .npy file.
inline constexpr std::string_view npy_magic = "\x93NUMPY";

/// The little-endian unsigned integer of `width` bytes at `at`.
inline std::uint64_t npy_le(std::string_view bytes, std::size_t at, int width) noexcept {
  std::uint64_t v = 0;
  for (int b = 0; b < width; ++b)
    v |= std::uint64_t{static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(b)])} << (8 * b);
  return v;
}

/// The fields of a .npy header dict, parsed from its Python literal text.
struct npy_header {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::uint64_t> shape;
};

/// A strict parser of the one Python literal a .npy header holds: a dict of the keys 'descr'
/// (a string), 'fortran_order' (True or False) and 'shape' (a tuple of integers), each once.
class npy_header_parser {
 public:
  npy_header_parser(std::string_view text, const std::filesystem::path& file, std::string_view who)
      : text_(text), file_(file), who_(who) {}

  npy_header parse() {
    npy_header h;
    bool have_descr = false, have_order = false, have_shape = false;
    expect('{');
    while (!peek('}')) {
      const std::string key = string_literal();
      expect(':');
      if (key == "descr" && !have_descr) {
        if (!peek('\'') && !peek('"'))
          bad("'descr' is not a string: only a plain dtype ('<f8' or '<f4') is supported, not a structured one");
        h.descr = string_literal();
        have_descr = true;
      } else if (key == "fortran_order" && !have_order) {
        h.fortran_order = boolean();
        have_order = true;
      } else if (key == "shape" && !have_shape) {
        h.shape = tuple();
        have_shape = true;
      } else if (key == "descr" || key == "fortran_order" || key == "shape") {
        bad("the key '" + key + "' appears twice");
      } else {
        bad("unexpected key '" + key + "' (a .npy header has only 'descr', 'fortran_order' and 'shape')");
      }
      if (!peek('}')) expect(',');
    }
    expect('}');
    skip_space();
    if (pos_ != text_.size()) bad("unexpected text after the closing '}'");
    if (!have_descr || !have_order || !have_shape)
      bad(std::string("the key '") + (!have_descr ? "descr" : !have_order ? "fortran_order" : "shape") +
          "' is missing");
    return h;
  }

 private:
  [[noreturn]] void bad(const std::string& what) const {
    fail_features(who_, file_, "the .npy header dict is malformed at character ", pos_ + 1, ": ", what,
                  " (header: ", trim_blanks(text_.substr(0, text_.find('\n'))), ")");
  }
  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\r'))
      ++pos_;
  }
  bool peek(char c) {
    skip_space();
    return pos_ < text_.size() && text_[pos_] == c;
  }
  void expect(char c) {
    if (!peek(c)) bad(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::string string_literal() {
    skip_space();
    if (pos_ >= text_.size() || (text_[pos_] != '\'' && text_[pos_] != '"')) bad("expected a quoted string");
    const char quote = text_[pos_++];
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != quote) {
      if (text_[pos_] == '\\') bad("escapes in strings are not supported");
      ++pos_;
    }
    if (pos_ >= text_.size()) bad("unterminated string");
    return std::string(text_.substr(start, pos_++ - start));
  }
  bool word(std::string_view w) {
    skip_space();
    if (text_.substr(pos_, w.size()) != w) return false;
    const std::size_t after = pos_ + w.size();
    if (after < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[after])) || text_[after] == '_'))
      return false;
    pos_ = after;
    return true;
  }
  bool boolean() {
    if (word("True")) return true;
    if (word("False")) return false;
    bad("'fortran_order' must be True or False");
  }
  std::vector<std::uint64_t> tuple() {
    std::vector<std::uint64_t> values;
    expect('(');
    while (!peek(')')) {
      skip_space();
      std::uint64_t v = 0;
      const auto [end, error] = std::from_chars(text_.data() + pos_, text_.data() + text_.size(), v);
      if (error != std::errc{}) bad("'shape' must be a tuple of non-negative integers");
      pos_ = static_cast<std::size_t>(end - text_.data());
      values.push_back(v);
      // Python writes a 1-tuple as (n,): the comma is required there and allowed after the last.
      if (peek(')')) {
        if (values.size() == 1) bad("a 1-tuple is written (n,)");
        break;
      }
      expect(',');
    }
    expect(')');
    return values;
  }

  std::string_view text_;
  const std::filesystem::path& file_;
  std::string_view who_;
  std::size_t pos_ = 0;
};

/// A shape as Python prints a tuple: `(2, 3)`, `(6,)`, `()`.
inline std::string npy_shape_text(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

/// Parses the bytes of a .npy trajectory-feature file (the format in this file's comment).
inline trajectory_feature_table parse_features_npy(std::string_view bytes, const std::filesystem::path& file,
                                                   std::string_view who) {
  if (bytes.size() < npy_magic.size() + 2 || !bytes.starts_with(npy_magic))
    fail_features(who, file, "is not a .npy file (it does not start with the magic \"\\x93NUMPY\")");
  const int major = static_cast<unsigned char>(bytes[6]);
  const int minor = static_cast<unsigned char>(bytes[7]);
  if (minor != 0 || major < 1 || major > 3)
    fail_features(who, file, ".npy format version ", major, ".", minor, " is not supported (1.0, 2.0 and 3.0 are)");
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  const std::size_t preamble = 8 + length_bytes;
  if (bytes.size() < preamble) fail_features(who, file, "is truncated: it ends inside the .npy header length");
  const std::size_t header_length = npy_le(bytes, 8, static_cast<int>(length_bytes));
  if (bytes.size() - preamble < header_length)
    fail_features(who, file, "is truncated: the .npy header says it is ", header_length, " bytes but only ",
                  bytes.size() - preamble, " follow");
  const npy_header h = npy_header_parser(bytes.substr(preamble, header_length), file, who).parse();

  std::size_t item = 0;
  if (h.descr == "<f8") item = 8;
  else if (h.descr == "<f4") item = 4;
  else
    fail_features(who, file, "dtype '", h.descr, "' is not supported (expected '<f8' or '<f4': little-endian float64 ",
                  "or float32)");
  if (h.shape.size() != 2)
    fail_features(who, file, "shape ", npy_shape_text(h.shape), " has ndim ", h.shape.size(),
                  "; expected a 2-D array (N trajectories, d features)");
  const std::uint64_t n = h.shape[0], d = h.shape[1];
  if (n == 0) fail_features(who, file, "shape ", npy_shape_text(h.shape), " has no data rows");
  if (d == 0) fail_features(who, file, "shape ", npy_shape_text(h.shape), " has no feature columns");
  const std::size_t data = bytes.size() - preamble - header_length;
  if (n > std::numeric_limits<std::uint64_t>::max() / d / item)
    fail_features(who, file, "shape ", npy_shape_text(h.shape), " is too large for any file (truncated or corrupt)");
  const std::uint64_t need = n * d * item;
  if (need != data)
    fail_features(who, file, "holds ", data, " bytes of data but shape ", npy_shape_text(h.shape), " of '", h.descr,
                  "' needs ", need, need > data ? " (truncated)" : " (trailing bytes)");

  trajectory_feature_table table;
  table.names.reserve(static_cast<std::size_t>(d));
  for (std::uint64_t c = 1; c <= d; ++c) {
    std::string name = std::to_string(c);  // not "f" + to_string(c): GCC 12 warns falsely (-Wrestrict, bug 105329)
    name.insert(name.begin(), 'f');
    table.names.push_back(std::move(name));
  }
  table.features.resize(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(n));
  const std::size_t at = preamble + header_length;
  for (std::uint64_t r = 0; r < n; ++r)
    for (std::uint64_t c = 0; c < d; ++c) {
      const std::uint64_t k = h.fortran_order ? c * n + r : r * d + c;  // index of element (r, c) in the file
      const std::size_t offset = at + static_cast<std::size_t>(k) * item;
      const double x = item == 8 ? std::bit_cast<double>(npy_le(bytes, offset, 8))
                                 : static_cast<double>(std::bit_cast<float>(
                                       static_cast<std::uint32_t>(npy_le(bytes, offset, 4))));
      if (!std::isfinite(x))
        fail_features(who, file, "row ", r + 1, ", column ", c + 1, " (\"f", c + 1, "\") is ", x,
                      " (NaN and infinities are refused)");
      table.features(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(r)) = x;
    }
  return table;
}

/// Reads `file` as the format its extension names.
inline trajectory_feature_table read_feature_table(const std::filesystem::path& file, std::string_view who) {
  std::string extension = file.extension().string();
  for (char& ch : extension) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const bool csv = extension == ".csv";
  if (!csv && extension != ".npy")
    fail_features(who, file,
                  extension.empty() ? std::string("has no extension")
                                    : "has extension \"" + file.extension().string() + "\"",
                  "; a trajectory-feature file must be .csv or .npy");
  std::string bytes;
  try {
    bytes = read_file(file, who);
  } catch (const std::filesystem::filesystem_error& e) {
    fail_features(who, file, "cannot be read: ", e.code().message());
  }
  return csv ? parse_features_csv(bytes, file, who) : parse_features_npy(bytes, file, who);
}

}  // namespace detail

/// The features of a user's trajectory set, Φ (d×N: column j is trajectory j), read from a CSV or
/// .npy file as the header comment of this file describes. Throws trajectory_features_error,
/// naming the file (and the row and column), for a file that is missing, unreadable, of another
/// extension, or not in its format, holds a non-finite value, or holds no trajectory.
inline Eigen::MatrixXd read_trajectory_features(const std::filesystem::path& file) {
  return detail::read_feature_table(file, "dpb::io::read_trajectory_features").features;
}

/// The names of the d features in `file`, in the order of Φ's rows: the CSV header's (trimmed),
/// or "f1", ..., "fd" for a .npy file. The whole file is read and checked, so it throws exactly
/// when read_trajectory_features does.
inline std::vector<std::string> read_trajectory_feature_names(const std::filesystem::path& file) {
  return detail::read_feature_table(file, "dpb::io::read_trajectory_feature_names").names;
}

/// Checks that features read from `file` have `expected_dim` rows (the d an environment or a
/// learner was made for). Throws trajectory_features_error naming the file and both dimensions.
inline void check_trajectory_features(const Eigen::MatrixXd& features, Eigen::Index expected_dim,
                                      const std::filesystem::path& file) {
  if (features.rows() != expected_dim)
    detail::fail_features("dpb::io::check_trajectory_features", file, "holds d = ", features.rows(),
                          " features per trajectory but d = ", expected_dim, " are expected");
}

}  // namespace dpb::io
