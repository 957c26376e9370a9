#pragma once
/// \file
/// `dpb::study::session`: one participant's way through a study as a deterministic state machine.
/// Given the study and the records so far (answers, questionnaire responses, acknowledgements,
/// experimenter events) it says what comes next; replaying the same records gives the same state.

#include <dpb/core/error.hpp>
#include <dpb/core/query.hpp>
#include <dpb/detail/random.hpp>
#include <dpb/sim/random.hpp>
#include <dpb/study/counterbalance.hpp>
#include <dpb/study/learner.hpp>
#include <dpb/study/questionnaire.hpp>
#include <dpb/study/study.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace dpb::study {

/// A record a session cannot take now: for another item than the current one, of the wrong kind,
/// with a value outside its range, or while the participant is paused. The session is unchanged.
class refused : public dpb::invalid_argument {
 public:
  using dpb::invalid_argument::invalid_argument;
};

/// What a participant is to see next.
enum class step_kind {
  condition_start,  ///< the start of a condition ("part 2 of 2"); acknowledged to go on
  query,            ///< a comparison query: trajectory A = pair.a or B = pair.b; answered
  question,         ///< a questionnaire item; responded to
  show_best,        ///< the best trajectory under the learned θ̂, before the end-of-condition items; acknowledged
  paused,           ///< the experimenter paused the session; nothing is handed out until resumed
  finished          ///< every condition is done
};

inline std::string_view name_of(step_kind k) noexcept {
  switch (k) {
    case step_kind::condition_start: return "condition_start";
    case step_kind::query: return "query";
    case step_kind::question: return "question";
    case step_kind::show_best: return "show_best";
    case step_kind::paused: return "paused";
    case step_kind::finished: return "finished";
  }
  return "finished";
}

/// One step. `condition` indexes the study's conditions, `position` is its place in this
/// participant's order, `item` counts the condition's items from 0 (the key of every record).
/// Fields that do not apply to a kind are −1.
struct step {
  step_kind kind = step_kind::finished;
  std::size_t condition = 0;
  std::size_t position = 0;
  std::size_t item = 0;
  Eigen::Index batch = -1;       ///< query, and questions asked after a query or batch
  Eigen::Index query = -1;       ///< the query's place in its batch as shown, 0 … b − 1
  Eigen::Index iteration = -1;   ///< the query's number in its condition, 0 … batches·b − 1
  trajectory_pair pair{-1, -1};  ///< query (and a question after it): the two trajectories (feature columns)
  Eigen::Index candidate = -1;   ///< query (and a question after it): its column in the study's pool
  Eigen::Index question = -1;    ///< question: its index in the questionnaire
  Eigen::Index trajectory = -1;  ///< show_best and the questions after it: the trajectory with the largest Φᵀθ̂
  bool a_on_right = false;       ///< query (and a question after it): show A (pair.a) on the right, B on the left

  friend bool operator==(const step&, const step&) = default;
};

/// The kinds of experimenter events.
enum class event_kind {
  environment_changed,  ///< the environment changed (the wine glass put on the desk, Figure 5c)
  paused,               ///< the participant paused
  resumed,              ///< the participant resumed
  note                  ///< free text
};

inline std::string_view name_of(event_kind k) noexcept {
  switch (k) {
    case event_kind::environment_changed: return "environment_changed";
    case event_kind::paused: return "paused";
    case event_kind::resumed: return "resumed";
    case event_kind::note: return "note";
  }
  return "note";
}

inline event_kind event_kind_named(std::string_view name) {
  for (event_kind k : {event_kind::environment_changed, event_kind::paused, event_kind::resumed, event_kind::note})
    if (name_of(k) == name) return k;
  dpb::detail::fail("dpb::study::event_kind_named", "kind = \"", name,
                    "\" must be environment_changed, paused, resumed or note");
}

/// The answer to a query item: label 1 if A (pair.a) was preferred, 0 for B; the response time
/// from the moment the query was fully shown to the answer, in milliseconds.
struct answer {
  std::size_t condition = 0;
  std::size_t item = 0;
  int label = 0;
  double response_ms = 0.0;
  friend bool operator==(const answer&, const answer&) = default;
};

/// The response to a question item: an integer in [1, points].
struct response {
  std::size_t condition = 0;
  std::size_t item = 0;
  int value = 0;
  friend bool operator==(const response&, const response&) = default;
};

/// The acknowledgement of a condition_start or show_best item (the participant went on).
struct acknowledgement {
  std::size_t condition = 0;
  std::size_t item = 0;
  friend bool operator==(const acknowledgement&, const acknowledgement&) = default;
};

/// An experimenter event; it belongs to the moment it is recorded, not to an item.
struct experimenter_event {
  event_kind kind = event_kind::note;
  std::string text;
  friend bool operator==(const experimenter_event&, const experimenter_event&) = default;
};

/// Everything a session takes.
using record = std::variant<answer, response, acknowledgement, experimenter_event>;

/// A batch whose last query was answered: the learner's state after `tell` (the library's save
/// format) and its θ̂.
struct told_batch {
  std::size_t condition = 0;
  Eigen::Index batch = 0;
  std::string state;
  Eigen::VectorXd theta_hat;
};

/// A batch the learner chose: its queries in the order they are shown.
struct asked_batch {
  std::size_t condition = 0;
  Eigen::Index batch = 0;
  std::vector<query> shown;
};

/// What one record caused beyond moving to the next item (for the caller to store).
struct effects {
  std::optional<told_batch> told;
  std::optional<asked_batch> asked;
};

/// Where a replay may find the stored state after a batch instead of running `tell` again:
/// returns the state saved for (condition, batch), or nothing.
using stored_states = std::function<std::optional<std::string>(std::size_t condition, Eigen::Index batch)>;

/// One participant's session. The participant's number (0-based, in the order of enrolment)
/// picks the order of conditions (`condition_order`); learner seeds and shuffles derive from the
/// study's seed, the participant's number and the condition, so a session is reproduced by the
/// study, the number and its records.
///
/// Each condition runs: its start; `batches` batches, each of b queries (asked of the learner
/// together, shown in a shuffled order if the study says so), every query followed by the
/// after_query items and every batch by the after_batch items (A is shown on the right for a
/// random half of the queries if the study says so: `step::a_on_right`, drawn from the study's
/// seed, the participant, the condition, the batch and the query's place); the learner is told a batch when
/// its last query is answered; then the best trajectory under θ̂ (if show_best) and the
/// after_condition items.
///
///     dpb::study::session s(study, 0);
///     while (s.next().kind != dpb::study::step_kind::finished) {
///       const dpb::study::step& now = s.next();
///       if (now.kind == dpb::study::step_kind::query)
///         s.apply(dpb::study::answer{now.condition, now.item, shown_to_person(now.pair), ms});
///       …
///     }
class session {
 public:
  /// Keeps a reference to `s`, which must outlive the session.
  session(const study&& s, std::size_t participant) = delete;
  session(const study& s, std::size_t participant)
      : study_(&s), participant_(participant), order_(condition_order(s.conditions().size(), participant)) {
    start_condition();
  }

  const study& of() const noexcept { return *study_; }
  std::size_t participant() const noexcept { return participant_; }
  /// The conditions in the order this participant meets them (indices into the study's).
  const std::vector<std::size_t>& order() const noexcept { return order_; }
  bool paused() const noexcept { return paused_; }
  bool finished() const noexcept { return position_ >= order_.size(); }

  /// What comes next (a paused step while paused).
  step next() const {
    if (finished()) return step{step_kind::finished, 0, order_.size(), 0};
    step now = current_item();
    if (paused_) {
      now.kind = step_kind::paused;
      now.batch = now.query = now.iteration = now.candidate = now.question = now.trajectory = -1;
      now.pair = {-1, -1};
      now.a_on_right = false;
    }
    return now;
  }

  /// The current condition's learner (the one of the last condition once finished).
  const any_learner& learner() const noexcept { return *learner_; }

  /// θ̂ at the end of each finished condition, by condition index (empty for those not finished).
  const std::vector<Eigen::VectorXd>& final_estimates() const noexcept { return final_; }

  /// Takes the record for the current item (or an experimenter event). Throws `refused` (and
  /// changes nothing) for a record of another condition or item, of the wrong kind, with a label
  /// not 0 or 1, a response time that is negative or not finite, a value outside the item's scale,
  /// while paused, or after the end; an experimenter event "resumed" when not paused, "paused"
  /// when paused, either after the end, or a note without text. Notes and environment changes
  /// are taken at any time (a note after the end records the debriefing). If the learner throws, the session is unchanged too.
  effects apply(const record& r) { return apply(r, nullptr); }

  /// As `apply`, but a batch whose state `stored` returns is loaded from it instead of told.
  effects apply(const record& r, const stored_states& stored) {
    if (const auto* e = std::get_if<experimenter_event>(&r)) {
      take_event(*e);
      return {};
    }
    if (finished()) refuse("the session is finished");
    if (paused_) refuse("the participant is paused; resume first");
    const step now = current_item();
    const auto [condition, item] = std::visit(
        [](const auto& x) -> std::pair<std::size_t, std::size_t> {
          if constexpr (std::is_same_v<std::decay_t<decltype(x)>, experimenter_event>) return {0, 0};
          else return {x.condition, x.item};
        },
        r);
    if (condition != now.condition || item != now.item)
      refuse("the record is for condition ", condition, ", item ", item, " but the current item is condition ",
             now.condition, " (", study_->conditions()[now.condition].name, "), item ", now.item, " (",
             name_of(now.kind), ")");
    const auto* a = std::get_if<answer>(&r);
    if (a) {
      if (now.kind != step_kind::query) refuse("an answer was given but item ", now.item, " is a ", name_of(now.kind));
      if (a->label != 0 && a->label != 1) refuse("label = ", a->label, " must be 0 (B) or 1 (A)");
      if (!std::isfinite(a->response_ms) || a->response_ms < 0)
        refuse("response_ms = ", a->response_ms, " must be finite and >= 0");
    } else if (const auto* v = std::get_if<response>(&r)) {
      if (now.kind != step_kind::question) refuse("a response was given but item ", now.item, " is a ", name_of(now.kind));
      const likert_item& q = study_->plan().questionnaire[static_cast<std::size_t>(now.question)];
      if (v->value < 1 || v->value > q.points)
        refuse("value = ", v->value, " for \"", q.id, "\" must be in [1, ", q.points, "]");
    } else {
      if (now.kind != step_kind::condition_start && now.kind != step_kind::show_best)
        refuse("an acknowledgement was given but item ", now.item, " is a ", name_of(now.kind));
    }
    // A record that ends a batch or a condition runs the learner: do it on a copy, so a learner
    // that throws leaves this session as it was.
    const bool ends_batch = a && answered_ + 1 == shown_.size();
    const bool ends_condition = item_ + 1 == study_->items_per_condition();
    if (!ends_batch && !ends_condition) {
      if (a) take_answer(now, a->label, stored);
      ++item_;
      return {};
    }
    session next(*this);
    effects fx;
    if (a) fx = next.take_answer(now, a->label, stored);
    next.advance(fx);
    *this = std::move(next);
    return fx;
  }

  /// The effects of starting the current condition (its first batch), for the caller to store
  /// when the session is new or has just moved to a condition.
  const std::optional<asked_batch>& first_batch() const noexcept { return first_batch_; }

 private:
  template <class... Parts>
  [[noreturn]] static void refuse(const Parts&... parts) {
    throw refused(dpb::detail::message("dpb::study::session::apply", parts...));
  }

  std::uint64_t derived(std::string_view what, std::size_t condition, Eigen::Index batch) const {
    const std::string label = "study/" + std::string(what) + "/" + std::to_string(participant_) + "/" +
                              std::to_string(condition) + "/" + std::to_string(batch);
    return sim::derive_seed(label, study_->seed());
  }

  void take_event(const experimenter_event& e) {
    if (finished() && (e.kind == event_kind::paused || e.kind == event_kind::resumed))
      refuse("the session is finished; it cannot be ", name_of(e.kind));
    if (e.kind == event_kind::paused && paused_) refuse("the participant is already paused");
    if (e.kind == event_kind::resumed && !paused_) refuse("the participant is not paused");
    if (e.kind == event_kind::note && e.text.empty()) refuse("a note needs text");
    if (e.kind == event_kind::paused) paused_ = true;
    if (e.kind == event_kind::resumed) paused_ = false;
  }

  // Builds the current condition's learner and asks its first batch.
  void start_condition() {
    first_batch_.reset();
    if (finished()) return;
    const std::size_t c = order_[position_];
    any_learner fresh = study_->conditions()[c].make(study_->pool(), derived("learner", c, -1));
    if (fresh.dim() != study_->dim())
      dpb::detail::fail("dpb::study::session", "condition \"", study_->conditions()[c].name, "\" built a learner of d = ",
                        fresh.dim(), " for features of d = ", study_->dim());
    auto batch = ask(fresh, c, 0);
    learner_.emplace(std::move(fresh));
    told_.clear();
    set_batch(std::move(batch), 0);
    first_batch_ = asked_batch{c, 0, shown_};
  }

  // Asks batch `batch` of `l`; returns it in the order shown, with each query's place in the
  // order asked.
  std::pair<std::vector<query>, std::vector<std::size_t>> ask(any_learner& l, std::size_t c, Eigen::Index batch) const {
    const Eigen::Index b = study_->plan().batch_size;
    std::vector<query> asked = l.ask(b);
    if (static_cast<Eigen::Index>(asked.size()) != b)
      dpb::detail::fail("dpb::study::session", "condition \"", study_->conditions()[c].name, "\" returned ", asked.size(),
                        " queries for a batch of ", b);
    for (const query& q : asked)
      if (!q.pair || q.index < 0 || q.index >= study_->pool().size() || study_->pool().pair(q.index) != q.pair)
        dpb::detail::fail("dpb::study::session", "condition \"", study_->conditions()[c].name,
                          "\" returned a query that is not a candidate of the study's pool");
    std::vector<std::size_t> place(asked.size());
    for (std::size_t k = 0; k < place.size(); ++k) place[k] = k;
    if (study_->plan().shuffle_queries) {
      dpb::detail::splitmix64 rng{derived("shuffle", c, batch)};
      for (std::size_t i = place.size(); i > 1; --i) {  // Fisher–Yates, library-independent
        const auto j = static_cast<std::size_t>(dpb::detail::uniform01(rng) * static_cast<double>(i));
        std::swap(place[i - 1], place[j]);
      }
    }
    std::vector<query> shown;
    shown.reserve(asked.size());
    for (std::size_t k : place) shown.push_back(std::move(asked[k]));
    return {std::move(shown), std::move(place)};
  }

  void set_batch(std::pair<std::vector<query>, std::vector<std::size_t>> batch, Eigen::Index index) {
    shown_batch_ = index;
    shown_ = std::move(batch.first);
    asked_place_ = std::move(batch.second);
    labels_.assign(shown_.size(), -1);
    answered_ = 0;
  }

  // Records the answer; after the batch's last, tells the learner the batch in the order it was
  // asked (or loads the stored state) and asks the next batch.
  effects take_answer(const step& now, int label, const stored_states& stored) {
    labels_[static_cast<std::size_t>(now.query)] = label;
    if (++answered_ < shown_.size()) return {};
    std::vector<query> asked(shown_.size());
    std::vector<int> labels(shown_.size());
    for (std::size_t k = 0; k < shown_.size(); ++k) {
      asked[asked_place_[k]] = shown_[k];
      labels[asked_place_[k]] = labels_[k];
    }
    std::optional<std::string> saved = stored ? stored(now.condition, now.batch) : std::nullopt;
    if (saved) learner_->load(*saved);
    else learner_->tell(asked, labels);
    effects fx;
    fx.told = told_batch{now.condition, now.batch, saved ? std::move(*saved) : learner_->save(), learner_->theta_hat()};
    if (now.batch + 1 < study_->plan().batches) {
      auto following = ask(*learner_, now.condition, now.batch + 1);
      told_ = std::move(shown_);  // the questions after the batch's last query are still about it
      set_batch(std::move(following), now.batch + 1);
      fx.asked = asked_batch{now.condition, now.batch + 1, shown_};
    }
    return fx;
  }

  void advance(effects& fx) {
    if (++item_ < study_->items_per_condition()) return;
    final_.resize(study_->conditions().size());
    final_[order_[position_]] = learner_->theta_hat();
    ++position_;
    item_ = 0;
    start_condition();
    if (first_batch_) fx.asked = first_batch_;
  }

  // The step of the current item, ignoring pause.
  step current_item() const {
    const study& s = *study_;
    const std::size_t c = order_[position_];
    step out;
    out.condition = c;
    out.position = position_;
    out.item = item_;
    const auto after_query = s.items_at(moment::after_query);
    const auto after_batch = s.items_at(moment::after_batch);
    const auto after_condition = s.items_at(moment::after_condition);
    const std::size_t b = static_cast<std::size_t>(s.plan().batch_size);
    const std::size_t per_query = 1 + after_query.size();
    const std::size_t per_batch = b * per_query + after_batch.size();
    const std::size_t batches = static_cast<std::size_t>(s.plan().batches);
    if (item_ == 0) {
      out.kind = step_kind::condition_start;
      return out;
    }
    std::size_t r = item_ - 1;
    if (r < batches * per_batch) {
      out.batch = static_cast<Eigen::Index>(r / per_batch);
      const std::size_t within = r % per_batch;
      if (within < b * per_query) {
        // The batch's last answer already asked the next batch: its after_query items are about
        // the batch told.
        const std::vector<query>& batch = out.batch == shown_batch_ ? shown_ : told_;
        const std::size_t q = within / per_query, sub = within % per_query;
        out.query = static_cast<Eigen::Index>(q);
        out.iteration = out.batch * s.plan().batch_size + out.query;
        if (sub == 0) {
          out.kind = step_kind::query;
        } else {
          out.kind = step_kind::question;
          out.question = static_cast<Eigen::Index>(after_query[sub - 1]);
        }
        out.pair = *batch[q].pair;  // a question after a query is about that query
        out.candidate = batch[q].index;
        // Which side A is shown on: one fair bit per query, from the study's seed alone.
        out.a_on_right = s.plan().randomise_sides &&
                         (derived("side/" + std::to_string(q), out.condition, out.batch) >> 63) != 0;
      } else {
        out.kind = step_kind::question;
        out.question = static_cast<Eigen::Index>(after_batch[within - b * per_query]);
      }
      return out;
    }
    r -= batches * per_batch;
    Eigen::Index best = 0;
    (s.trajectories().features.transpose() * learner_->theta_hat()).maxCoeff(&best);
    out.trajectory = best;  // the end-of-condition questions are about the best trajectory too
    if (s.plan().show_best) {
      if (r == 0) {
        out.kind = step_kind::show_best;
        return out;
      }
      --r;
    }
    out.kind = step_kind::question;
    out.question = static_cast<Eigen::Index>(after_condition[r]);
    return out;
  }

  const study* study_;
  std::size_t participant_;
  std::vector<std::size_t> order_;
  std::size_t position_ = 0;
  std::size_t item_ = 0;
  bool paused_ = false;
  std::optional<any_learner> learner_;
  std::vector<query> shown_;              // the current batch, in the order shown
  Eigen::Index shown_batch_ = 0;          // its index in the condition
  std::vector<query> told_;               // the batch before it, in the order shown
  std::vector<std::size_t> asked_place_;  // by shown place: the place in the order asked
  std::vector<int> labels_;               // by shown place; −1 until answered
  std::size_t answered_ = 0;
  std::vector<Eigen::VectorXd> final_;
  std::optional<asked_batch> first_batch_;
};

}  // namespace dpb::study
