#include <dpb/core/concepts.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/preference_bandit.hpp>
#include <dpb/core/scaled.hpp>
#include <dpb/sim/experiment.hpp>
#include <dpb/sim/noiseless_user.hpp>
#include <dpb/sim/random.hpp>
#include <dpb/sim/simulated_user.hpp>
#include <dpb/sim/smooth_scenario.hpp>
#include <dpb/sim/static_scenario.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// A learner whose queries and estimates are fixed in advance: query s (0-based) is column
// s mod K of the pool; after n answers θ̂ = estimates[n / b_seen]. It records the labels it gets.
struct scripted_learner {
  Eigen::MatrixXd pool;
  std::vector<Eigen::VectorXd> estimates;  // estimates[k] after the k-th tell (index 0: before any)
  std::vector<int> labels;
  std::size_t tells = 0;
  std::size_t t = 0;

  std::vector<dpb::query> ask(Eigen::Index b) {
    std::vector<dpb::query> q;
    for (Eigen::Index i = 0; i < b; ++i) {
      dpb::query x;
      x.index = static_cast<Eigen::Index>((t + static_cast<std::size_t>(i)) % static_cast<std::size_t>(pool.cols()));
      x.x = pool.col(x.index);
      q.push_back(x);
    }
    return q;
  }
  void tell(std::span<const dpb::query> qs, std::span<const int> ls) {
    labels.insert(labels.end(), ls.begin(), ls.end());
    t += qs.size();
    ++tells;
  }
  const Eigen::VectorXd& theta_hat() const { return estimates.at(tells); }
  Eigen::Index dim() const { return pool.rows(); }
  std::size_t round() const { return t; }
};
static_assert(dpb::preference_learner<scripted_learner>);

Eigen::MatrixXd gaussian(Eigen::Index r, Eigen::Index c, std::mt19937_64& rng) {
  std::normal_distribution<double> z;
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = z(rng);
  return m;
}

}  // namespace

TEST_CASE("run_experiment: every metric of every round against a brute-force replay", "[sim][experiment]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  const Eigen::Index d = 3;
  const Eigen::MatrixXd trajectories = gaussian(d, 40, rng);
  const Eigen::MatrixXd pool = gaussian(d, 7, rng);
  // Smooth scenario with 3 points, blocks of 4 rounds, 5 rounds at the end: T = 13, and a batch of
  // 5 so the last batch is shortened to 3 and a change (after round 4, 8) falls inside a batch.
  const auto scen = dpb::sim::smooth_scenario::random(d, rng, 3, 4, 5);
  REQUIRE(scen.rounds() == 13);
  scripted_learner learner{pool, {}, {}, 0, 0};
  for (int k = 0; k < 4; ++k) learner.estimates.push_back(dpb::sim::random_unit_vector(d, rng));
  dpb::sim::noiseless_user user;

  const auto records = dpb::sim::run_experiment(learner, scen, user, trajectories, pool, {0, 5});
  REQUIRE(records.size() == 13);
  REQUIRE(learner.tells == 3);
  double cumulative = 0.0, linear = 0.0;
  for (std::size_t s = 1; s <= 13; ++s) {
    INFO("round " << s);
    const Eigen::VectorXd& star = scen.theta(s);
    const Eigen::VectorXd x = pool.col(static_cast<Eigen::Index>((s - 1) % 7));
    // The label the noiseless person gave.
    CHECK(learner.labels[s - 1] == (x.dot(star) > 0 ? 1 : 0));
    // Eq. (6) by brute force over the pool.
    double top = 0.0;
    for (Eigen::Index c = 0; c < pool.cols(); ++c) top = std::max(top, sigmoid(std::abs(pool.col(c).dot(star))));
    cumulative += top - sigmoid(std::abs(x.dot(star)));
    // The linear regret: the same comparison in reward units, without μ.
    double top_reward = 0.0;
    for (Eigen::Index c = 0; c < pool.cols(); ++c) top_reward = std::max(top_reward, std::abs(pool.col(c).dot(star)));
    linear += top_reward - std::abs(x.dot(star));
    // The estimate after the batch holding round s: batches end at 5, 10, 13.
    const Eigen::VectorXd& hat = learner.estimates[(s - 1) / 5 + 1];
    double best_star = -1e300, best_hat = -1e300, value_of_hat_choice = 0.0;
    for (Eigen::Index j = 0; j < trajectories.cols(); ++j) {
      best_star = std::max(best_star, trajectories.col(j).dot(star));
      if (trajectories.col(j).dot(hat) > best_hat) {
        best_hat = trajectories.col(j).dot(hat);
        value_of_hat_choice = trajectories.col(j).dot(star);
      }
    }
    CHECK(records[s - 1].round == s);
    CHECK(records[s - 1].cosine == Approx(hat.dot(star) / (hat.norm() * star.norm())).epsilon(1e-12));
    CHECK(records[s - 1].simple_regret == Approx(best_star - value_of_hat_choice).margin(1e-12));
    CHECK(records[s - 1].cumulative_regret == Approx(cumulative).epsilon(1e-12));
    CHECK(records[s - 1].linear_regret == Approx(linear).epsilon(1e-12));
  }
}

TEST_CASE("run_experiment: DPB learns a static preference from a noiseless person", "[sim][experiment]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  const Eigen::MatrixXd phi = gaussian(4, 2000, rng) * 0.3;
  auto pool = dpb::pair_pool::halves(phi);
  const Eigen::MatrixXd candidates = pool.candidates();
  const dpb::sim::static_scenario scen(dpb::sim::random_unit_vector(4, rng), 200);
  dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::scaled<dpb::theorem1_radius>> dpb_learner(
      std::move(pool), dpb::geometric_discount{0.99}, dpb::scaled<dpb::theorem1_radius>{{}, 0.5});
  dpb::sim::simulated_user<> user(dpb::sim::derive_seed("user", Catch::rngSeed()));
  const auto records = dpb::sim::run_experiment(dpb_learner, scen, user, phi, candidates);
  REQUIRE(records.size() == 200);
  CAPTURE(records.back().cosine, records.back().simple_regret, records.back().cumulative_regret);
  CHECK(records.back().cosine > 0.8);
  // Cumulative regret is non-decreasing for queries of the pool.
  for (std::size_t s = 1; s < records.size(); ++s) REQUIRE(records[s].cumulative_regret >= records[s - 1].cumulative_regret);
}

TEST_CASE("run_experiment: mismatched dimensions are rejected", "[sim][experiment]") {
  std::mt19937_64 rng{1};
  scripted_learner learner{gaussian(3, 5, rng), {Eigen::VectorXd::Zero(3)}, {}, 0, 0};
  const dpb::sim::static_scenario scen(Eigen::VectorXd::Ones(3), 5);
  dpb::sim::noiseless_user user;
  CHECK_THROWS_WITH(dpb::sim::run_experiment(learner, scen, user, gaussian(2, 4, rng), learner.pool),
                    Catch::Contains("dpb::sim::run_experiment") && Catch::Contains("trajectories 2"));
  CHECK_THROWS_AS(dpb::sim::run_experiment(learner, scen, user, gaussian(3, 4, rng), learner.pool, {5, 0}),
                  dpb::invalid_argument);
}

TEST_CASE("run_experiment: a learner's own pool gives the run with its matrices passed explicitly",
          "[sim][experiment]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  const Eigen::MatrixXd phi = gaussian(4, 300, rng) * 0.3;
  const auto pool = dpb::pair_pool::halves(phi);
  const dpb::sim::static_scenario scen(dpb::sim::random_unit_vector(4, rng), 60);
  using bandit = dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::scaled<dpb::theorem1_radius>>;
  static_assert(dpb::sim::learner_with_trajectories<bandit>);
  static_assert(!dpb::sim::learner_with_trajectories<scripted_learner>);
  const auto run = [&](bool own_pool) {
    bandit learner(pool, dpb::geometric_discount{0.99}, dpb::scaled<dpb::theorem1_radius>{{}, 0.5});
    dpb::sim::simulated_user<> user(dpb::sim::derive_seed("user", Catch::rngSeed()));
    const dpb::sim::experiment_options o{0, 7};
    return own_pool ? dpb::sim::run_experiment(learner, scen, user, o)
                    : dpb::sim::run_experiment(learner, scen, user, phi, pool.candidates(), o);
  };
  const auto own = run(true);
  const auto explicit_matrices = run(false);
  REQUIRE(own.size() == 60);
  CHECK(own == explicit_matrices);
}
