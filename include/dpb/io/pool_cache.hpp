#pragma once
/// \file
/// The pool cache: the binary file in which a trajectory set's features Φ (d×n) are kept with
/// the key they were made from (docs/formats/pool-cache.md). env/trajectory_store.hpp decides
/// when a cache is used; this header only reads and writes the format.

#include <dpb/core/error.hpp>
#include <dpb/detail/hash.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/io/detail/file.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace dpb::io {

/// The version of the pool cache format that this header reads and writes. Version 1 (CRC-32
/// trailer) is refused as another version, so such a file is regenerated, never misread.
inline constexpr std::uint32_t trajectory_cache_version = 2;

/// The 8 bytes that open every pool cache file.
inline constexpr std::string_view trajectory_cache_magic = "DPBTRAJS";

/// What a cached trajectory set was made from: it is used only when all five match the request.
struct trajectory_cache_key {
  std::string env;         ///< E::name
  std::string parameters;  ///< env.parameters()
  std::uint64_t seed = 0;  ///< the set seed given to dpb::env::item_seed
  std::uint64_t n = 0;     ///< number of trajectories (columns of Φ)
  std::uint64_t d = 0;     ///< features per trajectory (rows of Φ)
  friend bool operator==(const trajectory_cache_key&, const trajectory_cache_key&) = default;
};

/// A trajectory set as read from a cache file: its key and Φ (d×n).
struct trajectory_cache {
  trajectory_cache_key key;
  Eigen::MatrixXd features;
};

/// A pool cache file as found: the format version it declares and, when that is
/// `trajectory_cache_version`, its contents (checked in full).
struct trajectory_cache_file {
  std::uint32_t version = 0;
  std::optional<trajectory_cache> contents;
};

namespace detail {

static_assert(std::numeric_limits<double>::is_iec559, "the pool cache stores IEEE-754 doubles");

/// Longest env name / parameter text a cache may record; longer fields mean a corrupt file.
inline constexpr std::uint32_t max_cache_text = 1u << 20;

/// Bytes of the trailing checksum (FNV-1a-64 of every byte before it).
inline constexpr std::size_t cache_checksum_bytes = 8;

inline void put_le(std::string& out, std::uint64_t v, int width) {
  for (int b = 0; b < width; ++b) out.push_back(static_cast<char>(static_cast<unsigned char>(v >> (8 * b))));
}

inline std::uint64_t get_le(std::string_view bytes, std::size_t at, int width) {
  std::uint64_t v = 0;
  for (int b = 0; b < width; ++b)
    v |= std::uint64_t{static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(b)])} << (8 * b);
  return v;
}

/// Reads little-endian fields from a byte buffer; running past its end is a truncated file.
class cache_reader {
 public:
  cache_reader(std::string_view bytes, const std::filesystem::path& file) : bytes_(bytes), file_(file) {}

  std::uint64_t u(int width, std::string_view field) {
    need(static_cast<std::size_t>(width), field);
    const std::uint64_t v = get_le(bytes_, pos_, width);
    pos_ += static_cast<std::size_t>(width);
    return v;
  }
  std::string text(std::string_view field) {
    const auto size = static_cast<std::uint32_t>(u(4, field));
    if (size > max_cache_text) corrupt(std::string(field) + " length " + std::to_string(size) + " is implausible");
    need(size, field);
    std::string s(bytes_.substr(pos_, size));
    pos_ += size;
    return s;
  }
  std::size_t remaining() const noexcept { return bytes_.size() - pos_; }

  [[noreturn]] void corrupt(const std::string& what) const {
    throw dpb::format_error("dpb::io::read_trajectory_cache: " + file_.string() + " is corrupt: " + what +
                            " (delete it to regenerate the trajectory set)");
  }

 private:
  void need(std::size_t k, std::string_view field) const {
    if (remaining() < k)
      corrupt("truncated at byte " + std::to_string(pos_) + " while reading " + std::string(field));
  }

  std::string_view bytes_;
  const std::filesystem::path& file_;
  std::size_t pos_ = 0;
};

/// The format version a cache file declares, after checking its magic; throws format_error for
/// a file too short to hold both or with another magic.
inline std::uint32_t cache_version(std::string_view bytes, const std::filesystem::path& file) {
  cache_reader r(bytes, file);
  if (bytes.size() < trajectory_cache_magic.size() + 4)
    r.corrupt("only " + std::to_string(bytes.size()) + " bytes, too short for the magic and version");
  if (!bytes.starts_with(trajectory_cache_magic))
    throw dpb::format_error("dpb::io::read_trajectory_cache: " + file.string() +
                            " is not a dpb trajectory cache (its first 8 bytes are not \"DPBTRAJS\")");
  r.u(8, "magic");
  return static_cast<std::uint32_t>(r.u(4, "version"));
}

/// Parses a cache of the current version (the caller has checked magic and version), verifying
/// its length and checksum.
inline trajectory_cache parse_cache(std::string_view bytes, const std::filesystem::path& file) {
  cache_reader r(bytes, file);
  r.u(8, "magic");
  r.u(4, "version");
  trajectory_cache c;
  c.key.env = r.text("env name");
  c.key.parameters = r.text("parameters");
  c.key.seed = r.u(8, "seed");
  c.key.n = r.u(8, "n");
  c.key.d = r.u(8, "d");
  if (c.key.n == 0 || c.key.d == 0)
    r.corrupt("n = " + std::to_string(c.key.n) + ", d = " + std::to_string(c.key.d) + " (both must be >= 1)");
  const std::uint64_t max_entries = (std::numeric_limits<std::uint64_t>::max() - cache_checksum_bytes) / 8 / c.key.d;
  if (c.key.n > max_entries)
    r.corrupt("n = " + std::to_string(c.key.n) + ", d = " + std::to_string(c.key.d) + " overflow");
  const std::uint64_t rest = 8 * c.key.n * c.key.d + cache_checksum_bytes;
  if (r.remaining() != rest)
    r.corrupt("it holds " + std::to_string(r.remaining()) + " bytes after the header but n = " +
              std::to_string(c.key.n) + ", d = " + std::to_string(c.key.d) + " need " + std::to_string(rest) +
              (r.remaining() < rest ? " (truncated)" : " (trailing bytes)"));
  const std::size_t checked = bytes.size() - cache_checksum_bytes;
  const std::uint64_t expected = dpb::detail::fnv1a64(bytes.substr(0, checked));
  const std::uint64_t stored = get_le(bytes, checked, 8);
  if (stored != expected)
    r.corrupt("checksum 0x" + dpb::detail::hex_u64(stored) + " does not match its contents (FNV-1a-64 0x" +
              dpb::detail::hex_u64(expected) + ")");
  c.features.resize(static_cast<Eigen::Index>(c.key.d), static_cast<Eigen::Index>(c.key.n));
  double* out = c.features.data();
  for (std::uint64_t k = 0; k < c.key.n * c.key.d; ++k) out[k] = std::bit_cast<double>(r.u(8, "features"));
  if (!c.features.allFinite()) r.corrupt("a feature is not finite");
  return c;
}

}  // namespace detail

/// Writes Φ (d×n) and its key to `file` in the documented format (docs/formats/pool-cache.md),
/// atomically: a reader never sees a half-written cache. Creates the parent directory if needed.
/// Requires: key.n, key.d match Φ (else dpb::invalid_argument). Throws
/// std::filesystem::filesystem_error when the file system refuses (the path and errno inside).
inline void write_trajectory_cache(const std::filesystem::path& file, const trajectory_cache_key& key,
                                   const Eigen::MatrixXd& features) {
  constexpr std::string_view who = "dpb::io::write_trajectory_cache";
  if (static_cast<std::uint64_t>(features.rows()) != key.d || static_cast<std::uint64_t>(features.cols()) != key.n)
    dpb::detail::fail(who, "features is ", features.rows(), "x", features.cols(), " but key says d = ", key.d,
                      ", n = ", key.n);
  if (key.env.size() > detail::max_cache_text || key.parameters.size() > detail::max_cache_text)
    dpb::detail::fail(who, "key.env or key.parameters is longer than ", detail::max_cache_text, " bytes");
  if (file.empty()) dpb::detail::fail(who, "file is empty");
  dpb::detail::require_finite(who, "features", features);

  std::string bytes;
  bytes.reserve(64 + key.env.size() + key.parameters.size() + 8 * static_cast<std::size_t>(features.size()));
  bytes += trajectory_cache_magic;
  detail::put_le(bytes, trajectory_cache_version, 4);
  detail::put_le(bytes, key.env.size(), 4);
  bytes += key.env;
  detail::put_le(bytes, key.parameters.size(), 4);
  bytes += key.parameters;
  detail::put_le(bytes, key.seed, 8);
  detail::put_le(bytes, key.n, 8);
  detail::put_le(bytes, key.d, 8);
  const double* data = features.data();
  for (Eigen::Index k = 0; k < features.size(); ++k) detail::put_le(bytes, std::bit_cast<std::uint64_t>(data[k]), 8);
  detail::put_le(bytes, dpb::detail::fnv1a64(bytes), 8);
  detail::replace_file(file, bytes, who);
}

/// Reads `file` as a pool cache of any version: its declared version, and its contents when the
/// version is `trajectory_cache_version`. Throws dpb::format_error when the file is not a pool
/// cache (magic), or is of this version and truncated, has trailing bytes or fails its checksum;
/// std::filesystem::filesystem_error when it cannot be opened or read.
inline trajectory_cache_file open_trajectory_cache(const std::filesystem::path& file) {
  const std::string bytes = detail::read_file(file, "dpb::io::read_trajectory_cache");
  trajectory_cache_file found;
  found.version = detail::cache_version(bytes, file);
  if (found.version == trajectory_cache_version) found.contents = detail::parse_cache(bytes, file);
  return found;
}

/// Reads a cache file written by `write_trajectory_cache`. Throws dpb::format_error when the file
/// is not a pool cache, has another format version, is truncated or has trailing bytes, or fails
/// its checksum (the message names the file and the fault); std::filesystem::filesystem_error
/// when it cannot be opened or read.
inline trajectory_cache read_trajectory_cache(const std::filesystem::path& file) {
  trajectory_cache_file found = open_trajectory_cache(file);
  if (!found.contents)
    throw dpb::format_error("dpb::io::read_trajectory_cache: " + file.string() + " has format version " +
                            std::to_string(found.version) + " but this build reads version " +
                            std::to_string(trajectory_cache_version));
  return std::move(*found.contents);
}

}  // namespace dpb::io
