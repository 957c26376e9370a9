#pragma once
/// \file
/// A query shown to the person: the vector X = Φ(ξ_A) − Φ(ξ_B) and where it came from.

#include <Eigen/Core>

#include <optional>

namespace dpb {

/// Two trajectories of a trajectory set, shown as "A or B?"; X = Φ_a − Φ_b.
///
///     dpb::trajectory_pair p{3, 103};           // trajectory 3 is A, 103 is B: X = Φ_3 − Φ_103
///     dpb::pair_pool pool(phi, {p, {4, 104}});
struct trajectory_pair {
  Eigen::Index a = 0;
  Eigen::Index b = 0;
  friend bool operator==(const trajectory_pair&, const trajectory_pair&) = default;
};

/// One query of a batch, as a learner's `ask` returns it and its `tell` takes it back.
///
/// `index` is the candidate's column in the pool, or `query::off_pool` for a query a learner
/// built itself (Max Regret pairs two trajectories of its own choosing). `score` is the value the
/// learner ranked by; for DPB it is eq. (4), `exploit + explore` with exploit = |Xᵀθ̂| and
/// explore = α_t ‖X‖_{V⁻¹}. Baselines set exploit = score and explore = 0.
///
///     std::vector<dpb::query> batch = bandit.ask(10);
///     std::vector<int> labels;
///     for (const dpb::query& q : batch)         // q.score = q.exploit + q.explore, eq. (4)
///       labels.push_back(person_prefers_first(q.pair->a, q.pair->b) ? 1 : 0);
///     bandit.tell(batch, labels);               // the same queries back, one label each
struct query {
  static constexpr Eigen::Index off_pool = -1;

  Eigen::Index index = off_pool;
  Eigen::VectorXd x;
  double score = 0.0;
  double exploit = 0.0;
  double explore = 0.0;
  std::optional<trajectory_pair> pair;
};

}  // namespace dpb
