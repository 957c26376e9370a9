#pragma once
// Writes arrays in NumPy's .npy format (version 1.0), so the NumPy reference in bench/reference
// reads exactly the inputs and results of the C++ benchmarks. Eigen matrices are column-major
// and are written with fortran_order True, so numpy.load gives the same d×K array.

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <optional>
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

/// The value of `--name=VALUE` among the arguments (and the argument removed), if there is one.
inline std::optional<std::string> take_option(int& argc, char** argv, const std::string& name) {
  const std::string flag = name + "=";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind(flag, 0) == 0) {
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      return a.substr(flag.size());
    }
  }
  return std::nullopt;
}

/// Whether the flag `--name` is among the arguments (and the argument removed).
inline bool take_flag(int& argc, char** argv, const std::string& name) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i] == name) {
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      return true;
    }
  }
  return false;
}

/// The sizes `--dpb_scaling` asks a benchmark program for: none (its own problems), the sizes of
/// `bench/compare --scaling`, or (`--dpb_scaling=quick`) only their smaller ones, for trying out
/// the driver.
enum class scaling { off, full, quick };

/// `--dpb_scaling` or `--dpb_scaling=full|quick` among the arguments (and the argument removed).
inline scaling take_scaling(int& argc, char** argv) {
  if (take_flag(argc, argv, "--dpb_scaling")) return scaling::full;
  const auto value = take_option(argc, argv, "--dpb_scaling");
  if (!value) return scaling::off;
  if (*value == "full") return scaling::full;
  if (*value == "quick") return scaling::quick;
  throw std::invalid_argument("--dpb_scaling=" + *value + ": expected full or quick");
}

/// `--dpb_export=DIR` among the arguments: DIR (and the argument removed), else empty.
inline std::filesystem::path export_dir(int& argc, char** argv) {
  return take_option(argc, argv, "--dpb_export").value_or("");
}

/// The peak resident set (ru_maxrss from wait4, in bytes) of a forked copy of this process that
/// runs `work` and exits. The copy starts with this process's pages, so what `work` adds is the
/// difference to a copy that runs nothing. (The driver cannot read this from its own child: on
/// Linux a process's ru_maxrss keeps the peak of the process it was exec'd from, the driver.)
template <class Work>
long forked_peak_rss(Work&& work) {
  std::cout.flush();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    int code = 0;
    try {
      work();
    } catch (const std::exception& e) {
      std::cerr << e.what() << "\n";
      code = 1;
    }
    std::cout.flush();
    std::_Exit(code);
  }
  int status = 0;
  rusage usage{};
  if (::wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("the measured child process failed");
  return long(usage.ru_maxrss) * 1024;  // KiB on Linux
}

/// The --dpb_rss mode of a benchmark program: prints `baseline_rss B` (the peak resident set of a
/// forked copy that runs nothing) and `peak_rss P` (of one that runs `work`), in bytes.
template <class Work>
int report_peak_rss(Work&& work) {
  const long baseline = forked_peak_rss([] {});
  const long peak = forked_peak_rss(work);
  std::cout << "baseline_rss " << baseline << "\npeak_rss " << peak << "\n";
  return 0;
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
