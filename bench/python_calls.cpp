// The C++ side of bench/python_overhead.py: the paper's DPB on Driver's 40,000 trajectories
// (K = 20,000), told 390 answers of a noiseless person, then timed: `ask(10)` repeatedly, and
// `tell` of one batch of 10 at a time from t = 390 on. The Python script makes exactly the same
// calls through the module, so the difference per call is the binding's cost.
//
//   bench_python_calls <ask calls> <tell calls>   → one JSON line: seconds per call

#include <dpb/baselines/paper_dpb.hpp>
#include <dpb/env/driver.hpp>
#include <dpb/env/trajectory_store.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

std::vector<int> labels(const std::vector<dpb::query>& queries, const Eigen::Vector4d& theta) {
  std::vector<int> out;
  for (const auto& q : queries) out.push_back(q.x.dot(theta) > 0.0 ? 1 : 0);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int ask_calls = argc > 1 ? std::atoi(argv[1]) : 2000;
  const int tell_calls = argc > 2 ? std::atoi(argv[2]) : 50;
  const Eigen::MatrixXd phi = dpb::env::generate_trajectory_features(dpb::env::driver{}, 40000, 1, 0, false);
  dpb::paper_dpb bandit = dpb::make_paper_dpb(dpb::pair_pool::halves(phi));
  const Eigen::Vector4d theta(0.5, -0.5, 0.5, 0.5);
  for (int k = 0; k < 39; ++k) {
    const auto q = bandit.ask(10);
    bandit.tell(q, labels(q, theta));
  }
  using clock = std::chrono::steady_clock;
  std::size_t sink = 0;
  auto start = clock::now();
  for (int i = 0; i < ask_calls; ++i) sink += std::size_t(bandit.ask(10).front().index);
  const double ask = std::chrono::duration<double>(clock::now() - start).count() / ask_calls;

  const auto batch = bandit.ask(10);
  const std::vector<int> answer = labels(batch, theta);
  start = clock::now();
  for (int i = 0; i < tell_calls; ++i) bandit.tell(batch, answer);
  const double tell = std::chrono::duration<double>(clock::now() - start).count() / tell_calls;
  std::printf("{\"ask\": %.9g, \"tell\": %.9g, \"round\": %zu, \"sink\": %zu}\n", ask, tell, bandit.round(), sink);
}
