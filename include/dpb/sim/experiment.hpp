#pragma once
/// \file
/// `dpb::sim::run_experiment`: one learner, one scenario, one simulated person — the loop of
/// Algorithm 1 with the paper's metrics recorded at every round.

#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/logistic_link.hpp>
#include <dpb/core/query.hpp>
#include <dpb/sim/metrics.hpp>
#include <dpb/sim/scenario.hpp>
#include <dpb/sim/user.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <concepts>
#include <cmath>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace dpb::sim {

/// The metrics after round t (t answered queries): m_CS and m_SR of the estimate the learner holds
/// after its last completed batch, against θ*_t; m_CR = Σ_{s ≤ t} of the regret (6) of query s;
/// and the same sum of the linear regret |X*_sᵀθ*_s| − |X_sᵀθ*_s| (reward differences, without μ),
/// the m_CR that the published experiment code reports.
struct round_record {
  std::size_t round = 0;
  double cosine = 0.0;
  double simple_regret = 0.0;
  double cumulative_regret = 0.0;
  double linear_regret = 0.0;
  friend bool operator==(const round_record&, const round_record&) = default;
};

/// Length and batch size of one run.
struct experiment_options {
  std::size_t rounds = 0;  ///< T; 0 takes the scenario's rounds()
  Eigen::Index batch = 10;  ///< b, queries per ask; the last batch is shortened to end at T
};

/// A `preference_learner` that holds its pool and the trajectory set behind it, as
/// dpb::preference_bandit and the baselines do on a pair_pool: `pool().features()` is Φ (d×N) and
/// `pool().candidates()` the queries X (d×K).
template <class L>
concept learner_with_trajectories = preference_learner<L> && requires(const L& l) {
  { l.pool().features() } -> std::convertible_to<const Eigen::MatrixXd&>;
  { l.pool().candidates() } -> std::convertible_to<const Eigen::MatrixXd&>;
};

/// Runs `learner` for T rounds: each batch asks b queries, the `user` answers query s (the s-th
/// round) under θ*_s of the `scenario`, and the learner is told the batch; a batch of b advances t
/// by b. Returns one `round_record` per round 1, …, T. Within a batch m_CS and m_SR use the
/// estimate after that batch (what the learner knows once the answers are in) against θ*_t of each
/// round; m_CR counts every query shown, against the best query of `candidates` (the learner's
/// pool, d×K) under θ*_s, eq. (6).
///
/// `trajectories` is the environment's trajectory set (d×N) for m_SR. Requires: the learner, the
/// scenario, the trajectories and the candidates of one dimension d; b ≥ 1; every asked query of
/// size d.
template <preference_learner Learner, scenario Scenario, user_model User, link_function Link = logistic_link>
std::vector<round_record> run_experiment(Learner& learner, const Scenario& scenario, User& user,
                                         const Eigen::MatrixXd& trajectories, const Eigen::MatrixXd& candidates,
                                         experiment_options options = {}, const Link& link = {}) {
  constexpr std::string_view who = "dpb::sim::run_experiment";
  const Eigen::Index d = scenario.dim();
  if (learner.dim() != d || trajectories.rows() != d || candidates.rows() != d)
    dpb::detail::fail(who, "dimensions disagree: learner ", learner.dim(), ", scenario ", d, ", trajectories ",
                 trajectories.rows(), ", candidates ", candidates.rows());
  if (trajectories.cols() == 0 || candidates.cols() == 0)
    dpb::detail::fail(who, "trajectories has ", trajectories.cols(), " and candidates ", candidates.cols(),
                 " columns; both need at least 1");
  if (options.batch < 1) dpb::detail::fail(who, "batch = ", options.batch, " must be >= 1");
  const std::size_t total = options.rounds != 0 ? options.rounds : scenario.rounds();

  // What depends only on θ*_t (its best trajectory's value, its best query's value) is computed
  // again only when θ*_t changes.
  Eigen::VectorXd star;
  Eigen::VectorXd star_values;  // Φᵀθ*_t
  double star_best = 0.0;       // max_j Φ_jᵀθ*_t
  double query_best = 0.0;      // max_X |Xᵀθ*_t|
  auto track = [&](const Eigen::VectorXd& theta) {
    if (star.size() == theta.size() && star == theta) return;
    star = theta;
    star_values = trajectories.transpose() * star;
    star_best = star_values.maxCoeff();
    query_best = best_query_value(candidates, star);
  };

  std::vector<round_record> records;
  records.reserve(total);
  std::vector<int> labels;
  std::vector<double> regrets, linear;
  double cumulative = 0.0, cumulative_linear = 0.0;
  for (std::size_t t = 0; t < total;) {
    const auto b = static_cast<Eigen::Index>(std::min<std::size_t>(static_cast<std::size_t>(options.batch), total - t));
    const std::vector<query> queries = learner.ask(b);
    if (static_cast<Eigen::Index>(queries.size()) != b)
      dpb::detail::fail(who, "the learner returned ", queries.size(), " queries for a batch of ", b);
    labels.assign(queries.size(), 0);
    regrets.assign(queries.size(), 0.0);
    linear.assign(queries.size(), 0.0);
    for (std::size_t i = 0; i < queries.size(); ++i) {
      if (queries[i].x.size() != d)
        dpb::detail::fail(who, "query ", i, " has size ", queries[i].x.size(), " but d = ", d);
      const Eigen::VectorXd& theta = scenario.theta(t + i + 1);
      track(theta);
      labels[i] = user.answer(queries[i].x, theta);
      regrets[i] = query_regret(query_best, queries[i].x, theta, link);
      linear[i] = query_best - std::abs(queries[i].x.dot(theta));
    }
    learner.tell(std::span<const query>(queries), std::span<const int>(labels));

    const Eigen::VectorXd theta_hat = learner.theta_hat();
    const Eigen::Index hat = best_trajectory(trajectories, theta_hat);
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const Eigen::VectorXd& theta = scenario.theta(t + i + 1);
      track(theta);
      cumulative += regrets[i];
      cumulative_linear += linear[i];
      records.push_back(
          {t + i + 1, cosine_similarity(theta_hat, theta), star_best - star_values(hat), cumulative, cumulative_linear});
    }
    t += queries.size();
  }
  return records;
}

/// `run_experiment` above with the trajectories and the candidates the learner's own pool holds:
/// m_SR over `learner.pool().features()`, the best query of m_CR over `learner.pool().candidates()`.
/// Requires a pool whose candidates stay fixed during the run (pair_pool); for a pool that
/// changes them, pass the candidates to measure against to the overload above.
template <learner_with_trajectories Learner, scenario Scenario, user_model User, link_function Link = logistic_link>
std::vector<round_record> run_experiment(Learner& learner, const Scenario& scenario, User& user,
                                         experiment_options options = {}, const Link& link = {}) {
  const auto& pool = learner.pool();
  return run_experiment(learner, scenario, user, pool.features(), pool.candidates(), options, link);
}

}  // namespace dpb::sim
