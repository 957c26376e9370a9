// Saves a learner mid-run in one process and continues it in another:
//   state_roundtrip save <learner> <state> <trace>   24 batches, save, then 5 more batches traced
//   state_roundtrip load <learner> <state> <trace>   a fresh learner, load, the same 5 batches traced
// The trace (every chosen index, score and θ̂, in hexadecimal floating point) of the two runs must
// be identical byte for byte (tests/io/state_roundtrip.cmake compares them).

#include "learners.hpp"

#include <dpb/io/learner_state.hpp>

#include <fstream>
#include <iostream>
#include <string>

namespace {

template <class Learner>
int run(const std::string& mode, const std::string& state, const std::string& trace) {
  Learner learner = dpb_test::make<Learner>(dpb_test::features(1), mode == "save" ? 11 : 12345);
  if (mode == "save") {
    for (int t = 0; t < 24; ++t) {
      const auto batch = learner.ask(5);
      learner.tell(batch, dpb_test::answers(batch));
    }
    std::ofstream out(state);
    dpb::save(learner, out);
  } else {
    std::ifstream in(state);
    dpb::load(learner, in);
  }
  std::ofstream out(trace);
  for (int t = 0; t < 5; ++t) {
    const auto batch = learner.ask(5);
    for (const auto& q : batch) out << q.index << ' ' << dpb::detail::hex_float(q.score) << '\n';
    learner.tell(batch, dpb_test::answers(batch));
    for (double v : learner.theta_hat()) out << dpb::detail::hex_float(v) << ' ';
    out << '\n';
  }
  return out ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: state_roundtrip save|load <learner> <state> <trace>\n";
    return 2;
  }
  const std::string mode = argv[1], name = argv[2];
  if (name == "dpb") return run<dpb::discounted_bandit>(mode, argv[3], argv[4]);
  if (name == "greedy") return run<dpb::greedy_learner>(mode, argv[3], argv[4]);
  if (name == "medoid") return run<dpb::medoid_learner>(mode, argv[3], argv[4]);
  if (name == "dpp") return run<dpb::dpp_learner>(mode, argv[3], argv[4]);
  if (name == "information") return run<dpb::information_learner>(mode, argv[3], argv[4]);
  if (name == "max_regret") return run<dpb::max_regret_learner>(mode, argv[3], argv[4]);
  if (name == "random") return run<dpb::random_learner>(mode, argv[3], argv[4]);
  std::cerr << "unknown learner " << name << '\n';
  return 2;
}
