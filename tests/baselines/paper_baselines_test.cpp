#include <dpb/baselines/paper_baselines.hpp>
#include <dpb/core/pair_pool.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <string>
#include <vector>

// Each baseline must learn a static preference: cosine(θ̂, θ*) > 0.9 after 200 answers (20
// batches of 10) on at least 18 of the 20 seeds 1, …, 20.
//
// The problem, per seed s: N = 2000 trajectories with features Φ ~ N(0, I₄) i.i.d., paired as the
// paper's pools are (trajectory i against i + N/2, so K = 1000 candidates X = Φ_i − Φ_{i+N/2} ~
// N(0, 2I)); θ* uniform on the unit sphere; the person answers label 1 with probability
// σ(Xᵀθ*) (the logistic model of eq. (3), ‖θ*‖ = 1). The learner's own seed is s too.

namespace {

struct outcome {
  std::vector<double> cosine;
  int passed = 0;
};

template <class Learner>
outcome learn(int seeds) {
  outcome out;
  for (int s = 1; s <= seeds; ++s) {
    std::mt19937_64 rng{std::uint64_t(s)};
    std::normal_distribution<double> normal;
    Eigen::MatrixXd phi(4, 2000);
    for (auto& v : phi.reshaped()) v = normal(rng);
    Eigen::Vector4d theta;
    for (auto& v : theta) v = normal(rng);
    theta.normalize();
    Learner learner(dpb::pair_pool::halves(phi), std::uint64_t(s));
    std::uniform_real_distribution<double> u;
    for (int round = 0; round < 20; ++round) {
      const auto batch = learner.ask(10);
      std::vector<int> labels;
      for (const auto& q : batch) labels.push_back(u(rng) < 1.0 / (1.0 + std::exp(-q.x.dot(theta))) ? 1 : 0);
      learner.tell(batch, labels);
    }
    const double c = learner.theta_hat().dot(theta);
    out.cosine.push_back(c);
    out.passed += c > 0.9;
  }
  return out;
}

template <class Learner>
void check_learns(const char* name) {
  const outcome r = learn<Learner>(20);
  std::string all;
  for (double c : r.cosine) all += std::to_string(c) + " ";
  INFO(name << ": cosines after 200 answers: " << all);
  CAPTURE(r.passed);
  CHECK(r.passed >= 18);
}

}  // namespace

TEST_CASE("Greedy learns a static preference", "[baselines][learning][long]") { check_learns<dpb::greedy_learner>("greedy"); }
TEST_CASE("Medoid learns a static preference", "[baselines][learning][long]") { check_learns<dpb::medoid_learner>("medoid"); }
TEST_CASE("DPP learns a static preference", "[baselines][learning][long]") { check_learns<dpb::dpp_learner>("dpp"); }
TEST_CASE("Information learns a static preference", "[baselines][learning][long]") {
  check_learns<dpb::information_learner>("information");
}
TEST_CASE("Max Regret learns a static preference", "[baselines][learning][long]") {
  check_learns<dpb::max_regret_learner>("max regret");
}
TEST_CASE("Random learns a static preference", "[baselines][learning][long]") { check_learns<dpb::random_learner>("random"); }
