#pragma once
// Writes arrays in NumPy's .npy format (version 1.0), so the NumPy reference in bench/reference
// reads exactly the inputs and results of the C++ benchmarks. Eigen matrices are column-major
// and are written with fortran_order True, so numpy.load gives the same d×K array.

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace dpb_bench {

namespace detail {
inline void write_npy(const std::filesystem::path& path, const char* descr, const std::vector<Eigen::Index>& shape,
                      const void* data, std::size_t bytes) {
  std::string shape_text = "(";
  for (const auto n : shape) shape_text += std::to_string(n) + ",";
  if (shape.size() > 1) shape_text.pop_back();
  shape_text += ")";
  std::string header = std::string("{'descr': '") + descr + "', 'fortran_order': True, 'shape': " + shape_text + ", }";
  const std::size_t preamble = 10;  // magic (6), version (2), header length (2)
  header.append(63 - (preamble + header.size()) % 64, ' ');
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out.write("\x93NUMPY\x01\x00", 8);
  const auto length = static_cast<std::uint16_t>(header.size());
  const char length_bytes[2] = {char(length & 0xff), char(length >> 8)};
  out.write(length_bytes, 2);
  out << header;
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  if (!out) throw std::runtime_error("short write to " + path.string());
}
}  // namespace detail

/// A real matrix (or vector: one column) as float64.
template <class Derived>
void save_npy(const std::filesystem::path& path, const Eigen::DenseBase<Derived>& a) {
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic> m = a;
  std::vector<Eigen::Index> shape{m.rows()};
  if (m.cols() != 1) shape.push_back(m.cols());
  detail::write_npy(path, "<f8", shape, m.data(), std::size_t(m.size()) * sizeof(double));
}

/// A list of integers as int64.
inline void save_npy(const std::filesystem::path& path, const std::vector<std::int64_t>& v) {
  detail::write_npy(path, "<i8", {Eigen::Index(v.size())}, v.data(), v.size() * sizeof(std::int64_t));
}

/// One number, as a 1-element float64 array.
inline void save_npy(const std::filesystem::path& path, double v) {
  detail::write_npy(path, "<f8", {1}, &v, sizeof v);
}

/// `--dpb_export=DIR` among the arguments: DIR (and the argument removed), else empty.
inline std::filesystem::path export_dir(int& argc, char** argv) {
  const std::string flag = "--dpb_export=";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind(flag, 0) == 0) {
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      return a.substr(flag.size());
    }
  }
  return {};
}

/// The main of a benchmark program that can also export its problems: with --dpb_export=DIR it
/// calls export_problems(DIR) and stops; otherwise register_benchmarks() and Google Benchmark.
template <class Export, class Register>
int export_or_benchmark(int argc, char** argv, Export export_problems, Register register_benchmarks) {
  if (const auto dir = export_dir(argc, argv); !dir.empty()) {
    export_problems(dir);
    return 0;
  }
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace dpb_bench
