#pragma once
/// \file
/// What the three environment examples (driver.cpp, tosser.cpp, avoiding.cpp) have in common:
/// their command line, the paper's pool read from (or written to) a cache, DPB with the published
/// settings, and a simulated person answering its queries. Each example adds only its own picture.
///
/// A program of your own on an environment `env` follows the same steps:
///
///   dpb_examples::options opt{.png = "mine.png"};
///   dpb_examples::add_options(app, opt);  // then CLI11_PARSE(app, argc, argv)
///   dpb::pair_pool pool = dpb_examples::paper_pool(env, n, opt);
///   const dpb_examples::outcome result =
///       dpb_examples::learn(env, std::move(pool), opt, "lane, speed, heading, other car");
///   // result.best_index and result.learned_index name the trajectories to draw.

#include <dpb/baselines/paper_dpb.hpp>
#include <dpb/dpb.hpp>
#include <dpb/env/environment.hpp>
#include <dpb/env/trajectory_store.hpp>
#include <dpb/sim/metrics.hpp>
#include <dpb/sim/random.hpp>
#include <dpb/sim/simulated_user.hpp>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dpb_examples {

/// The command-line settings of an environment example.
struct options {
  std::string cache_dir = "cache";  ///< directory of the cached trajectory set
  int answers = 300;                ///< answers to collect, rounded down to a multiple of `batch`
  std::uint64_t seed = 1;           ///< seed of θ* and of the simulated person
  std::uint64_t pool_seed = 1;      ///< seed of the trajectory set
  unsigned threads = 0;             ///< threads generating the set (0: all)
  std::string png;                  ///< picture to draw
};

/// Queries per batch, b = 10 as in the published experiments.
inline constexpr Eigen::Index batch = 10;

/// Registers `opt`'s fields on `app` as `[cache_dir] [--answers N] [--seed S] [--pool-seed P]
/// [--threads T] [--png FILE]`, with the values already in `opt` as the defaults.
inline void add_options(CLI::App& app, options& opt) {
  app.add_option("cache_dir", opt.cache_dir, "directory of the cached trajectory set")->capture_default_str();
  app.add_option("--answers", opt.answers, "answers to collect (rounded down to a multiple of the batch size 10)")
      ->check(CLI::Range(10, 100000))
      ->capture_default_str();
  app.add_option("--seed", opt.seed, "seed of theta* and of the simulated person")->capture_default_str();
  app.add_option("--pool-seed", opt.pool_seed, "seed of the trajectory set")->capture_default_str();
  app.add_option("--threads", opt.threads, "threads generating the set (0: all)")->capture_default_str();
  app.add_option("--png", opt.png, "picture to draw")->capture_default_str();
}

/// The paper's pool (§6, "Dataset"): n trajectories of `env` for `opt.pool_seed`, pair i =
/// trajectory i against i + n/2, generated once and cached under `opt.cache_dir`
/// (dpb::env::make_pair_pool). Prints K, N, the cache file, the time taken and the largest ‖X‖.
template <dpb::env::environment E>
dpb::pair_pool paper_pool(const E& env, Eigen::Index n, const options& opt) {
  const std::filesystem::path cache =
      std::filesystem::path(opt.cache_dir) / dpb::env::trajectory_cache_name(env, n, opt.pool_seed);
  const auto start = std::chrono::steady_clock::now();
  dpb::pair_pool pool = dpb::env::make_pair_pool(env, n, opt.pool_seed, cache, opt.threads);
  std::printf("pool: K = %td queries from %td trajectories (%s), %.2f s; largest |X| = %.3f\n", pool.size(),
              pool.features().cols(), cache.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              pool.candidates().colwise().norm().maxCoeff());
  return pool;
}

/// What `learn` found: the hidden and the learned weights, and the trajectory of the set each picks.
struct outcome {
  Eigen::VectorXd theta_star;  ///< θ*, the simulated person's hidden unit weights
  Eigen::VectorXd theta_hat;   ///< θ̂ after the last batch
  Eigen::Index best_index;     ///< argmax_j Φ_jᵀθ*, the trajectory the person likes best
  Eigen::Index learned_index;  ///< argmax_j Φ_jᵀθ̂, the trajectory the learner would pick
};

/// Prints `label = [v_1, …, v_d]` to three decimals, then `  (names)` if `names` is not empty.
inline void print_weights(const char* label, const Eigen::VectorXd& v, std::string_view names = {}) {
  std::printf("%s = [", label);
  for (Eigen::Index k = 0; k < v.size(); ++k) std::printf(k == 0 ? "%.3f" : ", %.3f", v(k));
  if (names.empty())
    std::printf("]\n");
  else
    std::printf("]  (%.*s)\n", static_cast<int>(names.size()), names.data());
}

/// Draws a random unit θ* and a simulated person answering by eq. (3) (both seeded from `opt.seed`
/// and the environment's name), lets DPB with the published settings (`dpb::make_paper_dpb(pool)`)
/// ask batches of `batch` queries until `opt.answers` are in, and returns what it learned.
///
/// Prints the cosine similarity m_CS of θ̂ and θ*, the simple regret m_SR of the trajectory θ̂ picks
/// and α_t every 50 answers and after the last batch, then θ* (with `feature_names`, e.g.
/// "lane, speed, heading, other car") and θ̂.
template <dpb::env::environment E>
outcome learn(const E& env, dpb::pair_pool pool, const options& opt, std::string_view feature_names) {
  dpb::paper_dpb bandit = dpb::make_paper_dpb(std::move(pool));
  const Eigen::MatrixXd& features = bandit.pool().features();  // Φ of the set, for m_SR

  const std::string name(E::name);
  std::mt19937_64 theta_rng(dpb::sim::derive_seed(name + " example/theta*", opt.seed));
  const Eigen::VectorXd theta_star = dpb::sim::random_unit_vector(env.dim(), theta_rng);
  dpb::sim::simulated_user<> person(dpb::sim::derive_seed(name + " example/user", opt.seed));

  const auto answers = static_cast<std::size_t>(opt.answers);
  std::printf("answers  m_CS    m_SR     alpha_t\n");
  while (bandit.round() + batch <= answers) {
    const std::vector<dpb::query> queries = bandit.ask(batch);  // top-b by eq. (4)
    std::vector<int> labels;
    for (const auto& q : queries) labels.push_back(person.answer(q.x, theta_star));  // 1: "A"
    bandit.tell(queries, labels);
    if (bandit.round() % 50 == 0 || bandit.round() + batch > answers)
      std::printf("%7zu  %6.3f  %7.4f  %7.3f\n", bandit.round(),
                  dpb::sim::cosine_similarity(bandit.theta_hat(), theta_star),
                  dpb::sim::simple_regret(features, bandit.theta_hat(), theta_star), bandit.alpha());
  }

  const Eigen::VectorXd& theta_hat = bandit.theta_hat();
  print_weights("theta*   ", theta_star, feature_names);
  print_weights("theta_hat", theta_hat);
  return {theta_star, theta_hat, dpb::sim::best_trajectory(features, theta_star),
          dpb::sim::best_trajectory(features, theta_hat)};
}

}  // namespace dpb_examples
