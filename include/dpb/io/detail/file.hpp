#pragma once
/// \file
/// The file-system side of dpb's persistent formats: reading a file whole and replacing one
/// atomically. Every refusal of the file system (a file that cannot be opened, read, written or
/// renamed, a directory that cannot be created) is a std::filesystem::filesystem_error carrying
/// the path and the operating system's error code; dpb::format_error is kept for content that is
/// not what the format says.

#include <array>
#include <cerrno>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <string_view>
#include <system_error>

namespace dpb::io::detail {

/// The error code of the last failed stream operation: errno when the C library set it, else EIO
/// (a stream may fail without a system call failing, e.g. on a short write).
inline std::error_code last_error() noexcept {
  const int e = errno;
  return {e != 0 ? e : EIO, std::generic_category()};
}

/// The bytes of `file`. Throws std::filesystem::filesystem_error naming `who` and the file when it
/// cannot be opened or read.
inline std::string read_file(const std::filesystem::path& file, std::string_view who) {
  errno = 0;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::filesystem::filesystem_error(std::string(who) + ": cannot open", file, last_error());
  // istream::read, unlike istreambuf_iterator, turns a failing read(2) (a directory, EIO) into
  // badbit instead of letting the stream buffer's exception out.
  std::string bytes;
  std::array<char, 1 << 16> buffer;
  while (in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || in.gcount() > 0)
    bytes.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw std::filesystem::filesystem_error(std::string(who) + ": cannot read", file, last_error());
  return bytes;
}

/// Replaces `file` by `bytes` atomically: they go to `<file>.tmp<random>` in the same directory,
/// which is then renamed over `file`, so a reader (even another process) never sees a
/// half-written file, and two writers of one file never share a temporary. Creates the parent
/// directory if needed. Throws std::filesystem::filesystem_error naming `who` and the path that
/// was refused; the temporary is removed on failure.
inline void replace_file(const std::filesystem::path& file, std::string_view bytes, std::string_view who) {
  if (file.has_parent_path()) {
    std::error_code error;
    std::filesystem::create_directories(file.parent_path(), error);
    if (error)
      throw std::filesystem::filesystem_error(std::string(who) + ": cannot create the directory", file.parent_path(),
                                              error);
  }
  std::filesystem::path temporary = file;
  temporary += ".tmp" + std::to_string(std::random_device{}());
  {
    errno = 0;
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (out) out.close();
    if (!out) {
      const std::error_code error = last_error();
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::filesystem::filesystem_error(std::string(who) + ": cannot write", temporary, error);
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::filesystem::filesystem_error(std::string(who) + ": cannot rename", temporary, file, error);
  }
}

}  // namespace dpb::io::detail
