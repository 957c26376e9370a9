#pragma once
/// \file
/// How the example programs draw their pictures: each writes a gnuplot script next to its PNG and
/// runs gnuplot on it. Examples only; the library itself never draws or starts a process.
///
///   std::ofstream gp(script);
///   gp << "set output " << dpb_examples::gnuplot_quote(png.string()) << "\n" << ...;
///   gp.close();
///   if (dpb_examples::run_gnuplot(script) != 0) { /* not installed, or the script failed */ }

#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

namespace dpb_examples {

/// `s` as a single-quoted gnuplot string: inside one, gnuplot reads '' as a quote.
inline std::string gnuplot_quote(std::string_view s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

/// Runs `gnuplot <script>` through the shell, its error output joined to its standard output.
/// Returns std::system's status: 0 when gnuplot ran the script without error.
inline int run_gnuplot(const std::filesystem::path& script) {
  std::string command = "gnuplot '";
  for (const char c : script.string()) command += c == '\'' ? std::string("'\\''") : std::string(1, c);
  command += "' 2>&1";
  return std::system(command.c_str());
}

}  // namespace dpb_examples
