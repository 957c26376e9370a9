#pragma once
// A test's own scratch directory, shared by the io tests that write files.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

namespace dpb_test {

/// A directory of its own under the system's temporary directory (named after `prefix` and two
/// random numbers), removed with everything in it.
struct scratch_dir {
  std::filesystem::path dir;
  explicit scratch_dir(const std::string& prefix) {
    std::random_device seed;
    dir = std::filesystem::temp_directory_path() / (prefix + std::to_string(seed()) + "_" + std::to_string(seed()));
    std::filesystem::create_directories(dir);
  }
  ~scratch_dir() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
  scratch_dir(const scratch_dir&) = delete;
  scratch_dir& operator=(const scratch_dir&) = delete;

  /// Writes `bytes` to `name` in this directory and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& bytes) const {
    const std::filesystem::path file = dir / name;
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    REQUIRE(out.good());
    return file;
  }
};

}  // namespace dpb_test
