// The baselines' costs at the paper's scale: one batch selection (ask(10)) per baseline on
// K = 20,000 candidates (N = 40,000 trajectories) with M = 100 posterior samples after 10, 100 and
// 400 answers, and one posterior update (a 6000-step chain: burn-in 1000, 100 samples thinned
// by 50) per sampler/likelihood pair.
//
// With --dpb_scaling the sizes of `bench/compare --scaling` instead: `select_scaling<learner>/K/M`,
// one ask(10) after 100 answers, for K = 2,000, 20,000, 200,000 at M = 100 and M = 10, 100, 1000
// at K = 20,000, next to the floors of the same run: `exp_floor/K/M/w` (K·M evaluations of
// dpb's packet exp on AVX2 packets, w = 0: e^{−a}, what volume removal needs; w = 1: e^{−a} and
// e/(1 + e), what mutual information needs; w = 2: glibc's scalar exp) and
// `regret_floor/K/M/isa` (the 2K·M·d multiply–adds of Max Regret's rewards w_mᵀΦ(ξ), isa 0: the
// build's own vectors, 1: AVX2). --dpb_scaling=quick: only K ≤ 20,000 and M ≤ 100.
#include "floors.hpp"
#include "npy.hpp"

#include <dpb/baselines.hpp>
#include <dpb/baselines/detail/information_kernel.hpp>
#include <dpb/baselines/detail/likelihood_kernel.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr Eigen::Index d = 4;
constexpr Eigen::Index paper_trajectories = 40000;  // K = 20,000 pairs

/// N trajectories' features, N(0, I) entries.
Eigen::MatrixXd features(Eigen::Index trajectories = paper_trajectories) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd phi(d, trajectories);
  for (auto& v : phi.reshaped()) v = normal(rng);
  return phi;
}

/// n answered random pool queries under a fixed θ*, logistic answers.
std::pair<std::vector<dpb::query>, std::vector<int>> answers(const dpb::pair_pool& pool, Eigen::Index n) {
  std::mt19937_64 rng(7);
  const Eigen::Vector4d theta = Eigen::Vector4d(0.5, -0.5, 0.5, 0.5);
  std::uniform_int_distribution<Eigen::Index> pick(0, pool.size() - 1);
  std::uniform_real_distribution<double> coin;
  std::vector<dpb::query> qs;
  std::vector<int> labels;
  for (Eigen::Index i = 0; i < n; ++i) {
    dpb::query q;
    q.index = pick(rng);
    q.x = pool.candidates().col(q.index);
    labels.push_back(coin(rng) < 1.0 / (1.0 + std::exp(-q.x.dot(theta))) ? 1 : 0);
    qs.push_back(std::move(q));
  }
  return {qs, labels};
}

/// One ask(10) of a baseline that has seen state.range(0) answers.
template <class Learner>
void select(benchmark::State& state) {
  const auto pool = dpb::pair_pool::halves(features());
  Learner learner(pool, 1);
  const auto [qs, labels] = answers(pool, state.range(0));
  learner.tell(qs, labels);
  for (auto _ : state) benchmark::DoNotOptimize(learner.ask(10));
  state.SetItemsProcessed(state.iterations() * pool.size());
}

/// The unit-ball log posterior as the learner evaluates unweighted answers: one pass of the
/// likelihood kernel over the answers laid out in tiles once (detail/likelihood_kernel.hpp).
template <class Likelihood>
struct ball_target {
  Eigen::MatrixXd psi;
  dpb::detail::answer_tiles tiles;
  double operator()(const Eigen::VectorXd& w) {
    if (w.squaredNorm() > 1.0) return -std::numeric_limits<double>::infinity();
    return dpb::detail::sum_log_likelihood<dpb::detail::likelihood_kernel_of<Likelihood>::term>(tiles, w.data());
  }
};

/// One posterior update (the published chain) over state.range(0) answers.
template <class Sampler, class Likelihood>
void posterior_update(benchmark::State& state) {
  const auto pool = dpb::pair_pool::halves(features());
  const auto [qs, labels] = answers(pool, state.range(0));
  ball_target<Likelihood> target;
  target.psi.resize(d, state.range(0));
  for (Eigen::Index i = 0; i < state.range(0); ++i)
    target.psi.col(i) = labels[std::size_t(i)] == 1 ? qs[std::size_t(i)].x : Eigen::VectorXd(-qs[std::size_t(i)].x);
  target.tiles.assign(target.psi);
  Sampler sampler;
  std::mt19937_64 rng(3);
  for (auto _ : state) benchmark::DoNotOptimize(sampler.sample(target, d, rng));
  state.SetItemsProcessed(state.iterations() * sampler.schedule().steps() * state.range(0));
}

/// The Information baseline's scoring kernel alone on K = 20,000 candidates, M = 100 unit-ball
/// samples: the kernel compiled for the build's own instruction set (state.range(0) = 0), or the
/// run-time dispatched one (1; the AVX2 twin in a build without AVX2 on a processor with it).
void information_kernel(benchmark::State& state) {
  const auto pool = dpb::pair_pool::halves(features());
  const Eigen::MatrixXd& x = pool.candidates();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd w(d, 100);
  for (auto& v : w.reshaped()) v = normal(rng);
  w.colwise().normalize();
  Eigen::VectorXd score(x.cols());
  const bool dispatched = state.range(0) == 1;
  for (auto _ : state) {
    if (dispatched)
      dpb::detail::information_scores(d, w.cols(), w.data(), x.data(), x.cols(), score.data());
    else
      dpb::detail::information_scores_portable(d, w.cols(), w.data(), x.data(), x.cols(), score.data());
    benchmark::DoNotOptimize(score.data());
  }
  state.SetLabel(dispatched && dpb::detail::use_avx2() ? "avx2 twin" : "build's own");
  state.SetItemsProcessed(state.iterations() * x.cols() * w.cols());
}


/// The scaling sizes (K, M): K at M = 100, then M at K = 20,000 (with --dpb_scaling=quick only
/// K ≤ 20,000 and M ≤ 100).
dpb_bench::scaling scaling_mode = dpb_bench::scaling::off;
std::vector<std::pair<Eigen::Index, Eigen::Index>> scaling_sizes() {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> sizes = {
      {2000, 100}, {20000, 100}, {200000, 100}, {20000, 10}, {20000, 1000}};
  if (scaling_mode == dpb_bench::scaling::quick)
    std::erase_if(sizes, [](const auto& s) { return s.first > 20000 || s.second > 100; });
  return sizes;
}

/// One ask(10) of a baseline on K candidates (2K trajectories) with M posterior samples (the
/// published chain, burn-in 1000 and thinning 50, keeping M states) after 100 answers.
template <class Learner>
void select_scaling(benchmark::State& state) {
  const Eigen::Index k = state.range(0), m = state.range(1);
  const auto pool = dpb::pair_pool::halves(features(2 * k));
  using sampler = typename Learner::sampler_type;
  Learner learner(pool, 1, {}, {}, sampler(dpb::mcmc_schedule{m, 1000, 50}));
  const auto [qs, labels] = answers(pool, 100);
  learner.tell(qs, labels);
  if (learner.posterior().w.cols() != m) return state.SkipWithError("the posterior does not hold M samples");
  for (auto _ : state) benchmark::DoNotOptimize(learner.ask(10));
  state.SetItemsProcessed(state.iterations() * k);
}

/// K·M evaluations of what volume removal (0) or mutual information (1) needs per margin, or
/// of glibc's exp (2).
void exp_floor(benchmark::State& state) {
  dpb_bench::exp_floor(state, state.range(0) * state.range(1), dpb_bench::exp_work(state.range(2)));
}

/// Max Regret's rewards w_mᵀΦ(ξ) for its 2K trajectories and M samples: 2K·M·d multiply–adds.
void regret_floor(benchmark::State& state) {
  dpb_bench::muladd_floor(state, 2 * state.range(0) * state.range(1) * d, dpb_bench::floor_isa(state.range(2)));
}

void register_benchmarks() {
  const auto selection = [](benchmark::internal::Benchmark* b) {
    b->Arg(10)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);
  };
  selection(benchmark::RegisterBenchmark("select<dpb::greedy_learner>", select<dpb::greedy_learner>));
  selection(benchmark::RegisterBenchmark("select<dpb::medoid_learner>", select<dpb::medoid_learner>));
  selection(benchmark::RegisterBenchmark("select<dpb::dpp_learner>", select<dpb::dpp_learner>));
  selection(benchmark::RegisterBenchmark("select<dpb::information_learner>", select<dpb::information_learner>));
  selection(benchmark::RegisterBenchmark("select<dpb::max_regret_learner>", select<dpb::max_regret_learner>));
  selection(benchmark::RegisterBenchmark("select<dpb::random_learner>", select<dpb::random_learner>));
  benchmark::RegisterBenchmark("information_kernel", information_kernel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
  // The floors of the selections at K = 20,000, M = 100 (see register_scaling).
  for (const std::int64_t work : {0, 1})
    benchmark::RegisterBenchmark("exp_floor", exp_floor)->Args({20000, 100, work})->Unit(benchmark::kMillisecond);
  for (const std::int64_t isa : {0, 1})
    benchmark::RegisterBenchmark("regret_floor", regret_floor)->Args({20000, 100, isa})->Unit(benchmark::kMillisecond);
  const auto update = [](benchmark::internal::Benchmark* b) {
    b->Arg(10)->Arg(100)->Arg(390)->Arg(400)->Unit(benchmark::kMillisecond);
  };
  update(benchmark::RegisterBenchmark("posterior_update<dpb::adaptive_metropolis, dpb::clipped_exponential_likelihood>",
                                      posterior_update<dpb::adaptive_metropolis, dpb::clipped_exponential_likelihood>));
  update(benchmark::RegisterBenchmark("posterior_update<dpb::random_walk_metropolis, dpb::logistic_likelihood>",
                                      posterior_update<dpb::random_walk_metropolis, dpb::logistic_likelihood>));
}

template <class Learner>
void register_select_scaling(const char* name) {
  for (const auto& [k, m] : scaling_sizes())
    benchmark::RegisterBenchmark(name, select_scaling<Learner>)->Args({k, m})->Unit(benchmark::kMillisecond);
}

void register_scaling() {
  register_select_scaling<dpb::greedy_learner>("select_scaling<dpb::greedy_learner>");
  register_select_scaling<dpb::medoid_learner>("select_scaling<dpb::medoid_learner>");
  register_select_scaling<dpb::dpp_learner>("select_scaling<dpb::dpp_learner>");
  register_select_scaling<dpb::information_learner>("select_scaling<dpb::information_learner>");
  register_select_scaling<dpb::max_regret_learner>("select_scaling<dpb::max_regret_learner>");
  register_select_scaling<dpb::random_learner>("select_scaling<dpb::random_learner>");
  for (const auto& [k, m] : scaling_sizes()) {
    for (const std::int64_t work : {0, 1, 2})
      benchmark::RegisterBenchmark("exp_floor", exp_floor)->Args({k, m, work})->Unit(benchmark::kMillisecond);
    for (const std::int64_t isa : {0, 1})
      benchmark::RegisterBenchmark("regret_floor", regret_floor)->Args({k, m, isa})->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  scaling_mode = dpb_bench::take_scaling(argc, argv);
  (scaling_mode != dpb_bench::scaling::off ? register_scaling : register_benchmarks)();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
