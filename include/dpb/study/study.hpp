#pragma once
/// \file
/// `dpb::study::study`: what a user study is — the trajectories people compare, the conditions,
/// the schedule of queries and questions, and a seed.

#include <dpb/core/error.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/query.hpp>
#include <dpb/study/learner.hpp>
#include <dpb/study/questionnaire.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace dpb::study {

/// The trajectories of a study: Φ as a d × N matrix (one column per trajectory), optionally one
/// media file per trajectory (what a person is shown: a video, GIF or image), and the pairs that
/// make the query pool (X = Φ_a − Φ_b).
struct trajectory_set {
  Eigen::MatrixXd features;
  std::vector<std::string> media;  ///< empty, or one entry per column of `features`
  std::vector<trajectory_pair> pairs;
};

/// Every unordered pair {i, j}, i < j, of n trajectories, as (i, j): n(n − 1)/2 pairs.
inline std::vector<trajectory_pair> all_pairs(Eigen::Index n) {
  if (n < 2) dpb::detail::fail("dpb::study::all_pairs", "n = ", n, " must be >= 2");
  std::vector<trajectory_pair> pairs;
  pairs.reserve(static_cast<std::size_t>(n * (n - 1) / 2));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) pairs.push_back({i, j});
  return pairs;
}

/// Trajectory i against i + n/2 for i < n/2, as the simulation experiments pair their sets
/// (dpb::pair_pool::halves): n/2 pairs. Requires n even and ≥ 2.
inline std::vector<trajectory_pair> half_pairs(Eigen::Index n) {
  if (n < 2 || n % 2 != 0) dpb::detail::fail("dpb::study::half_pairs", "n = ", n, " must be even and >= 2");
  std::vector<trajectory_pair> pairs;
  for (Eigen::Index i = 0; i < n / 2; ++i) pairs.push_back({i, i + n / 2});
  return pairs;
}

/// The schedule of a study. The paper's §8.1 design is 2 batches of 4 queries per condition
/// (eight iterations); its §8.2 design 5 batches of 6 (thirty iterations).
struct schedule {
  Eigen::Index batches = 5;     ///< batches per condition, ≥ 1
  Eigen::Index batch_size = 6;  ///< queries per batch b, ≥ 1 and ≤ the pool size
  std::vector<likert_item> questionnaire = paper_questionnaire();
  bool show_best = true;        ///< show the best trajectory under θ̂ before the after_condition items
  bool shuffle_queries = true;  ///< show a batch's queries in a random order (§8.1.2)
  bool randomise_sides = true;  ///< show A on the right for a random half of the queries (step::a_on_right)
};

/// A user study: a name, its trajectories, its conditions (each participant meets every
/// condition: a within-subject design, the order counterbalanced), its schedule and a seed from
/// which every random choice derives (learner seeds, the shuffles).
///
/// The constructor checks everything and throws dpb::invalid_argument naming the field: no
/// condition or two with one name; a condition without a factory; features that are empty or not
/// finite; media of another count than the trajectories; no pair or a pair out of range or of a
/// trajectory with itself; batches or batch size < 1 or b larger than the pool; a bad
/// questionnaire (check_questionnaire).
class study {
 public:
  study(std::string name, trajectory_set trajectories, std::vector<condition> conditions, schedule plan,
        std::uint64_t seed)
      : name_(std::move(name)),
        trajectories_(checked(std::move(trajectories))),
        conditions_(std::move(conditions)),
        plan_(std::move(plan)),
        seed_(seed),
        pool_(trajectories_.features, trajectories_.pairs) {
    constexpr std::string_view who = "dpb::study::study";
    if (name_.empty()) dpb::detail::fail(who, "the study needs a name");
    if (conditions_.empty()) dpb::detail::fail(who, "the study needs at least one condition");
    std::set<std::string> names;
    for (std::size_t c = 0; c < conditions_.size(); ++c) {
      if (conditions_[c].name.empty()) dpb::detail::fail(who, "condition ", c + 1, " has an empty name");
      if (!names.insert(conditions_[c].name).second)
        dpb::detail::fail(who, "condition name \"", conditions_[c].name, "\" is used twice");
      if (!conditions_[c].make) dpb::detail::fail(who, "condition \"", conditions_[c].name, "\" has no learner factory");
    }
    if (plan_.batches < 1) dpb::detail::fail(who, "batches = ", plan_.batches, " must be >= 1");
    if (plan_.batch_size < 1 || plan_.batch_size > pool_.size())
      dpb::detail::fail(who, "batch_size = ", plan_.batch_size, " must be in [1, K = ", pool_.size(), "]");
    check_questionnaire(plan_.questionnaire);
  }

  const std::string& name() const noexcept { return name_; }
  const trajectory_set& trajectories() const noexcept { return trajectories_; }
  const std::vector<condition>& conditions() const noexcept { return conditions_; }
  const schedule& plan() const noexcept { return plan_; }
  std::uint64_t seed() const noexcept { return seed_; }
  /// The query pool: one candidate per pair of `trajectories().pairs`, in that order.
  const pair_pool& pool() const noexcept { return pool_; }
  /// d, the length of every Φ.
  Eigen::Index dim() const noexcept { return trajectories_.features.rows(); }

  /// The questionnaire items asked at `when`, in the questionnaire's order (indices into it).
  std::vector<std::size_t> items_at(moment when) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < plan_.questionnaire.size(); ++i)
      if (plan_.questionnaire[i].when == when) out.push_back(i);
    return out;
  }

  /// The number of items one condition hands out: its start, every query and question, the best
  /// trajectory shown (if show_best) and the end-of-condition questions.
  std::size_t items_per_condition() const {
    const auto per_query = 1 + items_at(moment::after_query).size();
    const auto per_batch = static_cast<std::size_t>(plan_.batch_size) * per_query + items_at(moment::after_batch).size();
    return 1 + static_cast<std::size_t>(plan_.batches) * per_batch + (plan_.show_best ? 1 : 0) +
           items_at(moment::after_condition).size();
  }

 private:
  static trajectory_set checked(trajectory_set t) {
    constexpr std::string_view who = "dpb::study::study";
    const Eigen::Index n = t.features.cols();
    if (t.features.rows() < 1 || n < 2)
      dpb::detail::fail(who, "features are ", t.features.rows(), " x ", n, "; need d >= 1 rows and N >= 2 columns");
    dpb::detail::require_finite(who, "features", t.features);
    if (!t.media.empty() && static_cast<Eigen::Index>(t.media.size()) != n)
      dpb::detail::fail(who, "media lists ", t.media.size(), " files for N = ", n, " trajectories");
    if (t.pairs.empty()) dpb::detail::fail(who, "the trajectory set has no pairs");
    for (std::size_t k = 0; k < t.pairs.size(); ++k) {
      const trajectory_pair p = t.pairs[k];
      if (p.a < 0 || p.a >= n || p.b < 0 || p.b >= n || p.a == p.b)
        dpb::detail::fail(who, "pair ", k, " = (", p.a, ", ", p.b, ") must be two distinct trajectories in [0, ", n, ")");
    }
    return t;
  }

  std::string name_;
  trajectory_set trajectories_;
  std::vector<condition> conditions_;
  schedule plan_;
  std::uint64_t seed_;
  pair_pool pool_;
};

}  // namespace dpb::study
