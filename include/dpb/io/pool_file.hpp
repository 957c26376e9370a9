#pragma once
/// \file
/// Pool files: a trajectory set and the pairing of its trajectories into queries, read into a
/// dpb::pair_pool from a `.csv`, `.npy` or NumPy `.npz` file and written back to one
/// (docs/formats/pool-files.md). The published code's pools (`ctrl_samples/*_features.npz`: an
/// array `features` of shape (N, d) whose row i is paired with row i + N/2) are read by the
/// defaults:
///
///     dpb::pair_pool pool = dpb::io::read_pool_file("ctrl_samples/driver_features.npz");  // K = 20,000
///     dpb::io::write_pool_file("driver_pool.npy", pool);       // the same trajectory set as one .npy
///
/// `.csv` and `.npy` hold Φ as io/trajectory_features.hpp reads and writes it; an `.npz` is a zip
/// archive of `.npy` members (numpy.savez stores them, numpy.savez_compressed deflates them), read
/// and written with libzip. This header therefore needs libzip: link the CMake target
/// dpb::pool_files (dpb::dpb and io/trajectory_features.hpp do not).

#include <dpb/core/error.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/query.hpp>
#include <dpb/io/detail/file.hpp>
#include <dpb/io/trajectory_features.hpp>

#include <Eigen/Core>
#include <zip.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_set>
#include <utility>
#include <vector>

namespace dpb::io {

/// How the trajectories of a pool file are paired into queries: pair (a, b) is the candidate
/// X = Φ_a − Φ_b, eq. (3).
enum class pool_layout {
  halves,  ///< N even, pair i = (i, i + N/2) for i < N/2, K = N/2: the paper's pools, the published code's
  pairs,   ///< the pairs the file lists: K rows (a, b) of 0-based trajectory indices
};

/// The name of `layout` as pool_layout_from_name reads it: "halves" or "pairs" ("" for a value
/// that is no pool_layout).
constexpr std::string_view pool_layout_name(pool_layout layout) noexcept {
  switch (layout) {
    case pool_layout::halves: return "halves";
    case pool_layout::pairs: return "pairs";
  }
  return "";
}

/// The layout called `name` ("halves" or "pairs", as a command line gives it). Throws
/// dpb::invalid_argument for another name, naming `file` (the pool file the layout is for) when
/// it is given.
inline pool_layout pool_layout_from_name(std::string_view name, const std::filesystem::path& file = {}) {
  for (const pool_layout layout : {pool_layout::halves, pool_layout::pairs})
    if (name == pool_layout_name(layout)) return layout;
  dpb::detail::fail("dpb::io::pool_layout_from_name", file.empty() ? std::string() : file.string() + ": ",
                    "layout \"", name, "\" is unknown (the layouts are \"halves\": trajectory i against i + N/2, ",
                    "and \"pairs\": the pairs the file lists)");
}

/// Where a pool file keeps its parts, and what read_pool_file requires of them. The defaults read
/// the published code's `ctrl_samples/*_features.npz`. The same options given to write_pool_file
/// and then to read_pool_file give the same pool back.
struct pool_file_options {
  /// In an .npz: the array holding the trajectory set, shape (N, d), one row per trajectory (the
  /// member `<array>.npy`, as numpy.savez names it). Not used for a .csv or .npy file.
  std::string array = "features";
  /// How the trajectories are paired into queries.
  pool_layout layout = pool_layout::halves;
  /// Layout pairs, in an .npz without pairs_file: the array holding the pairs, shape (K, 2), integers.
  std::string pairs_array = "pairs";
  /// Layout pairs: a .csv (header of two names, then K rows `a,b`) or .npy (shape (K, 2),
  /// integers) file of the pairs; required for a .csv or .npy pool file, optional for an .npz.
  std::filesystem::path pairs_file{};
  /// The features per trajectory (d) the pool must have, 0 for any.
  Eigen::Index dim = 0;
  /// Writing a .csv: its header, d names (default f1, ..., fd). Ignored otherwise.
  std::vector<std::string> names{};
  /// Writing an .npz: deflate the members (as numpy.savez_compressed) instead of storing them
  /// (as numpy.savez, and as the published pools are). Reading takes both.
  bool compress = false;
};

namespace detail {

/// `<file>, array "<name>"`: how a member of an .npz archive is named in messages.
inline std::string npz_source(const std::filesystem::path& file, std::string_view array) {
  return file.string() + ", array \"" + std::string(array) + "\"";
}

/// The member of an .npz that holds `array`: `<array>.npy`, as numpy.savez names it (an array
/// name that already ends in .npy is the member's name).
inline std::string npz_member(std::string_view array) {
  return array.ends_with(".npy") ? std::string(array) : std::string(array) + ".npy";
}

/// A zip_error_t that releases itself.
struct zip_error_holder {
  zip_error_t error;
  zip_error_holder() noexcept { zip_error_init(&error); }
  ~zip_error_holder() { zip_error_fini(&error); }
  zip_error_holder(const zip_error_holder&) = delete;
  zip_error_holder& operator=(const zip_error_holder&) = delete;
  std::string text() { return zip_error_strerror(&error); }
};

struct zip_discard_archive {
  void operator()(zip_t* archive) const noexcept { zip_discard(archive); }
};
struct zip_close_file {
  void operator()(zip_file_t* member) const noexcept { zip_fclose(member); }
};
struct zip_free_source {
  void operator()(zip_source_t* source) const noexcept { zip_source_free(source); }
};

/// An .npz archive, read whole into memory and opened with libzip's consistency checks.
class npz_reader {
 public:
  npz_reader(const std::filesystem::path& file, std::string_view who) : file_(file), who_(who) {
    bytes_ = read_input_file(file, who);
    // libzip opens zero bytes as an empty archive; no .npz is empty.
    if (bytes_.empty()) fail_features(who_, file_.string(), "is empty (0 bytes), not an .npz (zip) archive");
    zip_error_holder error;
    zip_source_t* source = zip_source_buffer_create(bytes_.data(), bytes_.size(), 0, &error.error);
    if (source == nullptr) fail_features(who_, file_.string(), "cannot be opened by libzip: ", error.text());
    zip_t* archive = zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error.error);
    if (archive == nullptr) {
      zip_source_free(source);
      fail_features(who_, file_.string(), "is not a readable .npz (zip) archive: ", error.text());
    }
    archive_.reset(archive);
    const zip_int64_t n = zip_get_num_entries(archive, 0);
    std::unordered_set<std::string> seen;
    for (zip_int64_t i = 0; i < n; ++i) {
      const char* name = zip_get_name(archive, static_cast<zip_uint64_t>(i), 0);
      if (name == nullptr)
        fail_features(who_, file_.string(), "member ", i + 1, " has no readable name: ", zip_strerror(archive));
      if (!seen.insert(name).second)
        fail_features(who_, file_.string(), "holds the member \"", name, "\" twice (a damaged archive)");
      members_.emplace_back(name);
    }
  }
  npz_reader(const npz_reader&) = delete;  // libzip reads from bytes_, which must not move
  npz_reader& operator=(const npz_reader&) = delete;

  /// The arrays in the archive, as numpy.load names them (a member's name without `.npy`).
  std::vector<std::string> arrays() const {
    std::vector<std::string> names;
    for (const std::string& m : members_) names.push_back(m.ends_with(".npy") ? m.substr(0, m.size() - 4) : m);
    return names;
  }

  /// The bytes of the member holding `array`. Throws naming the file and the array when it is
  /// missing (listing the arrays there are), or cannot be read (a CRC or inflate error, say).
  std::string member(std::string_view array) const {
    const std::string source = npz_source(file_, array);
    if (array.empty()) fail_features(who_, file_.string(), "the array name is empty");
    const auto at = [&](const std::string& name) { return std::find(members_.begin(), members_.end(), name); };
    auto found = at(npz_member(array));
    if (found == members_.end()) found = at(std::string(array));
    if (found == members_.end()) {
      std::string listed;
      for (const std::string& name : arrays()) listed += (listed.empty() ? "\"" : ", \"") + name + "\"";
      // The published code keeps each pool's candidates, not its trajectories, in <env>.npz.
      const bool published_candidates = std::find(members_.begin(), members_.end(), "psi_set.npy") != members_.end();
      fail_features(who_, file_.string(), "has no array \"", array, "\" (",
                    listed.empty() ? std::string("it holds no arrays") : "its arrays: " + listed, ")",
                    published_candidates ? "; psi_set holds the published code's query differences, not a trajectory "
                                           "set: read the matching <env>_features.npz"
                                         : "");
    }
    const auto index = static_cast<zip_uint64_t>(found - members_.begin());
    zip_stat_t stat;
    zip_stat_init(&stat);
    if (zip_stat_index(archive_.get(), index, 0, &stat) != 0)
      fail_features(who_, source, "cannot be read from the archive: ", zip_strerror(archive_.get()));
    const std::unique_ptr<zip_file_t, zip_close_file> member(zip_fopen_index(archive_.get(), index, 0));
    if (!member) fail_features(who_, source, "cannot be read from the archive: ", zip_strerror(archive_.get()));
    const bool sized = (stat.valid & ZIP_STAT_SIZE) != 0;
    std::string out;
    if (sized) out.reserve(static_cast<std::size_t>(std::min<zip_uint64_t>(stat.size, zip_uint64_t{1} << 26)));
    std::array<char, 1 << 16> buffer;
    // Read to the end: libzip checks the CRC (and the size) only there.
    for (;;) {
      const zip_int64_t got = zip_fread(member.get(), buffer.data(), buffer.size());
      if (got < 0)
        fail_features(who_, source, "cannot be read from the archive: ", zip_file_strerror(member.get()));
      if (got == 0) break;
      out.append(buffer.data(), static_cast<std::size_t>(got));
      if (sized && out.size() > stat.size)
        fail_features(who_, source, "holds more than the ", stat.size, " bytes the archive declares (a damaged archive)");
    }
    if (sized && out.size() != stat.size)
      fail_features(who_, source, "holds ", out.size(), " bytes but the archive declares ", stat.size);
    return out;
  }

 private:
  std::filesystem::path file_;
  std::string who_;
  std::string bytes_;  // declared before archive_, so it outlives it
  std::unique_ptr<zip_t, zip_discard_archive> archive_;
  std::vector<std::string> members_;
};

/// The bytes of an .npz archive (a zip archive as numpy.savez writes one) holding `members`
/// (name, bytes) in that order, each stored or deflated. The timestamps are fixed, so equal
/// members give equal archives.
inline std::string npz_bytes(const std::vector<std::pair<std::string, std::string>>& members, bool compress,
                             std::string_view who) {
  const auto fail_zip = [&](std::string_view what, const std::string& why) {
    dpb::detail::fail_format(who, "cannot build the .npz archive in memory (", what, "): ", why);
  };
  zip_error_holder error;
  zip_source_t* buffer = zip_source_buffer_create(nullptr, 0, 0, &error.error);
  if (buffer == nullptr) fail_zip("buffer", error.text());
  zip_t* opened = zip_open_from_source(buffer, ZIP_TRUNCATE, &error.error);
  if (opened == nullptr) {
    zip_source_free(buffer);
    fail_zip("open", error.text());
  }
  zip_source_keep(buffer);  // the bytes are read from it after zip_close
  const std::unique_ptr<zip_source_t, zip_free_source> kept(buffer);
  std::unique_ptr<zip_t, zip_discard_archive> archive(opened);  // destroyed first: releases its own reference

  constexpr std::time_t zip_epoch = 315532800;  // 1980-01-01 00:00 UTC, the earliest time a zip entry holds
  for (const auto& [name, data] : members) {
    zip_source_t* source = zip_source_buffer(archive.get(), data.data(), data.size(), 0);
    if (source == nullptr) fail_zip(name, zip_strerror(archive.get()));
    const zip_int64_t index = zip_file_add(archive.get(), name.c_str(), source, 0);
    if (index < 0) {
      zip_source_free(source);
      fail_zip(name, zip_strerror(archive.get()));
    }
    const auto i = static_cast<zip_uint64_t>(index);
    if (zip_set_file_compression(archive.get(), i, compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0) != 0 ||
        zip_file_set_mtime(archive.get(), i, zip_epoch, 0) != 0)
      fail_zip(name, zip_strerror(archive.get()));
  }
  if (zip_close(archive.get()) != 0) fail_zip("close", zip_strerror(archive.get()));
  (void)archive.release();  // zip_close freed it

  zip_stat_t stat;
  zip_stat_init(&stat);
  if (zip_source_stat(buffer, &stat) != 0 || zip_source_open(buffer) != 0)
    fail_zip("read back", zip_error_strerror(zip_source_error(buffer)));
  std::string out(static_cast<std::size_t>(stat.size), '\0');
  const zip_int64_t got = zip_source_read(buffer, out.data(), out.size());
  zip_source_close(buffer);
  if (got < 0 || static_cast<zip_uint64_t>(got) != stat.size)
    fail_zip("read back", zip_error_strerror(zip_source_error(buffer)));
  return out;
}

/// What a pairs file or array must have, for the message when it has not.
inline constexpr std::string_view pairs_columns_text = "a pairs table has 2 columns (a, b)";

/// The pairs of `table` (K rows of two indices) checked against a trajectory set of n
/// trajectories (`features_source`): every index in [0, n), a ≠ b.
inline std::vector<trajectory_pair> checked_pairs(const trajectory_index_table& table, Eigen::Index n,
                                                  std::string_view source, std::string_view features_source,
                                                  std::string_view who) {
  std::vector<trajectory_pair> pairs;
  pairs.reserve(table.values.size() / 2);
  for (std::size_t k = 0; 2 * k + 1 < table.values.size(); ++k) {
    const std::int64_t a = table.values[2 * k], b = table.values[2 * k + 1];
    const std::string place = "row " + std::to_string(k + 1) +
                              (table.line_offset ? " (line " + std::to_string(k + 1 + table.line_offset) + ")" : "");
    if (a < 0 || a >= n || b < 0 || b >= n)
      fail_features(who, source, place, ": the pair (", a, ", ", b, ") must index trajectories in [0, ", n, "): ",
                    features_source, " holds N = ", n);
    if (a == b) fail_features(who, source, place, ": the pair (", a, ", ", b, ") compares a trajectory with itself");
    pairs.push_back({static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)});
  }
  return pairs;
}

/// Reads a pairs file (.csv or .npy) named by pool_file_options::pairs_file.
inline trajectory_index_table read_pairs_file(const std::filesystem::path& file, std::string_view who) {
  const std::string extension = lower_extension(file);
  if (extension != ".csv" && extension != ".npy")
    fail_features(who, file.string(), "(the pairs file) ", extension_text(file), "; a pairs file must be .csv or .npy");
  const std::string bytes = read_input_file(file, who);
  return extension == ".csv" ? parse_indices_csv(bytes, file.string(), who, 2, pairs_columns_text)
                             : parse_indices_npy(bytes, file.string(), who, {"a", "b"}, pairs_columns_text);
}

/// Refuses a pool_layout value that is none of the enumerators.
inline void check_layout(pool_layout layout, const std::filesystem::path& file, std::string_view who) {
  if (pool_layout_name(layout).empty())
    dpb::detail::fail(who, file.string(), ": layout ", static_cast<int>(layout),
                      " is no dpb::io::pool_layout (the layouts are halves and pairs)");
}

/// The extension of a pool file, lower-cased, when it is one of .csv, .npy, .npz.
inline std::string pool_extension(const std::filesystem::path& file, std::string_view who, bool reading) {
  const std::string extension = lower_extension(file);
  if (extension != ".csv" && extension != ".npy" && extension != ".npz") {
    if (reading) fail_features(who, file.string(), extension_text(file), "; a pool file must be .csv, .npy or .npz");
    dpb::detail::fail(who, file.string(), ": ", extension_text(file), "; a pool file must be .csv, .npy or .npz");
  }
  return extension;
}

}  // namespace detail

/// The arrays an .npz archive holds, in archive order, named as numpy.load names them (a
/// member `features.npy` is the array "features"). Throws trajectory_features_error naming the
/// file when it is missing, unreadable, empty or no zip archive.
inline std::vector<std::string> npz_arrays(const std::filesystem::path& file) {
  return detail::npz_reader(file, "dpb::io::npz_arrays").arrays();
}

/// The pool in `file`: its trajectory set Φ (d×N, column j is trajectory j, from the file's row j)
/// and the pairs `options.layout` makes of it. The format is the extension's, case-insensitively:
/// `.csv` or `.npy` as read_trajectory_features reads them, or `.npz` whose member
/// `options.array` is such a .npy (stored or deflated). `options.dim` (when not 0) is the d it
/// must have. Layout halves needs an even N ≥ 2 and gives pair i = (i, i + N/2); layout pairs
/// reads K ≥ 1 pairs from `options.pairs_file`, or from the .npz's `options.pairs_array`.
///
/// Throws trajectory_features_error (a dpb::invalid_argument) naming the file, in an .npz the
/// array, and where it applies the row (and a CSV's line and column) for: a missing or unreadable
/// file; another extension; a file, array or archive not in its format (a damaged zip, a CRC
/// error); a missing array (the message lists the arrays there are); ragged CSV rows; a value that
/// is not a number, NaN or ±Inf; d other than options.dim; an odd N for halves; a pair outside
/// [0, N) or of a trajectory with itself. An options.layout value that is no pool_layout is a
/// dpb::invalid_argument.
inline dpb::pair_pool read_pool_file(const std::filesystem::path& file, const pool_file_options& options = {}) {
  constexpr std::string_view who = "dpb::io::read_pool_file";
  detail::check_layout(options.layout, file, who);
  const std::string extension = detail::pool_extension(file, who, true);

  std::unique_ptr<detail::npz_reader> npz;
  std::string source = file.string();
  Eigen::MatrixXd features;
  if (extension == ".npz") {
    npz = std::make_unique<detail::npz_reader>(file, who);
    source = detail::npz_source(file, options.array);
    features = detail::parse_features_npy(npz->member(options.array), source, who).features;
  } else {
    features = detail::read_feature_table(file, who).features;
  }
  const Eigen::Index n = features.cols();
  if (options.dim != 0 && features.rows() != options.dim)
    detail::fail_features(who, source, "holds d = ", features.rows(), " features per trajectory (columns) but d = ",
                          options.dim, " are expected");

  std::vector<trajectory_pair> pairs;
  if (options.layout == pool_layout::halves) {
    if (n < 2 || n % 2 != 0)
      detail::fail_features(who, source, "holds N = ", n, " trajectories (rows), but layout \"halves\" pairs ",
                            "trajectory i with i + N/2 and needs an even N >= 2");
    pairs.reserve(static_cast<std::size_t>(n / 2));
    for (Eigen::Index i = 0; i < n / 2; ++i) pairs.push_back({i, i + n / 2});
  } else {
    detail::trajectory_index_table table;
    std::string pairs_source;
    if (!options.pairs_file.empty()) {
      table = detail::read_pairs_file(options.pairs_file, who);
      pairs_source = options.pairs_file.string();
    } else if (npz) {
      if (detail::npz_member(options.pairs_array) == detail::npz_member(options.array))
        detail::fail_features(who, file.string(), "the pairs array and the features array are both \"",
                              options.array, "\"");
      pairs_source = detail::npz_source(file, options.pairs_array);
      table = detail::parse_indices_npy(npz->member(options.pairs_array), pairs_source, who, {"a", "b"},
                                        detail::pairs_columns_text);
    } else {
      detail::fail_features(who, file.string(), "layout \"pairs\" needs options.pairs_file for a ", extension,
                            " pool file (only an .npz holds its pairs beside the features)");
    }
    pairs = detail::checked_pairs(table, n, pairs_source, source, who);
  }
  return dpb::pair_pool(std::move(features), std::move(pairs));
}

/// Writes `pool` so that read_pool_file(file, options) gives it back exactly (every double bit
/// for bit, the pairs in order). The format is the extension's: `.csv` (header options.names,
/// default f1, ..., fd) or `.npy` (shape (N, d), '<f8') hold the trajectory set, and for layout
/// pairs options.pairs_file (.csv `a,b` or .npy '<i8' of shape (K, 2)) the pairs; an `.npz` holds
/// the set as its array options.array and, for layout pairs without a pairs_file, the pairs as its
/// array options.pairs_array, each member stored or, with options.compress, deflated. Each file
/// is replaced atomically, its directory created if needed.
///
/// Throws dpb::invalid_argument for another extension, layout halves when the pool's pairs are
/// not (i, i + N/2), layout pairs without a place for the pairs, or CSV names that would not read
/// back; dpb::format_error if libzip cannot build the archive; std::filesystem::filesystem_error
/// when a file cannot be written.
inline void write_pool_file(const std::filesystem::path& file, const dpb::pair_pool& pool,
                            const pool_file_options& options = {}) {
  constexpr std::string_view who = "dpb::io::write_pool_file";
  detail::check_layout(options.layout, file, who);
  const std::string extension = detail::pool_extension(file, who, false);
  const Eigen::MatrixXd& features = pool.features();
  const std::vector<trajectory_pair>& pairs = pool.pairs();
  detail::check_writable_features(who, features);
  const std::vector<std::string> names = detail::csv_names(who, options.names, features.rows());

  const Eigen::Index n = features.cols();
  if (options.layout == pool_layout::halves) {
    if (n % 2 != 0 || static_cast<Eigen::Index>(pairs.size()) != n / 2)
      dpb::detail::fail(who, file.string(), ": the pool's pairs are not layout \"halves\" (it has N = ", n,
                        " trajectories and K = ", pairs.size(), " pairs; halves has K = N/2); write it with layout pairs");
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const auto half = static_cast<Eigen::Index>(i);
      if (pairs[i] != trajectory_pair{half, half + n / 2})
        dpb::detail::fail(who, file.string(), ": the pool's pairs are not layout \"halves\" (pair ", i, " is (",
                          pairs[i].a, ", ", pairs[i].b, "), halves has (", half, ", ", half + n / 2,
                          ")); write it with layout pairs");
    }
  }

  std::vector<std::int64_t> values;
  std::string pairs_extension;
  if (options.layout == pool_layout::pairs) {
    for (const trajectory_pair& p : pairs) {
      values.push_back(static_cast<std::int64_t>(p.a));
      values.push_back(static_cast<std::int64_t>(p.b));
    }
    if (!options.pairs_file.empty()) {
      pairs_extension = detail::lower_extension(options.pairs_file);
      if (pairs_extension != ".csv" && pairs_extension != ".npy")
        dpb::detail::fail(who, options.pairs_file.string(), ": (the pairs file) ",
                          detail::extension_text(options.pairs_file), "; a pairs file must be .csv or .npy");
    } else if (extension != ".npz") {
      dpb::detail::fail(who, file.string(), ": layout \"pairs\" needs options.pairs_file for a ", extension,
                        " pool file (only an .npz holds its pairs beside the features)");
    } else if (detail::npz_member(options.pairs_array) == detail::npz_member(options.array)) {
      dpb::detail::fail(who, file.string(), ": the pairs array and the features array are both \"", options.array,
                        "\"");
    }
  }
  if (extension == ".npz" && (options.array.empty() || (options.layout == pool_layout::pairs &&
                                                         options.pairs_file.empty() && options.pairs_array.empty())))
    dpb::detail::fail(who, file.string(), ": an array name is empty");

  if (!pairs_extension.empty()) {
    const std::vector<std::string> ab{"a", "b"};
    detail::replace_file(options.pairs_file,
                         pairs_extension == ".csv"
                             ? detail::csv_text(ab, static_cast<Eigen::Index>(pairs.size()),
                                                [&](Eigen::Index k, Eigen::Index c) {
                                                  return std::to_string(values[static_cast<std::size_t>(2 * k + c)]);
                                                })
                             : detail::indices_npy_bytes(values, 2),
                         who);
  }
  if (extension == ".csv") {
    detail::replace_file(file, detail::features_csv_text(features, names), who);
  } else if (extension == ".npy") {
    detail::replace_file(file, detail::features_npy_bytes(features), who);
  } else {
    std::vector<std::pair<std::string, std::string>> members;
    members.emplace_back(detail::npz_member(options.array), detail::features_npy_bytes(features));
    if (options.layout == pool_layout::pairs && options.pairs_file.empty())
      members.emplace_back(detail::npz_member(options.pairs_array), detail::indices_npy_bytes(values, 2));
    detail::replace_file(file, detail::npz_bytes(members, options.compress, who), who);
  }
}

}  // namespace dpb::io
