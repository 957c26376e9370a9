// The C++ side of tests/python/test_reference.py: runs learners of several compositions on one
// trajectory set and writes, as JSON on stdout, the set, every batch (indices and scores), the
// labels, θ̂ after each batch and each learner's saved state, and one run_experiment. The Python
// module, given the same set and labels, must reproduce all of it bit for bit (numbers are
// written with 17 significant digits, which read back as the same double).

#include <dpb/baselines/paper_baselines.hpp>
#include <dpb/baselines/paper_dpb.hpp>
#include <dpb/core/constant_radius.hpp>
#include <dpb/core/fixed_pool.hpp>
#include <dpb/core/no_discount.hpp>
#include <dpb/core/preference_bandit.hpp>
#include <dpb/core/probit_link.hpp>
#include <dpb/core/sliding_window.hpp>
#include <dpb/io/learner_state.hpp>
#include <dpb/sim/experiment.hpp>
#include <dpb/sim/random.hpp>
#include <dpb/sim/simulated_user.hpp>
#include <dpb/sim/smooth_scenario.hpp>

#include <Eigen/Core>

#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr Eigen::Index batch_size = 5;
constexpr int batches = 4;

void number(double v) { std::printf("%.17g", v); }

template <class V>
void numbers(const V& v) {
  std::printf("[");
  for (Eigen::Index i = 0; i < Eigen::Index(v.size()); ++i) {
    if (i) std::printf(", ");
    number(v[i]);
  }
  std::printf("]");
}

std::string hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out += digits[c >> 4];
    out += digits[c & 15];
  }
  return out;
}

/// One learner's run: `batches` batches of `batch_size`, labels from a simulated person under a
/// fixed θ*. `name` is the key the Python test builds the same learner from.
template <class L>
void run(const char* name, L learner, bool first) {
  const Eigen::Vector4d star(0.6, -0.5, 0.4, 0.3);
  dpb::sim::simulated_user<> user(11);
  std::printf("%s\n  \"%s\": {\"batches\": [", first ? "" : ",", name);
  for (int k = 0; k < batches; ++k) {
    const std::vector<dpb::query> queries = learner.ask(batch_size);
    std::vector<int> labels;
    std::vector<double> index, score, exploit, explore;
    for (const auto& q : queries) {
      labels.push_back(user.answer(q.x, star.normalized()));
      index.push_back(double(q.index));
      score.push_back(q.score);
      exploit.push_back(q.exploit);
      explore.push_back(q.explore);
    }
    learner.tell(queries, labels);
    std::printf("%s\n    {\"indices\": ", k ? "," : "");
    numbers(index);
    std::printf(", \"score\": ");
    numbers(score);
    std::printf(", \"exploit\": ");
    numbers(exploit);
    std::printf(", \"explore\": ");
    numbers(explore);
    std::printf(", \"labels\": [");
    for (std::size_t i = 0; i < labels.size(); ++i) std::printf("%s%d", i ? ", " : "", labels[i]);
    std::printf("], \"theta\": ");
    numbers(learner.theta_hat());
    if constexpr (requires { learner.alpha(); }) {
      std::printf(", \"alpha\": ");
      number(learner.alpha());
    }
    std::printf("}");
  }
  std::ostringstream state;
  dpb::save(learner, state);
  std::printf("],\n   \"state\": \"%s\"}", hex(state.str()).c_str());
}

}  // namespace

int main() {
  // Φ: 60 trajectories, d = 4, standard normal entries from a library-independent generator.
  std::mt19937_64 rng(2024);
  Eigen::MatrixXd phi(4, 60);
  for (Eigen::Index j = 0; j < phi.cols(); ++j)
    for (Eigen::Index i = 0; i < 4; ++i) phi(i, j) = 0.5 * dpb::sim::standard_normal(rng);
  const dpb::pair_pool pool = dpb::pair_pool::halves(phi);

  std::printf("{\"phi\": [");
  for (Eigen::Index j = 0; j < phi.cols(); ++j) {
    std::printf("%s", j ? ", " : "");
    numbers(Eigen::VectorXd(phi.col(j)));
  }
  std::printf("],\n \"learners\": {");

  run("paper_dpb", dpb::make_paper_dpb(pool), true);
  {
    dpb::paper_dpb_settings official;
    official.first_batch_seed = 77;
    official.normalise_theta = true;
    run("paper_dpb_official", dpb::make_paper_dpb(pool, official), false);
  }
  {
    using bandit = dpb::preference_bandit<dpb::probit_link, dpb::no_discount, dpb::constant_radius, dpb::fixed_pool>;
    run("probit_none_constant_fixed", bandit(dpb::fixed_pool(pool.candidates()), {}, dpb::constant_radius{0.8}), false);
  }
  {
    using bandit = dpb::preference_bandit<dpb::logistic_link, dpb::sliding_window, dpb::theorem1_radius, dpb::pair_pool>;
    run("logistic_window_theorem1", bandit(pool, dpb::sliding_window{7}, {}, dpb::bandit_options{.lambda = 0.5}), false);
  }
  {
    using bandit = dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::scaled<dpb::theorem1_radius>,
                                          dpb::pair_pool>;
    run("logistic_geometric_exact",
        bandit(pool, dpb::geometric_discount{0.9}, dpb::scaled<dpb::theorem1_radius>{{}, 0.25},
               dpb::bandit_options{.lambda = 2.0, .delta = 0.2, .S = 2.0, .exact_answers = 6}),
        false);
  }
  const dpb::mcmc_schedule schedule{20, 40, 3};
  run("Greedy", dpb::greedy_learner(pool, 5, {}, {}, dpb::adaptive_metropolis{schedule}), false);
  run("Medoid",
      dpb::medoid_learner(pool, 5, dpb::volume_removal{}, dpb::k_medoids{12}, dpb::adaptive_metropolis{schedule}), false);
  run("DPP", dpb::dpp_learner(pool, 5, dpb::volume_removal{}, dpb::greedy_k_dpp{12}, dpb::adaptive_metropolis{schedule}),
      false);
  run("Information", dpb::information_learner(pool, 5, {}, {}, dpb::random_walk_metropolis{schedule}), false);
  run("MaxRegret",
      dpb::max_regret_learner(pool, 5, dpb::max_regret{}, dpb::top_b{}, dpb::random_walk_metropolis{schedule}), false);
  run("Random", dpb::random_learner(pool, 5, {}, {}, dpb::adaptive_metropolis{schedule}), false);
  std::printf("},\n");

  // One cell: the paper's DPB on a short smooth scenario against a simulated person.
  dpb::paper_dpb learner = dpb::make_paper_dpb(pool);
  std::mt19937_64 scenario_rng(dpb::sim::derive_seed("scenario/test", 3));
  const auto scenario = dpb::sim::smooth_scenario::random(4, scenario_rng, 4, 6, 9);
  dpb::sim::simulated_user<> user(dpb::sim::derive_seed("user/test", 3));
  const auto records = dpb::sim::run_experiment(learner, scenario, user, {0, 4});
  std::printf(" \"experiment\": {\"cosine\": [");
  for (std::size_t i = 0; i < records.size(); ++i) {
    std::printf("%s", i ? ", " : "");
    number(records[i].cosine);
  }
  std::printf("], \"simple_regret\": [");
  for (std::size_t i = 0; i < records.size(); ++i) {
    std::printf("%s", i ? ", " : "");
    number(records[i].simple_regret);
  }
  std::printf("], \"cumulative_regret\": [");
  for (std::size_t i = 0; i < records.size(); ++i) {
    std::printf("%s", i ? ", " : "");
    number(records[i].cumulative_regret);
  }
  std::printf("]}}\n");
}
