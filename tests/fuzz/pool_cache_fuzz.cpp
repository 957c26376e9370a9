// libFuzzer target: any bytes read as a pool cache either parse into a finite d×n set or are
// refused with dpb::format_error. Each input is tried as it is and re-signed (its last 8 bytes
// replaced by the FNV-1a-64 of the rest), so mutations reach the header and length checks.

#include <dpb/io/pool_cache.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

void try_parse(const std::string& bytes) {
  const std::filesystem::path file = "fuzz.bin";
  try {
    if (dpb::io::detail::cache_version(bytes, file) != dpb::io::trajectory_cache_version) return;
    const auto cache = dpb::io::detail::parse_cache(bytes, file);
    if (cache.features.rows() != static_cast<Eigen::Index>(cache.key.d) ||
        cache.features.cols() != static_cast<Eigen::Index>(cache.key.n) || !cache.features.allFinite())
      std::abort();
  } catch (const dpb::format_error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string raw(reinterpret_cast<const char*>(data), size);
  try_parse(raw);
  if (raw.size() >= 8) {
    std::string signed_bytes = raw.substr(0, raw.size() - 8);
    dpb::io::detail::put_le(signed_bytes, dpb::detail::fnv1a64(signed_bytes), 8);
    try_parse(signed_bytes);
  }
  return 0;
}
