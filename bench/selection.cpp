// ask(b) throughput: candidates scored by eq. (4) per second, for K candidates of dimension d,
// next to the memory-read floor (streaming the same d×K matrix once). With --dpb_export=DIR it
// instead writes each problem (candidates, θ̂, V, α, b) and dpb's top-b for bench/reference.
#include "npy.hpp"

#include <dpb/dpb.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <iostream>
#include <random>
#include <string>
#include <vector>

namespace {

using fixed_bandit =
    dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::theorem1_radius, dpb::fixed_pool>;

/// The problems the comparison uses: (K, d, b).
const std::vector<std::vector<std::int64_t>> problems = {
    {20000, 4, 10}, {2000000, 4, 10}, {20000, 16, 10}, {20000, 64, 10}};

/// K random candidates (N(0, I/d) entries), so ‖X‖ ≈ 1 whatever d.
Eigen::MatrixXd candidates(Eigen::Index d, Eigen::Index k) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd x(d, k);
  for (auto& e : x.reshaped()) e = normal(rng) / std::sqrt(double(d));
  return x;
}

/// A learner over those candidates that has already seen 100 answers (ten batches of its own
/// top-10, logistic answers under a fixed θ*), so V and θ̂ are generic.
fixed_bandit trained(Eigen::Index d, Eigen::Index k) {
  std::mt19937_64 rng(43);
  fixed_bandit bandit(dpb::fixed_pool(candidates(d, k)), dpb::geometric_discount{0.99});
  const Eigen::VectorXd theta = Eigen::VectorXd::Ones(d).normalized();
  std::uniform_real_distribution<double> coin;
  for (int t = 0; t < 100; t += 10) {
    const auto qs = bandit.ask(10);
    std::vector<int> labels;
    for (const auto& q : qs) labels.push_back(coin(rng) < dpb::logistic_link::mean(q.x.dot(theta)));
    bandit.tell(qs, labels);
  }
  return bandit;
}

void ask(benchmark::State& state) {
  const Eigen::Index k = state.range(0), d = state.range(1), b = state.range(2);
  auto bandit = trained(d, k);
  for (auto _ : state) benchmark::DoNotOptimize(bandit.ask(b));
  state.SetItemsProcessed(state.iterations() * k);
  state.counters["ns_per_candidate"] =
      benchmark::Counter(double(k), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// The memory-read floor: stream a d×K matrix once (a sum over every entry).
void stream(benchmark::State& state) {
  const Eigen::Index k = state.range(0), d = state.range(1);
  const Eigen::MatrixXd x = candidates(d, k);
  for (auto _ : state) benchmark::DoNotOptimize(x.sum());
  state.SetItemsProcessed(state.iterations() * k);
  state.SetBytesProcessed(state.iterations() * k * d * Eigen::Index(sizeof(double)));
}

/// Writes every problem and dpb's answer to it under dir/ask_K<K>_d<d>_b<b>/.
void export_problems(const std::filesystem::path& dir) {
  for (const auto& p : problems) {
    const Eigen::Index k = p[0], d = p[1], b = p[2];
    auto bandit = trained(d, k);
    const auto top = bandit.ask(b);
    const auto out = dir / ("ask_K" + std::to_string(k) + "_d" + std::to_string(d) + "_b" + std::to_string(b));
    std::filesystem::create_directories(out);
    dpb_bench::save_npy(out / "X.npy", bandit.pool().candidates());
    dpb_bench::save_npy(out / "theta.npy", bandit.theta_hat());
    dpb_bench::save_npy(out / "V.npy", bandit.design());
    dpb_bench::save_npy(out / "alpha.npy", bandit.alpha());
    dpb_bench::save_npy(out / "b.npy", std::vector<std::int64_t>{b});
    std::vector<std::int64_t> index;
    Eigen::VectorXd score(b);
    for (const auto& q : top) {
      score(Eigen::Index(index.size())) = q.score;
      index.push_back(q.index);
    }
    dpb_bench::save_npy(out / "index.npy", index);
    dpb_bench::save_npy(out / "score.npy", score);
    std::cout << "wrote " << out.string() << "\n";
  }
}

void register_benchmarks() {
  for (const auto& p : problems) {
    benchmark::RegisterBenchmark("ask", ask)->Args({p[0], p[1], p[2]})->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("stream", stream)->Args({p[0], p[1]})->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return dpb_bench::export_or_benchmark(argc, argv, export_problems, register_benchmarks);
}
