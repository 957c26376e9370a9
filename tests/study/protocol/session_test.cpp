// The session as a state machine: replaying its records reproduces it, a record it cannot take
// is refused and changes nothing, and a learner that throws leaves it as it was.

#include "fixtures.hpp"

#include <dpb/baselines/paper_dpb.hpp>
#include <dpb/study.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using namespace dpb_study_test;
using dpb::study::acknowledgement;
using dpb::study::answer;
using dpb::study::event_kind;
using dpb::study::experimenter_event;
using dpb::study::record;
using dpb::study::refused;
using dpb::study::response;
using dpb::study::session;
using dpb::study::step;
using dpb::study::step_kind;

namespace {

dpb::study::study make_study(dpb::study::schedule plan, std::vector<dpb::study::condition> conditions,
                             std::uint64_t seed = 11) {
  return dpb::study::study("test", trajectories(), std::move(conditions), std::move(plan), seed);
}

/// A run with a simulated participant: each step, with the experimenter's event before it.
std::vector<applied> run_with(session& s, const dpb::study::simulated_participant& person) {
  std::vector<applied> out;
  for (auto now = s.next(); now.kind != step_kind::finished; now = s.next()) {
    if (auto e = person.experimenter_before(now)) {
      record r = *e;
      dpb::study::effects fx = s.apply(r);
      out.push_back({now, std::move(r), std::move(fx)});
      CHECK(s.next() == now);  // an event is not an item
    }
    record r = person.respond(now);
    dpb::study::effects fx = s.apply(r);
    out.push_back({now, std::move(r), std::move(fx)});
  }
  return out;
}

/// Applies the deterministic responder until `stop` holds for the next step.
template <class Stop>
void advance_until(session& s, Stop stop) {
  while (!stop(s.next())) {
    REQUIRE(s.next().kind != step_kind::finished);
    s.apply(deterministic_response(s.of(), s.next()));
  }
}

/// Everything observable about a session.
struct snapshot {
  step next;
  bool paused;
  bool finished;
  std::string learner_state;
  std::size_t round;
  std::vector<Eigen::VectorXd> finals;
  bool has_first_batch;

  explicit snapshot(const session& s)
      : next(s.next()),
        paused(s.paused()),
        finished(s.finished()),
        learner_state(s.learner().save()),
        round(s.learner().round()),
        finals(s.final_estimates()),
        has_first_batch(s.first_batch().has_value()) {}

  bool operator==(const snapshot& o) const {
    return next == o.next && paused == o.paused && finished == o.finished && learner_state == o.learner_state &&
           round == o.round && finals == o.finals && has_first_batch == o.has_first_batch;
  }
};

/// `r` is refused with a message containing `what`, and the session is unchanged.
void check_refused(session& s, const record& r, const std::string& what) {
  INFO("expecting a refusal naming: " << what);
  const snapshot before(s);
  CHECK_THROWS_AS(s.apply(r), refused);
  CHECK_THROWS_WITH(s.apply(r), Catch::Contains(what));
  CHECK(snapshot(s) == before);
}

/// Finishes `s` with the deterministic responder and compares with an undisturbed session.
void check_finishes_as_undisturbed(session& s) {
  session clean(s.of(), s.participant());
  const auto expected = walk(clean, [&](const step& now) { return deterministic_response(clean.of(), now); });
  std::size_t done = 0;
  while (done < expected.size() && !(expected[done].at == s.next())) ++done;
  REQUIRE(done < expected.size());
  for (; done < expected.size(); ++done) {
    REQUIRE(s.next() == expected[done].at);
    CHECK(same_effects(s.apply(expected[done].r), expected[done].fx));
  }
  CHECK(s.finished());
  CHECK(s.final_estimates() == clean.final_estimates());
  CHECK(s.learner().save() == clean.learner().save());
}

// A learner for the strong-guarantee test: DPB, but `tell` throws after it has told the inner
// learner while `failures` (shared by every copy) is positive and the batch starts at round
// `fail_at`.
struct flaky_learner {
  static constexpr std::string_view state_kind = "flaky_learner";

  dpb::paper_dpb inner;
  std::shared_ptr<int> failures;
  std::size_t fail_at = 0;

  std::vector<dpb::query> ask(Eigen::Index b) { return inner.ask(b); }
  void tell(std::span<const dpb::query> queries, std::span<const int> labels) {
    const bool fail = inner.round() == fail_at && *failures > 0;
    inner.tell(queries, labels);  // the learner changes before it throws
    if (fail) {
      --*failures;
      throw std::runtime_error("flaky_learner: tell failed");
    }
  }
  const Eigen::VectorXd& theta_hat() const { return inner.theta_hat(); }
  Eigen::Index dim() const { return inner.dim(); }
  std::size_t round() const { return inner.round(); }

  template <class Archive>
  void serialize(Archive& ar) {
    ar.object("inner", inner);
  }
};
static_assert(dpb::study::study_learner<flaky_learner>);

dpb::study::condition flaky_condition(std::shared_ptr<int> failures, std::size_t fail_at) {
  return {"Flaky", [failures, fail_at](const dpb::pair_pool& pool, std::uint64_t) {
            return dpb::study::any_learner(flaky_learner{dpb::make_paper_dpb(pool), failures, fail_at});
          }};
}

}  // namespace

// ---- replay ------------------------------------------------------------------------------

TEST_CASE("session: replaying the records reproduces every step and effect", "[study][session]") {
  const auto s = make_study(simulation_plan(), dpb_and_greedy());
  for (std::size_t participant : {0, 1}) {
    INFO("participant " << participant);
    const dpb::study::simulated_participant person(s, 100 + participant);
    session first(s, participant);
    REQUIRE(first.first_batch().has_value());
    const dpb::study::asked_batch first_batch = *first.first_batch();
    const auto run = run_with(first, person);
    REQUIRE(first.finished());
    int told = 0, events = 0;
    for (const auto& a : run) {
      told += a.fx.told.has_value();
      events += std::holds_alternative<experimenter_event>(a.r);
    }
    CHECK(told == 10);   // 2 conditions × 5 batches
    CHECK(events == 2);  // the change, once per condition

    session again(s, participant);
    REQUIRE(again.first_batch().has_value());
    CHECK(again.first_batch()->condition == first_batch.condition);
    CHECK(same_batch(again.first_batch()->shown, first_batch.shown));
    for (std::size_t i = 0; i < run.size(); ++i) {
      INFO("record " << i);
      REQUIRE(again.next() == run[i].at);
      const dpb::study::effects fx = again.apply(run[i].r);
      CHECK(same_effects(fx, run[i].fx));
    }
    CHECK(again.finished());
    CHECK(again.final_estimates() == first.final_estimates());
    CHECK(again.learner().save() == first.learner().save());
  }
}

TEST_CASE("session: replaying with the stored states loads them instead of telling", "[study][session]") {
  const auto s = make_study(simulation_plan(), dpb_and_greedy());
  const std::size_t participant = 1;
  const dpb::study::simulated_participant person(s, 7);
  session first(s, participant);
  const auto run = run_with(first, person);
  std::map<std::pair<std::size_t, Eigen::Index>, std::string> states;
  for (const auto& a : run)
    if (a.fx.told) states[{a.fx.told->condition, a.fx.told->batch}] = a.fx.told->state;
  REQUIRE(states.size() == 10);

  for (bool every_batch : {true, false}) {
    INFO((every_batch ? "every batch stored" : "only the odd batches stored"));
    int looked_up = 0, found = 0;
    const dpb::study::stored_states stored = [&](std::size_t c, Eigen::Index batch) -> std::optional<std::string> {
      ++looked_up;
      if (!every_batch && batch % 2 == 0) return std::nullopt;
      const auto it = states.find({c, batch});
      if (it == states.end()) return std::nullopt;
      ++found;
      return it->second;
    };
    session again(s, participant);
    for (std::size_t i = 0; i < run.size(); ++i) {
      INFO("record " << i);
      REQUIRE(again.next() == run[i].at);
      CHECK(same_effects(again.apply(run[i].r, stored), run[i].fx));
    }
    CHECK(again.finished());
    CHECK(looked_up == 10);
    CHECK(found == (every_batch ? 10 : 4));
    CHECK(again.final_estimates() == first.final_estimates());
  }
}

TEST_CASE("session: a stored state is loaded, not recomputed", "[study][session]") {
  // The state stored for condition c's batch 0 is a state of another history: the session
  // continues from it (asks what that learner asks), so it did not tell the answers.
  const auto s = make_study(simulation_plan(), two_dpb());
  session reference(s, 0);
  const auto run = walk(reference, [&](const step& now) { return deterministic_response(s, now); });
  std::string batch1_state;  // the state after batch 1 of the first condition
  for (const auto& a : run)
    if (a.fx.told && a.fx.told->condition == reference.order()[0] && a.fx.told->batch == 1) batch1_state = a.fx.told->state;
  REQUIRE(!batch1_state.empty());
  const dpb::study::stored_states stored = [&](std::size_t c, Eigen::Index batch) -> std::optional<std::string> {
    if (c == reference.order()[0] && batch == 0) return batch1_state;
    return std::nullopt;
  };
  session other(s, 0);
  advance_until(other, [](const step& now) { return now.kind == step_kind::query && now.batch == 0 && now.query == 5; });
  const dpb::study::effects fx = other.apply(deterministic_response(s, other.next()), stored);
  REQUIRE(fx.told);
  CHECK(fx.told->state == batch1_state);
  CHECK(other.learner().save() == batch1_state);
  CHECK(other.learner().round() == 12);
}

TEST_CASE("session: participant numbers pick the order and the learner seeds", "[study][session]") {
  const auto s = make_study(simulation_plan(), {quick_greedy(), dpb::study::dpb_condition()});
  const session p0(s, 0), p1(s, 1), p2(s, 2), p0_again(s, 0);
  CHECK(p0.participant() == 0);
  CHECK(p0.order() == std::vector<std::size_t>{0, 1});
  CHECK(p1.order() == std::vector<std::size_t>{1, 0});
  CHECK(p2.order() == std::vector<std::size_t>{0, 1});
  // Participants 0 and 2 both start with Greedy, with learners of different seeds.
  CHECK(p0.learner().save() == p0_again.learner().save());
  CHECK(p0.learner().save() != p2.learner().save());
  // …and the same study with another seed gives participant 0 another learner seed.
  const auto reseeded = make_study(simulation_plan(), {quick_greedy(), dpb::study::dpb_condition()}, 12);
  CHECK(session(reseeded, 0).learner().save() != p0.learner().save());
}

TEST_CASE("session: participants meet shuffles of their own", "[study][session]") {
  // DPB asks the same batches of everyone answering alike; the order shown differs.
  const auto s = make_study(simulation_plan(), two_dpb());
  session p0(s, 0), p2(s, 2);
  REQUIRE(p0.order() == p2.order());
  const auto a = walk(p0, [&](const step& now) { return deterministic_response(s, now); });
  const auto b = walk(p2, [&](const step& now) { return deterministic_response(s, now); });
  REQUIRE(a.size() == b.size());
  int differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i].at.candidate != b[i].at.candidate;
  CHECK(differ > 0);
  CHECK(p0.final_estimates() == p2.final_estimates());
}

// ---- refusals ----------------------------------------------------------------------------

TEST_CASE("session refuses a record for another item or condition", "[study][session][errors]") {
  const auto s = make_study(real_world_plan(), two_dpb());
  session x(s, 0);
  const std::size_t other = 1 - x.order()[0];
  // At the condition start.
  check_refused(x, acknowledgement{x.next().condition, 1}, "item 1");
  check_refused(x, acknowledgement{other, 0}, "the record is for condition " + std::to_string(other));
  // At a query in the middle of a batch.
  advance_until(x, [](const step& now) { return now.kind == step_kind::query && now.batch == 0 && now.query == 2; });
  const step now = x.next();
  check_refused(x, answer{now.condition, now.item + 1, 1, 900.0}, "item " + std::to_string(now.item + 1));
  check_refused(x, answer{now.condition, now.item - 1, 1, 900.0}, "item " + std::to_string(now.item - 1));
  check_refused(x, answer{other, now.item, 1, 900.0}, "the record is for condition");
  check_refused(x, answer{now.condition + 7, now.item, 1, 900.0}, "the record is for condition");
  check_finishes_as_undisturbed(x);
}

TEST_CASE("session refuses a record of the wrong kind", "[study][session][errors]") {
  const auto s = make_study(real_world_plan(), two_dpb());
  session x(s, 1);
  step now = x.next();
  REQUIRE(now.kind == step_kind::condition_start);
  check_refused(x, answer{now.condition, now.item, 1, 900.0}, "is a condition_start");
  check_refused(x, response{now.condition, now.item, 4}, "is a condition_start");
  advance_until(x, [](const step& n) { return n.kind == step_kind::query; });
  now = x.next();
  check_refused(x, response{now.condition, now.item, 4}, "a response was given but item");
  check_refused(x, acknowledgement{now.condition, now.item}, "an acknowledgement was given but item");
  advance_until(x, [](const step& n) { return n.kind == step_kind::question; });
  now = x.next();
  check_refused(x, answer{now.condition, now.item, 0, 900.0}, "an answer was given but item");
  check_refused(x, acknowledgement{now.condition, now.item}, "is a question");
  // The last query of a batch (it would tell the learner).
  advance_until(x, [](const step& n) { return n.kind == step_kind::query && n.query == 3; });
  now = x.next();
  check_refused(x, response{now.condition, now.item, 4}, "is a query");
  advance_until(x, [](const step& n) { return n.kind == step_kind::show_best; });
  now = x.next();
  check_refused(x, answer{now.condition, now.item, 1, 900.0}, "is a show_best");
  check_refused(x, response{now.condition, now.item, 4}, "is a show_best");
  check_finishes_as_undisturbed(x);
}

TEST_CASE("session refuses labels, times and values out of range", "[study][session][errors]") {
  const auto s = make_study(real_world_plan(), two_dpb());
  session x(s, 0);
  advance_until(x, [](const step& now) { return now.kind == step_kind::query; });
  step now = x.next();
  check_refused(x, answer{now.condition, now.item, 2, 900.0}, "label = 2");
  check_refused(x, answer{now.condition, now.item, -1, 900.0}, "label = -1");
  check_refused(x, answer{now.condition, now.item, 1, -1.0}, "response_ms = -1");
  check_refused(x, answer{now.condition, now.item, 1, std::numeric_limits<double>::quiet_NaN()}, "response_ms = nan");
  check_refused(x, answer{now.condition, now.item, 1, std::numeric_limits<double>::infinity()}, "response_ms = inf");
  // The last query of a batch too.
  advance_until(x, [](const step& n) { return n.kind == step_kind::query && n.query == 3; });
  now = x.next();
  check_refused(x, answer{now.condition, now.item, 2, 900.0}, "label = 2");
  check_refused(x, answer{now.condition, now.item, 0, -0.5}, "response_ms = -0.5");
  x.apply(answer{now.condition, now.item, 0, 0.0});  // 0 ms is a time
  now = x.next();
  REQUIRE(now.kind == step_kind::question);  // Q2, 7 points
  check_refused(x, response{now.condition, now.item, 0}, "value = 0 for \"Q2\" must be in [1, 7]");
  check_refused(x, response{now.condition, now.item, 8}, "value = 8 for \"Q2\" must be in [1, 7]");
  x.apply(response{now.condition, now.item, 7});
  now = x.next();
  REQUIRE(now.kind == step_kind::question);  // Q3
  check_refused(x, response{now.condition, now.item, -3}, "value = -3 for \"Q3\"");
  x.apply(response{now.condition, now.item, 1});
  check_finishes_as_undisturbed(x);
}

TEST_CASE("session refuses values outside a shorter scale", "[study][session][errors]") {
  auto plan = real_world_plan();
  plan.questionnaire[1].points = 5;  // Q2 on 5 points
  const auto s = make_study(plan, two_dpb());
  session x(s, 0);
  advance_until(x, [](const step& now) { return now.kind == step_kind::question; });
  const step now = x.next();
  check_refused(x, response{now.condition, now.item, 6}, "value = 6 for \"Q2\" must be in [1, 5]");
  x.apply(response{now.condition, now.item, 5});
  check_finishes_as_undisturbed(x);
}

TEST_CASE("session: paused hands out nothing until resumed", "[study][session][errors]") {
  const auto s = make_study(real_world_plan(), two_dpb());
  session x(s, 0);
  advance_until(x, [](const step& now) { return now.kind == step_kind::query && now.query == 1; });
  const step before = x.next();
  check_refused(x, experimenter_event{event_kind::resumed, ""}, "not paused");
  CHECK(x.apply(experimenter_event{event_kind::paused, "a break"}).told == std::nullopt);
  CHECK(x.paused());
  const step p = x.next();
  CHECK(p.kind == step_kind::paused);
  CHECK(p.condition == before.condition);
  CHECK(p.position == before.position);
  CHECK(p.item == before.item);
  CHECK(p.batch == -1);
  CHECK(p.query == -1);
  CHECK(p.iteration == -1);
  CHECK(p.candidate == -1);
  CHECK(p.pair == dpb::trajectory_pair{-1, -1});
  check_refused(x, answer{before.condition, before.item, 1, 900.0}, "paused");
  check_refused(x, response{before.condition, before.item, 3}, "paused");
  check_refused(x, acknowledgement{before.condition, before.item}, "paused");
  check_refused(x, experimenter_event{event_kind::paused, ""}, "already paused");
  check_refused(x, experimenter_event{event_kind::note, ""}, "a note needs text");
  x.apply(experimenter_event{event_kind::resumed, ""});
  CHECK_FALSE(x.paused());
  CHECK(x.next() == before);
  check_refused(x, experimenter_event{event_kind::resumed, ""}, "not paused");
  // Paused again at a question, at a batch's last query and at show_best: each resumes where it was.
  for (auto kind : {step_kind::question, step_kind::query, step_kind::show_best}) {
    advance_until(x, [&](const step& now) { return now.kind == kind && (kind != step_kind::query || now.query == 3); });
    const step at = x.next();
    x.apply(experimenter_event{event_kind::paused, ""});
    CHECK(x.next().kind == step_kind::paused);
    check_refused(x, deterministic_response(s, at), "paused");
    x.apply(experimenter_event{event_kind::resumed, ""});
    CHECK(x.next() == at);
  }
  check_finishes_as_undisturbed(x);
}

TEST_CASE("session refuses a note without text (notes and changes are not items)", "[study][session][errors]") {
  const auto s = make_study(real_world_plan(), two_dpb());
  session x(s, 0);
  check_refused(x, experimenter_event{event_kind::note, ""}, "a note needs text");
  advance_until(x, [](const step& now) { return now.kind == step_kind::query; });
  const step before = x.next();
  check_refused(x, experimenter_event{event_kind::note, ""}, "a note needs text");
  const auto fx = x.apply(experimenter_event{event_kind::note, "the participant asked a question"});
  CHECK_FALSE(fx.told.has_value());
  CHECK_FALSE(fx.asked.has_value());
  x.apply(experimenter_event{event_kind::environment_changed, ""});
  CHECK(x.next() == before);
  check_finishes_as_undisturbed(x);
}

TEST_CASE("session refuses every item record after it finished", "[study][session][errors]") {
  const auto s = make_study(real_world_plan(), two_dpb());
  session x(s, 0);
  walk(x, [&](const step& now) { return deterministic_response(s, now); });
  REQUIRE(x.finished());
  for (std::size_t c : {0, 1})
    for (std::size_t item : {std::size_t{0}, std::size_t{1}, s.items_per_condition() - 1, s.items_per_condition()}) {
      check_refused(x, answer{c, item, 1, 900.0}, "finished");
      check_refused(x, response{c, item, 4}, "finished");
      check_refused(x, acknowledgement{c, item}, "finished");
    }
  // Notes and environment changes may come at any time, a note after the end too; it changes
  // nothing.
  const snapshot done(x);
  const auto fx = x.apply(experimenter_event{event_kind::note, "debriefed"});
  CHECK_FALSE(fx.told.has_value());
  CHECK_FALSE(fx.asked.has_value());
  CHECK(snapshot(x) == done);
  check_refused(x, experimenter_event{event_kind::note, ""}, "a note needs text");
  // A finished session cannot be paused or resumed.
  check_refused(x, experimenter_event{event_kind::paused, ""}, "cannot be paused");
  check_refused(x, experimenter_event{event_kind::resumed, ""}, "cannot be resumed");
  CHECK_FALSE(x.paused());
  CHECK(x.next().kind == step_kind::finished);
}

TEST_CASE("session: event kinds by name", "[study][session]") {
  for (auto k : {event_kind::environment_changed, event_kind::paused, event_kind::resumed, event_kind::note})
    CHECK(dpb::study::event_kind_named(dpb::study::name_of(k)) == k);
  CHECK_THROWS_WITH(dpb::study::event_kind_named("coffee"), Catch::Contains("coffee"));
  CHECK(dpb::study::name_of(step_kind::show_best) == "show_best");
}

// ---- the strong guarantee ----------------------------------------------------------------

TEST_CASE("session: a learner that throws in tell leaves the session unchanged", "[study][session][errors]") {
  const auto failures = std::make_shared<int>(1);
  const auto s = make_study(simulation_plan(), {flaky_condition(failures, 6), dpb::study::dpb_condition()});
  const auto never = std::make_shared<int>(0);
  const auto clean_study = make_study(simulation_plan(), {flaky_condition(never, 6), dpb::study::dpb_condition()});
  session clean(clean_study, 0);
  const auto expected = walk(clean, [&](const step& now) { return deterministic_response(clean_study, now); });

  session x(s, 0);
  REQUIRE(x.order()[0] == 0);  // the flaky condition first
  // The last answer of batch 1: the learner is told at round 6 and throws.
  advance_until(x, [](const step& now) { return now.kind == step_kind::query && now.batch == 1 && now.query == 5; });
  const snapshot before(x);
  const record last = deterministic_response(s, x.next());
  CHECK_THROWS_WITH(x.apply(last), Catch::Contains("flaky_learner: tell failed"));
  CHECK(*failures == 0);
  CHECK(snapshot(x) == before);
  CHECK(x.learner().round() == 6);
  // The same answer again goes through, and the session ends as one that never failed.
  const dpb::study::effects fx = x.apply(last);
  REQUIRE(fx.told);
  CHECK(fx.told->batch == 1);
  CHECK(x.learner().round() == 12);
  std::size_t i = 0;
  while (!(expected[i].at == before.next)) ++i;
  CHECK(same_effects(fx, expected[i].fx));
  for (++i; i < expected.size(); ++i) {
    REQUIRE(x.next() == expected[i].at);
    CHECK(same_effects(x.apply(expected[i].r), expected[i].fx));
  }
  CHECK(x.finished());
  CHECK(x.final_estimates() == clean.final_estimates());
}

TEST_CASE("session: a factory that throws at the next condition leaves the session unchanged",
          "[study][session][errors]") {
  auto calls = std::make_shared<int>(0);
  dpb::study::condition second{"Second", [calls](const dpb::pair_pool& pool, std::uint64_t) {
                                 if (++*calls == 1) throw std::runtime_error("the second condition failed to start");
                                 return dpb::study::any_learner(dpb::make_paper_dpb(pool));
                               }};
  const auto s = make_study(real_world_plan(), {dpb::study::dpb_condition(), second});
  session x(s, 0);
  REQUIRE(x.order() == std::vector<std::size_t>{0, 1});
  advance_until(x, [&](const step& now) { return now.item + 1 == s.items_per_condition(); });  // Q1 of the first
  const snapshot before(x);
  const record last = deterministic_response(s, x.next());
  CHECK_THROWS_WITH(x.apply(last), Catch::Contains("failed to start"));
  CHECK(snapshot(x) == before);
  CHECK(x.final_estimates().empty());
  const dpb::study::effects fx = x.apply(last);
  REQUIRE(fx.asked);  // the second condition's first batch
  CHECK(fx.asked->condition == 1);
  CHECK(fx.asked->batch == 0);
  CHECK(x.next().kind == step_kind::condition_start);
  CHECK(x.next().condition == 1);
  REQUIRE(x.final_estimates().size() == 2);
  CHECK(x.final_estimates()[0].size() == 4);
  walk(x, [&](const step& now) { return deterministic_response(s, now); });
  CHECK(x.finished());
}

TEST_CASE("session refuses a condition whose learner has another dimension", "[study][session][errors]") {
  dpb::study::condition wrong{"Wrong", [](const dpb::pair_pool&, std::uint64_t) {
                                return dpb::study::any_learner(dpb::make_paper_dpb(dpb::pair_pool::halves(features(3, 3, 8))));
                              }};
  const auto s = make_study(real_world_plan(), {wrong});
  CHECK_THROWS_WITH(session(s, 0), Catch::Contains("condition \"Wrong\" built a learner of d = 3 for features of d = 4"));
}

// ---- any_learner -------------------------------------------------------------------------

TEST_CASE("any_learner: copies are independent, and save and load round-trip", "[study][session]") {
  const auto s = make_study(real_world_plan(), two_dpb());
  dpb::study::any_learner a = s.conditions()[0].make(s.pool(), 0);
  const std::string fresh = a.save();
  dpb::study::any_learner b = a;
  const auto batch = a.ask(4);
  a.tell(batch, std::vector<int>{1, 0, 1, 1});
  CHECK(a.round() == 4);
  CHECK(b.round() == 0);
  CHECK(b.save() == fresh);
  b.load(a.save());
  CHECK(b.round() == 4);
  CHECK(b.theta_hat() == a.theta_hat());
  CHECK(b.dim() == 4);
  CHECK_THROWS_AS(b.load("not a state"), dpb::format_error);
  CHECK(b.round() == 4);
  // A state of another learner type is refused too.
  const dpb::study::any_learner g = quick_greedy().make(s.pool(), 1);
  CHECK_THROWS_AS(b.load(g.save()), dpb::format_error);
  CHECK(b.save() == a.save());
}

TEST_CASE("session refuses a learner that hands out queries of another pool", "[study][session][errors]") {
  // The learner is built on a pool of its own (other trajectories), not the study's.
  const Eigen::MatrixXd other = Eigen::MatrixXd::Random(trajectories().features.rows(), 60);
  std::vector<dpb::study::condition> conditions{
      {"Elsewhere", [other](const dpb::pair_pool&, std::uint64_t) {
         return dpb::study::any_learner(dpb::make_paper_dpb(dpb::pair_pool::halves(other)));
       }}};
  const auto s = make_study(real_world_plan(), std::move(conditions));
  CHECK_THROWS_WITH(session(s, 0), Catch::Contains("not a candidate of the study's pool"));
}
