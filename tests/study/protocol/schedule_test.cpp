// The study's checks and the schedule a session hands out: the paper's two studies (§8.1: 2
// batches of 4; §8.2: 5 batches of 6), Q2 after every query, Q3 after each batch, the best
// trajectory and then Q1 at the end of each condition; the queries the learner asked.

#include "fixtures.hpp"

#include <dpb/baselines/paper_dpb.hpp>
#include <dpb/study.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace dpb_study_test;
using dpb::study::step;
using dpb::study::step_kind;

namespace {

/// A step as the paper's description names it: "start", "query", "Q1"/"Q2"/"Q3", "best".
std::string token(const dpb::study::study& s, const step& now) {
  switch (now.kind) {
    case step_kind::condition_start: return "start";
    case step_kind::query: return "query";
    case step_kind::question: return s.plan().questionnaire[static_cast<std::size_t>(now.question)].id;
    case step_kind::show_best: return "best";
    case step_kind::paused: return "paused";
    case step_kind::finished: return "finished";
  }
  return "?";
}

/// The paper's order within one condition (§8.1.7): Q2 after responding to each query, Q3 after
/// each batch of queries, then the optimal trajectory under the learned parameters, then Q1.
std::vector<std::string> paper_sequence(int batches, int batch_size) {
  std::vector<std::string> out{"start"};
  for (int k = 0; k < batches; ++k) {
    for (int q = 0; q < batch_size; ++q) {
      out.push_back("query");
      out.push_back("Q2");
    }
    out.push_back("Q3");
  }
  out.push_back("best");
  out.push_back("Q1");
  return out;
}

/// Walks a whole session of `s` for `participant` and checks everything about the schedule.
void check_schedule(const dpb::study::study& s, std::size_t participant, const std::vector<std::string>& expected) {
  dpb::study::session session(s, participant);
  const std::size_t n_conditions = s.conditions().size();
  CHECK(session.order() == dpb::study::condition_order(n_conditions, participant));
  const std::vector<applied> steps = walk(session, [&](const step& now) { return deterministic_response(s, now); });
  REQUIRE(steps.size() == n_conditions * expected.size());
  REQUIRE(s.items_per_condition() == expected.size());

  const Eigen::Index b = s.plan().batch_size;
  const auto index_of = [&](const std::string& id) {
    for (std::size_t i = 0; i < s.plan().questionnaire.size(); ++i)
      if (s.plan().questionnaire[i].id == id) return static_cast<Eigen::Index>(i);
    return Eigen::Index{-1};
  };
  for (std::size_t position = 0; position < n_conditions; ++position) {
    const std::size_t c = session.order()[position];
    INFO("position " << position << ", condition " << c);
    Eigen::Index queries = 0;
    const step* last_query = nullptr;
    Eigen::Index best = -1;
    for (std::size_t item = 0; item < expected.size(); ++item) {
      const step& now = steps[position * expected.size() + item].at;
      INFO("item " << item << " expected " << expected[item] << ", got " << token(s, now));
      REQUIRE(token(s, now) == expected[item]);
      CHECK(now.condition == c);
      CHECK(now.position == position);
      CHECK(now.item == item);
      switch (now.kind) {
        case step_kind::condition_start:
          CHECK(now.batch == -1);
          CHECK(now.query == -1);
          CHECK(now.iteration == -1);
          CHECK(now.question == -1);
          CHECK(now.candidate == -1);
          CHECK(now.trajectory == -1);
          break;
        case step_kind::query:
          CHECK(now.iteration == queries);
          CHECK(now.batch == queries / b);
          CHECK(now.query == queries % b);
          CHECK(now.question == -1);
          CHECK(now.trajectory == -1);
          CHECK(now.candidate >= 0);
          last_query = &now;
          ++queries;
          break;
        case step_kind::question:
          if (expected[item] == "Q2") {  // about the query just answered
            REQUIRE(last_query != nullptr);
            CHECK(now.question == index_of("Q2"));
            CHECK(now.batch == last_query->batch);
            CHECK(now.query == last_query->query);
            CHECK(now.iteration == last_query->iteration);
            CHECK(now.pair == last_query->pair);
            CHECK(now.candidate == last_query->candidate);
            CHECK(now.trajectory == -1);
          } else if (expected[item] == "Q3") {  // after the batch's last query
            REQUIRE(last_query != nullptr);
            CHECK(now.question == index_of("Q3"));
            CHECK(now.batch == last_query->batch);
            CHECK(last_query->query == b - 1);
            CHECK(now.query == -1);
            CHECK(now.iteration == -1);
            CHECK(now.candidate == -1);
            CHECK(now.trajectory == -1);
          } else {  // Q1, about the best trajectory just shown
            CHECK(now.question == index_of("Q1"));
            CHECK(now.batch == -1);
            CHECK(now.candidate == -1);
            CHECK(now.trajectory == best);
          }
          break;
        case step_kind::show_best:
          best = now.trajectory;
          CHECK(now.batch == -1);
          CHECK(now.question == -1);
          break;
        default: FAIL("unexpected step kind");
      }
    }
    CHECK(queries == s.plan().batches * b);
    // The best trajectory shown is the largest Φᵀθ̂ under the condition's final θ̂.
    REQUIRE(session.final_estimates().size() == n_conditions);
    Eigen::Index argmax = -1;
    (s.trajectories().features.transpose() * session.final_estimates()[c]).maxCoeff(&argmax);
    CHECK(best == argmax);
  }
  // `finished` comes after both conditions, and stays.
  const step end = session.next();
  CHECK(end.kind == step_kind::finished);
  CHECK(end.position == n_conditions);
  CHECK(session.finished());
  CHECK(session.next() == end);
}

dpb::study::study make_study(dpb::study::schedule plan, std::vector<dpb::study::condition> conditions,
                             std::uint64_t seed = 11) {
  return dpb::study::study("test", trajectories(), std::move(conditions), std::move(plan), seed);
}

}  // namespace

// ---- the study's checks -------------------------------------------------------------------

TEST_CASE("study: all_pairs and half_pairs", "[study][schedule]") {
  const auto all = dpb::study::all_pairs(4);
  const std::vector<dpb::trajectory_pair> expected{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  CHECK(all == expected);
  CHECK(dpb::study::all_pairs(12).size() == 66);
  CHECK(dpb::study::half_pairs(6) == std::vector<dpb::trajectory_pair>{{0, 3}, {1, 4}, {2, 5}});
  CHECK_THROWS_AS(dpb::study::all_pairs(1), dpb::invalid_argument);
  CHECK_THROWS_AS(dpb::study::half_pairs(5), dpb::invalid_argument);
  CHECK_THROWS_AS(dpb::study::half_pairs(0), dpb::invalid_argument);
}

TEST_CASE("study: the accessors keep what it was built with, and the pool is the pairs in order", "[study][schedule]") {
  const auto s = make_study(real_world_plan(), dpb_and_greedy(), 99);
  CHECK(s.name() == "test");
  CHECK(s.seed() == 99);
  CHECK(s.dim() == 4);
  CHECK(s.conditions().size() == 2);
  REQUIRE(s.pool().size() == 66);
  for (Eigen::Index j = 0; j < s.pool().size(); ++j) {
    const auto p = s.trajectories().pairs[static_cast<std::size_t>(j)];
    CHECK(s.pool().pair(j) == p);
    CHECK(s.pool().candidates().col(j) == s.trajectories().features.col(p.a) - s.trajectories().features.col(p.b));
  }
}

TEST_CASE("study: the constructor refuses bad conditions by name", "[study][schedule][errors]") {
  using dpb::study::study;
  CHECK_THROWS_WITH(study("test", trajectories(), {}, real_world_plan(), 1), Catch::Contains("at least one condition"));
  CHECK_THROWS_AS(study("test", trajectories(), {}, real_world_plan(), 1), dpb::invalid_argument);
  CHECK_THROWS_WITH(study("test", trajectories(), {dpb::study::dpb_condition(), dpb::study::dpb_condition()},
                          real_world_plan(), 1),
                    Catch::Contains("condition name \"DPB\" is used twice"));
  CHECK_THROWS_WITH(study("test", trajectories(), {dpb::study::dpb_condition("")}, real_world_plan(), 1),
                    Catch::Contains("condition 1 has an empty name"));
  CHECK_THROWS_WITH(study("test", trajectories(), {dpb::study::condition{"Nothing", {}}}, real_world_plan(), 1),
                    Catch::Contains("condition \"Nothing\" has no learner factory"));
  CHECK_THROWS_WITH(study("", trajectories(), dpb_and_greedy(), real_world_plan(), 1), Catch::Contains("needs a name"));
}

TEST_CASE("study: the constructor refuses bad trajectories by name", "[study][schedule][errors]") {
  using dpb::study::study;
  const auto refuses = [](dpb::study::trajectory_set t, const std::string& what) {
    INFO(what);
    CHECK_THROWS_AS(study("test", t, dpb_and_greedy(), real_world_plan(), 1), dpb::invalid_argument);
    CHECK_THROWS_WITH(study("test", t, dpb_and_greedy(), real_world_plan(), 1), Catch::Contains(what));
  };
  auto t = trajectories();
  t.features = Eigen::MatrixXd(0, 0);
  refuses(t, "features are 0 x 0");
  t = trajectories();
  t.features = Eigen::MatrixXd::Ones(4, 1);
  t.pairs = {};
  refuses(t, "features are 4 x 1");
  t = trajectories();
  t.features(1, 2) = std::numeric_limits<double>::quiet_NaN();
  refuses(t, "features(1, 2) = nan");
  t = trajectories();
  t.features(3, 0) = std::numeric_limits<double>::infinity();
  refuses(t, "features(3, 0) = inf");
  t = trajectories();
  t.media = {"a.mp4", "b.mp4", "c.mp4"};
  refuses(t, "media lists 3 files for N = 12");
  t = trajectories();
  t.pairs = {};
  refuses(t, "no pairs");
  t = trajectories();
  t.pairs = {{0, 1}, {0, 12}};
  refuses(t, "pair 1 = (0, 12)");
  t.pairs = {{-1, 1}};
  refuses(t, "pair 0 = (-1, 1)");
  t.pairs = {{3, 3}};
  refuses(t, "pair 0 = (3, 3) must be two distinct trajectories");
  // One media file per trajectory is accepted.
  t = trajectories();
  t.media.assign(12, "clip.mp4");
  CHECK_NOTHROW(study("test", t, dpb_and_greedy(), real_world_plan(), 1));
}

TEST_CASE("study: the constructor refuses a bad schedule by name", "[study][schedule][errors]") {
  using dpb::study::study;
  const auto refuses = [](dpb::study::schedule plan, const std::string& what) {
    INFO(what);
    CHECK_THROWS_AS(study("test", trajectories(), dpb_and_greedy(), plan, 1), dpb::invalid_argument);
    CHECK_THROWS_WITH(study("test", trajectories(), dpb_and_greedy(), plan, 1), Catch::Contains(what));
  };
  auto plan = real_world_plan();
  plan.batch_size = 0;
  refuses(plan, "batch_size = 0 must be in [1, K = 66]");
  plan.batch_size = 67;
  refuses(plan, "batch_size = 67 must be in [1, K = 66]");
  plan.batch_size = 66;
  CHECK_NOTHROW(study("test", trajectories(), dpb_and_greedy(), plan, 1));
  plan = real_world_plan();
  plan.batches = 0;
  refuses(plan, "batches = 0 must be >= 1");
  plan.batches = -3;
  refuses(plan, "batches = -3");
}

TEST_CASE("study: the constructor refuses a bad questionnaire by name", "[study][schedule][errors]") {
  using dpb::study::study;
  const auto refuses = [](std::vector<dpb::study::likert_item> items, const std::string& what) {
    INFO(what);
    auto plan = real_world_plan();
    plan.questionnaire = items;
    CHECK_THROWS_AS(study("test", trajectories(), dpb_and_greedy(), plan, 1), dpb::invalid_argument);
    CHECK_THROWS_WITH(study("test", trajectories(), dpb_and_greedy(), plan, 1), Catch::Contains(what));
    CHECK_THROWS_WITH(dpb::study::check_questionnaire(items), Catch::Contains(what));
  };
  auto items = dpb::study::paper_questionnaire();
  items[2].id = "Q2";
  refuses(items, "id \"Q2\" is used twice");
  items = dpb::study::paper_questionnaire();
  items[0].points = 1;
  refuses(items, "item \"Q1\": points = 1 must be in [2, 11]");
  items[0].points = 12;
  refuses(items, "item \"Q1\": points = 12 must be in [2, 11]");
  items = dpb::study::paper_questionnaire();
  items[1].id = "";
  refuses(items, "item 2 has an empty id");
  items = dpb::study::paper_questionnaire();
  items[1].text = "";
  refuses(items, "item \"Q2\" has an empty text");
  items = dpb::study::paper_questionnaire();
  items[2].high = "";
  refuses(items, "item \"Q3\" needs both anchors");
  // 2 and 11 points, and no questionnaire at all, are fine.
  items = dpb::study::paper_questionnaire();
  items[0].points = 2;
  items[1].points = 11;
  CHECK_NOTHROW(dpb::study::check_questionnaire(items));
  CHECK_NOTHROW(dpb::study::check_questionnaire({}));
}

TEST_CASE("questionnaire: the paper's items and the names of moments", "[study][schedule]") {
  const auto items = dpb::study::paper_questionnaire();
  REQUIRE(items.size() == 3);
  CHECK(items[0].id == "Q1");
  CHECK(items[0].when == dpb::study::moment::after_condition);
  CHECK(items[0].text == "The robot behavior matched how I wanted the task to be done.");
  CHECK(items[1].id == "Q2");
  CHECK(items[1].when == dpb::study::moment::after_query);
  CHECK(items[1].text == "It was easy to choose a preferred trajectory in the comparison query.");
  CHECK(items[2].id == "Q3");
  CHECK(items[2].when == dpb::study::moment::after_batch);
  CHECK(items[2].text == "Is there any change in your optimal trajectory while interacting with the robot?");
  for (const auto& q : items) {
    CHECK(q.points == 7);
    CHECK(q.low == "Strongly disagree");
    CHECK(q.high == "Strongly agree");
  }
  for (auto m : {dpb::study::moment::after_query, dpb::study::moment::after_batch, dpb::study::moment::after_condition})
    CHECK(dpb::study::moment_named(dpb::study::name_of(m)) == m);
  CHECK_THROWS_WITH(dpb::study::moment_named("after_all"), Catch::Contains("after_all"));
}

// ---- the schedule ------------------------------------------------------------------------

TEST_CASE("schedule: items_per_condition and items_at", "[study][schedule]") {
  CHECK(make_study(real_world_plan(), two_dpb()).items_per_condition() == 21);   // 1 + 2·(4·2 + 1) + 1 + 1
  CHECK(make_study(simulation_plan(), two_dpb()).items_per_condition() == 68);   // 1 + 5·(6·2 + 1) + 1 + 1
  const auto s = make_study(real_world_plan(), two_dpb());
  CHECK(s.items_at(dpb::study::moment::after_query) == std::vector<std::size_t>{1});
  CHECK(s.items_at(dpb::study::moment::after_batch) == std::vector<std::size_t>{2});
  CHECK(s.items_at(dpb::study::moment::after_condition) == std::vector<std::size_t>{0});

  auto plan = real_world_plan();
  plan.questionnaire = {};
  plan.show_best = false;
  CHECK(make_study(plan, two_dpb()).items_per_condition() == 1 + 2 * 4);
  plan.show_best = true;
  plan.questionnaire = dpb::study::paper_questionnaire();
  plan.questionnaire.push_back({"Q4", "Another one after each query.", 5, "No", "Yes", dpb::study::moment::after_query});
  CHECK(make_study(plan, two_dpb()).items_per_condition() == 1 + 2 * (4 * 3 + 1) + 1 + 1);
}

TEST_CASE("schedule: the real-world study of section 8.1 (2 batches of 4)", "[study][schedule]") {
  // Literally, per condition: the start, then for each of the two batches four times "query, Q2"
  // and Q3, then the best trajectory and Q1.
  const std::vector<std::string> expected{
      "start",                                                                      //
      "query", "Q2", "query", "Q2", "query", "Q2", "query", "Q2", "Q3",             // batch 0
      "query", "Q2", "query", "Q2", "query", "Q2", "query", "Q2", "Q3",             // batch 1
      "best",  "Q1"};
  CHECK(expected == paper_sequence(2, 4));
  const auto s = make_study(real_world_plan(), dpb_and_greedy());
  for (std::size_t participant : {0, 1}) {
    INFO("participant " << participant);
    check_schedule(s, participant, expected);
  }
}

TEST_CASE("schedule: the simulation study of section 8.2 (5 batches of 6, 30 iterations)", "[study][schedule]") {
  const auto s = make_study(simulation_plan(), dpb_and_greedy());
  for (std::size_t participant : {0, 1}) {
    INFO("participant " << participant);
    check_schedule(s, participant, paper_sequence(5, 6));
  }
}

TEST_CASE("schedule: without show_best the end-of-condition items follow the last batch", "[study][schedule]") {
  auto plan = real_world_plan();
  plan.show_best = false;
  const auto s = make_study(plan, two_dpb());
  std::vector<std::string> expected = paper_sequence(2, 4);
  expected.erase(std::find(expected.begin(), expected.end(), "best"));
  dpb::study::session session(s, 0);
  const auto steps = walk(session, [&](const step& now) { return deterministic_response(s, now); });
  REQUIRE(steps.size() == 2 * expected.size());
  for (std::size_t i = 0; i < steps.size(); ++i) CHECK(token(s, steps[i].at) == expected[i % expected.size()]);
  // Q1 is still about the best trajectory under θ̂.
  const step& q1 = steps[expected.size() - 1].at;
  Eigen::Index argmax = -1;
  (s.trajectories().features.transpose() * session.final_estimates()[q1.condition]).maxCoeff(&argmax);
  CHECK(q1.trajectory == argmax);
}

// ---- the queries -------------------------------------------------------------------------

TEST_CASE("queries: pairs of the pool, distinct within a batch, and as the effects say", "[study][schedule]") {
  const auto s = make_study(simulation_plan(), dpb_and_greedy());
  for (std::size_t participant : {0, 1}) {
    dpb::study::session session(s, participant);
    REQUIRE(session.first_batch().has_value());
    std::map<std::pair<std::size_t, Eigen::Index>, std::vector<Eigen::Index>> asked;  // by (condition, batch)
    asked[{session.first_batch()->condition, 0}] = candidates(session.first_batch()->shown);
    CHECK(session.first_batch()->condition == session.order()[0]);
    CHECK(session.first_batch()->batch == 0);
    std::map<std::pair<std::size_t, Eigen::Index>, std::vector<Eigen::Index>> shown;
    const auto steps = walk(session, [&](const step& now) { return deterministic_response(s, now); });
    for (const auto& a : steps) {
      if (a.fx.asked) {
        CHECK(a.fx.asked->shown.size() == 6);
        asked[{a.fx.asked->condition, a.fx.asked->batch}] = candidates(a.fx.asked->shown);
      }
      if (a.at.kind != step_kind::query) continue;
      INFO("participant " << participant << ", condition " << a.at.condition << ", iteration " << a.at.iteration);
      REQUIRE(a.at.candidate >= 0);
      REQUIRE(a.at.candidate < s.pool().size());
      CHECK(s.pool().pair(a.at.candidate) == a.at.pair);
      CHECK(s.trajectories().pairs[static_cast<std::size_t>(a.at.candidate)] == a.at.pair);
      shown[{a.at.condition, a.at.batch}].push_back(a.at.candidate);
    }
    CHECK(shown.size() == 10);  // 2 conditions × 5 batches
    for (const auto& [key, list] : shown) {
      INFO("condition " << key.first << ", batch " << key.second);
      CHECK(list.size() == 6);
      CHECK(std::set<Eigen::Index>(list.begin(), list.end()).size() == list.size());
      CHECK(asked[key] == list);  // the effects list the batch in the order shown
    }
  }
}

TEST_CASE("queries: without shuffling, shown in the order the learner asked them", "[study][schedule]") {
  auto plan = simulation_plan();
  plan.shuffle_queries = false;
  const auto s = make_study(plan, two_dpb());
  for (std::size_t participant : {0, 1}) {
    dpb::study::session session(s, participant);
    const auto steps = walk(session, [&](const step& now) { return deterministic_response(s, now); });
    for (std::size_t c = 0; c < 2; ++c) {
      INFO("participant " << participant << ", condition " << c);
      // DPB does not use its seed: a learner of the same factory and pool is the session's.
      dpb::study::any_learner reference = s.conditions()[c].make(s.pool(), 12345);
      std::vector<const applied*> queries;
      for (const auto& a : steps)
        if (a.at.kind == step_kind::query && a.at.condition == c) queries.push_back(&a);
      REQUIRE(queries.size() == 30);
      for (Eigen::Index batch = 0; batch < 5; ++batch) {
        const std::vector<dpb::query> expected = reference.ask(6);
        std::vector<int> labels;
        for (Eigen::Index k = 0; k < 6; ++k) {
          const applied& a = *queries[static_cast<std::size_t>(batch * 6 + k)];
          CHECK(a.at.candidate == expected[static_cast<std::size_t>(k)].index);
          CHECK(a.at.pair == expected[static_cast<std::size_t>(k)].pair);
          labels.push_back(std::get<dpb::study::answer>(a.r).label);
        }
        reference.tell(expected, labels);
      }
      CHECK(session.final_estimates()[c] == reference.theta_hat());
    }
  }
}

TEST_CASE("queries: shuffled, the same candidates as asked in a permuted order", "[study][schedule]") {
  const auto s = make_study(simulation_plan(), two_dpb());
  int reordered = 0;
  for (std::size_t participant : {0, 1, 2, 3}) {
    dpb::study::session session(s, participant);
    const auto steps = walk(session, [&](const step& now) { return deterministic_response(s, now); });
    for (std::size_t c = 0; c < 2; ++c) {
      INFO("participant " << participant << ", condition " << c);
      dpb::study::any_learner reference = s.conditions()[c].make(s.pool(), 0);
      std::vector<const applied*> queries;
      for (const auto& a : steps)
        if (a.at.kind == step_kind::query && a.at.condition == c) queries.push_back(&a);
      REQUIRE(queries.size() == 30);
      for (std::size_t batch = 0; batch < 5; ++batch) {
        const std::vector<dpb::query> expected = reference.ask(6);
        std::map<Eigen::Index, int> label_of;
        std::vector<Eigen::Index> shown;
        for (std::size_t k = 0; k < 6; ++k) {
          const applied& a = *queries[batch * 6 + k];
          shown.push_back(a.at.candidate);
          label_of[a.at.candidate] = std::get<dpb::study::answer>(a.r).label;
        }
        std::vector<Eigen::Index> asked = candidates(expected);
        reordered += shown != asked;
        std::sort(shown.begin(), shown.end());
        std::sort(asked.begin(), asked.end());
        CHECK(shown == asked);
        // The learner was told the batch in the order asked: the reference must agree on θ̂.
        std::vector<int> labels;
        for (const auto& q : expected) labels.push_back(label_of.at(q.index));
        reference.tell(expected, labels);
      }
      CHECK(session.final_estimates()[c] == reference.theta_hat());
    }
  }
  CHECK(reordered > 30);  // of 40 batches of 6: the identity would come 1 in 720
}

TEST_CASE("schedule: A is shown on the right for about half of the queries, the same for a query and its questions",
          "[study][schedule]") {
  const dpb::study::study s("sides", dpb_study_test::trajectories(), dpb_study_test::two_dpb(),
                            dpb_study_test::simulation_plan(), 11);
  dpb::study::session x(s, 0);
  std::size_t queries = 0, right = 0;
  bool last = false;
  for (auto now = x.next(); now.kind != dpb::study::step_kind::finished; now = x.next()) {
    if (now.kind == dpb::study::step_kind::query) {
      ++queries;
      right += now.a_on_right;
      last = now.a_on_right;
    } else if (now.kind == dpb::study::step_kind::question && now.query >= 0) {
      CHECK(now.a_on_right == last);  // the question after a query is about that query, as shown
    } else {
      CHECK_FALSE(now.a_on_right);
    }
    x.apply(dpb_study_test::deterministic_response(s, now));
  }
  REQUIRE(queries == 60);
  // A fair bit per query: 60 draws land outside [15, 45] with probability below 10⁻⁴.
  CHECK(right >= 15);
  CHECK(right <= 45);

  auto plan = dpb_study_test::simulation_plan();
  plan.randomise_sides = false;
  const dpb::study::study fixed("sides", dpb_study_test::trajectories(), dpb_study_test::two_dpb(), plan, 11);
  dpb::study::session y(fixed, 0);
  for (auto now = y.next(); now.kind != dpb::study::step_kind::finished; now = y.next()) {
    CHECK_FALSE(now.a_on_right);
    y.apply(dpb_study_test::deterministic_response(fixed, now));
  }
}
