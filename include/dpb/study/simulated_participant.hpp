#pragma once
/// \file
/// `dpb::study::simulated_participant`: a documented model of a person taking a study, for
/// piloting, power analysis and tests. It meets the very same session as a real participant.

#include <dpb/core/error.hpp>
#include <dpb/core/logistic_link.hpp>
#include <dpb/detail/random.hpp>
#include <dpb/sim/random.hpp>
#include <dpb/study/questionnaire.hpp>
#include <dpb/study/session.hpp>
#include <dpb/study/study.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace dpb::study {

/// The parameters of a simulated participant.
///
/// Preference: θ* is a unit vector drawn uniformly from the sphere (`theta_before`) until the
/// start of batch `change_batch` of every condition, and a second independent one (`theta_after`)
/// from then on — the wine glass of §8.1, put on the desk at the same point of every condition.
/// `change_batch` = −1: no change. An experimenter event `environment_changed` is recorded just
/// before the first query of that batch.
///
/// Answers: A with probability μ(Xᵀθ*) (logistic, eq. (3)), as dpb::sim::simulated_user.
///
/// Likert items, by when they are asked; u ∈ [0, 1] and the value is
/// round(1 + (points − 1)·u + σ·z), z standard normal, kept in [1, points]:
/// - after a query (Q2, "easy to choose"): u = 2μ(|Xᵀθ*|) − 1, how sure the answer is;
/// - after a batch (Q3, "any change in your optimal trajectory"): u = min(1, 1 − cos(θ*_k, θ*_{k−1}))
///   between this batch's θ* and the previous one's (0 for the first batch);
/// - at the end of a condition (Q1, "matched how I wanted"): u = (Φ_bᵀθ* − min_j Φ_jᵀθ*) /
///   (max_j Φ_jᵀθ* − min_j Φ_jᵀθ*) for the best trajectory b under θ̂ that was shown, θ* of the
///   last batch.
///
/// Response time (ms) of the n-th query the participant answers across all conditions (n from 0):
/// t = floor + scale·(1.5 − u_ease)·exp(−n / tau)·exp(noise·z), u_ease as for Q2 — faster for
/// easy queries and as the participant gets used to the robot (§8.2).
struct participant_model {
  Eigen::Index change_batch = 1;  ///< −1 or in [0, batches)
  double likert_noise = 0.5;      ///< σ ≥ 0
  double rt_floor_ms = 600.0;     ///< ≥ 0
  double rt_scale_ms = 2400.0;    ///< ≥ 0
  double rt_tau = 20.0;           ///< > 0, in queries
  double rt_noise = 0.3;          ///< ≥ 0, of the log-normal factor
};

/// A simulated participant. Every draw comes from a generator seeded by the participant's seed
/// and the step alone, so its record for a step is the same however often it is asked (a study
/// interrupted and resumed meets the same person).
///
///     dpb::study::simulated_participant person(study, seed);
///     for (auto now = session.next(); now.kind != dpb::study::step_kind::finished; now = session.next()) {
///       if (auto e = person.experimenter_before(now)) session.apply(*e);
///       session.apply(person.respond(now));
///     }
class simulated_participant {
 public:
  /// Keeps a reference to `s`, which must outlive the participant.
  simulated_participant(const study&& s, std::uint64_t seed, participant_model model = {}) = delete;
  simulated_participant(const study& s, std::uint64_t seed, participant_model model = {})
      : study_(&s), seed_(seed), model_(model) {
    constexpr std::string_view who = "dpb::study::simulated_participant";
    if (model.change_batch < -1 || model.change_batch >= s.plan().batches)
      dpb::detail::fail(who, "change_batch = ", model.change_batch, " must be -1 or in [0, batches = ",
                        s.plan().batches, ")");
    if (!(model.likert_noise >= 0) || !std::isfinite(model.likert_noise))
      dpb::detail::fail(who, "likert_noise = ", model.likert_noise, " must be finite and >= 0");
    if (!(model.rt_floor_ms >= 0) || !std::isfinite(model.rt_floor_ms))
      dpb::detail::fail(who, "rt_floor_ms = ", model.rt_floor_ms, " must be finite and >= 0");
    if (!(model.rt_scale_ms >= 0) || !std::isfinite(model.rt_scale_ms))
      dpb::detail::fail(who, "rt_scale_ms = ", model.rt_scale_ms, " must be finite and >= 0");
    if (!(model.rt_tau > 0) || !std::isfinite(model.rt_tau))
      dpb::detail::fail(who, "rt_tau = ", model.rt_tau, " must be finite and > 0");
    if (!(model.rt_noise >= 0) || !std::isfinite(model.rt_noise))
      dpb::detail::fail(who, "rt_noise = ", model.rt_noise, " must be finite and >= 0");
    dpb::detail::splitmix64 rng{sim::derive_seed("study/participant/theta", seed)};
    before_ = sim::random_unit_vector(s.dim(), rng);
    after_ = sim::random_unit_vector(s.dim(), rng);
  }

  const participant_model& model() const noexcept { return model_; }
  const Eigen::VectorXd& theta_before() const noexcept { return before_; }
  const Eigen::VectorXd& theta_after() const noexcept { return after_; }

  /// θ* during batch `batch` of any condition (batch −1: before the first).
  const Eigen::VectorXd& theta_star(Eigen::Index batch) const noexcept {
    return model_.change_batch >= 0 && batch >= model_.change_batch ? after_ : before_;
  }

  /// The experimenter's event due just before `now`: environment_changed before the first query
  /// of the change batch.
  std::optional<experimenter_event> experimenter_before(const step& now) const {
    if (now.kind == step_kind::query && now.batch == model_.change_batch && now.query == 0)
      return experimenter_event{event_kind::environment_changed, "the preference changes (simulated)"};
    return std::nullopt;
  }

  /// The participant's record for `now` (a condition_start, query, question or show_best step).
  record respond(const step& now) const {
    const study& s = *study_;
    dpb::detail::splitmix64 rng{sim::derive_seed(
        "study/participant/" + std::to_string(now.condition) + "/" + std::to_string(now.item), seed_)};
    switch (now.kind) {
      case step_kind::query: {
        const Eigen::VectorXd x = difference(now.pair);
        const Eigen::VectorXd& theta = theta_star(now.batch);
        const int label = dpb::detail::uniform01(rng) < logistic_link::mean(x.dot(theta)) ? 1 : 0;
        const double n = static_cast<double>(now.position) *
                             static_cast<double>(s.plan().batches * s.plan().batch_size) +
                         static_cast<double>(now.iteration);
        const double ms = model_.rt_floor_ms + model_.rt_scale_ms * (1.5 - ease(x, theta)) * std::exp(-n / model_.rt_tau) *
                                                   std::exp(model_.rt_noise * dpb::detail::standard_normal(rng));
        return answer{now.condition, now.item, label, ms};
      }
      case step_kind::question: {
        const likert_item& q = s.plan().questionnaire[static_cast<std::size_t>(now.question)];
        double u = 0.0;
        if (q.when == moment::after_query) {
          u = ease(difference(now.pair), theta_star(now.batch));
        } else if (q.when == moment::after_batch) {
          // The first batch has no previous one, even when θ* changes at batch 0.
          if (now.batch > 0) u = std::min(1.0, 1.0 - theta_star(now.batch).dot(theta_star(now.batch - 1)));
        } else {
          const Eigen::VectorXd r = s.trajectories().features.transpose() * theta_star(s.plan().batches - 1);
          const double lo = r.minCoeff(), hi = r.maxCoeff();
          u = hi > lo ? (r(now.trajectory) - lo) / (hi - lo) : 1.0;
        }
        const double v = std::round(1.0 + (q.points - 1) * u + model_.likert_noise * dpb::detail::standard_normal(rng));
        return response{now.condition, now.item, static_cast<int>(std::clamp(v, 1.0, double(q.points)))};
      }
      case step_kind::condition_start:
      case step_kind::show_best: return acknowledgement{now.condition, now.item};
      default:
        dpb::detail::fail("dpb::study::simulated_participant::respond", "step kind ", name_of(now.kind),
                          " takes no record from a participant");
    }
  }

 private:
  Eigen::VectorXd difference(trajectory_pair p) const {
    const Eigen::MatrixXd& phi = study_->trajectories().features;
    return phi.col(p.a) - phi.col(p.b);
  }
  static double ease(const Eigen::VectorXd& x, const Eigen::VectorXd& theta) {
    return 2.0 * logistic_link::mean(std::abs(x.dot(theta))) - 1.0;
  }

  const study* study_;
  std::uint64_t seed_;
  participant_model model_;
  Eigen::VectorXd before_, after_;
};

}  // namespace dpb::study
