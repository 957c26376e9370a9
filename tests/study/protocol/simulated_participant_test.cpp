// simulated_participant: a pure function of the step, θ* switching at change_batch, the
// experimenter's event, and the documented Likert, answer and response-time models.

#include "fixtures.hpp"

#include <dpb/core/logistic_link.hpp>
#include <dpb/study.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace dpb_study_test;
using dpb::study::participant_model;
using dpb::study::record;
using dpb::study::response;
using dpb::study::session;
using dpb::study::simulated_participant;
using dpb::study::step;
using dpb::study::step_kind;

namespace {

dpb::study::study make_study(dpb::study::schedule plan = simulation_plan(),
                             std::vector<dpb::study::condition> conditions = two_dpb()) {
  return dpb::study::study("test", trajectories(), std::move(conditions), std::move(plan), 11);
}

/// One trajectory feature in R¹, Φ = (0, 0.5, 1, 2), every pair: Xᵀθ* = ±(Φ_a − Φ_b) exactly,
/// since θ* ∈ {−1, +1}.
dpb::study::study tiny_study() {
  dpb::study::trajectory_set t;
  t.features = Eigen::MatrixXd(1, 4);
  t.features << 0.0, 0.5, 1.0, 2.0;
  t.pairs = dpb::study::all_pairs(4);
  dpb::study::schedule plan;
  plan.batches = 3;
  plan.batch_size = 2;
  return dpb::study::study("tiny", t, two_dpb(), plan, 3);
}

/// A question step about `pair` in batch `batch` (Q2 = item 1 of the paper's questionnaire).
step question(Eigen::Index index, Eigen::Index batch, dpb::trajectory_pair pair = {-1, -1}, Eigen::Index trajectory = -1,
              std::size_t item = 2) {
  step s;
  s.kind = step_kind::question;
  s.condition = 0;
  s.item = item;
  s.batch = batch;
  s.question = index;
  s.pair = pair;
  s.trajectory = trajectory;
  return s;
}

constexpr Eigen::Index Q1 = 0, Q2 = 1, Q3 = 2;  // in paper_questionnaire()

int value_of(const record& r) { return std::get<response>(r).value; }

/// Walks `s` with `person` (events included); calls `look(now, record)` for every item.
template <class Look>
void walk_with(session& s, const simulated_participant& person, Look look) {
  for (auto now = s.next(); now.kind != step_kind::finished; now = s.next()) {
    if (auto e = person.experimenter_before(now)) s.apply(*e);
    const record r = person.respond(now);
    look(now, r);
    s.apply(r);
  }
}

}  // namespace

TEST_CASE("simulated participant: its record is a pure function of the step", "[study][participant]") {
  const auto s = make_study(simulation_plan(), dpb_and_greedy());
  const simulated_participant person(s, 21), twin(s, 21), other(s, 22);
  session x(s, 0);
  int differ = 0, items = 0;
  walk_with(x, person, [&](const step& now, const record& r) {
    CHECK(person.respond(now) == r);
    CHECK(twin.respond(now) == r);
    differ += other.respond(now) != r;
    ++items;
  });
  CHECK(items == 2 * 68);
  CHECK(differ > 30);  // another person answers otherwise
  CHECK(other.theta_before() != person.theta_before());
}

TEST_CASE("simulated participant: theta* switches at change_batch", "[study][participant]") {
  const auto s = make_study();
  const simulated_participant person(s, 5, {.change_batch = 2});
  CHECK(person.theta_before().norm() == Approx(1.0));
  CHECK(person.theta_after().norm() == Approx(1.0));
  CHECK(person.theta_before().size() == 4);
  CHECK(person.theta_before() != person.theta_after());
  for (Eigen::Index b = -1; b < 2; ++b) CHECK(person.theta_star(b) == person.theta_before());
  for (Eigen::Index b = 2; b < 5; ++b) CHECK(person.theta_star(b) == person.theta_after());
  const simulated_participant steady(s, 5, {.change_batch = -1});
  for (Eigen::Index b = -1; b < 5; ++b) CHECK(steady.theta_star(b) == steady.theta_before());
  CHECK(steady.theta_before() == person.theta_before());  // θ* depends on the seed only
  CHECK(simulated_participant(s, 5, {.change_batch = 0}).theta_star(0) == person.theta_after());
}

TEST_CASE("simulated participant: the environment changes before the first query of change_batch",
          "[study][participant]") {
  const auto s = make_study();
  for (Eigen::Index change : {-1, 0, 1, 3, 4}) {
    INFO("change_batch = " << change);
    const simulated_participant person(s, 9, {.change_batch = change});
    session x(s, 1);
    std::vector<step> at;
    for (auto now = x.next(); now.kind != step_kind::finished; now = x.next()) {
      if (auto e = person.experimenter_before(now)) {
        CHECK(e->kind == dpb::study::event_kind::environment_changed);
        CHECK_FALSE(e->text.empty());
        at.push_back(now);
        x.apply(*e);
      }
      x.apply(person.respond(now));
    }
    if (change < 0) {
      CHECK(at.empty());
      continue;
    }
    REQUIRE(at.size() == 2);  // once in each condition
    for (std::size_t p = 0; p < 2; ++p) {
      CHECK(at[p].kind == step_kind::query);
      CHECK(at[p].batch == change);
      CHECK(at[p].query == 0);
      CHECK(at[p].iteration == change * 6);
      CHECK(at[p].position == p);
      CHECK(at[p].condition == x.order()[p]);
    }
  }
}

TEST_CASE("simulated participant: Q2 without noise is round(1 + 6u), u = 2 mu(|X'theta*|) - 1", "[study][participant]") {
  // In R¹ with θ* = ±1, |Xᵀθ*| = |Φ_a − Φ_b|, and 2μ(z) − 1 = tanh(z / 2):
  // |X| = 0.5: 1 + 6·tanh(0.25) = 2.47 → 2;  1: 1 + 6·tanh(0.5) = 3.77 → 4;
  // 1.5: 1 + 6·tanh(0.75) = 4.81 → 5;  2: 1 + 6·tanh(1) = 5.57 → 6.
  const auto s = tiny_study();
  const simulated_participant person(s, 1, {.likert_noise = 0.0});
  REQUIRE(std::abs(person.theta_star(0)(0)) == 1.0);
  CHECK(value_of(person.respond(question(Q2, 0, {0, 1}))) == 2);
  CHECK(value_of(person.respond(question(Q2, 0, {1, 2}))) == 2);
  CHECK(value_of(person.respond(question(Q2, 0, {0, 2}))) == 4);
  CHECK(value_of(person.respond(question(Q2, 0, {2, 3}))) == 4);
  CHECK(value_of(person.respond(question(Q2, 0, {1, 3}))) == 5);
  CHECK(value_of(person.respond(question(Q2, 0, {0, 3}))) == 6);
  CHECK(value_of(person.respond(question(Q2, 2, {3, 0}))) == 6);  // the order of the pair does not matter
  // Other items of the same step: the value does not depend on the item number without noise.
  CHECK(value_of(person.respond(question(Q2, 1, {0, 3}, -1, 17))) == 6);
}

TEST_CASE("simulated participant: Q2 in a session is about the query just answered", "[study][participant]") {
  const auto s = make_study();
  const simulated_participant person(s, 31, {.change_batch = 2, .likert_noise = 0.0});
  const Eigen::MatrixXd& phi = s.trajectories().features;
  session x(s, 0);
  step last_query;
  int q2 = 0;
  walk_with(x, person, [&](const step& now, const record& r) {
    if (now.kind == step_kind::query) last_query = now;
    if (now.kind != step_kind::question || now.question != Q2) return;
    ++q2;
    INFO("condition " << now.condition << ", batch " << last_query.batch << ", query " << last_query.query);
    const Eigen::VectorXd xq = phi.col(last_query.pair.a) - phi.col(last_query.pair.b);
    const double u = 2.0 * dpb::logistic_link::mean(std::abs(xq.dot(person.theta_star(last_query.batch)))) - 1.0;
    CHECK(value_of(r) == static_cast<int>(std::round(1.0 + 6.0 * u)));
  });
  CHECK(q2 == 60);
}

TEST_CASE("simulated participant: Q3 without noise is 1 but at the change", "[study][participant]") {
  const auto s = make_study();
  SECTION("no change: 1 after every batch") {
    const simulated_participant person(s, 4, {.change_batch = -1, .likert_noise = 0.0});
    for (Eigen::Index b = 0; b < 5; ++b) CHECK(value_of(person.respond(question(Q3, b))) == 1);
  }
  SECTION("a change at batch 2: round(1 + 6 min(1, 1 - cos)) there, 1 elsewhere") {
    const simulated_participant person(s, 4, {.change_batch = 2, .likert_noise = 0.0});
    const double u = std::min(1.0, 1.0 - person.theta_after().dot(person.theta_before()));
    CHECK(value_of(person.respond(question(Q3, 2))) == static_cast<int>(std::round(1.0 + 6.0 * u)));
    for (Eigen::Index b : {0, 1, 3, 4}) CHECK(value_of(person.respond(question(Q3, b))) == 1);
  }
  SECTION("a change at batch 0: the first batch has no previous one, so 1") {
    const simulated_participant person(s, 4, {.change_batch = 0, .likert_noise = 0.0});
    for (Eigen::Index b = 0; b < 5; ++b) CHECK(value_of(person.respond(question(Q3, b))) == 1);
  }
  SECTION("in R1 a flipped preference is 7") {
    const auto t = tiny_study();
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const simulated_participant person(t, seed, {.change_batch = 1, .likert_noise = 0.0});
      const bool flipped = person.theta_after()(0) != person.theta_before()(0);
      CHECK(value_of(person.respond(question(Q3, 1))) == (flipped ? 7 : 1));
      CHECK(value_of(person.respond(question(Q3, 2))) == 1);
    }
  }
}

TEST_CASE("simulated participant: Q1 without noise scores the best trajectory shown", "[study][participant]") {
  const auto s = make_study();
  const simulated_participant person(s, 8, {.change_batch = 3, .likert_noise = 0.0});
  const Eigen::VectorXd r = s.trajectories().features.transpose() * person.theta_star(4);
  Eigen::Index best = -1, worst = -1;
  r.maxCoeff(&best);
  r.minCoeff(&worst);
  CHECK(value_of(person.respond(question(Q1, -1, {-1, -1}, best))) == 7);
  CHECK(value_of(person.respond(question(Q1, -1, {-1, -1}, worst))) == 1);
  for (Eigen::Index j = 0; j < r.size(); ++j) {
    const double u = (r(j) - r(worst)) / (r(best) - r(worst));
    CHECK(value_of(person.respond(question(Q1, -1, {-1, -1}, j))) == static_cast<int>(std::round(1.0 + 6.0 * u)));
  }
  // In R¹, θ* = ±1: the middle trajectory Φ = 1 is halfway between 0 and 2 either way, so 4.
  const auto t = tiny_study();
  const simulated_participant tiny(t, 2, {.likert_noise = 0.0});
  const Eigen::Index top = tiny.theta_star(2)(0) > 0 ? 3 : 0;
  CHECK(value_of(tiny.respond(question(Q1, -1, {-1, -1}, top))) == 7);
  CHECK(value_of(tiny.respond(question(Q1, -1, {-1, -1}, 2))) == 4);
  // All trajectories equally good: the shown one is the best, 7.
  dpb::study::trajectory_set flat;
  flat.features = Eigen::MatrixXd::Ones(2, 3);
  flat.pairs = dpb::study::all_pairs(3);
  dpb::study::schedule plan;
  plan.batches = 1;
  plan.batch_size = 1;
  const dpb::study::study f("flat", flat, two_dpb(), plan, 1);
  const simulated_participant flat_person(f, 3, {.change_batch = -1, .likert_noise = 0.0});
  CHECK(value_of(flat_person.respond(question(Q1, -1, {-1, -1}, 1))) == 7);
}

TEST_CASE("simulated participant: Q1 in a session is about the trajectory shown", "[study][participant]") {
  const auto s = make_study(real_world_plan(), dpb_and_greedy());
  const simulated_participant person(s, 12, {.change_batch = 1, .likert_noise = 0.0});
  const Eigen::VectorXd r = s.trajectories().features.transpose() * person.theta_star(1);
  session x(s, 1);
  int q1 = 0;
  Eigen::Index shown = -1;
  walk_with(x, person, [&](const step& now, const record& rec) {
    if (now.kind == step_kind::show_best) shown = now.trajectory;
    if (now.kind != step_kind::question || now.question != Q1) return;
    ++q1;
    CHECK(now.trajectory == shown);
    const double u = (r(shown) - r.minCoeff()) / (r.maxCoeff() - r.minCoeff());
    CHECK(value_of(rec) == static_cast<int>(std::round(1.0 + 6.0 * u)));
  });
  CHECK(q1 == 2);
}

TEST_CASE("simulated participant: Likert noise stays on the scale", "[study][participant]") {
  const auto t = tiny_study();
  const simulated_participant noisy(t, 6, {.likert_noise = 3.0});
  int low = 0, high = 0;
  for (std::size_t item = 0; item < 2000; ++item) {
    const int v = value_of(noisy.respond(question(Q2, 0, {1, 2}, -1, item)));
    CHECK(v >= 1);
    CHECK(v <= 7);
    low += v == 1;
    high += v == 7;
  }
  CHECK(low > 100);  // σ = 3 around 2.47 reaches both ends often
  CHECK(high > 20);
}

TEST_CASE("simulated participant: answers A with probability mu(X'theta*)", "[study][participant]") {
  const auto t = tiny_study();
  const simulated_participant person(t, 10, {.change_batch = -1});
  const double theta = person.theta_star(0)(0);
  step q;
  q.kind = step_kind::query;
  q.condition = 1;
  q.batch = 0;
  q.query = 0;
  q.iteration = 0;
  q.pair = {2, 0};  // X = 1
  q.candidate = 1;
  const double p = dpb::logistic_link::mean(1.0 * theta);
  int ones = 0;
  const int n = 4000;
  for (int item = 0; item < n; ++item) {
    q.item = static_cast<std::size_t>(item);
    const auto a = std::get<dpb::study::answer>(person.respond(q));
    CHECK(a.condition == 1);
    CHECK(a.item == q.item);
    REQUIRE((a.label == 0 || a.label == 1));
    ones += a.label;
  }
  // The binomial standard deviation is below 0.008; allow 5 of them.
  CHECK(double(ones) / n == Approx(p).margin(0.04));

  // Far apart trajectories: the answer follows the sign of Xᵀθ*.
  dpb::study::trajectory_set far = t.trajectories();
  far.features *= 100.0;
  const dpb::study::study f("far", far, two_dpb(), t.plan(), 3);
  const simulated_participant sure(f, 10, {.change_batch = -1});
  for (dpb::trajectory_pair pair : dpb::study::all_pairs(4)) {
    q.pair = pair;
    const double z = (far.features.col(pair.a) - far.features.col(pair.b)).dot(sure.theta_star(0));
    CHECK(std::get<dpb::study::answer>(sure.respond(q)).label == (z > 0 ? 1 : 0));
  }
}

TEST_CASE("simulated participant: response times follow the documented model", "[study][participant]") {
  const auto s = make_study(simulation_plan(), dpb_and_greedy());
  const participant_model model{.change_batch = 2, .likert_noise = 0.5, .rt_floor_ms = 500.0, .rt_scale_ms = 2000.0,
                                .rt_tau = 15.0, .rt_noise = 0.0};
  const simulated_participant person(s, 41, model);
  const Eigen::MatrixXd& phi = s.trajectories().features;
  session x(s, 1);
  int queries = 0;
  walk_with(x, person, [&](const step& now, const record& r) {
    if (now.kind != step_kind::query) return;
    ++queries;
    const auto a = std::get<dpb::study::answer>(r);
    const Eigen::VectorXd xq = phi.col(now.pair.a) - phi.col(now.pair.b);
    const double ease = 2.0 * dpb::logistic_link::mean(std::abs(xq.dot(person.theta_star(now.batch)))) - 1.0;
    const double n = static_cast<double>(now.position) * 30.0 + static_cast<double>(now.iteration);
    INFO("position " << now.position << ", iteration " << now.iteration);
    CHECK(a.response_ms == Approx(500.0 + 2000.0 * (1.5 - ease) * std::exp(-n / 15.0)).epsilon(1e-12));
    CHECK(a.response_ms >= 500.0);
  });
  CHECK(queries == 60);
  // With noise, times stay positive and finite.
  const simulated_participant noisy(s, 41, {.rt_noise = 1.0});
  session y(s, 0);
  walk_with(y, noisy, [&](const step& now, const record& r) {
    if (now.kind != step_kind::query) return;
    const double ms = std::get<dpb::study::answer>(r).response_ms;
    CHECK(std::isfinite(ms));
    CHECK(ms >= 600.0);
  });
}

TEST_CASE("simulated participant: acknowledges starts and the best trajectory but not pauses",
          "[study][participant]") {
  const auto s = make_study();
  const simulated_participant person(s, 1);
  step now;
  now.kind = step_kind::condition_start;
  now.condition = 1;
  now.item = 0;
  CHECK(person.respond(now) == record{dpb::study::acknowledgement{1, 0}});
  now.kind = step_kind::show_best;
  now.item = 66;
  CHECK(person.respond(now) == record{dpb::study::acknowledgement{1, 66}});
  now.kind = step_kind::paused;
  CHECK_THROWS_AS(person.respond(now), dpb::invalid_argument);
  now.kind = step_kind::finished;
  CHECK_THROWS_AS(person.respond(now), dpb::invalid_argument);
}

TEST_CASE("simulated participant: invalid model parameters are refused by name", "[study][participant][errors]") {
  const auto s = make_study();  // 5 batches
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto refuses = [&](participant_model m, const std::string& what) {
    INFO(what);
    CHECK_THROWS_AS(simulated_participant(s, 1, m), dpb::invalid_argument);
    CHECK_THROWS_WITH(simulated_participant(s, 1, m), Catch::Contains(what));
  };
  refuses({.change_batch = -2}, "change_batch = -2");
  refuses({.change_batch = 5}, "change_batch = 5 must be -1 or in [0, batches = 5)");
  refuses({.likert_noise = -0.1}, "likert_noise = -0.1");
  refuses({.likert_noise = nan}, "likert_noise = nan");
  refuses({.likert_noise = inf}, "likert_noise = inf");
  refuses({.rt_floor_ms = -1.0}, "rt_floor_ms = -1");
  refuses({.rt_floor_ms = inf}, "rt_floor_ms = inf");
  refuses({.rt_scale_ms = nan}, "rt_scale_ms = nan");
  refuses({.rt_scale_ms = -5.0}, "rt_scale_ms = -5");
  refuses({.rt_tau = 0.0}, "rt_tau = 0");
  refuses({.rt_tau = -1.0}, "rt_tau = -1");
  refuses({.rt_tau = inf}, "rt_tau = inf");
  refuses({.rt_noise = -0.25}, "rt_noise = -0.25");
  refuses({.rt_noise = nan}, "rt_noise = nan");
  CHECK_NOTHROW(simulated_participant(s, 1, {.change_batch = 4, .likert_noise = 0.0, .rt_floor_ms = 0.0,
                                             .rt_scale_ms = 0.0, .rt_tau = 1e-9, .rt_noise = 0.0}));
}
