#pragma once
// The reproduction's settings: everything its results depend on, and each cell's fingerprint.

#include <dpb/baselines/paper_dpb.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace reproduce {

/// The points where the paper's text and the published experiment code (jenior97/DPB) differ
/// (docs/reproduction.md, "Paper, published code and dpb"). `--profile paper` (the default)
/// follows the text, `--profile official` the code; each flag below selects one point.
struct fidelity {
  bool random_first_batch = false;    // --first-batch random: DPB's first batch drawn at random, as the baselines'
  bool normalise_theta = false;       // --normalise-theta: DPB's θ̂ rescaled to unit norm after every solve
  bool linear_regret = false;         // --regret linear: m_CR of the tables and figures sums |X*ᵀθ*| − |Xᵀθ*|
  bool official_abrupt = false;       // --abrupt official: the published Figure 3 schedule (400 rounds, small jumps)
  bool published_max_regret = false;  // --max-regret ratio: Max Regret maximises R(m, n) + R(n, m)
  bool published_tosser = false;      // --tosser-model published: the published model's physical parameters
};

/// The name of the profile whose points `f` selects: "paper", "official", or "custom".
std::string profile_name(const fidelity& f);

/// The column of the cell files that the tables and figures show as m_CR.
inline const char* regret_metric(const fidelity& f) { return f.linear_regret ? "linear_regret" : "cumulative_regret"; }

/// Everything the results depend on; the flags set it, the report prints it.
struct settings {
  std::vector<std::string> figures{"figure2", "figure3", "figure4"};
  std::vector<std::string> envs;  // empty: every environment of the selected figures
  std::vector<std::string> algorithms{"DPB", "Greedy", "Medoid", "DPP", "Information", "MaxRegret", "Random"};
  unsigned seeds = 10;
  std::size_t rounds = 0;  // 0: each scenario's own length
  Eigen::Index batch = 10;
  dpb::paper_dpb_settings dpb;  // the published code's values
  // DPB's radius (--radius): "theorem1" (dpb.alpha_scale · α_t of Theorem 1, as published),
  // "design" (dpb.alpha_scale · α★_t of dpb::design_radius, valid at every batch of a run at once)
  // or "constant" (α_t = alpha in every round)
  std::string radius = "theorem1";
  double alpha = 0.0;
  // --pool-constants: DPB's D is the pool's largest ‖X‖ and c_μ = μ̇(S·D) (Assumption 1 and
  // Definition 1 hold), instead of the published D = 1.4 and c_μ = 0.2
  bool pool_constants = false;
  fidelity fid;                 // paper text or published code, point by point
  // baselines (issue 4: the published code's values)
  Eigen::Index samples = 100;
  Eigen::Index burn_in = 1000;
  Eigen::Index thin = 50;
  // pools
  Eigen::Index driver_trajectories = 40000;
  Eigen::Index tosser_trajectories = 40000;
  Eigen::Index avoiding_trajectories = 5000;
  // Avoiding's model (--avoiding-model): "point" (the end effector alone) or "arm" (the A0912), and
  // its scene (--avoiding-scene): "standard" or "wine_glass" (docs/env/avoiding.md)
  std::string avoiding_model = "point";
  std::string avoiding_scene = "standard";
  std::uint64_t pool_seed = 1;
  // pools read from files instead (--pool-file env=FILE): environment → file, and the .npz array
  std::map<std::string, std::filesystem::path> pool_files;
  std::string pool_array = "features";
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

/// The fingerprint of a cell of `algorithm` on `scenario` ("smooth", "abrupt", "static") over the
/// set `set_name`: `fingerprint` and the scenario.
std::string cell_fingerprint(const settings& s, const std::string& algorithm, const std::string& set_name,
                             const std::string& scenario);

/// The smoke configuration (--quick): 3 seeds, pools of 2,000 / 2,000 / 400 trajectories,
/// schedules scaled by 0.2, the baselines' sampler M = 50, burn-in 200, thin 10. The seeds and the
/// sampler's three numbers only where `keep` does not name them ("seeds", "samples", "burn_in",
/// "thin": given by the user).
void apply_quick(settings& s, const std::vector<std::string>& keep = {});

}  // namespace reproduce
