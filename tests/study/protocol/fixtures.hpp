#pragma once
// Studies, responders and walkers shared by the protocol tests.

#include <dpb/study.hpp>

#include <Eigen/Core>

#include <catch2/catch.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace dpb_study_test {

/// Φ: d × n standard normal features from `seed`.
inline Eigen::MatrixXd features(std::uint64_t seed, Eigen::Index d = 4, Eigen::Index n = 12) {
  std::mt19937_64 rng{seed};
  Eigen::MatrixXd phi(d, n);
  for (auto& v : phi.reshaped()) v = dpb::detail::standard_normal(rng);
  return phi;
}

/// 12 trajectories in R⁴, every pair of them: K = 66 candidates.
inline dpb::study::trajectory_set trajectories(std::uint64_t seed = 5) {
  dpb::study::trajectory_set t;
  t.features = features(seed);
  t.pairs = dpb::study::all_pairs(t.features.cols());
  return t;
}

/// Greedy with a short chain, so a session takes milliseconds.
inline dpb::study::condition quick_greedy(std::string name = "Greedy") {
  return dpb::study::greedy_condition(std::move(name), dpb::mcmc_schedule{.samples = 20, .burn_in = 200, .thin = 5});
}

/// The paper's §8.1 schedule: 2 batches of 4 queries, the paper's questionnaire, shuffled queries.
inline dpb::study::schedule real_world_plan() {
  dpb::study::schedule plan;
  plan.batches = 2;
  plan.batch_size = 4;
  return plan;
}

/// The paper's §8.2 schedule: 5 batches of 6 queries (30 iterations).
inline dpb::study::schedule simulation_plan() {
  dpb::study::schedule plan;
  plan.batches = 5;
  plan.batch_size = 6;
  return plan;
}

/// Two DPB conditions (deterministic and quick): "DPB" and "DPB-2" with another γ.
inline std::vector<dpb::study::condition> two_dpb() {
  return {dpb::study::dpb_condition("DPB"), dpb::study::dpb_condition("DPB-2", {.gamma = 0.9})};
}

/// DPB and a quick Greedy, the paper's two conditions.
inline std::vector<dpb::study::condition> dpb_and_greedy() { return {dpb::study::dpb_condition(), quick_greedy()}; }

/// A responder whose record depends only on the step: label 1 for even candidates, value
/// 1 + item mod points, 1500 ms.
inline dpb::study::record deterministic_response(const dpb::study::study& s, const dpb::study::step& now) {
  using namespace dpb::study;
  switch (now.kind) {
    case step_kind::query: return answer{now.condition, now.item, now.candidate % 2 == 0 ? 1 : 0, 1500.0};
    case step_kind::question: {
      const int points = s.plan().questionnaire[static_cast<std::size_t>(now.question)].points;
      return response{now.condition, now.item, 1 + static_cast<int>(now.item % static_cast<std::size_t>(points))};
    }
    default: return acknowledgement{now.condition, now.item};
  }
}

/// Everything applying one record caused, and the step it was applied at.
struct applied {
  dpb::study::step at;
  dpb::study::record r;
  dpb::study::effects fx;
};

/// Walks `session` to its end with `respond`, collecting every step and record.
inline std::vector<applied> walk(dpb::study::session& session,
                                 const std::function<dpb::study::record(const dpb::study::step&)>& respond) {
  std::vector<applied> out;
  for (auto now = session.next(); now.kind != dpb::study::step_kind::finished; now = session.next()) {
    dpb::study::record r = respond(now);
    dpb::study::effects fx = session.apply(r);
    out.push_back({now, std::move(r), std::move(fx)});
  }
  return out;
}

/// The candidates (pool columns) of a batch, in its order.
inline std::vector<Eigen::Index> candidates(const std::vector<dpb::query>& batch) {
  std::vector<Eigen::Index> out;
  for (const auto& q : batch) out.push_back(q.index);
  return out;
}

/// Two batches are equal: the same candidates, pairs, vectors and scores in the same order.
inline bool same_batch(const std::vector<dpb::query>& a, const std::vector<dpb::query>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].index != b[k].index || a[k].pair != b[k].pair || a[k].x != b[k].x || a[k].score != b[k].score ||
        a[k].exploit != b[k].exploit || a[k].explore != b[k].explore)
      return false;
  return true;
}

inline bool same_effects(const dpb::study::effects& a, const dpb::study::effects& b) {
  if (a.told.has_value() != b.told.has_value() || a.asked.has_value() != b.asked.has_value()) return false;
  if (a.told && (a.told->condition != b.told->condition || a.told->batch != b.told->batch ||
                 a.told->state != b.told->state || a.told->theta_hat != b.told->theta_hat))
    return false;
  if (a.asked && (a.asked->condition != b.asked->condition || a.asked->batch != b.asked->batch ||
                  !same_batch(a.asked->shown, b.asked->shown)))
    return false;
  return true;
}

}  // namespace dpb_study_test
