// tell latency: one batch of b = 10 answers at round t (V_t updated ten times, eq. (5) solved
// once, warm-started, over the newest 917 answers and the Taylor model of the older ones). Each iteration restores the learner at round t first, so every batch is
// timed at the same t; `restore` times that copy alone. With --dpb_export=DIR it instead writes
// each problem (history, V, θ̂, the batch) and dpb's θ̂ after the batch for bench/reference.
// `design_statistics` times what dpb::design_radius adds to each ask at round t.
#include "npy.hpp"

#include <dpb/dpb.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr Eigen::Index d = 4;

template <class Discount>
using fixed_bandit = dpb::preference_bandit<dpb::logistic_link, Discount, dpb::theorem1_radius, dpb::fixed_pool>;

/// A learner at round t and the next batch of ten answers.
template <class Discount>
struct problem {
  fixed_bandit<Discount> learner;
  std::vector<dpb::query> batch;
  std::vector<int> labels;
};

/// Random queries X = 0.5·N(0, I) answered under a fixed θ* with the logistic model; the pool
/// is small because tell never reads it.
template <class Discount>
problem<Discount> at_round(Discount discount, Eigen::Index t) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> coin;
  Eigen::MatrixXd source(d, 4000);
  for (auto& e : source.reshaped()) e = 0.5 * normal(rng);
  problem<Discount> p{fixed_bandit<Discount>(dpb::fixed_pool(source.leftCols(16)), discount), {}, {}};
  const Eigen::Vector4d theta = Eigen::Vector4d(1, -1, 0.5, 0.2).normalized();
  auto draw = [&] {
    p.batch.assign(10, dpb::query{});
    p.labels.clear();
    for (auto& q : p.batch) {
      q.x = source.col(std::uniform_int_distribution<Eigen::Index>(0, source.cols() - 1)(rng));
      p.labels.push_back(coin(rng) < dpb::logistic_link::mean(q.x.dot(theta)) ? 1 : 0);
    }
  };
  for (Eigen::Index s = 0; s < t; s += 10) {
    draw();
    p.learner.tell(p.batch, p.labels);
  }
  draw();
  return p;
}

template <class Discount>
void tell(benchmark::State& state, Discount discount) {
  const auto p = at_round(discount, state.range(0));
  auto learner = p.learner;
  for (auto _ : state) {
    learner = p.learner;
    learner.tell(p.batch, p.labels);
    benchmark::DoNotOptimize(learner.theta_hat().data());
  }
  state.SetItemsProcessed(state.iterations() * Eigen::Index(p.batch.size()));
  state.counters["history"] = double(p.learner.history().size());
}

template <class Discount>
void restore(benchmark::State& state, Discount discount) {
  const auto p = at_round(discount, state.range(0));
  auto learner = p.learner;
  for (auto _ : state) {
    learner = p.learner;
    benchmark::DoNotOptimize(learner.theta_hat().data());
  }
}

/// What a `design_aware_radius` (dpb::design_radius) adds to each ask: the design statistics of
/// the answers kept at round t.
template <class Discount>
void statistics(benchmark::State& state, Discount discount) {
  const auto p = at_round(discount, state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(p.learner.design_statistics());
  state.counters["history"] = double(p.learner.history().size());
}

const std::vector<std::int64_t> geometric_rounds = {390, 1000, 3000, 10000, 100000};
const std::vector<std::int64_t> undiscounted_rounds = {390, 1000, 10000};

/// Writes the problem at round t and dpb's answer under dir/tell_<name>_t<t>/.
template <class Discount>
void export_problem(const std::filesystem::path& dir, const std::string& name, Discount discount, double gamma,
                    Eigen::Index t) {
  const auto p = at_round(discount, t);
  auto after = p.learner;
  after.tell(p.batch, p.labels);
  const auto out = dir / ("tell_" + name + "_t" + std::to_string(t));
  std::filesystem::create_directories(out);
  const auto& h = p.learner.history();
  dpb_bench::save_npy(out / "X.npy", h.queries());
  dpb_bench::save_npy(out / "R.npy", h.labels());
  dpb_bench::save_npy(out / "V.npy", p.learner.design());
  dpb_bench::save_npy(out / "theta.npy", p.learner.theta_hat());
  Eigen::MatrixXd batch(d, Eigen::Index(p.batch.size()));
  Eigen::VectorXd labels(batch.cols());
  for (Eigen::Index i = 0; i < batch.cols(); ++i) {
    batch.col(i) = p.batch[std::size_t(i)].x;
    labels(i) = p.labels[std::size_t(i)];
  }
  dpb_bench::save_npy(out / "batch_X.npy", batch);
  dpb_bench::save_npy(out / "batch_R.npy", labels);
  dpb_bench::save_npy(out / "gamma.npy", gamma);
  dpb_bench::save_npy(out / "lambda.npy", p.learner.options().lambda);
  dpb_bench::save_npy(out / "S.npy", p.learner.options().S);
  dpb_bench::save_npy(out / "horizon.npy", double(p.learner.discount().horizon()));
  // The answers eq. (5) sums one by one and the Taylor model of the older ones (zero when none).
  const double window = double(p.learner.exact_answers());
  const auto& model = p.learner.aged_answers();
  dpb_bench::save_npy(out / "exact_answers.npy", window);
  dpb_bench::save_npy(out / "modelled.npy", std::max(0.0, double(h.size()) - window));
  dpb_bench::save_npy(out / "model_b.npy", model.empty() ? Eigen::VectorXd::Zero(d).eval() : model.b);
  dpb_bench::save_npy(out / "model_Q.npy", model.empty() ? Eigen::MatrixXd::Zero(d, d).eval() : model.Q);
  dpb_bench::save_npy(out / "model_scale.npy", model.empty() ? 0.0 : model.scale);
  dpb_bench::save_npy(out / "theta_after.npy", after.theta_hat());
  dpb_bench::save_npy(out / "multiplier_after.npy", after.multiplier());
  dpb_bench::save_npy(out / "V_after.npy", after.design());
  std::cout << "wrote " << out.string() << "\n";
}

void export_problems(const std::filesystem::path& dir) {
  for (const auto t : geometric_rounds) export_problem(dir, "geometric", dpb::geometric_discount{0.99}, 0.99, t);
  for (const auto t : undiscounted_rounds) export_problem(dir, "undiscounted", dpb::no_discount{}, 1.0, t);
}

void register_benchmarks() {
  for (const auto t : geometric_rounds) {
    benchmark::RegisterBenchmark("tell_geometric", tell<dpb::geometric_discount>, dpb::geometric_discount{0.99})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("restore_geometric", restore<dpb::geometric_discount>, dpb::geometric_discount{0.99})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("design_statistics_geometric", statistics<dpb::geometric_discount>,
                                 dpb::geometric_discount{0.99})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
  }
  for (const auto t : undiscounted_rounds) {
    benchmark::RegisterBenchmark("tell_undiscounted", tell<dpb::no_discount>, dpb::no_discount{})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("restore_undiscounted", restore<dpb::no_discount>, dpb::no_discount{})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("design_statistics_undiscounted", statistics<dpb::no_discount>, dpb::no_discount{})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return dpb_bench::export_or_benchmark(argc, argv, export_problems, register_benchmarks);
}
