// libFuzzer target: any bytes stored as a sweep cell either read back as rows 1, 2, … or are
// refused with a reason (nullopt), never an exception. Each input is tried as it is and re-signed
// (its end line's checksum recomputed), so mutations reach the row parser.

#include <dpb/io/sweep_cells.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>

namespace {

struct row {
  std::size_t round = 0;
  double cosine = 0.0, simple_regret = 0.0, cumulative_regret = 0.0, linear_regret = 0.0;
};

/// A scratch directory of this process, removed at exit.
const std::filesystem::path& directory() {
  struct scratch {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("dpb-sweep-cell-fuzz-" + std::to_string(::getpid()));
    ~scratch() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const scratch dir;
  return dir.path;
}

void try_read(const std::string& bytes) {
  const dpb::io::sweep_cell c{"f", "e", "A", 1, "settings 1"};
  const auto file = dpb::io::sweep_cell_file(directory(), c);
  std::filesystem::create_directories(file.parent_path());
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  std::string why;
  const auto rows = dpb::io::read_sweep_cell<row>(directory(), c, &why);
  if (rows) {
    for (std::size_t i = 0; i < rows->size(); ++i)
      if ((*rows)[i].round != i + 1) std::abort();
  } else if (why.empty() && !bytes.empty()) {
    std::abort();  // a file that exists and is refused must say why
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string raw(reinterpret_cast<const char*>(data), size);
  try_read(raw);
  const auto end = raw.rfind("# end ");
  if (end != std::string::npos) {
    const std::string body = raw.substr(0, end);
    const auto line_end = raw.find('\n', end);
    std::string count = raw.substr(end + 6, line_end == std::string::npos ? std::string::npos : line_end - end - 6);
    if (const auto at = count.find(' '); at != std::string::npos) count.resize(at);
    try_read(body + "# end " + count + " fnv1a64 " + dpb::detail::hex_u64(dpb::detail::fnv1a64(body)) + "\n");
  }
  return 0;
}
