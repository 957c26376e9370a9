#pragma once
/// \file
/// `dpb::sim::run_sweep`: the cells of an experiment sweep, in parallel, sharded and resumable.
/// The cell files themselves are io/sweep_cells.hpp.

#include <dpb/core/error.hpp>
#include <dpb/detail/parallel.hpp>
#include <dpb/detail/progress.hpp>
#include <dpb/io/sweep_cells.hpp>
#include <dpb/sim/experiment.hpp>
#include <dpb/sim/results.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace dpb::sim {

/// One independent run of a sweep (figure, environment, algorithm, seed, fingerprint); see
/// dpb::io::sweep_cell.
using cell = dpb::io::sweep_cell;

/// Where a cell's result is kept: <directory>/<figure>/<env>/cells/<algorithm>-seed<seed>.csv.
inline std::filesystem::path cell_file(const std::filesystem::path& directory, const cell& c) {
  return dpb::io::sweep_cell_file(directory, c);
}

/// Writes a cell's records to its file atomically (dpb::io::write_sweep_cell, the format of
/// docs/formats/sweep-cells.md). Throws std::filesystem::filesystem_error when the file system
/// refuses.
inline void save_cell(const std::filesystem::path& directory, const cell& c, const std::vector<round_record>& records) {
  dpb::io::write_sweep_cell(directory, c, records);
}

/// The records of a stored cell, or nullopt when there is none, it was written for another
/// fingerprint, or it is damaged; in the last two cases `why` (when given) receives the reason
/// (dpb::io::read_sweep_cell).
inline std::optional<std::vector<round_record>> load_cell(const std::filesystem::path& directory, const cell& c,
                                                          std::string* why = nullptr) {
  return dpb::io::read_sweep_cell<round_record>(directory, c, why);
}

/// The stored results of `cells` in the order given, as `run_result`s (algorithm, seed, records),
/// or nullopt when any of them is not stored (yet) with its fingerprint.
inline std::optional<std::vector<run_result>> collect_cells(const std::filesystem::path& directory,
                                                            std::span<const cell> cells) {
  std::vector<run_result> runs;
  runs.reserve(cells.size());
  for (const cell& c : cells) {
    auto records = load_cell(directory, c);
    if (!records) return std::nullopt;
    runs.push_back({c.algorithm, c.seed, std::move(*records)});
  }
  return runs;
}

/// How to run a sweep.
struct sweep_options {
  std::filesystem::path directory = "results";  ///< where the cells are kept (see cell_file)
  unsigned threads = 0;                          ///< cells run at once; 0: one per hardware thread
  unsigned shard = 0;                            ///< this process runs the cells i with i mod shards = shard
  unsigned shards = 1;                           ///< number of shards the sweep is split into
  bool progress = true;                          ///< a progress bar (terminal) or a few lines on stderr
  /// Start no new cell once this many have been computed (the others stay pending; a later run
  /// resumes them). For time-boxed runs and for testing resumption.
  std::size_t max_computed = std::numeric_limits<std::size_t>::max();
  /// When set and true, no new cell is started (e.g. set from a SIGINT handler).
  const std::atomic<bool>* stop = nullptr;
};

/// What a sweep did.
struct sweep_report {
  std::size_t computed = 0;    ///< cells run now
  std::size_t reused = 0;      ///< cells of this shard found complete on disk
  std::size_t other_shard = 0; ///< cells left to the other shards
  std::size_t pending = 0;     ///< cells of this shard neither found nor run (stopped early)
};

/// Runs every cell of `cells` that belongs to this shard and is not already stored, by calling
/// `run_cell(c)` → std::vector<round_record>, and stores each result as soon as it is done
/// (`save_cell`), so an interrupted sweep loses only the cells in flight. Cells run in parallel
/// (`dpb::detail::parallel_for`, one cell at a time per thread); the result of a cell must depend
/// on the cell alone (seed its generators from it, e.g. with `derive_seed`), which makes the
/// stored files the same for any thread count, shard split or interruption.
/// Requires: shards ≥ 1, shard < shards; `run_cell` safe to call concurrently for distinct cells.
/// An exception from `run_cell` stops the sweep (cells already stored are kept) and is rethrown.
template <class RunCell>
sweep_report run_sweep(std::span<const cell> cells, RunCell&& run_cell, const sweep_options& options) {
  constexpr std::string_view who = "dpb::sim::run_sweep";
  if (options.shards < 1 || options.shard >= options.shards)
    dpb::detail::fail(who, "shard = ", options.shard, " of shards = ", options.shards,
                      " must satisfy 0 <= shard < shards");
  sweep_report report;
  std::vector<std::size_t> todo;
  std::map<std::string, std::size_t> rejected;  // reason → count of stored cells not used
  std::string first_rejected;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    dpb::io::check_sweep_cell(cells[i]);
    if (i % options.shards != options.shard) {
      ++report.other_shard;
      continue;
    }
    std::string why;
    if (load_cell(options.directory, cells[i], &why)) {
      ++report.reused;
      continue;
    }
    todo.push_back(i);
    if (!why.empty()) {
      if (rejected.empty()) first_rejected = cell_file(options.directory, cells[i]).string();
      ++rejected[why];
    }
  }
  if (!rejected.empty()) {
    std::ostringstream msg;
    msg << "dpb::sim::run_sweep: stored cells not used, computing them again:";
    for (const auto& [why, n] : rejected) msg << ' ' << n << " " << why << ';';
    msg << " (the first: " << first_rejected << ")\n";
    std::cerr << msg.str();
  }

  std::optional<dpb::detail::progress_bar> bar;
  if (options.progress && !todo.empty())
    bar.emplace("cells (" + std::to_string(report.reused) + " done before)", todo.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> started{0};
  std::atomic<std::size_t> computed{0};
  std::atomic<bool> failed{false};
  const unsigned workers = dpb::detail::worker_count(todo.size(), options.threads);
  // One task per worker, each pulling single cells from a shared counter: cells differ a lot in
  // cost (DPB against an MCMC baseline), so they are handed out one by one.
  dpb::detail::parallel_for(workers, workers, [&](std::size_t) {
    while (!failed.load()) {
      if (options.stop != nullptr && options.stop->load()) return;
      if (started.fetch_add(1) >= options.max_computed) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      const cell& c = cells[todo[k]];
      try {
        const std::vector<round_record> records = run_cell(c);
        save_cell(options.directory, c, records);
      } catch (...) {
        failed.store(true);
        throw;
      }
      computed.fetch_add(1);
      if (bar) bar->tick();
    }
  });
  report.computed = computed.load();
  report.pending = todo.size() - report.computed;
  return report;
}

}  // namespace dpb::sim
