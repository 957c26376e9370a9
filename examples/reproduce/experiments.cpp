// The pools, the scenarios, and the table of algorithms (name → how its learner is built and run).

#include "experiments.hpp"

#include <dpb/baselines/paper_dpb.hpp>
#include <dpb/core/radius.hpp>
#include <dpb/core/error.hpp>
#include <dpb/env/driver.hpp>
#include <dpb/env/trajectory_store.hpp>
#include <dpb/sim/random.hpp>
#include <dpb/sim/simulated_user.hpp>

#ifdef DPB_REPRODUCE_TOSSER
#include <dpb/env/tosser.hpp>
#endif
#ifdef DPB_REPRODUCE_AVOIDING
#include <dpb/env/avoiding.hpp>
#include <dpb/env/arm_avoiding.hpp>
#endif
#ifdef DPB_REPRODUCE_BASELINES
#include <dpb/baselines.hpp>
#endif
#ifdef DPB_REPRODUCE_POOL_FILES
#include <dpb/io/pool_file.hpp>
#endif
#include <dpb/detail/hash.hpp>
#include <dpb/detail/text.hpp>

#include <Eigen/Core>

#include <array>
#include <chrono>
#include <fstream>
#include <iterator>
#include <iomanip>
#include <iostream>
#include <random>
#include <utility>

namespace reproduce {

namespace {

/// The name of a set read from a file: the file's name, a hash of its bytes and the array read.
std::string pool_file_set_name(const std::filesystem::path& file, const settings& s) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw dpb::invalid_argument("reproduce: --pool-file " + file.string() + " cannot be read");
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return "file:" + file.filename().string() + "-" + dpb::detail::hex_u64(dpb::detail::fnv1a64(bytes)).substr(0, 8) +
         "-" + s.pool_array;
}

/// The name of the set that `load_environment` reads or generates: `pool_file_set_name` for a pool
/// file, else the cache name of the generated set (env, N, seed, parameters).
template <class Env>
std::string set_name_of(const Env& env, Eigen::Index n, const settings& s) {
  if (const auto f = s.pool_files.find(std::string(Env::name)); f != s.pool_files.end())
    return pool_file_set_name(f->second, s);
  return dpb::env::trajectory_cache_name(env, n, s.pool_seed);
}

/// The environment's pool read from the user's file (--pool-file), in place of a generated set.
/// The set's name, which the cells' fingerprints carry, is the file's name and a hash of its bytes.
template <class Env>
environment_data read_environment(const Env& env, const std::string& title, const std::filesystem::path& file,
                                  const settings& s) {
#ifdef DPB_REPRODUCE_POOL_FILES
  std::cerr << "pool " << Env::name << ": from " << file.string() << "\n";
  dpb::io::pool_file_options options;
  options.array = s.pool_array;
  options.dim = env.dim();
  dpb::pair_pool pool = dpb::io::read_pool_file(file, options);
  const std::string name = pool_file_set_name(file, s);
  std::cerr << "pool " << Env::name << ": " << pool.features().cols() << " trajectories, K = " << pool.size() << "\n";
  return {std::string(Env::name), title + " (" + file.filename().string() + ")", name, std::move(pool)};
#else
  (void)env, (void)title, (void)s;
  throw dpb::invalid_argument("reproduce: --pool-file " + file.string() + " needs a build with libzip (dpb::pool_files)");
#endif
}

template <class Env>
environment_data load_environment(const Env& env, const std::string& title, Eigen::Index n, const settings& s) {
  if (const auto f = s.pool_files.find(std::string(Env::name)); f != s.pool_files.end())
    return read_environment(env, title, f->second, s);
  const std::filesystem::path file = s.cache / dpb::env::trajectory_cache_name(env, n, s.pool_seed);
  const auto start = std::chrono::steady_clock::now();
  std::cerr << "pool " << Env::name << ": " << n << " trajectories (cache " << file.string() << ")\n";
  dpb::pair_pool pool = dpb::env::make_pair_pool(env, n, s.pool_seed, file, s.threads, s.progress);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "pool " << Env::name << ": ready in " << std::fixed << std::setprecision(1) << sec << " s\n";
  return {std::string(Env::name), title, file.filename().string(), std::move(pool)};
}

/// Calls `f(env, title, n)` with environment `name` as the settings choose it (model, scene,
/// published parameters) and its number of trajectories.
template <class F>
auto with_environment(const std::string& name, const settings& s, F&& f) {
  if (name == "driver") return f(dpb::env::driver{}, "Driver", s.driver_trajectories);
#ifdef DPB_REPRODUCE_TOSSER
  if (name == "tosser")
    return s.fid.published_tosser ? f(dpb::env::tosser::published(), "Tosser (published model)", s.tosser_trajectories)
                                  : f(dpb::env::tosser{}, "Tosser", s.tosser_trajectories);
#endif
#ifdef DPB_REPRODUCE_AVOIDING
  if (name == "avoiding") {
    const auto scene = s.avoiding_scene == "wine_glass" ? dpb::env::avoiding_scene::wine_glass()
                                                        : dpb::env::avoiding_scene::standard();
    const std::string title = std::string(s.avoiding_model == "arm" ? "Avoiding (arm)" : "Avoiding") +
                              (scene.glass ? " with the wine glass" : "");
    if (s.avoiding_model == "arm") return f(dpb::env::arm_avoiding({}, scene), title, s.avoiding_trajectories);
    return f(dpb::env::avoiding({}, scene), title, s.avoiding_trajectories);
  }
#endif
  throw dpb::invalid_argument("reproduce: environment " + name + " is not built into this program");
}

/// The paper's abrupt jumps ‖Δθ*‖ for Driver (§7.2).
constexpr std::array<double, 2> abrupt_jumps{1.267, 1.775};

/// Runs `learner` through the experiment loop on the cell's scenario, against a simulated person.
template <class Learner>
std::vector<dpb::sim::round_record> run(Learner& learner, const cell_inputs& c) {
  dpb::sim::simulated_user<> user(c.user_seed);
  const dpb::sim::experiment_options o{c.s.rounds, c.s.batch};
  return std::visit([&](const auto& scenario) { return dpb::sim::run_experiment(learner, scenario, user, o); },
                    c.scenario);
}

#ifdef DPB_REPRODUCE_BASELINES
/// The baselines' posterior samplers, with the schedule of the flags.
dpb::mcmc_schedule schedule(const settings& s) { return {s.samples, s.burn_in, s.thin}; }
dpb::adaptive_metropolis adaptive(const settings& s) { return dpb::adaptive_metropolis{schedule(s)}; }
dpb::random_walk_metropolis walk(const settings& s) { return dpb::random_walk_metropolis{schedule(s)}; }
#endif

/// DPB as published (include/dpb/baselines/paper_dpb.hpp) with the settings of the flags, and the
/// six baselines as the paper's code ran them (include/dpb/baselines/paper_baselines.hpp) with the
/// posterior sampler's schedule from the flags.
constexpr algorithm table[] = {
    {"DPB",
     [](const cell_inputs& c) {
       dpb::paper_dpb_settings settings = c.s.dpb;
       if (c.s.fid.random_first_batch) settings.first_batch_seed = c.learner_seed;
       settings.normalise_theta = c.s.fid.normalise_theta;
       dpb::bandit_options options = dpb::paper_dpb_options(settings);
       if (c.s.pool_constants) {  // the bandit's defaults: D = the pool's largest ‖X‖, c_μ = μ̇(S·D)
         options.D.reset();
         options.c_mu.reset();
       }
       if (c.s.radius == "design") {
         // α★ must hold at each batch's ask at once: a union over the run's batches.
         const std::size_t rounds =
             c.s.rounds != 0 ? c.s.rounds : std::visit([](const auto& scenario) { return scenario.rounds(); }, c.scenario);
         const std::size_t batches = (rounds + std::size_t(c.s.batch) - 1) / std::size_t(c.s.batch);
         using radius = dpb::scaled<dpb::design_radius>;
         dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, radius, dpb::pair_pool> l(
             c.env.pool, dpb::geometric_discount{settings.gamma},
             radius{dpb::design_radius{std::max<std::size_t>(batches, 1)}, settings.alpha_scale}, options);
         return run(l, c);
       }
       if (c.s.radius == "constant") {
         dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::constant_radius, dpb::pair_pool> l(
             c.env.pool, dpb::geometric_discount{settings.gamma}, dpb::constant_radius{c.s.alpha}, options);
         return run(l, c);
       }
       dpb::paper_dpb l(c.env.pool, dpb::geometric_discount{settings.gamma},
                        dpb::scaled<dpb::theorem1_radius>{dpb::theorem1_radius{}, settings.alpha_scale}, options);
       return run(l, c);
     }},
#ifdef DPB_REPRODUCE_BASELINES
    {"Greedy",
     [](const cell_inputs& c) {
       dpb::greedy_learner l(c.env.pool, c.learner_seed, {}, {}, adaptive(c.s));
       return run(l, c);
     }},
    {"Medoid",
     [](const cell_inputs& c) {
       dpb::medoid_learner l(c.env.pool, c.learner_seed, dpb::volume_removal{}, dpb::k_medoids{}, adaptive(c.s));
       return run(l, c);
     }},
    {"DPP",
     [](const cell_inputs& c) {
       dpb::dpp_learner l(c.env.pool, c.learner_seed, dpb::volume_removal{}, dpb::greedy_k_dpp{}, adaptive(c.s));
       return run(l, c);
     }},
    {"Information",
     [](const cell_inputs& c) {
       dpb::information_learner l(c.env.pool, c.learner_seed, {}, {}, walk(c.s));
       return run(l, c);
     }},
    {"MaxRegret",
     [](const cell_inputs& c) {
       const dpb::max_regret objective{c.s.fid.published_max_regret ? dpb::regret_scale::published_ratio
                                                                     : dpb::regret_scale::reward_range};
       dpb::max_regret_learner l(c.env.pool, c.learner_seed, objective, dpb::top_b{}, walk(c.s));
       return run(l, c);
     }},
    {"Random",
     [](const cell_inputs& c) {
       dpb::random_learner l(c.env.pool, c.learner_seed, {}, {}, adaptive(c.s));
       return run(l, c);
     }},
#endif
};

}  // namespace

std::vector<std::string> available_envs() {
  std::vector<std::string> e{"driver"};
#ifdef DPB_REPRODUCE_TOSSER
  e.push_back("tosser");
#endif
#ifdef DPB_REPRODUCE_AVOIDING
  e.push_back("avoiding");
#endif
  return e;
}

environment_data make_environment(const std::string& name, const settings& s) {
  return with_environment(name, s, [&](const auto& env, const std::string& title, Eigen::Index n) {
    return load_environment(env, title, n, s);
  });
}

std::string environment_set_name(const std::string& name, const settings& s) {
  return with_environment(name, s, [&](const auto& env, const std::string&, Eigen::Index n) {
    return set_name_of(env, n, s);
  });
}

std::string environment_title(const std::string& name, const settings& s) {
  return with_environment(name, s, [&](const auto&, const std::string& title, Eigen::Index) {
    const auto f = s.pool_files.find(name);
    return f == s.pool_files.end() ? title : title + " (" + f->second.filename().string() + ")";
  });
}

bool environment_ready(const std::string& name, const settings& s) {
  return s.pool_files.count(name) > 0 || std::filesystem::exists(s.cache / environment_set_name(name, s));
}

std::vector<experiment> figure_experiments(const std::string& figure) {
  if (figure == "figure2") return {{figure, "driver", "smooth"}, {figure, "tosser", "smooth"}, {figure, "avoiding", "smooth"}};
  if (figure == "figure3") return {{figure, "driver", "abrupt"}};
  if (figure == "figure4") return {{figure, "avoiding", "static"}};
  throw dpb::invalid_argument("reproduce: --figure " + figure + " must be 2, 3 or 4");
}

std::string figure_of_scenario(const std::string& scenario) {
  if (scenario == "smooth") return "figure2";
  if (scenario == "abrupt") return "figure3";
  if (scenario == "static") return "figure4";
  throw dpb::invalid_argument("reproduce: scenario " + scenario + " must be smooth, abrupt or static");
}

std::uint64_t learner_seed(const experiment& e, const std::string& algorithm, std::uint64_t seed) {
  return dpb::sim::derive_seed("learner/" + e.figure + "/" + e.env + "/" + algorithm, seed);
}

std::uint64_t user_seed(const experiment& e, std::uint64_t seed) {
  return dpb::sim::derive_seed("user/" + e.figure + "/" + e.env, seed);
}

scenario_instance make_scenario(const experiment& e, std::uint64_t seed, const settings& s) {
  const Eigen::Index d = 4;
  const std::size_t hold = scaled_rounds(s, 30), tail = scaled_rounds(s, 120);
  if (e.scenario == "smooth" || e.scenario == "static") {
    std::mt19937_64 rng(dpb::sim::derive_seed("scenario/" + e.env, seed));
    auto smooth = dpb::sim::smooth_scenario::random(d, rng, 10, hold, tail);
    if (e.scenario == "smooth") return smooth;
    return dpb::sim::static_scenario(smooth.points().front(), smooth.rounds());
  }
  std::mt19937_64 rng(dpb::sim::derive_seed("abrupt/" + e.env, seed));
  const std::size_t c1 = scaled_rounds(s, 100), c2 = scaled_rounds(s, 200);
  if (s.fid.official_abrupt) {
    // The published Figure 3 run: the first three points of the smooth walk (ten points from θ₁*
    // to θ₂*), changing after rounds 100 and 200 and held to round 400.
    const auto walk = dpb::sim::smooth_scenario::random(d, rng, 10, 1, 1);
    const std::vector<Eigen::VectorXd> thetas(walk.points().begin(), walk.points().begin() + 3);
    return dpb::sim::abrupt_scenario(thetas, {c1, c2}, scaled_rounds(s, 400));
  }
  return dpb::sim::abrupt_scenario::random(d, rng, abrupt_jumps, {c1, c2}, scaled_rounds(s, 300));
}

std::vector<std::size_t> change_points(const scenario_instance& sc) {
  return std::visit([](const auto& scenario) { return scenario.change_points(); }, sc);
}

std::vector<double> jumps(const scenario_instance& sc) {
  const std::vector<Eigen::VectorXd>* thetas = nullptr;  // the successive values of θ*
  if (const auto* smooth = std::get_if<dpb::sim::smooth_scenario>(&sc)) thetas = &smooth->points();
  if (const auto* abrupt = std::get_if<dpb::sim::abrupt_scenario>(&sc)) thetas = &abrupt->thetas();
  std::vector<double> j;
  if (thetas != nullptr)
    for (std::size_t k = 1; k < thetas->size(); ++k) j.push_back(((*thetas)[k] - (*thetas)[k - 1]).norm());
  return j;
}

std::vector<std::string> available_algorithms() {
  std::vector<std::string> names;
  for (const algorithm& a : table) names.emplace_back(a.name);
  return names;
}

std::vector<dpb::sim::round_record> run_algorithm(std::string_view name, const cell_inputs& cell) {
  for (const algorithm& a : table)
    if (a.name == name) return a.run(cell);
  throw dpb::invalid_argument("reproduce: algorithm " + std::string(name) + " is not built into this program");
}

}  // namespace reproduce
