#pragma once
// The reproduction's settings: everything its results depend on, and each cell's fingerprint.

#include <dpb/baselines/paper_dpb.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace reproduce {

/// Everything the results depend on; the flags set it, the report prints it.
struct settings {
  std::vector<std::string> figures{"figure2", "figure3", "figure4"};
  std::vector<std::string> envs;  // empty: every environment of the selected figures
  std::vector<std::string> algorithms{"DPB", "Greedy", "Medoid", "DPP", "Information", "MaxRegret", "Random"};
  unsigned seeds = 10;
  std::size_t rounds = 0;  // 0: each scenario's own length
  Eigen::Index batch = 10;
  dpb::paper_dpb_settings dpb;  // the published code's values
  // baselines (issue 4: the published code's values)
  Eigen::Index samples = 100;
  Eigen::Index burn_in = 1000;
  Eigen::Index thin = 50;
  // pools
  Eigen::Index driver_trajectories = 40000;
  Eigen::Index tosser_trajectories = 40000;
  Eigen::Index avoiding_trajectories = 5000;
  std::uint64_t pool_seed = 1;
  // scenarios: the paper's schedules, or shortened by `schedule_scale` (--quick)
  double schedule_scale = 1.0;
  // running
  unsigned threads = 0;
  unsigned shard = 0, shards = 1;
  std::filesystem::path out = "results";
  std::filesystem::path cache = "cache";
  bool quick = false;
  bool progress = true;
  bool plots = true;
};

/// A length of the paper's schedules (30, 100, 120, …) scaled by `schedule_scale`, at least 1.
std::size_t scaled_rounds(const settings& s, std::size_t r);

/// The hash of the sources this program was built from (examples/reproduce_source_hash.cmake).
std::string_view source_hash();

/// The fingerprint of a cell: every setting its result depends on, on one line.
std::string fingerprint(const settings& s, const std::string& algorithm, const std::string& set_name);

}  // namespace reproduce
