// reproduce — the paper's simulation results (§7: Figures 2, 3 and 4) from one command.
//
//   reproduce                 # every figure, the paper's settings: 7 algorithms × 10 seeds
//   reproduce --quick         # a smoke run of every figure in well under a minute
//   reproduce --figure 3 --algorithms DPB,Greedy --seeds 5
//   reproduce --shard 0/4     # one of four shards of the sweep (e.g. a cluster array job)
//   reproduce --sweep my.json # a sweep of one's own (docs/sweeps.md)
//   reproduce --slurm ...     # either, as Slurm jobs (docs/cluster.md)
//
// For every experiment (figure, environment) it runs every (algorithm, seed) cell — DPB and the
// six baselines against a simulated person whose θ*_t follows the figure's scenario — in
// parallel, keeps each finished cell on disk (an interrupted run resumes where it stopped), and
// writes under --out (default results/):
//   <figure>/<env>/rounds.csv    algorithm,seed,round,cosine,simple_regret,cumulative_regret,linear_regret
//   <figure>/<env>/summary.csv   algorithm,metric,mean,std,p_welch,p_paired,p_bonferroni
//   <figure>.png                 columns m_CS, m_SR, m_CR against rounds (mean ± 0.5 std)
//   REPORT.md                    the figures, the tables, the settings, and the paper's claims
// The trajectory sets are generated once and cached under --cache. docs/reproduction.md explains
// every choice.

// The program's parts: settings.hpp (the settings and each cell's fingerprint), experiments.hpp
// (pools, scenarios, and the table of algorithms), report.hpp (CSVs, curves, figures, REPORT.md),
// runner.hpp (a run's stages: sets, cells, results), sweep_file.hpp (sweep files), slurm.hpp (the
// stages as Slurm jobs), and this file (the command line and the paper's plan).

#include "experiments.hpp"
#include "report.hpp"
#include "runner.hpp"
#include "settings.hpp"
#include "slurm.hpp"
#include "sweep_file.hpp"

#include <dpb/core/error.hpp>
#include <dpb/sim/random.hpp>
#include <dpb/sim/sweep.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <exception>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <vector>

using reproduce::experiment;
using reproduce::experiment_result;
using reproduce::num;
using reproduce::plan;
using reproduce::pool_set;
using reproduce::settings;

namespace {

std::atomic<bool> interrupted{false};

void on_interrupt(int) {
  interrupted.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the program at once
}

std::vector<std::string> split_list(const std::vector<std::string>& v) {
  std::vector<std::string> out;
  for (const auto& s : v) {
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ','))
      if (!item.empty()) out.push_back(item);
  }
  return out;
}

/// The paper's figures as a plan: the sets of their environments, every (experiment, algorithm,
/// seed) cell in a fixed order, and the CSVs, figures and REPORT.md of every complete experiment.
plan paper_plan(const settings& s, const std::vector<experiment>& experiments) {
  struct state {
    settings s;
    std::vector<experiment> experiments;
    std::map<std::string, std::string> set_of_env, scenario_of;
    std::vector<dpb::sim::cell> cells;
  };
  auto st = std::make_shared<state>();
  st->s = s;
  st->experiments = experiments;
  plan p;
  p.name = "reproduce";
  p.cell_dir = s.out;
  for (const auto& e : experiments) {
    st->scenario_of[e.figure + "/" + e.env] = e.scenario;
    if (st->set_of_env.count(e.env)) continue;
    st->set_of_env[e.env] = reproduce::environment_set_name(e.env, s);
    p.pools.push_back({e.env, s, st->set_of_env[e.env]});
  }
  for (const auto& e : experiments)
    for (const auto& a : s.algorithms)
      for (unsigned seed = 0; seed < s.seeds; ++seed)
        st->cells.push_back(
            {e.figure, e.env, a, seed, reproduce::cell_fingerprint(s, a, st->set_of_env.at(e.env), e.scenario)});
  p.cells = st->cells;
  p.run = [st](std::size_t k, const pool_set& pools) {
    const dpb::sim::cell& c = st->cells[k];
    const experiment e{c.figure, c.env, st->scenario_of.at(c.figure + "/" + c.env)};
    const reproduce::scenario_instance sc = reproduce::make_scenario(e, c.seed, st->s);
    return reproduce::run_algorithm(c.algorithm, {sc, pools.at(st->set_of_env.at(c.env)), reproduce::learner_seed(e, c.algorithm, c.seed),
                                                  reproduce::user_seed(e, c.seed), st->s});
  };
  p.write = [st](double seconds) {
    const settings& s = st->s;
    // Assemble what is complete: CSVs per experiment, a PNG per figure, the report.
    std::vector<experiment_result> results;
    std::map<std::string, bool> figure_complete;
    for (const auto& e : st->experiments) {
      auto r = reproduce::collect_experiment(e, st->cells, reproduce::environment_title(e.env, s), s);
      if (!r) {
        figure_complete[e.figure] = false;
        continue;
      }
      if (!figure_complete.count(e.figure)) figure_complete[e.figure] = true;
      results.push_back(std::move(*r));
    }
    std::map<std::string, std::vector<const experiment_result*>> figure_rows;
    for (const auto& r : results) figure_rows[r.e.figure].push_back(&r);
    std::map<std::string, bool> plotted;
    for (const auto& [figure, rows] : figure_rows)
      if (figure_complete[figure] && s.plots)
        plotted[figure] = reproduce::plot_figure(s.out / (figure + ".png"), rows, s);
    if (!results.empty()) {
      reproduce::write_report(s.out / "REPORT.md", s, results, plotted, seconds);
      std::cout << "wrote " << (s.out / "REPORT.md").string() << "\n";
    }
    for (const auto& r : results) {
      std::cout << r.e.figure << "/" << r.e.env << " last round (mean over " << s.seeds << " seeds):\n";
      for (const auto& c : r.curves) {
        const dpb::sim::round_bands& last = c.rounds.back();
        std::cout << "  " << std::left << std::setw(12) << c.algorithm << std::right << " m_CS "
                  << num(last.cosine.mean) << "  m_SR " << num(last.simple_regret.mean) << "  m_CR "
                  << num((s.fid.linear_regret ? last.linear_regret : last.cumulative_regret).mean, 2) << '\n';
      }
    }
    std::cout << "total " << num(seconds, 1) << " s\n";
    return results.size() == st->experiments.size();
  };
  return p;
}

/// The command's arguments without those the Slurm jobs set themselves (where the run writes,
/// the stage, the shard, the threads, the --slurm options), and a sweep file replaced by `sweep`.
std::vector<std::string> job_arguments(int argc, char** argv, const std::string& sweep) {
  const std::vector<std::string> valued{"--out", "--cache", "--threads", "--shard", "--stage", "--max-cells", "--sweep",
                                        "--slurm-partition", "--slurm-account", "--slurm-time", "--slurm-cpus",
                                        "--slurm-array", "--slurm-max-running", "--slurm-flag", "--slurm-program"};
  const std::vector<std::string> flags{"--slurm", "--dry-run", "--no-progress"};
  std::vector<std::string> out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (std::find(flags.begin(), flags.end(), a) != flags.end()) continue;
    if (std::find(valued.begin(), valued.end(), a) != valued.end()) {
      ++i;
      continue;
    }
    const auto eq = a.find('=');
    if (eq != std::string::npos && std::find(valued.begin(), valued.end(), a.substr(0, eq)) != valued.end()) continue;
    out.push_back(a);
  }
  if (!sweep.empty()) {
    out.push_back("--sweep");
    out.push_back(sweep);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  settings s;
  CLI::App app{"Reproduces the simulation results of Kim et al. 2024 (Figures 2, 3, 4): DPB against six "
               "baselines under smooth, abrupt and static preference changes. Writes CSVs, PNGs and REPORT.md."};
  std::vector<std::string> figures, envs, algorithms;
  std::string shard;
  app.add_option("--figure", figures,
                 "Figures to reproduce: 2 (smooth: Driver, Tosser, Avoiding), 3 (abrupt: Driver), 4 (static: "
                 "Avoiding); comma-separated or repeated. Default: all three");
  app.add_option("--env", envs, "Only these environments of the selected figures (driver, tosser, avoiding)");
  app.add_option("--algorithms", algorithms,
                 "Algorithms, comma-separated: DPB, Greedy, Medoid, DPP, Information, MaxRegret, Random. "
                 "Default: all seven. The p-values compare each with DPB (with the first listed if DPB is not)");
  app.add_option("--seeds", s.seeds, "Number of seeds (0 … n−1); each draws its own θ* and answers")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--rounds", s.rounds,
                 "Rounds per run (answered queries); 0: each scenario's length (smooth 390, abrupt 300, static 390)")
      ->capture_default_str();
  app.add_option("--batch", s.batch, "Queries per batch b (a batch advances t by b)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--gamma", s.dpb.gamma, "DPB discount γ in (0, 1)")->capture_default_str();
  app.add_option("--lambda", s.dpb.lambda, "DPB regulariser λ > 0")->capture_default_str();
  app.add_option("--delta", s.dpb.delta, "DPB failure probability δ in (0, 1) of Theorem 1")->capture_default_str();
  app.add_option("--S", s.dpb.S, "DPB bound S on ‖θ*‖ (constraint of eq. (5))")->capture_default_str();
  app.add_option("--D", s.dpb.D, "DPB bound D on ‖X‖ in α_t")->capture_default_str();
  app.add_option("--c-mu", s.dpb.c_mu, "DPB c_μ in α_t")->capture_default_str();
  app.add_option("--radius", s.radius,
                 "DPB's radius: theorem1 (α_t of Theorem 1, as published), design (α★_t of dpb::design_radius, "
                 "valid at every batch of a run at once) or constant (--alpha)")
      ->capture_default_str()
      ->check(CLI::IsMember({"theorem1", "design", "constant"}));
  app.add_option("--alpha-scale", s.dpb.alpha_scale,
                 "DPB width = alpha-scale · the radius (default 0.5 with theorem1, as published; 1 with design)");
  app.add_option("--alpha", s.alpha, "The width α of --radius constant (finite, >= 0)");
  app.add_flag("--pool-constants", s.pool_constants,
               "DPB's D = the pool's largest ‖X‖ and c_μ = μ̇(S·D), so that Assumption 1 and Definition 1 hold "
               "(instead of the published D = 1.4, c_μ = 0.2)");
  app.add_option("--samples", s.samples, "Baselines: posterior samples M per batch")->capture_default_str();
  app.add_option("--burn-in", s.burn_in, "Baselines: Metropolis burn-in steps")->capture_default_str();
  app.add_option("--thin", s.thin, "Baselines: Metropolis thinning")->capture_default_str();
  app.add_option("--pool-seed", s.pool_seed, "Seed of the trajectory sets (one set per environment)")->capture_default_str();
  app.add_option("--threads", s.threads, "Cells run at once (and pool generation threads); 0: all cores")->capture_default_str();
  app.add_option("--shard", shard,
                 "Run only shard i of n (\"i/n\", 0 ≤ i < n): cells k with k mod n = i. Run every shard into the "
                 "same --out; the run that finds all cells done writes the CSVs, figures and report");
  app.add_option("--out", s.out, "Results directory (default results/, or results/quick/ with --quick)");
  app.add_option("--cache", s.cache, "Directory of the cached trajectory sets")->capture_default_str();
  std::vector<std::string> pool_files;
  app.add_option("--pool-file", pool_files,
                 "env=FILE: that environment's trajectory set from a .csv, .npy or .npz file (e.g. the published "
                 "ctrl_samples/driver_features.npz), paired i against i + N/2; repeatable (docs/formats/pool-files.md)");
  app.add_option("--pool-array", s.pool_array, "The array of an .npz pool file that holds the features")
      ->capture_default_str();
  app.add_flag("--quick", s.quick,
               "Smoke configuration: 3 seeds, pools of 2,000 / 2,000 / 400 trajectories, schedules scaled by 0.2 "
               "(smooth 78 rounds, abrupt changes at 20 and 40 of 60), baselines with M = 50, burn-in 200, thin 10; "
               "writes to results/quick/ unless --out is given");
  // Paper text or published code (docs/reproduction.md, "Paper, published code and dpb").
  std::string profile = "paper", first_batch, regret, abrupt, max_regret, tosser_model;
  bool normalise = false;
  app.add_option("--profile", profile,
                 "paper: follow the paper's text (the default); official: do what the published experiment code "
                 "does at every point where the two differ (the flags below, each of which overrides it); writes to "
                 "results/official/ unless --out is given")
      ->check(CLI::IsMember({"paper", "official"}))->capture_default_str();
  app.add_option("--first-batch", first_batch, "DPB's first batch: eq4 (eq. (4) at theta = 0) or random (as the baselines')")
      ->check(CLI::IsMember({"eq4", "random"}));
  auto* normalise_flag = app.add_flag("--normalise-theta,!--no-normalise-theta", normalise,
               "Rescale DPB's theta-hat to unit norm after every solve of eq. (5), as the published code does");
  app.add_option("--regret", regret,
                 "The m_CR of the tables and figures: eq6 (the regret of eq. (6), with mu) or linear (reward "
                 "differences, the published code's); the cell files keep both")
      ->check(CLI::IsMember({"eq6", "linear"}));
  app.add_option("--abrupt", abrupt,
                 "Figure 3's schedule: paper (300 rounds, jumps 1.267 and 1.775) or official (the published run: "
                 "400 rounds, three consecutive points of the smooth walk)")
      ->check(CLI::IsMember({"paper", "official"}));
  app.add_option("--max-regret", max_regret,
                 "Max Regret's objective: regret (1 - R, on the reward range) or ratio (R(m,n) + R(n,m), the "
                 "published code's)")
      ->check(CLI::IsMember({"regret", "ratio"}));
  app.add_option("--tosser-model", tosser_model,
                 "Tosser's MuJoCo model: dpb (our own) or published (the published model's physical parameters)")
      ->check(CLI::IsMember({"dpb", "published"}));
  app.add_option("--avoiding-model", s.avoiding_model,
                 "Avoiding's robot: point (the end effector alone, planned in 3-D; the default) or arm (the 6-DoF "
                 "A0912, planned in joint space); writes to results/arm/ unless --out is given")
      ->check(CLI::IsMember({"point", "arm"}))->capture_default_str();
  app.add_option("--avoiding-scene", s.avoiding_scene,
                 "Avoiding's scene: standard or wine_glass (a glass on the table beside the path); a non-standard "
                 "scene adds its name to the default results directory")
      ->check(CLI::IsMember({"standard", "wine_glass"}))->capture_default_str();
  app.add_flag("!--no-progress", s.progress, "No progress bars");
  app.add_flag("!--no-plots", s.plots, "Do not run gnuplot");
  // Sweeps of one's own and runs on a cluster (docs/sweeps.md, docs/cluster.md).
  std::string sweep_file, sweep_copy, stage_name = "all";
  std::size_t max_cells = static_cast<std::size_t>(-1);
  reproduce::slurm_options slurm;
  bool on_slurm = false;
  app.add_option("--sweep", sweep_file,
                 "Run the sweep of this JSON file (docs/sweeps.md) instead of the paper's figures; writes to "
                 "results/sweep-<name>/ unless --out is given");
  app.add_option("--stage", stage_name,
                 "Only this stage: pools (make the trajectory sets), cells (this shard's missing cells), merge "
                 "(the results from the stored cells), or all")
      ->check(CLI::IsMember({"all", "pools", "cells", "merge"}))->capture_default_str();
  app.add_option("--max-cells", max_cells, "Start no new cell after this many (a time-boxed run; the rest resume later)");
  app.add_flag("--slurm", on_slurm,
               "Submit the run to Slurm with sbatch instead of running it: a job for the trajectory sets, an array "
               "with a task per shard, a merge job (docs/cluster.md); again after failures: only what is missing");
  app.add_option("--slurm-partition", slurm.partition, "Slurm: the partition of every job");
  app.add_option("--slurm-account", slurm.account, "Slurm: the account of every job");
  app.add_option("--slurm-time", slurm.time, "Slurm: the time limit of every job (e.g. 2:00:00)");
  app.add_option("--slurm-cpus", slurm.cpus, "Slurm: CPUs per task (the cells a task runs at once)")->capture_default_str();
  app.add_option("--slurm-array", slurm.array,
                 "Slurm: array tasks, one shard each; default: as the last submission to --out, else min(cells, 100)");
  app.add_option("--slurm-max-running", slurm.max_running, "Slurm: at most this many array tasks at once (--array=...%M)");
  app.add_option("--slurm-flag", slurm.flags, "Slurm: another #SBATCH line for every job, e.g. --slurm-flag=--qos=long; repeatable")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--slurm-program", slurm.program, "Slurm: the program the jobs run (default: this one; it must be "
                                                   "visible on the compute nodes)");
  app.add_flag("--dry-run", slurm.dry_run, "With --slurm: print the job scripts and sbatch commands, submit nothing");
  CLI11_PARSE(app, argc, argv);

  try {
    const bool out_given = app.count("--out") > 0;
    for (const std::string& p : pool_files) {
      const auto eq = p.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == p.size())
        throw dpb::invalid_argument("reproduce: --pool-file " + p + " must be env=FILE (e.g. driver=driver_features.npz)");
      s.pool_files[p.substr(0, eq)] = p.substr(eq + 1);
    }
    if (slurm.dry_run && !on_slurm) throw dpb::invalid_argument("reproduce: --dry-run needs --slurm");
    if (s.radius == "constant" && !app.count("--alpha"))
      throw dpb::invalid_argument("reproduce: --radius constant needs --alpha (the width in every round)");
    if (s.radius != "constant" && app.count("--alpha"))
      throw dpb::invalid_argument("reproduce: --alpha = " + std::to_string(s.alpha) + " needs --radius constant (radius is " +
                                  s.radius + ")");
    if (s.radius == "constant" && app.count("--alpha-scale"))
      throw dpb::invalid_argument("reproduce: --alpha-scale scales --radius theorem1 or design, not constant (give --alpha)");
    if (s.radius == "constant" && !(s.alpha >= 0.0 && std::isfinite(s.alpha)))
      throw dpb::invalid_argument("reproduce: --alpha = " + std::to_string(s.alpha) + " must be finite and >= 0");
    if (s.radius == "design" && !app.count("--alpha-scale")) s.dpb.alpha_scale = 1.0;  // a valid radius at full width
    if (s.pool_constants && (app.count("--D") || app.count("--c-mu")))
      throw dpb::invalid_argument("reproduce: --pool-constants takes D and c_mu from the pool; drop --D and --c-mu");
    if (!shard.empty()) {
      const auto slash = shard.find('/');
      if (slash == std::string::npos) throw dpb::invalid_argument("reproduce: --shard " + shard + " must be i/n");
      s.shard = static_cast<unsigned>(std::stoul(shard.substr(0, slash)));
      s.shards = static_cast<unsigned>(std::stoul(shard.substr(slash + 1)));
      if (s.shards < 1 || s.shard >= s.shards)
        throw dpb::invalid_argument("reproduce: --shard " + shard + " must satisfy 0 <= i < n");
    }
    if (on_slurm && (!shard.empty() || app.count("--stage") || app.count("--max-cells")))
      throw dpb::invalid_argument("reproduce: --slurm sets --shard, --stage and --max-cells of its jobs itself");
    // On a cluster the cache goes with the results onto the shared file system.
    const auto cache_for = [&](const std::filesystem::path& out) {
      if (on_slurm && !app.count("--cache")) s.cache = out / "cache";
    };

    plan the_plan;
    if (!sweep_file.empty()) {
      for (const char* flag : {"--figure", "--env", "--algorithms", "--seeds", "--rounds", "--batch", "--gamma",
                               "--lambda", "--delta", "--S", "--D", "--c-mu", "--alpha-scale", "--radius", "--alpha", "--pool-constants", "--samples",
                               "--burn-in", "--thin", "--pool-seed", "--quick", "--profile", "--first-batch",
                               "--normalise-theta", "--regret", "--abrupt", "--max-regret", "--tosser-model",
                               "--avoiding-model", "--avoiding-scene"})
        if (app.count(flag))
          throw dpb::invalid_argument(std::string("reproduce: ") + flag +
                                      " cannot be combined with --sweep: set it in the sweep file (fixed or grid)");
      // The sweep's name (and so its default directory) comes from the file.
      reproduce::sweep w = reproduce::read_sweep(sweep_file, s);
      if (!out_given) s.out = "results/sweep-" + w.name;
      cache_for(s.out);
      for (reproduce::sweep_point& point : w.points) point.s.cache = s.cache;
      // The copy the Slurm jobs read: named after the sweep, so that a file without "name" keeps it.
      sweep_copy = (std::filesystem::absolute(s.out) / (w.name + ".json")).string();
      the_plan = reproduce::sweep_plan(w, s.out);
      std::cerr << "sweep " << w.name << ": " << w.points.size() << " points × " << w.seeds.size() << " seeds, "
                << the_plan.cells.size() << " distinct cells\n";
    } else {
      const bool official = profile == "official";
      s.fid = {official, official, official, official, official, official};
      if (!first_batch.empty()) s.fid.random_first_batch = first_batch == "random";
      if (normalise_flag->count() > 0) s.fid.normalise_theta = normalise;
      if (!regret.empty()) s.fid.linear_regret = regret == "linear";
      if (!abrupt.empty()) s.fid.official_abrupt = abrupt == "official";
      if (!max_regret.empty()) s.fid.published_max_regret = max_regret == "ratio";
      if (!tosser_model.empty()) s.fid.published_tosser = tosser_model == "published";
      // The default results directory names what differs from the paper's setting: the profile, the
      // arm, the scene (e.g. results/official, results/arm, results/quick-arm-wine_glass).
      std::string profile_dir = reproduce::profile_name(s.fid) == "paper" ? "" : reproduce::profile_name(s.fid);
      for (const std::string part : {s.radius == "theorem1" ? "" : s.radius.c_str(), s.pool_constants ? "pool" : "",
                                     s.avoiding_model == "arm" ? "arm" : "",
                                     s.avoiding_scene == "standard" ? "" : s.avoiding_scene.c_str()})
        if (!part.empty()) profile_dir += (profile_dir.empty() ? "" : "-") + part;
      if (!out_given && !profile_dir.empty()) s.out = "results/" + profile_dir;
      if (s.quick) {
        std::vector<std::string> keep;
        for (const char* flag : {"seeds", "samples", "burn-in", "thin"})
          if (app.count(std::string("--") + flag)) keep.push_back(flag == std::string("burn-in") ? "burn_in" : flag);
        reproduce::apply_quick(s, keep);
        if (!out_given) s.out = profile_dir.empty() ? "results/quick" : "results/quick-" + profile_dir;
      }
      cache_for(s.out);
      if (!figures.empty()) {
        s.figures.clear();
        for (std::string f : split_list(figures)) s.figures.push_back(f.starts_with("figure") ? f : "figure" + f);
      }
      s.envs = split_list(envs);
      if (!algorithms.empty()) s.algorithms = split_list(algorithms);
      const auto algs = reproduce::available_algorithms();
      if (algorithms.empty()) {  // the default: all seven, less any this build lacks
        std::vector<std::string> kept;
        for (const auto& a : s.algorithms)
          if (std::find(algs.begin(), algs.end(), a) != algs.end())
            kept.push_back(a);
          else
            std::cerr << "reproduce: skipping " << a << ": not built into this program\n";
        s.algorithms = kept;
      }
      for (const auto& a : s.algorithms)
        if (std::find(algs.begin(), algs.end(), a) == algs.end())
          throw dpb::invalid_argument("reproduce: --algorithms " + a + " is not available in this build");

      // The experiments selected, and the environments they need.
      std::vector<experiment> experiments;
      const auto envs_built = reproduce::available_envs();
      for (const auto& f : s.figures)
        for (const auto& e : reproduce::figure_experiments(f)) {
          if (!s.envs.empty() && std::find(s.envs.begin(), s.envs.end(), e.env) == s.envs.end()) continue;
          if (std::find(envs_built.begin(), envs_built.end(), e.env) == envs_built.end()) {
            std::cerr << "reproduce: skipping " << e.figure << "/" << e.env << ": this build has no " << e.env
                      << " environment\n";
            continue;
          }
          experiments.push_back(e);
        }
      if (experiments.empty()) throw dpb::invalid_argument("reproduce: nothing selected to run");
      the_plan = paper_plan(s, experiments);
      std::cerr << "reproduce: " << the_plan.cells.size() << " cells (" << experiments.size() << " experiments × "
                << s.algorithms.size() << " algorithms × " << s.seeds << " seeds)\n";
    }

    if (on_slurm)
      return reproduce::submit_to_slurm(the_plan,
                                        job_arguments(argc, argv, sweep_copy), s.out, s.cache, sweep_file,
                                        sweep_copy, slurm);
    std::signal(SIGINT, on_interrupt);
    reproduce::stage_options o;
    o.threads = s.threads;
    o.shard = s.shard;
    o.shards = s.shards;
    o.progress = s.progress;
    o.max_cells = max_cells;
    o.stop = &interrupted;
    return reproduce::run_stage(the_plan, reproduce::stage_named(stage_name), o);
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
