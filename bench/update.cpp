// tell latency: one batch of b = 10 answers at round t (V_t updated ten times, eq. (5) solved
// once, warm-started, over the newest 917 answers and the Taylor model of the older ones). Each iteration restores the learner at round t first, so every batch is
// timed at the same t; `restore` times that copy alone. With --dpb_export=DIR it instead writes
// each problem (history, V, θ̂, the batch) and dpb's θ̂ after the batch for bench/reference.
// `design_statistics` times what dpb::design_radius adds to each ask at round t.
//
// With --dpb_scaling the rounds of `bench/compare --scaling` instead, t = 10 … 10⁶ for each
// discount (`tell_scaling_<discount>/t`, `restore_scaling_<discount>/t`; exported the same way
// with --dpb_export; --dpb_scaling=quick: only t ≤ 10⁴): one learner per discount grown through
// the rounds in turn, for at most --dpb_build_budget=SECONDS (30) each, since without discount a
// tell costs O(t) and so does growing the learner; a round not reached within it is reported as
// skipped. --dpb_rss=D,t (D = geometric or undiscounted) prints the peak resident set of a forked
// copy of the program that builds that one learner and tells once, and of one that builds
// nothing, for the driver's memory table.
#include "npy.hpp"

#include <dpb/dpb.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <limits>
#include <optional>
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

/// A learner grown batch by batch: random queries X = 0.5·N(0, I) answered under a fixed θ* with
/// the logistic model, ten per `tell`; the pool is small because tell never reads it. Growing one
/// learner through increasing rounds gives at each the same learner and next batch as building
/// it from scratch, so the scaling sizes of a discount are built once.
template <class Discount>
class growing_problem {
 public:
  explicit growing_problem(Discount discount) : rng_(7), source_(d, 4000) {
    std::normal_distribution<double> normal;
    for (auto& e : source_.reshaped()) e = 0.5 * normal(rng_);
    learner_.emplace(dpb::fixed_pool(source_.leftCols(16)), discount);
  }

  /// Tells batches until round t (the batches of rounds 0, 10, …, below t), or until the time
  /// spent growing this learner reaches `budget` seconds; returns whether round t was reached.
  bool advance(Eigen::Index t, double budget = std::numeric_limits<double>::infinity()) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<dpb::query> batch;
    std::vector<int> labels;
    while (round_ < t) {
      if (spent_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= budget) break;
      draw(rng_, batch, labels);
      learner_->tell(batch, labels);
      round_ += 10;
    }
    spent_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return round_ >= t;
  }

  /// The learner at the current round and the next batch of ten answers.
  problem<Discount> current() const {
    problem<Discount> p{*learner_, {}, {}};
    auto rng = rng_;
    draw(rng, p.batch, p.labels);
    return p;
  }

  Eigen::Index round() const noexcept { return round_; }
  const fixed_bandit<Discount>& learner() const noexcept { return *learner_; }
  /// Seconds spent in `advance` so far.
  double seconds() const noexcept { return spent_; }

 private:
  void draw(std::mt19937_64& rng, std::vector<dpb::query>& batch, std::vector<int>& labels) const {
    const Eigen::Vector4d theta = Eigen::Vector4d(1, -1, 0.5, 0.2).normalized();
    std::uniform_real_distribution<double> coin;
    batch.assign(10, dpb::query{});
    labels.clear();
    for (auto& q : batch) {
      q.x = source_.col(std::uniform_int_distribution<Eigen::Index>(0, source_.cols() - 1)(rng));
      labels.push_back(coin(rng) < dpb::logistic_link::mean(q.x.dot(theta)) ? 1 : 0);
    }
  }

  std::mt19937_64 rng_;
  Eigen::MatrixXd source_;
  std::optional<fixed_bandit<Discount>> learner_;
  Eigen::Index round_ = 0;
  double spent_ = 0.0;
};

/// The learner at round t and the next batch (see `growing_problem`).
template <class Discount>
problem<Discount> at_round(Discount discount, Eigen::Index t) {
  growing_problem<Discount> g(discount);
  g.advance(t);
  return g.current();
}

/// Times one batch at the problem's round, restoring the learner first.
template <class Discount>
void time_tell(benchmark::State& state, const problem<Discount>& p) {
  auto learner = p.learner;
  for (auto _ : state) {
    learner = p.learner;
    learner.tell(p.batch, p.labels);
    benchmark::DoNotOptimize(learner.theta_hat().data());
  }
  state.SetItemsProcessed(state.iterations() * Eigen::Index(p.batch.size()));
  state.counters["history"] = double(p.learner.history().size());
}

/// Times the restoring copy alone.
template <class Discount>
void time_restore(benchmark::State& state, const problem<Discount>& p) {
  auto learner = p.learner;
  for (auto _ : state) {
    learner = p.learner;
    benchmark::DoNotOptimize(learner.theta_hat().data());
  }
}

template <class Discount>
void tell(benchmark::State& state, Discount discount) {
  time_tell(state, at_round(discount, state.range(0)));
}

template <class Discount>
void restore(benchmark::State& state, Discount discount) {
  time_restore(state, at_round(discount, state.range(0)));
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

/// Writes the problem p at round t and dpb's answer under dir/tell_<name>_t<t>/.
template <class Discount>
void write_problem(const std::filesystem::path& dir, const std::string& name, const problem<Discount>& p,
                   double gamma, Eigen::Index t) {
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

template <class Discount>
void export_problem(const std::filesystem::path& dir, const std::string& name, Discount discount, double gamma,
                    Eigen::Index t) {
  write_problem(dir, name, at_round(discount, t), gamma, t);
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

/// The rounds of the scaling run, for each discount (with --dpb_scaling=quick only t ≤ 10⁴).
dpb_bench::scaling scaling_mode = dpb_bench::scaling::off;
std::vector<std::int64_t> scaling_rounds() {
  if (scaling_mode == dpb_bench::scaling::quick) return {10, 100, 1000, 10000};
  return {10, 100, 1000, 10000, 100000, 1000000};
}

/// Seconds a discount's learner may spend growing through the scaling rounds (--dpb_build_budget).
double build_budget = 30.0;

/// The learner of a discount grown through the scaling rounds, shared by the scaling benchmarks
/// and the export: rounds asked for in increasing order grow one learner (a smaller round starts
/// it again), within `build_budget` seconds in all.
template <class Discount>
struct scaling_learner {
  std::optional<growing_problem<Discount>> grower;
  std::optional<problem<Discount>> at;  // the problem at grower->round()

  /// The problem at round t, or nothing if growing to it ran out of the budget.
  const problem<Discount>* at_round(Discount discount, Eigen::Index t) {
    if (!grower || grower->round() > t) {
      grower.emplace(discount);
      at.reset();
    }
    if (!at || grower->round() != t) {
      at.reset();
      if (!grower->advance(t, build_budget)) return nullptr;
      at.emplace(grower->current());
    }
    return &*at;
  }
};

template <class Discount>
scaling_learner<Discount>& scaling(Discount) {
  static scaling_learner<Discount> learner;
  return learner;
}

template <class Discount>
void tell_scaling(benchmark::State& state, Discount discount) {
  if (const auto* p = scaling(discount).at_round(discount, state.range(0)))
    time_tell(state, *p);
  else
    state.SkipWithError("round not reached within the build budget");
}

template <class Discount>
void restore_scaling(benchmark::State& state, Discount discount) {
  if (const auto* p = scaling(discount).at_round(discount, state.range(0)))
    time_restore(state, *p);
  else
    state.SkipWithError("round not reached within the build budget");
}

template <class Discount>
void export_scaling_rounds(const std::filesystem::path& dir, const std::string& name, Discount discount,
                           double gamma) {
  for (const auto t : scaling_rounds()) {
    auto& learner = scaling(discount);
    if (const auto* p = learner.at_round(discount, t)) {
      write_problem(dir, name, *p, gamma, t);
      continue;
    }
    std::cout << "skipped tell_" << name << "_t" << t << ": growing the learner reached t = "
              << learner.grower->round() << " in the build budget of " << build_budget << " s\n";
    return;
  }
}

void export_scaling(const std::filesystem::path& dir) {
  export_scaling_rounds(dir, "geometric", dpb::geometric_discount{0.99}, 0.99);
  export_scaling_rounds(dir, "undiscounted", dpb::no_discount{}, 1.0);
}

/// The driver's peak-resident-set measurement: "geometric,t" or "undiscounted,t" grows that
/// learner to round t and tells one more batch in a forked copy of this process (which prints
/// the number of answers the learner keeps), next to a copy that builds nothing.
int rss_mode(const std::string& what) {
  const auto comma = what.find(',');
  const std::string name = what.substr(0, comma);
  if (comma == std::string::npos || (name != "geometric" && name != "undiscounted")) {
    std::cerr << "--dpb_rss=" << what << ": expected geometric,t or undiscounted,t\n";
    return 2;
  }
  const Eigen::Index t = std::stol(what.substr(comma + 1));
  const auto grow = [t](auto discount) {
    growing_problem<decltype(discount)> g(discount);
    g.advance(t + 10);
    std::cout << "answers_kept " << g.learner().history().size() << "\n";
  };
  if (name == "geometric") return dpb_bench::report_peak_rss([&] { grow(dpb::geometric_discount{0.99}); });
  return dpb_bench::report_peak_rss([&] { grow(dpb::no_discount{}); });
}

void register_scaling() {
  for (const auto t : scaling_rounds()) {
    benchmark::RegisterBenchmark("tell_scaling_geometric", tell_scaling<dpb::geometric_discount>,
                                 dpb::geometric_discount{0.99})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("restore_scaling_geometric", restore_scaling<dpb::geometric_discount>,
                                 dpb::geometric_discount{0.99})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
  }
  for (const auto t : scaling_rounds()) {
    benchmark::RegisterBenchmark("tell_scaling_undiscounted", tell_scaling<dpb::no_discount>, dpb::no_discount{})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("restore_scaling_undiscounted", restore_scaling<dpb::no_discount>,
                                 dpb::no_discount{})
        ->Arg(t)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto rss = dpb_bench::take_option(argc, argv, "--dpb_rss")) return rss_mode(*rss);
  scaling_mode = dpb_bench::take_scaling(argc, argv);
  const bool scaling = scaling_mode != dpb_bench::scaling::off;
  if (const auto budget = dpb_bench::take_option(argc, argv, "--dpb_build_budget")) build_budget = std::stod(*budget);
  return dpb_bench::export_or_benchmark(argc, argv, scaling ? export_scaling : export_problems,
                                        scaling ? register_scaling : register_benchmarks);
}
