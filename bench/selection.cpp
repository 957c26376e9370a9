// ask(b) throughput: candidates scored by eq. (4) per second, for K candidates of dimension d,
// next to the memory-read floor (streaming the same d×K matrix once). With --dpb_export=DIR it
// instead writes each problem (candidates, θ̂, V, α, b) and dpb's top-b for bench/reference.
//
// With --dpb_scaling the sizes of `bench/compare --scaling` instead (K = 10³ … 10⁷ at d = 4 and
// d = 2 … 128 at K = 20,000; exported the same way with --dpb_export; --dpb_scaling=quick: only
// K ≤ 10⁵ and d ≤ 16): `ask_scaling/K/d`, the memory floor `stream_scaling/K/d` over the same
// learner's candidates, and the arithmetic floor `muladd_floor/K/d/isa`, the multiply–adds eq. (4)
// needs for K candidates in a register-resident loop (isa 0: the build's own vectors, 1: AVX2). --dpb_rss=K,d prints the peak resident set of
// a forked copy of the program that builds that one learner and asks once, and of one that
// builds nothing, for the driver's memory table.
#include "floors.hpp"
#include "npy.hpp"

#include <dpb/dpb.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <utility>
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

/// Writes a learner's problem (candidates, θ̂, V, α, b) and its top-b under dir/ask_K<K>_d<d>_b<b>/.
void write_problem(const std::filesystem::path& dir, fixed_bandit& bandit, Eigen::Index b) {
  const Eigen::Index k = bandit.pool().size(), d = bandit.dim();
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

/// Writes every problem and dpb's answer to it.
void export_problems(const std::filesystem::path& dir) {
  for (const auto& p : problems) {
    auto bandit = trained(p[1], p[0]);
    write_problem(dir, bandit, p[2]);
  }
}


/// The scaling sizes (K, d): K at d = 4, then d at K = 20,000; b = 10 throughout. With
/// --dpb_scaling=quick only K ≤ 10⁵ and d ≤ 16.
dpb_bench::scaling scaling_mode = dpb_bench::scaling::off;
std::vector<std::pair<Eigen::Index, Eigen::Index>> scaling_sizes() {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> sizes;
  for (const Eigen::Index k : {1000, 10000, 100000, 1000000, 10000000}) sizes.emplace_back(k, 4);
  for (const Eigen::Index d : {2, 4, 8, 16, 32, 64, 128}) sizes.emplace_back(20000, d);
  if (scaling_mode == dpb_bench::scaling::quick)
    std::erase_if(sizes, [](const auto& s) { return s.first > 100000 || s.second > 16; });
  return sizes;
}
constexpr Eigen::Index scaling_b = 10;

/// The trained learner of the last (K, d) asked for. The scaling benchmarks of one size share it
/// (and Google Benchmark calls each several times), so each size is built once and only one
/// learner (at K = 10⁷, d = 4: 320 MB of candidates) is alive at a time.
fixed_bandit& shared_trained(Eigen::Index d, Eigen::Index k) {
  static std::optional<fixed_bandit> cached;
  static std::pair<Eigen::Index, Eigen::Index> size{0, 0};
  if (!cached || size != std::pair{d, k}) {
    cached.reset();
    cached.emplace(trained(d, k));
    size = {d, k};
  }
  return *cached;
}

void ask_scaling(benchmark::State& state) {
  const Eigen::Index k = state.range(0), d = state.range(1);
  auto& bandit = shared_trained(d, k);
  for (auto _ : state) benchmark::DoNotOptimize(bandit.ask(scaling_b));
  state.SetItemsProcessed(state.iterations() * k);
}

/// The memory floor at a scaling size: one pass over the shared learner's own candidates.
void stream_scaling(benchmark::State& state) {
  const Eigen::Index k = state.range(0), d = state.range(1);
  const Eigen::MatrixXd& x = shared_trained(d, k).pool().candidates();
  for (auto _ : state) benchmark::DoNotOptimize(x.sum());
  state.SetItemsProcessed(state.iterations() * k);
  state.SetBytesProcessed(state.iterations() * k * d * Eigen::Index(sizeof(double)));
}

/// The multiply–adds eq. (4) needs per candidate: d(d − 1)/2 for the off-diagonal part of the
/// forward substitution L⁻¹x, d for its diagonal (multiplies by 1/L_ii), d for ‖L⁻¹x‖² and d for
/// xᵀθ̂, so d(d + 5)/2 in all (a lone multiply counted as one).
constexpr std::int64_t eq4_muladds(std::int64_t d) { return d * (d + 5) / 2; }

/// The arithmetic floor at a scaling size: K·d(d + 5)/2 multiply–adds at the machine's
/// throughput in the build's own vectors (state.range(2) = 0) or AVX2 ones (1).
void muladd_floor(benchmark::State& state) {
  const std::int64_t k = state.range(0), d = state.range(1);
  dpb_bench::muladd_floor(state, k * eq4_muladds(d), dpb_bench::floor_isa(state.range(2)));
}

/// The problems' own benchmarks: ask, the memory floor and the arithmetic floor of each.
void register_benchmarks() {
  for (const auto& p : problems) {
    benchmark::RegisterBenchmark("ask", ask)->Args({p[0], p[1], p[2]})->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("stream", stream)->Args({p[0], p[1]})->Unit(benchmark::kMicrosecond);
    for (const std::int64_t isa : {0, 1})
      benchmark::RegisterBenchmark("muladd_floor", muladd_floor)->Args({p[0], p[1], isa})->Unit(benchmark::kMicrosecond);
  }
}

void export_scaling(const std::filesystem::path& dir) {
  for (const auto& [k, d] : scaling_sizes()) write_problem(dir, shared_trained(d, k), scaling_b);
}

void register_scaling() {
  for (const auto& [k, d] : scaling_sizes()) {
    const auto unit = k * d >= 4000000 ? benchmark::kMillisecond : benchmark::kMicrosecond;
    benchmark::RegisterBenchmark("ask_scaling", ask_scaling)->Args({k, d})->Unit(unit);
    benchmark::RegisterBenchmark("stream_scaling", stream_scaling)->Args({k, d})->Unit(unit);
    for (const std::int64_t isa : {0, 1})
      benchmark::RegisterBenchmark("muladd_floor", muladd_floor)->Args({k, d, isa})->Unit(unit);
  }
}

/// The driver's peak-resident-set measurement: "K,d" builds that learner and asks once in a
/// forked copy of this process, next to a copy that builds nothing.
int rss_mode(const std::string& what) {
  const auto comma = what.find(',');
  if (comma == std::string::npos) {
    std::cerr << "--dpb_rss=" << what << ": expected K,d\n";
    return 2;
  }
  const Eigen::Index k = std::stol(what.substr(0, comma)), d = std::stol(what.substr(comma + 1));
  return dpb_bench::report_peak_rss([&] {
    auto bandit = trained(d, k);
    benchmark::DoNotOptimize(bandit.ask(scaling_b));
  });
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto rss = dpb_bench::take_option(argc, argv, "--dpb_rss")) return rss_mode(*rss);
  scaling_mode = dpb_bench::take_scaling(argc, argv);
  const bool scaling = scaling_mode != dpb_bench::scaling::off;
  return dpb_bench::export_or_benchmark(argc, argv, scaling ? export_scaling : export_problems,
                                        scaling ? register_scaling : register_benchmarks);
}
