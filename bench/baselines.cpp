// The baselines' costs at the paper's scale: one batch selection (ask(10)) per baseline on
// K = 20,000 candidates (N = 40,000 trajectories) with M = 100 posterior samples after 10, 100 and
// 400 answers, and one posterior update (a 6000-step chain: burn-in 1000, 100 samples thinned
// by 50) per sampler/likelihood pair.
#include <dpb/baselines.hpp>
#include <dpb/baselines/detail/information_kernel.hpp>
#include <dpb/baselines/detail/likelihood_kernel.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

constexpr Eigen::Index d = 4;
constexpr Eigen::Index trajectories = 40000;  // K = 20,000 pairs

Eigen::MatrixXd features() {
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
  state.SetLabel(dispatched && dpb::detail::information_uses_avx2() ? "avx2 twin" : "build's own");
  state.SetItemsProcessed(state.iterations() * x.cols() * w.cols());
}

}  // namespace

#define DPB_SELECT(learner) \
  BENCHMARK_TEMPLATE(select, learner)->Arg(10)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond)
DPB_SELECT(dpb::greedy_learner);
DPB_SELECT(dpb::medoid_learner);
DPB_SELECT(dpb::dpp_learner);
DPB_SELECT(dpb::information_learner);
DPB_SELECT(dpb::max_regret_learner);
DPB_SELECT(dpb::random_learner);
BENCHMARK(information_kernel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_TEMPLATE(posterior_update, dpb::adaptive_metropolis, dpb::clipped_exponential_likelihood)
    ->Arg(10)->Arg(100)->Arg(390)->Arg(400)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(posterior_update, dpb::random_walk_metropolis, dpb::logistic_likelihood)
    ->Arg(10)->Arg(100)->Arg(390)->Arg(400)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
