#pragma once
/// \file
/// Sweep cell files: the per-round results of one independent run of an experiment sweep, one
/// CSV file per cell, written atomically and read back only when complete and made with the same
/// settings (docs/formats/sweep-cells.md). sim/sweep.hpp runs sweeps over them.

#include <dpb/core/error.hpp>
#include <dpb/detail/hash.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/io/detail/file.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace dpb::io {

/// One independent run of a sweep: an algorithm on one (figure, environment) for one seed.
/// `fingerprint` is everything else the result depends on (hyper-parameters, rounds, batch,
/// the pool's parameters), one line of text; a stored cell with another fingerprint is stale.
struct sweep_cell {
  std::string figure;
  std::string env;
  std::string algorithm;
  std::uint64_t seed = 0;
  std::string fingerprint;
};

/// A row of a cell file: one round's metrics. Requires the members `round` (std::size_t, 1, 2, …)
/// and `cosine`, `simple_regret`, `cumulative_regret`, `linear_regret` (double), and a default
/// constructor.
/// Models: dpb::sim::round_record.
template <class R>
concept sweep_cell_row = std::default_initializable<R> && requires(R r) {
  { r.round } -> std::same_as<std::size_t&>;
  { r.cosine } -> std::same_as<double&>;
  { r.simple_regret } -> std::same_as<double&>;
  { r.cumulative_regret } -> std::same_as<double&>;
  { r.linear_regret } -> std::same_as<double&>;
};

/// The first line of every cell file; its last word is the format version.
inline constexpr std::string_view sweep_cell_magic = "# dpb sim cell v3";

/// The CSV header line of a cell file.
inline constexpr std::string_view sweep_cell_columns = "round,cosine,simple_regret,cumulative_regret,linear_regret";

/// Throws dpb::invalid_argument unless the names of `c` can be path components (non-empty, not
/// "." or "..", without '/', '\\', ',' or a line break) and its fingerprint is one line.
inline void check_sweep_cell(const sweep_cell& c) {
  constexpr std::string_view who = "dpb::io::sweep_cell";
  for (std::string_view part : {std::string_view(c.figure), std::string_view(c.env), std::string_view(c.algorithm)})
    if (part.empty() || part.find_first_of("/\\,\n\r") != std::string_view::npos || part == "." || part == "..")
      dpb::detail::fail(who, "name \"", part, "\" must be non-empty without '/', '\\', ',' or a line break");
  if (c.fingerprint.find_first_of("\n\r") != std::string::npos)
    dpb::detail::fail(who, "fingerprint of ", c.algorithm, " must be one line");
}

/// Where a cell's result is kept: <directory>/<figure>/<env>/cells/<algorithm>-seed<seed>.csv.
inline std::filesystem::path sweep_cell_file(const std::filesystem::path& directory, const sweep_cell& c) {
  return directory / c.figure / c.env / "cells" / (c.algorithm + "-seed" + std::to_string(c.seed) + ".csv");
}

namespace detail {

/// A metric as written in a cell: the shortest decimal that reads back exactly; NaN as an empty field.
inline std::string cell_number(double x) { return std::isnan(x) ? std::string() : dpb::detail::shortest_decimal(x); }

/// Reads a field written by `cell_number`; nullopt if it is not one.
inline std::optional<double> parse_cell_number(std::string_view s) {
  if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
  double x = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return x;
}

}  // namespace detail

/// Writes a cell's rows to `sweep_cell_file(directory, c)` atomically (a temporary file beside
/// it, then renamed), so an interrupted write never leaves a file that looks complete. The last
/// line, `# end <rows> fnv1a64 <16 hex digits>`, carries the FNV-1a-64 of every byte before it.
/// Throws dpb::invalid_argument for a cell that fails `check_sweep_cell`, and
/// std::filesystem::filesystem_error (path and errno inside) when the file system refuses.
template <sweep_cell_row Row>
void write_sweep_cell(const std::filesystem::path& directory, const sweep_cell& c, const std::vector<Row>& rows) {
  check_sweep_cell(c);
  std::ostringstream out;
  out << sweep_cell_magic << '\n' << "# " << c.fingerprint << '\n' << sweep_cell_columns << '\n';
  for (const Row& r : rows)
    out << r.round << ',' << detail::cell_number(r.cosine) << ',' << detail::cell_number(r.simple_regret) << ','
        << detail::cell_number(r.cumulative_regret) << ',' << detail::cell_number(r.linear_regret) << '\n';
  const std::string body = out.str();
  detail::replace_file(sweep_cell_file(directory, c),
                       body + "# end " + std::to_string(rows.size()) + " fnv1a64 " +
                           dpb::detail::hex_u64(dpb::detail::fnv1a64(body)) + '\n',
                       "dpb::io::write_sweep_cell");
}

/// The rows of a stored cell, or nullopt when there is none, it was written for another
/// fingerprint or format version, or it is damaged; in the last cases `why` (when given) receives
/// the reason, so the caller can say that the cell is computed again — a stale or damaged cell is
/// never used: its checksum must hold (an emptied field or a changed digit is damage). Throws dpb::invalid_argument for a cell that fails `check_sweep_cell`.
template <sweep_cell_row Row>
std::optional<std::vector<Row>> read_sweep_cell(const std::filesystem::path& directory, const sweep_cell& c,
                                                std::string* why = nullptr) {
  check_sweep_cell(c);
  std::ifstream file(sweep_cell_file(directory, c), std::ios::binary);
  if (!file) return std::nullopt;
  auto reject = [&](std::string_view reason) -> std::optional<std::vector<Row>> {
    if (why != nullptr) *why = std::string(reason);
    return std::nullopt;
  };
  const std::string all{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  const auto tail = all.size() >= 2 ? all.rfind("\n# end ", all.size() - 2) : std::string::npos;
  if (tail == std::string::npos || all.back() != '\n') return reject("truncated (no end line)");
  const std::string_view body = std::string_view(all).substr(0, tail + 1);
  const std::string_view end_line = std::string_view(all).substr(tail + 1, all.size() - tail - 2);
  const auto sum_at = end_line.rfind(" fnv1a64 ");
  if (sum_at == std::string_view::npos || end_line.substr(sum_at + 9) != dpb::detail::hex_u64(dpb::detail::fnv1a64(body)))
    return reject(all.starts_with(sweep_cell_magic) ? "checksum does not match (damaged)" : "not a cell file of this version");
  std::istringstream in{std::string(body) + std::string(end_line.substr(0, sum_at)) + "\n"};
  std::string line;
  if (!std::getline(in, line) || line != sweep_cell_magic) return reject("not a cell file of this version");
  if (!std::getline(in, line) || line != "# " + c.fingerprint) return reject("written with other settings or code");
  if (!std::getline(in, line) || line != sweep_cell_columns) return reject("bad header");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    if (line.starts_with("# end ")) {
      if (line != "# end " + std::to_string(rows.size())) return reject("row count does not match");
      if (std::getline(in, line)) return reject("text after the end line");
      return rows;
    }
    constexpr std::size_t fields = 5;
    std::array<std::string_view, fields> f;
    std::string_view rest = line;
    for (std::size_t k = 0; k < fields; ++k) {
      const std::size_t comma = k + 1 < fields ? rest.find(',') : rest.size();
      if (comma == std::string_view::npos) return reject("a row has fewer than 5 fields");
      f[k] = rest.substr(0, comma);
      rest = k + 1 < fields ? rest.substr(comma + 1) : std::string_view{};
    }
    Row r;
    const auto [end, ec] = std::from_chars(f[0].data(), f[0].data() + f[0].size(), r.round);
    const auto cs = detail::parse_cell_number(f[1]), sr = detail::parse_cell_number(f[2]),
               cr = detail::parse_cell_number(f[3]), lr = detail::parse_cell_number(f[4]);
    if (ec != std::errc{} || end != f[0].data() + f[0].size() || !cs || !sr || !cr || !lr || f[4].find(',') != f[4].npos)
      return reject("a row does not parse");
    r.cosine = *cs;
    r.simple_regret = *sr;
    r.cumulative_regret = *cr;
    r.linear_regret = *lr;
    if (r.round != rows.size() + 1) return reject("rounds are not 1, 2, ...");
    rows.push_back(r);
  }
  return reject("truncated (no end line)");
}

}  // namespace dpb::io
