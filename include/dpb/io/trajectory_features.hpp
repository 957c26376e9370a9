#pragma once
/// \file
/// A user's own trajectory set: the features of trajectories recorded outside dpb (on a real
/// robot, say), read from a CSV or NumPy `.npy` file into Φ (d×N, one column per trajectory, as
/// dpb::pair_pool takes it), and written back to one. The format is chosen by the extension,
/// case-insensitively:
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
/// and its name); nothing is skipped or clamped. write_trajectory_features writes both formats so
/// that they read back bit for bit. docs/formats/trajectory-features.md has examples.
///
/// `.npz` archives, and trajectory sets paired into queries (a dpb::pair_pool), are
/// io/pool_file.hpp's: it needs libzip (CMake target dpb::pool_files), this header only the core.

#include <dpb/core/error.hpp>
#include <dpb/detail/text.hpp>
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

/// What a file of trajectory indices holds (io/pool_file.hpp's pairs): the column names and the
/// integers row after row, not yet checked against a trajectory set. `line_offset` is 1 for a CSV
/// (data row r is line r + 1), 0 for a .npy, so later checks can name the line too.
struct trajectory_index_table {
  std::vector<std::string> names;
  std::vector<std::int64_t> values;
  std::size_t line_offset = 0;
};

/// Throws trajectory_features_error with the message `who: source: parts...`. `source` names the
/// data: the file, and for a member of an .npz archive the array too.
template <class... Parts>
[[noreturn]] void fail_features(std::string_view who, std::string_view source, const Parts&... parts) {
  throw trajectory_features_error(dpb::detail::message(who, source, ": ", parts...));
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

/// Splits the bytes of a CSV file (the layout in this file's comment) into its header and rows,
/// and hands every cell, trimmed and non-empty, in file order to `cell(text, place)` where place
/// is csv_place's text. `columns` (0 for any) is the number of columns the header must name;
/// `what` says what that number is, for the message. Returns the names.
template <class Cell>
std::vector<std::string> parse_csv(std::string_view text, std::string_view source, std::string_view who,
                                   std::size_t columns, std::string_view what, Cell&& cell) {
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
  if (lines.empty()) fail_features(who, source, "is empty (a CSV needs a header line and at least one data row)");

  std::vector<std::string> names;
  std::unordered_set<std::string_view> seen;
  for (const std::string_view header_cell : split_cells(lines.front())) {
    const std::size_t column = names.size() + 1;
    const std::string_view name = trim_blanks(header_cell);
    if (name.empty()) fail_features(who, source, "line 1 (header): the name of column ", column, " is empty");
    if (name.find('"') != std::string_view::npos)
      fail_features(who, source, "line 1 (header): the name of column ", column, " (", name,
                    ") is quoted; quoted CSV fields are not supported");
    if (!seen.insert(name).second)
      fail_features(who, source, "line 1 (header): column ", column, " repeats the name \"", name, "\"");
    names.emplace_back(name);
  }
  const std::size_t d = names.size();
  if (columns != 0 && d != columns)
    fail_features(who, source, "line 1 (header) names ", d, d == 1 ? " column" : " columns", " but ", what);
  const std::size_t n = lines.size() - 1;
  if (n == 0) fail_features(who, source, "has a header line but no data rows");

  for (std::size_t row = 1; row <= n; ++row) {
    const std::size_t line = row + 1;
    if (blank(lines[line - 1]))
      fail_features(who, source, "row ", row, " (line ", line, ") is blank; blank lines may only follow the last row");
    const std::vector<std::string_view> cells = split_cells(lines[line - 1]);
    if (cells.size() < d)
      fail_features(who, source, "row ", row, " (line ", line, ") has ", cells.size(), " cells but the header names ",
                    d, " columns: column ", cells.size() + 1, " (\"", names[cells.size()], "\") is missing");
    if (cells.size() > d)
      fail_features(who, source, "row ", row, " (line ", line, ") has ", cells.size(), " cells but the header names ",
                    d, " columns: column ", d + 1, " has no name");
    for (std::size_t c = 0; c < d; ++c) {
      const std::string_view value = trim_blanks(cells[c]);
      const std::string place = csv_place(row, line, c + 1, names[c]);
      if (value.empty()) fail_features(who, source, place, " is empty");
      cell(value, place);
    }
  }
  return names;
}

/// Parses the bytes of a CSV trajectory-feature file (the format in this file's comment).
inline trajectory_feature_table parse_features_csv(std::string_view text, std::string_view source,
                                                   std::string_view who) {
  std::vector<double> values;  // row after row: exactly the column-major layout of Φ (d×N)
  const auto number = [&](std::string_view cell, const std::string& place) {
    double x = 0;
    const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), x);
    if (error == std::errc::invalid_argument || end != cell.data() + cell.size())
      fail_features(who, source, place, ": \"", cell, "\" is not a number");
    if (error != std::errc{})
      fail_features(who, source, place, ": \"", cell,
                    "\" is out of the range of a double (too large, or too small to be told from 0)");
    if (!std::isfinite(x))
      fail_features(who, source, place, ": \"", cell, "\" is not finite (NaN and infinities are refused)");
    values.push_back(x);
  };
  trajectory_feature_table table;
  table.names = parse_csv(text, source, who, 0, "", number);
  const auto d = static_cast<Eigen::Index>(table.names.size());
  table.features = Eigen::Map<const Eigen::MatrixXd>(values.data(), d, static_cast<Eigen::Index>(values.size()) / d);
  return table;
}

/// Parses the bytes of a CSV file of trajectory indices: the CSV layout of this file's comment
/// with exactly `columns` columns whose cells are decimal integers (std::from_chars, so `-1`
/// parses and is refused later as no index; `+1`, `1.0` and `1e3` are not integers).
inline trajectory_index_table parse_indices_csv(std::string_view text, std::string_view source, std::string_view who,
                                                std::size_t columns, std::string_view what) {
  trajectory_index_table table;
  table.line_offset = 1;
  const auto integer = [&](std::string_view cell, const std::string& place) {
    std::int64_t v = 0;
    const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (error == std::errc::invalid_argument || end != cell.data() + cell.size())
      fail_features(who, source, place, ": \"", cell, "\" is not an integer (a 0-based trajectory index)");
    if (error != std::errc{}) fail_features(who, source, place, ": \"", cell, "\" is out of the range of an index");
    table.values.push_back(v);
  };
  table.names = parse_csv(text, source, who, columns, what, integer);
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
  npy_header_parser(std::string_view text, std::string_view source, std::string_view who)
      : text_(text), source_(source), who_(who) {}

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
    fail_features(who_, source_, "the .npy header dict is malformed at character ", pos_ + 1, ": ", what,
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
  std::string_view source_;
  std::string_view who_;
  std::size_t pos_ = 0;
};

/// A shape as Python prints a tuple: `(2, 3)`, `(6,)`, `()`.
inline std::string npy_shape_text(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

/// What a .npy reader accepts: trajectory features (float64, float32) or trajectory indices
/// (little-endian integers of 1, 2, 4 or 8 bytes, signed or not).
enum class npy_content { features, indices };

/// A 2-D .npy array whose header has been checked: shape (rows, cols), the element type and where
/// the data are.
struct npy_array {
  std::uint64_t rows = 0;
  std::uint64_t cols = 0;
  char kind = 'f';        ///< 'f' (IEEE float), 'i' (signed) or 'u' (unsigned integer)
  std::size_t item = 8;   ///< bytes per element
  bool fortran_order = false;
  std::string_view data;  ///< exactly rows·cols·item bytes

  /// The bytes of element (r, c), as an unsigned integer of `item` bytes.
  std::uint64_t bits(std::uint64_t r, std::uint64_t c) const noexcept {
    const std::uint64_t k = fortran_order ? c * rows + r : r * cols + c;  // index of element (r, c) in the file
    return npy_le(data, static_cast<std::size_t>(k) * item, static_cast<int>(item));
  }
};

/// Checks the magic, version, header and size of a .npy file holding `content` and returns where
/// its data are. `columns` (0 for any) is the number of columns the array must have, `what` the
/// reason, for the message.
inline npy_array parse_npy(std::string_view bytes, std::string_view source, std::string_view who,
                           npy_content content, std::uint64_t columns = 0, std::string_view what = {}) {
  if (bytes.size() < npy_magic.size() + 2 || !bytes.starts_with(npy_magic))
    fail_features(who, source, "is not a .npy file (it does not start with the magic \"\\x93NUMPY\")");
  const int major = static_cast<unsigned char>(bytes[6]);
  const int minor = static_cast<unsigned char>(bytes[7]);
  if (minor != 0 || major < 1 || major > 3)
    fail_features(who, source, ".npy format version ", major, ".", minor, " is not supported (1.0, 2.0 and 3.0 are)");
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  const std::size_t preamble = 8 + length_bytes;
  if (bytes.size() < preamble) fail_features(who, source, "is truncated: it ends inside the .npy header length");
  const std::size_t header_length = npy_le(bytes, 8, static_cast<int>(length_bytes));
  if (bytes.size() - preamble < header_length)
    fail_features(who, source, "is truncated: the .npy header says it is ", header_length, " bytes but only ",
                  bytes.size() - preamble, " follow");
  const npy_header h = npy_header_parser(bytes.substr(preamble, header_length), source, who).parse();

  npy_array a;
  a.fortran_order = h.fortran_order;
  if (content == npy_content::features) {
    if (h.descr == "<f8") a.item = 8;
    else if (h.descr == "<f4") a.item = 4;
    else
      fail_features(who, source, "dtype '", h.descr, "' is not supported (expected '<f8' or '<f4': little-endian ",
                    "float64 or float32)");
  } else {
    // '<' (little-endian) for the wider integers; NumPy writes the one-byte ones with '|'.
    const std::string_view d = h.descr;
    const bool integer = d.size() == 3 && (d[1] == 'i' || d[1] == 'u') &&
                         ((d[0] == '<' && (d[2] == '2' || d[2] == '4' || d[2] == '8')) ||
                          ((d[0] == '|' || d[0] == '<') && d[2] == '1'));
    if (!integer)
      fail_features(who, source, "dtype '", h.descr, "' is not supported for trajectory indices (expected a ",
                    "little-endian integer dtype: '<i8', '<i4', '<i2', '|i1' or their unsigned 'u' forms)");
    a.kind = d[1];
    a.item = static_cast<std::size_t>(d[2] - '0');
  }
  const std::string_view dims = content == npy_content::features ? "(N trajectories, d features)"
                                                                 : "(K rows of indices)";
  if (h.shape.size() != 2)
    fail_features(who, source, "shape ", npy_shape_text(h.shape), " has ndim ", h.shape.size(),
                  "; expected a 2-D array ", dims);
  a.rows = h.shape[0];
  a.cols = h.shape[1];
  if (a.rows == 0) fail_features(who, source, "shape ", npy_shape_text(h.shape), " has no data rows");
  if (columns != 0 && a.cols != columns)
    fail_features(who, source, "shape ", npy_shape_text(h.shape), " has ", a.cols, a.cols == 1 ? " column" : " columns",
                  " but ", what);
  if (a.cols == 0) fail_features(who, source, "shape ", npy_shape_text(h.shape), " has no feature columns");
  const std::size_t data = bytes.size() - preamble - header_length;
  if (a.rows > std::numeric_limits<std::uint64_t>::max() / a.cols / a.item)
    fail_features(who, source, "shape ", npy_shape_text(h.shape), " is too large for any file (truncated or corrupt)");
  const std::uint64_t need = a.rows * a.cols * a.item;
  if (need != data)
    fail_features(who, source, "holds ", data, " bytes of data but shape ", npy_shape_text(h.shape), " of '", h.descr,
                  "' needs ", need, need > data ? " (truncated)" : " (trailing bytes)");
  a.data = bytes.substr(preamble + header_length);
  return a;
}

/// Parses the bytes of a .npy trajectory-feature file (the format in this file's comment).
inline trajectory_feature_table parse_features_npy(std::string_view bytes, std::string_view source,
                                                   std::string_view who) {
  const npy_array a = parse_npy(bytes, source, who, npy_content::features);
  trajectory_feature_table table;
  table.names.reserve(static_cast<std::size_t>(a.cols));
  for (std::uint64_t c = 1; c <= a.cols; ++c) {
    std::string name = std::to_string(c);  // not "f" + to_string(c): GCC 12 warns falsely (-Wrestrict, bug 105329)
    name.insert(name.begin(), 'f');
    table.names.push_back(std::move(name));
  }
  table.features.resize(static_cast<Eigen::Index>(a.cols), static_cast<Eigen::Index>(a.rows));
  for (std::uint64_t r = 0; r < a.rows; ++r)
    for (std::uint64_t c = 0; c < a.cols; ++c) {
      const std::uint64_t bits = a.bits(r, c);
      const double x = a.item == 8 ? std::bit_cast<double>(bits)
                                   : static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(bits)));
      if (!std::isfinite(x))
        fail_features(who, source, "row ", r + 1, ", column ", c + 1, " (\"f", c + 1, "\") is ", x,
                      " (NaN and infinities are refused)");
      table.features(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(r)) = x;
    }
  return table;
}

/// Parses the bytes of a .npy file of trajectory indices: a 2-D integer array of `columns`
/// columns (named `names`, for the messages); an unsigned value beyond the range of int64 is
/// refused here, every other value is checked by the caller.
inline trajectory_index_table parse_indices_npy(std::string_view bytes, std::string_view source, std::string_view who,
                                                const std::vector<std::string>& names, std::string_view what) {
  const npy_array a = parse_npy(bytes, source, who, npy_content::indices, names.size(), what);
  trajectory_index_table table;
  table.names = names;
  table.values.reserve(static_cast<std::size_t>(a.rows * a.cols));
  const int width = static_cast<int>(8 * a.item);
  for (std::uint64_t r = 0; r < a.rows; ++r)
    for (std::uint64_t c = 0; c < a.cols; ++c) {
      const std::uint64_t bits = a.bits(r, c);
      std::int64_t v = 0;
      if (a.kind == 'u') {
        if (bits > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
          fail_features(who, source, "row ", r + 1, ", column ", c + 1, " (\"", names[c], "\") is ", bits,
                        ", out of the range of an index");
        v = static_cast<std::int64_t>(bits);
      } else {
        // Sign-extend the `width`-bit two's complement value.
        const std::uint64_t sign = std::uint64_t{1} << (width - 1);
        v = width == 64 ? std::bit_cast<std::int64_t>(bits)
                        : static_cast<std::int64_t>(bits ^ sign) - static_cast<std::int64_t>(sign);
      }
      table.values.push_back(v);
    }
  return table;
}

/// The extension of `file`, lower-cased (".csv", ".npy", "").
inline std::string lower_extension(const std::filesystem::path& file) {
  std::string extension = file.extension().string();
  for (char& ch : extension) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return extension;
}

/// `has extension ".txt"` or `has no extension`: the start of a wrong-extension message.
inline std::string extension_text(const std::filesystem::path& file) {
  return file.extension().empty() ? std::string("has no extension")
                                  : "has extension \"" + file.extension().string() + "\"";
}

/// The bytes of `file`; a refusal of the file system becomes a trajectory_features_error.
inline std::string read_input_file(const std::filesystem::path& file, std::string_view who) {
  try {
    return read_file(file, who);
  } catch (const std::filesystem::filesystem_error& e) {
    fail_features(who, file.string(), "cannot be read: ", e.code().message());
  }
}

/// Reads `file` as the format its extension names.
inline trajectory_feature_table read_feature_table(const std::filesystem::path& file, std::string_view who) {
  const std::string extension = lower_extension(file);
  const bool csv = extension == ".csv";
  if (!csv && extension != ".npy")
    fail_features(who, file.string(), extension_text(file), "; a trajectory-feature file must be .csv or .npy",
                  extension == ".npz" ? " (an .npz archive is read by dpb::io::read_pool_file, <dpb/io/pool_file.hpp>)"
                                      : "");
  const std::string bytes = read_input_file(file, who);
  return csv ? parse_features_csv(bytes, file.string(), who) : parse_features_npy(bytes, file.string(), who);
}

/// The d ≥ 1 names of a CSV header that writes and reads back as `names`: each non-empty,
/// without blanks around it, commas, quotes or line breaks, and all distinct. Empty `names`
/// means f1, ..., fd (the names a .npy file's columns get).
inline std::vector<std::string> csv_names(std::string_view who, const std::vector<std::string>& names,
                                          Eigen::Index d) {
  if (names.empty()) {
    std::vector<std::string> generated;
    for (Eigen::Index c = 1; c <= d; ++c) {
      std::string name = std::to_string(c);
      name.insert(name.begin(), 'f');
      generated.push_back(std::move(name));
    }
    return generated;
  }
  if (static_cast<Eigen::Index>(names.size()) != d)
    dpb::detail::fail(who, "names has ", names.size(), " entries but the features have d = ", d, " rows");
  std::unordered_set<std::string_view> seen;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string& name = names[c];
    if (name.empty() || trim_blanks(name) != name || name.find_first_of(",\"\r\n") != std::string::npos)
      dpb::detail::fail(who, "names[", c, "] = \"", name, "\" cannot be a CSV column name (it must be non-empty, ",
                        "without spaces or tabs around it, commas, quotes or line breaks)");
    if (!seen.insert(name).second) dpb::detail::fail(who, "names[", c, "] = \"", name, "\" repeats an earlier name");
  }
  return names;
}

/// The CSV text of a table of `rows` rows: the header `names`, then one line per row whose cells
/// `cell(r, c)` gives as text; lines end in LF.
template <class Cell>
std::string csv_text(const std::vector<std::string>& names, Eigen::Index rows, Cell&& cell) {
  std::string out;
  for (std::size_t c = 0; c < names.size(); ++c) out += (c ? "," : "") + names[c];
  out += '\n';
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (c) out += ',';
      out += cell(r, static_cast<Eigen::Index>(c));
    }
    out += '\n';
  }
  return out;
}

/// The CSV text of Φ (d×N): the header, then trajectory j's d features on line j + 2, each the
/// shortest decimal that reads back as exactly that double.
inline std::string features_csv_text(const Eigen::MatrixXd& features, const std::vector<std::string>& names) {
  return csv_text(names, features.cols(),
                  [&](Eigen::Index j, Eigen::Index i) { return dpb::detail::shortest_decimal(features(i, j)); });
}

inline void npy_put_le(std::string& out, std::uint64_t v, int width) {
  for (int b = 0; b < width; ++b) out.push_back(static_cast<char>(static_cast<unsigned char>(v >> (8 * b))));
}

/// A version 1.0 .npy file as numpy.save writes one: the magic, the version, the header length,
/// the header dict padded with spaces and ended by '\n' so the data start at a multiple of 64
/// bytes, then `data`.
inline std::string npy_file(std::string_view descr, std::uint64_t rows, std::uint64_t cols, std::string_view data) {
  std::string header = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  while ((npy_magic.size() + 4 + header.size() + 1) % 64 != 0) header.push_back(' ');
  header.push_back('\n');
  std::string out(npy_magic);
  out.push_back('\x01');
  out.push_back('\x00');
  npy_put_le(out, header.size(), 2);
  out += header;
  out += data;
  return out;
}

/// Φ (d×N) as a .npy file of shape (N, d), dtype '<f8', C order: row j is trajectory j, so the
/// data are Φ's column-major elements in order.
inline std::string features_npy_bytes(const Eigen::MatrixXd& features) {
  std::string data;
  data.reserve(static_cast<std::size_t>(features.size()) * 8);
  for (const double x : features.reshaped()) npy_put_le(data, std::bit_cast<std::uint64_t>(x), 8);
  return npy_file("<f8", static_cast<std::uint64_t>(features.cols()), static_cast<std::uint64_t>(features.rows()),
                  data);
}

/// `values` (row after row, `cols` per row) as a .npy file of dtype '<i8' (int64), C order.
inline std::string indices_npy_bytes(const std::vector<std::int64_t>& values, std::uint64_t cols) {
  std::string data;
  data.reserve(values.size() * 8);
  for (const std::int64_t v : values) npy_put_le(data, std::bit_cast<std::uint64_t>(v), 8);
  return npy_file("<i8", values.size() / cols, cols, data);
}

/// Refuses features that no reader would give back: an empty Φ or a non-finite value.
inline void check_writable_features(std::string_view who, const Eigen::MatrixXd& features) {
  if (features.rows() == 0 || features.cols() == 0)
    dpb::detail::fail(who, "features is ", features.rows(), "x", features.cols(),
                      " but needs d >= 1 rows and at least 1 trajectory (column)");
  dpb::detail::require_finite(who, "features", features);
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
    detail::fail_features("dpb::io::check_trajectory_features", file.string(), "holds d = ", features.rows(),
                          " features per trajectory but d = ", expected_dim, " are expected");
}

/// Writes Φ (d×N, column j is trajectory j) to `file` in the format its extension names
/// (case-insensitively): `.csv` with the header `names` (default f1, ..., fd) and one line per
/// trajectory, each value the shortest decimal that reads back as exactly that double; or `.npy`
/// (version 1.0, shape (N, d), dtype '<f8', C order, as numpy.save writes it). Either reads back
/// through read_trajectory_features bit for bit (−0 and subnormals included). The file is replaced
/// atomically, its directory created if needed.
///
/// Throws dpb::invalid_argument for another extension, an empty Φ, a non-finite value (which no
/// reader would take back), or names that are not d distinct CSV column names (non-empty, without
/// blanks around them, commas, quotes or line breaks); std::filesystem::filesystem_error when the
/// file cannot be written.
inline void write_trajectory_features(const std::filesystem::path& file, const Eigen::MatrixXd& features,
                                      const std::vector<std::string>& names = {}) {
  constexpr std::string_view who = "dpb::io::write_trajectory_features";
  const std::string extension = detail::lower_extension(file);
  if (extension != ".csv" && extension != ".npy")
    dpb::detail::fail(who, file.string(), ": ", detail::extension_text(file),
                      "; a trajectory-feature file must be .csv or .npy");
  detail::check_writable_features(who, features);
  const std::vector<std::string> header = detail::csv_names(who, names, features.rows());
  detail::replace_file(file,
                       extension == ".csv" ? detail::features_csv_text(features, header)
                                           : detail::features_npy_bytes(features),
                       who);
}

}  // namespace dpb::io
