#pragma once
/// \file
/// Reproducible trajectory sets of an `environment`: per-item seeds, parallel generation, and a
/// cache on disk (its format is io/pool_cache.hpp, documented in docs/formats/pool-cache.md),
/// plus the paper's pools built from them.

#include <dpb/core/error.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/detail/hash.hpp>
#include <dpb/detail/parallel.hpp>
#include <dpb/detail/progress.hpp>
#include <dpb/detail/random.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/env/environment.hpp>
#include <dpb/io/pool_cache.hpp>

#include <Eigen/Core>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace dpb::env {

/// The seed of item i of the trajectory set `set_seed`: the (i + 1)-th output of a splitmix64
/// generator whose state starts at the first output of splitmix64 seeded with `set_seed`, i.e.
///   h = mix(set_seed + g),  item_seed(set_seed, i) = mix(h + (i + 1)·g)   (mod 2⁶⁴),
/// with g = `dpb::detail::splitmix64_increment` and mix = `dpb::detail::splitmix64_mix`. Item
/// seeds of one set are distinct (mix is a bijection); hashing the set seed first keeps sets
/// with nearby seeds unrelated. Requires: i ≥ 0.
inline std::uint64_t item_seed(std::uint64_t set_seed, Eigen::Index i) {
  if (i < 0) dpb::detail::fail("dpb::env::item_seed", "i = ", i, " must be >= 0");
  using dpb::detail::splitmix64_increment, dpb::detail::splitmix64_mix;
  const std::uint64_t h = splitmix64_mix(set_seed + splitmix64_increment);
  return splitmix64_mix(h + (static_cast<std::uint64_t>(i) + 1) * splitmix64_increment);
}

/// A double drawn uniformly from [lo, hi) (hi reachable only through rounding) using one 64-bit
/// word w of `g`: lo + (hi − lo)·u with u = ⌊w / 2¹¹⌋·2⁻⁵³ (`dpb::detail::uniform01`). Unlike
/// std::uniform_real_distribution, whose algorithm each standard library chooses, this gives the
/// same number everywhere, so a seed reproduces a trajectory set across compilers.
/// Requires: g produces full 64-bit words (e.g. std::mt19937_64); lo < hi, both finite.
template <std::uniform_random_bit_generator G>
double uniform_real(G& g, double lo, double hi) {
  static_assert(G::min() == 0 && G::max() == std::numeric_limits<std::uint64_t>::max(),
                "dpb::env::uniform_real needs a generator of full 64-bit words, e.g. std::mt19937_64");
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi))
    dpb::detail::fail("dpb::env::uniform_real", "[lo, hi) = [", lo, ", ", hi, ") must be finite with lo < hi");
  return lo + (hi - lo) * dpb::detail::uniform01(g);
}

// The pool cache format, reachable under the names it had when it lived here.
using dpb::io::read_trajectory_cache;
using dpb::io::trajectory_cache;
using dpb::io::trajectory_cache_key;
using dpb::io::trajectory_cache_magic;
using dpb::io::trajectory_cache_version;
using dpb::io::write_trajectory_cache;

/// Φ (d×n) of n fresh trajectories of `env`, column i = env.sample_features(item_seed(seed, i)),
/// computed on `threads` threads (0: one per hardware thread) — the same matrix for any thread
/// count — with a progress bar on stderr when `progress` is set. No cache involved.
/// Requires: n ≥ 1, env.dim() ≥ 1; each Φ must have env.dim() finite entries.
template <environment E>
Eigen::MatrixXd generate_trajectory_features(const E& env, Eigen::Index n, std::uint64_t seed, unsigned threads = 0,
                                             bool progress = true) {
  constexpr std::string_view who = "dpb::env::generate_trajectory_features";
  if (n < 1) dpb::detail::fail(who, "n = ", n, " must be >= 1");
  const Eigen::Index d = static_cast<Eigen::Index>(env.dim());
  if (d < 1) dpb::detail::fail(who, "env.dim() = ", d, " must be >= 1");
  Eigen::MatrixXd features(d, n);
  dpb::detail::progress_bar bar(std::string(E::name) + " trajectories", static_cast<std::size_t>(n),
                                progress ? dpb::detail::progress_style::automatic : dpb::detail::progress_style::none);
  dpb::detail::parallel_for(static_cast<std::size_t>(n), threads, [&](std::size_t k) {
    const auto i = static_cast<Eigen::Index>(k);
    const Eigen::VectorXd phi = env.sample_features(item_seed(seed, i));
    if (phi.size() != d)
      dpb::detail::fail(who, E::name, ".sample_features(item_seed(", seed, ", ", i, ")) returned ", phi.size(),
                        " features but env.dim() = ", d);
    for (Eigen::Index r = 0; r < d; ++r)
      if (!std::isfinite(phi(r)))
        dpb::detail::fail(who, E::name, ".sample_features(item_seed(", seed, ", ", i, "))(", r, ") = ", phi(r),
                          " must be finite");
    features.col(i) = phi;
    bar.tick();
  });
  return features;
}

/// A cache file name for a set that differs whenever the key does:
/// "<env>-n<n>-seed<seed>-<hash>.bin", hash = the high 32 bits of FNV-1a-64 of env.parameters()
/// in 8 hex digits. Using it keeps differently made sets in different files instead of
/// regenerating one file back and forth.
template <environment E>
std::string trajectory_cache_name(const E& env, Eigen::Index n, std::uint64_t seed) {
  const std::string hash = dpb::detail::hex_u64(dpb::detail::fnv1a64(env.parameters()));
  return std::string(E::name) + "-n" + std::to_string(n) + "-seed" + std::to_string(seed) + '-' + hash.substr(0, 8) +
         ".bin";
}

/// Φ (d×n) of n trajectories of `env` for the set seed `seed`, as `generate_trajectory_features`
/// computes it, cached in `cache_file` (an empty path: no cache).
///
/// - No file: generate, then write the cache.
/// - A valid cache whose key (env name, parameters, seed, n, d) matches: its Φ, nothing generated.
/// - A valid cache made for another key, or a cache of another format version: a message on stderr
///   saying which field differs, then generate and overwrite it.
/// - A corrupt file (not a trajectory cache, truncated, trailing bytes, bad checksum): throws
///   dpb::format_error naming the file and the fault, and leaves the file alone.
/// - A file the file system will not let us read or replace: std::filesystem::filesystem_error
///   with the path and the operating system's error code.
/// A cache is never used unless its key matches and its checksum holds.
/// Requires: n ≥ 1; env models `environment`.
template <environment E>
Eigen::MatrixXd trajectory_features(const E& env, Eigen::Index n, std::uint64_t seed,
                                    const std::filesystem::path& cache_file, unsigned threads = 0, bool progress = true) {
  constexpr std::string_view who = "dpb::env::trajectory_features";
  if (n < 1) dpb::detail::fail(who, "n = ", n, " must be >= 1");
  if (cache_file.empty()) return generate_trajectory_features(env, n, seed, threads, progress);

  const trajectory_cache_key wanted{std::string(E::name), env.parameters(), seed, static_cast<std::uint64_t>(n),
                                    static_cast<std::uint64_t>(env.dim())};
  std::error_code error;
  if (std::filesystem::exists(cache_file, error)) {
    dpb::io::trajectory_cache_file found = dpb::io::open_trajectory_cache(cache_file);
    std::string stale;
    if (!found.contents) {
      stale = "format version " + std::to_string(found.version) + " (this build writes " +
              std::to_string(trajectory_cache_version) + ")";
    } else {
      trajectory_cache& cached = *found.contents;
      if (cached.key == wanted) return std::move(cached.features);
      std::ostringstream diff;
      auto field = [&](std::string_view name, const auto& have, const auto& want) {
        if (have == want) return;
        if (diff.tellp() > 0) diff << ", ";
        diff << name << " = " << have << " (requested " << want << ')';
      };
      field("env", cached.key.env, wanted.env);
      if (cached.key.parameters != wanted.parameters)
        diff << (diff.tellp() > 0 ? ", " : "") << "parameters \"" << cached.key.parameters << "\" (requested \""
             << wanted.parameters << "\")";
      field("seed", cached.key.seed, wanted.seed);
      field("n", cached.key.n, wanted.n);
      field("d", cached.key.d, wanted.d);
      stale = diff.str();
    }
    std::cerr << who << ": " << cache_file.string() << " was made for " << stale << "; regenerating it\n";
  }
  Eigen::MatrixXd features = generate_trajectory_features(env, n, seed, threads, progress);
  write_trajectory_cache(cache_file, wanted, features);
  return features;
}

/// The paper's pool (§6, "Dataset"): n trajectories of `env` (n even; 40,000 for Driver and Tosser,
/// 5,000 for Avoiding) from `trajectory_features`, pair i = trajectory i against i + n/2, so
/// K = n/2 candidates. The pool keeps Φ for simple regret and Max Regret.
template <environment E>
pair_pool make_pair_pool(const E& env, Eigen::Index n, std::uint64_t seed, const std::filesystem::path& cache_file,
                         unsigned threads = 0, bool progress = true) {
  if (n < 2 || n % 2 != 0) dpb::detail::fail("dpb::env::make_pair_pool", "n = ", n, " must be even and >= 2");
  return pair_pool::halves(trajectory_features(env, n, seed, cache_file, threads, progress));
}

}  // namespace dpb::env
