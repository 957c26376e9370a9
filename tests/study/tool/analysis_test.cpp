#include "study/analysis.hpp"
#include "study/tables.hpp"

#include <dpb/core/error.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/study/questionnaire.hpp>

#include <catch2/catch.hpp>

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using dpb::study_tool::study_tables;

namespace {

// The two-sided p-value P(|T_ν| ≥ |t|) of Student's t for an integer ν in closed form
// (Abramowitz & Stegun 26.7.3–26.7.4, θ = atan(|t|/√ν)), independent of Boost:
// ν odd:  A = (2/π)(θ + sin θ (cos θ + (2/3) cos³θ + … + (2·4…(ν−3))/(1·3…(ν−2)) cos^{ν−2}θ)), A = 2θ/π for ν = 1;
// ν even: A = sin θ (1 + (1/2) cos²θ + (1·3)/(2·4) cos⁴θ + … + (1·3…(ν−3))/(2·4…(ν−2)) cos^{ν−2}θ);
// p = 1 − A.
double student_p(double t, int nu) {
  const double theta = std::atan(std::abs(t) / std::sqrt(double(nu)));
  const double s = std::sin(theta), c = std::cos(theta);
  double sum = 0.0;
  if (nu % 2 == 1) {
    double term = c;
    for (int j = 1; 2 * j - 1 <= nu - 2; ++j) {
      sum += term;
      term *= (2.0 * j) / (2.0 * j + 1.0) * c * c;
    }
    return 1.0 - 2.0 / M_PI * (theta + s * sum);
  }
  double term = 1.0;
  for (int j = 0; 2 * j <= nu - 2; ++j) {
    sum += term;
    term *= (2.0 * j + 1.0) / (2.0 * j + 2.0) * c * c;
  }
  return 1.0 - s * sum;
}

// A small within-subject study: conditions DPB and Greedy, the paper's Q1 (end), Q2 (after each
// query) and Q3 (after each batch), 2 batches of 2 queries. Four finished participants (P03 and
// P04 simulated, d = 2) and a fifth who answered one query only (left out of the analysis).
//
// The expected numbers, by hand (s² with divisor n − 1):
// Q1: DPB {6, 5, 7, 6} mean 6, s² 2/3; Greedy {4, 4, 5, 3} mean 4, s² 2/3.
//   Welch: se² = 2/3/4 + 2/3/4 = 1/3, t = 2/√(1/3) = 2√3, ν = (1/3)² / (2·(1/6)²/3) = 6.
//   Paired: d = {2, 1, 2, 3}, mean 2, s_d² = 2/3, t = 2/(√(2/3)/2) = 2√6, ν = 3.
// Q2 (per participant the mean of 4 answers): DPB {6.5, 5.5, 6.5, 5.5} mean 6, s² 1/3;
//   Greedy {4.5, 4.5, 3.5, 3.5} mean 4, s² 1/3. Welch: se² = 1/6, t = 2√6, ν = 6.
//   Paired: d = {2, 1, 3, 2}: t = 2√6, ν = 3.
//   Per batch: DPB b0 {6.5, 5, 7, 5.5} mean 6, s² 5/6; b1 {6.5, 6, 6, 5.5} mean 6, s² 1/6;
//   Greedy b0 {4.5, 4, 3.5, 3} mean 3.75, s² 5/12; b1 {4.5, 5, 3.5, 4} mean 4.25, s² 5/12.
// Q3: DPB b0 {2, 1, 2, 3} mean 2, s² 2/3; b1 {6, 5, 7, 6} mean 6, s² 2/3;
//   Greedy b0 {1, 2, 1, 2} mean 1.5, s² 1/3; b1 {4, 4, 5, 3} mean 4, s² 2/3.
// Response time at iteration i: DPB 1000(p + 1) + 100 i ms: mean 2500 + 100 i, s² = 5e6/3;
//   Greedy 500(p + 1) + 50 i: mean 1250 + 50 i, s² = 1.25e6/3.
// Final cosine (θ* = (0, 1) for both simulated participants): DPB θ̂ (3, 4), (0, 2): {0.8, 1}, mean
//   0.9, s² 0.02; Greedy (3, 4), (4, 3): {0.8, 0.6}, mean 0.7, s² 0.02. Welch: se² = 0.02, t = √2,
//   ν = 0.02² / (2·0.01²) = 2. Paired: d = {0, 0.4}, mean 0.2, s_d² = 0.08, t = 0.2/(√0.08/√2) = 1, ν = 1.
// Bonferroni: the family is {Q1, Q2} × 1 pair, m = 2.
study_tables hand_tables() {
  study_tables t;
  t.study = "hand study";
  t.conditions = {"DPB", "Greedy"};
  t.questionnaire = dpb::study::paper_questionnaire();
  t.batches = 2;
  t.batch_size = 2;
  const int q1[2][4] = {{6, 5, 7, 6}, {4, 4, 5, 3}};
  // q2[condition][participant][iteration]
  const int q2[2][4][4] = {{{6, 7, 6, 7}, {5, 5, 6, 6}, {7, 7, 6, 6}, {5, 6, 5, 6}},
                           {{4, 5, 4, 5}, {4, 4, 5, 5}, {3, 4, 3, 4}, {3, 3, 4, 4}}};
  const int q3[2][4][2] = {{{2, 6}, {1, 5}, {2, 7}, {3, 6}}, {{1, 4}, {2, 4}, {1, 5}, {2, 3}}};
  const char* last_theta_hat[2][4] = {{"1 0", "1 0", "3 4", "0 2"}, {"1 0", "1 0", "3 4", "4 3"}};
  const std::array<const char*, 4> order{"DPB;Greedy", "Greedy;DPB", "DPB;Greedy", "Greedy;DPB"};
  std::int64_t clock = 1'700'000'000'000;
  for (std::int64_t p = 0; p < 4; ++p) {
    const bool simulated = p >= 2;
    t.participants.push_back({p, "P0" + std::to_string(p + 1), order[p], "finished", simulated,
                              simulated ? (p == 2 ? "1 0" : "0 1") : "", simulated ? (p == 2 ? "0 1" : "1 0") : "",
                              simulated ? (p == 2 ? 1 : -1) : -1, clock});
    for (std::int64_t position = 0; position < 2; ++position) {
      const int c = (p % 2 == 0) ? int(position) : 1 - int(position);
      const std::string name = t.conditions[c];
      std::int64_t item = 1;  // item 0 is the condition's start
      for (std::int64_t batch = 0; batch < 2; ++batch) {
        for (std::int64_t query = 0; query < 2; ++query) {
          const std::int64_t iteration = batch * 2 + query;
          if (batch == 1 && query == 0)
            t.events.push_back({p, name, position, item, batch, "environment_changed", "wine glass", clock});
          const double ms = c == 0 ? 1000.0 * double(p + 1) + 100.0 * double(iteration)
                                   : 500.0 * double(p + 1) + 50.0 * double(iteration);
          t.answers.push_back({p, name, position, item++, batch, query, iteration, 0, 1, 1, ms, clock++, false});
          t.responses.push_back({p, name, position, item++, batch, query, "Q2", "after_query", q2[c][p][iteration], clock++});
        }
        t.responses.push_back({p, name, position, item++, batch, -1, "Q3", "after_batch", q3[c][p][batch], clock++});
        t.estimates.push_back({p, name, batch, batch == 0 ? "1 0" : last_theta_hat[c][p]});
      }
      ++item;  // the best trajectory shown
      t.responses.push_back({p, name, position, item, -1, -1, "Q1", "after_condition", q1[c][p], clock++});
    }
  }
  // P05 answered one query of DPB: an incomplete condition, left out (its 99999 ms would show).
  t.participants.push_back({4, "P05", "DPB;Greedy", "active", false, "", "", -1, clock});
  t.answers.push_back({4, "DPB", 0, 1, 0, 0, 0, 0, 1, 0, 99999.0, clock++, false});
  t.responses.push_back({4, "DPB", 0, 2, 0, 0, "Q2", "after_query", 1, clock++});
  return t;
}

// A directory for one test case's output: $DPB_ANALYSIS_TEST_OUT/<name> when that variable is set
// (kept, e.g. for tests/study/check_analysis.py), else a fresh temporary directory removed after.
class output_dir {
 public:
  explicit output_dir(const std::string& name) {
    if (const char* keep = std::getenv("DPB_ANALYSIS_TEST_OUT")) {
      path_ = fs::path(keep) / name;
      keep_ = true;
    } else {
      path_ = fs::temp_directory_path() / ("dpb_analysis_test_" + std::to_string(::getpid()) + "_" + name);
    }
    fs::remove_all(path_);
  }
  ~output_dir() {
    std::error_code ignored;
    if (!keep_) fs::remove_all(path_, ignored);
  }
  output_dir(const output_dir&) = delete;
  output_dir& operator=(const output_dir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  bool keep_ = false;
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::vector<std::string> lines;
  std::istringstream in(slurp(file));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Splits a line of our summary/tests CSV (no quoted fields in these tests).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

double number(const std::string& field) { return field.empty() ? std::nan("") : std::stod(field); }

bool is_png(const fs::path& file) {
  const std::string bytes = slurp(file);
  return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

// summary.csv as measure|condition|batch|iteration → {n, mean, std}.
std::map<std::string, std::array<double, 3>> read_summary(const fs::path& file) {
  const auto lines = lines_of(file);
  REQUIRE(!lines.empty());
  CHECK(lines[0] == "measure,condition,batch,iteration,n,mean,std");
  std::map<std::string, std::array<double, 3>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = split(lines[i]);
    REQUIRE(f.size() == 7);
    rows[f[0] + "|" + f[1] + "|" + f[2] + "|" + f[3]] = {number(f[4]), number(f[5]), number(f[6])};
  }
  return rows;
}

// tests.csv as measure|a|b|test → the 12 fields.
std::map<std::string, std::vector<std::string>> read_tests(const fs::path& file) {
  const auto lines = lines_of(file);
  REQUIRE(!lines.empty());
  CHECK(lines[0] == "measure,condition_a,condition_b,test,n_a,n_b,mean_a,mean_b,t,df,p,p_bonferroni");
  std::map<std::string, std::vector<std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = split(lines[i]);
    REQUIRE(f.size() == 12);
    rows[f[0] + "|" + f[1] + "|" + f[2] + "|" + f[3]] = f;
  }
  return rows;
}

bool close(double actual, double expected, double rel = 1e-12) {
  return std::abs(actual - expected) <= rel * std::max(1.0, std::abs(expected));
}

}  // namespace

TEST_CASE("write_csv: header lines, shortest decimals and RFC 4180 quoting", "[study][tool][export]") {
  study_tables t;
  t.study = "quoting";
  t.conditions = {"A"};
  t.questionnaire = dpb::study::paper_questionnaire();
  t.batches = 1;
  t.batch_size = 1;
  t.participants.push_back({0, "P,1", "A", "finished", true, "0.1 -2", "", -1, 42});
  t.answers.push_back({0, "A", 0, 1, 0, 0, 0, 3, 7, 1, 1234.5, 43, true});
  t.events.push_back({0, "A", 0, 1, 0, "note", "she said \"stop\", then\nwent on", 44});
  output_dir out("quoting");
  dpb::study_tool::write_csv(t, out.path());

  const std::string participants = slurp(out.path() / "participants.csv");
  CHECK(participants ==
        "participant,label,order,status,simulated,theta_before,theta_after,change_batch,created_ms\n"
        "0,\"P,1\",A,finished,1,0.1 -2,,-1,42\n");
  CHECK(slurp(out.path() / "answers.csv") ==
        "participant,condition,position,item,batch,query,iteration,trajectory_a,trajectory_b,a_on_right,label,"
        "response_ms,recorded_ms\n0,A,0,1,0,0,0,3,7,1,1,1234.5,43\n");
  CHECK(slurp(out.path() / "events.csv") ==
        "participant,condition,position,item,batch,kind,text,recorded_ms\n"
        "0,A,0,1,0,note,\"she said \"\"stop\"\", then\nwent on\",44\n");
  CHECK(slurp(out.path() / "responses.csv") ==
        "participant,condition,position,item,batch,query,question,when,value,recorded_ms\n");
  CHECK(slurp(out.path() / "estimates.csv") == "participant,condition,batch,theta_hat\n");
  CHECK(slurp(out.path() / "study.csv") == "study,conditions,batches,batch_size\nquoting,A,1,1\n");
  const auto questionnaire = lines_of(out.path() / "questionnaire.csv");
  REQUIRE(questionnaire.size() == 4);
  CHECK(questionnaire[0] == "id,text,points,low,high,when");
  CHECK(questionnaire[1] ==
        "Q1,The robot behavior matched how I wanted the task to be done.,7,Strongly disagree,Strongly agree,"
        "after_condition");
  CHECK(questionnaire[3] ==
        "Q3,Is there any change in your optimal trajectory while interacting with the robot?,7,Strongly disagree,"
        "Strongly agree,after_batch");

  CHECK(dpb::study_tool::csv_field("plain") == "plain");
  CHECK(dpb::study_tool::csv_field("a\rb") == "\"a\rb\"");
  CHECK(dpb::study_tool::csv_field("\"") == "\"\"\"\"");
}

TEST_CASE("analyze: summaries and tests of a hand-computed study", "[study][tool][analysis]") {
  output_dir out("hand");
  const auto s = dpb::study_tool::analyze(hand_tables(), out.path());
  CHECK(s.participants == 5);
  CHECK(s.finished == 4);
  CHECK(s.completed_conditions == 8);
  CHECK(s.incomplete_conditions == 1);
  CHECK(s.family_size == 2);
  REQUIRE(s.change_batch.has_value());
  CHECK(*s.change_batch == 1.0);
  CHECK(s.change_batch_uniform);

  const auto summary = read_summary(out.path() / "summary.csv");
  // key → {n, mean, variance}
  std::map<std::string, std::array<double, 3>> expected{
      {"Q1|DPB||", {4, 6, 2.0 / 3}},          {"Q1|Greedy||", {4, 4, 2.0 / 3}},
      {"Q2|DPB||", {4, 6, 1.0 / 3}},          {"Q2|DPB|0|", {4, 6, 5.0 / 6}},
      {"Q2|DPB|1|", {4, 6, 1.0 / 6}},         {"Q2|Greedy||", {4, 4, 1.0 / 3}},
      {"Q2|Greedy|0|", {4, 3.75, 5.0 / 12}},  {"Q2|Greedy|1|", {4, 4.25, 5.0 / 12}},
      {"Q3|DPB|0|", {4, 2, 2.0 / 3}},         {"Q3|DPB|1|", {4, 6, 2.0 / 3}},
      {"Q3|Greedy|0|", {4, 1.5, 1.0 / 3}},    {"Q3|Greedy|1|", {4, 4, 2.0 / 3}},
      {"final_cosine|DPB||", {2, 0.9, 0.02}}, {"final_cosine|Greedy||", {2, 0.7, 0.02}},
  };
  for (int i = 0; i < 4; ++i) {
    const std::string batch = std::to_string(i / 2), it = std::to_string(i);
    expected["response_ms|DPB|" + batch + "|" + it] = {4, 2500.0 + 100.0 * i, 5e6 / 3};
    expected["response_ms|Greedy|" + batch + "|" + it] = {4, 1250.0 + 50.0 * i, 1.25e6 / 3};
  }
  CHECK(summary.size() == expected.size());
  for (const auto& [key, e] : expected) {
    CAPTURE(key);
    REQUIRE(summary.contains(key));
    const auto& row = summary.at(key);
    CHECK(row[0] == e[0]);
    CHECK(close(row[1], e[1]));
    CHECK(close(row[2], std::sqrt(e[2])));
  }

  const auto tests = read_tests(out.path() / "tests.csv");
  CHECK(tests.size() == 6);
  struct expectation {
    std::string key;
    double n_a, n_b, mean_a, mean_b, t, df;
    bool family;
  };
  const std::vector<expectation> tested{
      {"Q1|DPB|Greedy|welch", 4, 4, 6, 4, 2 * std::sqrt(3.0), 6, true},
      {"Q1|DPB|Greedy|paired", 4, 4, 6, 4, 2 * std::sqrt(6.0), 3, true},
      {"Q2|DPB|Greedy|welch", 4, 4, 6, 4, 2 * std::sqrt(6.0), 6, true},
      {"Q2|DPB|Greedy|paired", 4, 4, 6, 4, 2 * std::sqrt(6.0), 3, true},
      {"final_cosine|DPB|Greedy|welch", 2, 2, 0.9, 0.7, std::sqrt(2.0), 2, false},
      {"final_cosine|DPB|Greedy|paired", 2, 2, 0.9, 0.7, 1, 1, false},
  };
  for (const auto& e : tested) {
    CAPTURE(e.key);
    REQUIRE(tests.contains(e.key));
    const auto& f = tests.at(e.key);
    CHECK(number(f[4]) == e.n_a);
    CHECK(number(f[5]) == e.n_b);
    CHECK(close(number(f[6]), e.mean_a));
    CHECK(close(number(f[7]), e.mean_b));
    CHECK(close(number(f[8]), e.t, 1e-10));
    CHECK(close(number(f[9]), e.df, 1e-10));
    const double p = student_p(e.t, int(e.df));
    CHECK(std::abs(number(f[10]) - p) <= 1e-10);
    if (e.family)
      CHECK(std::abs(number(f[11]) - std::min(1.0, 2 * p)) <= 2e-10);
    else
      CHECK(f[11].empty());
  }
  // Two of the closed forms written out: ν = 1 gives p = 1 − (2/π) atan(1) = 1/2; ν = 2 at t = √2
  // gives 1 − √2/√4.
  CHECK(std::abs(number(tests.at("final_cosine|DPB|Greedy|paired")[10]) - 0.5) <= 1e-10);
  CHECK(std::abs(number(tests.at("final_cosine|DPB|Greedy|welch")[10]) - (1 - std::sqrt(0.5))) <= 1e-10);

  for (const char* name : {"figure_q1_q2", "figure_q3", "figure_response_time"}) {
    CAPTURE(name);
    CHECK(is_png(out.path() / (std::string(name) + ".png")));
    CHECK(fs::file_size(out.path() / (std::string(name) + ".dat")) > 0);
  }
  CHECK(s.figures.size() == 3);
  CHECK(s.skipped.empty());
  for (const char* file : {"participants.csv", "answers.csv", "responses.csv", "events.csv", "estimates.csv"})
    CHECK(fs::exists(out.path() / "export" / file));

  const std::string report = slurp(out.path() / "REPORT.md");
  CHECK(report.find("# Study analysis: hand study") != std::string::npos);
  for (const char* text : {"DPB", "Greedy", "figure_q1_q2.png", "figure_q3.png", "figure_response_time.png",
                           "5 enrolled, 4 finished", "always in batch 2", "DPB vs Greedy on Q1: mean 6.00 vs 4.00"})
    CHECK(report.find(text) != std::string::npos);
}

// Random tables of 3 conditions, 3 batches of 2, 7 participants (the last one's third condition
// lacks its Q1, so it is left out); every other participant simulated with d = 3. Checked here for
// the counts and the Bonferroni factor; tests/study/check_analysis.py recomputes every number of
// its output (DPB_ANALYSIS_TEST_OUT=dir keeps it in dir/random).
TEST_CASE("analyze: random tables, three conditions", "[study][tool][analysis]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::uniform_int_distribution<int> likert(1, 7);
  std::uniform_real_distribution<double> ms(300.0, 5000.0), coordinate(-1.0, 1.0);
  auto vector3 = [&] {
    std::ostringstream v;
    v << dpb::detail::shortest_decimal(coordinate(rng)) << ' ' << dpb::detail::shortest_decimal(coordinate(rng)) << ' '
      << dpb::detail::shortest_decimal(coordinate(rng));
    return v.str();
  };
  study_tables t;
  t.study = "random";
  t.conditions = {"DPB", "Greedy", "Random"};
  t.questionnaire = dpb::study::paper_questionnaire();
  t.batches = 3;
  t.batch_size = 2;
  for (std::int64_t p = 0; p < 7; ++p) {
    const bool simulated = p % 2 == 0;
    const std::int64_t change = simulated ? std::int64_t(rng() % 3) - 1 : -1;
    t.participants.push_back({p, "P" + std::to_string(p), "", p == 6 ? "active" : "finished", simulated,
                              simulated ? vector3() : "", simulated ? vector3() : "", change, 0});
    for (std::int64_t position = 0; position < 3; ++position) {
      const std::string name = t.conditions[std::size_t((p + position) % 3)];
      t.participants.back().order += (position ? ";" : "") + name;
      std::int64_t item = 1;
      for (std::int64_t batch = 0; batch < 3; ++batch) {
        for (std::int64_t query = 0; query < 2; ++query) {
          if (query == 0 && batch == 1 + p % 2)
            t.events.push_back({p, name, position, item, batch, "environment_changed", "", 0});
          t.answers.push_back({p, name, position, item++, batch, query, batch * 2 + query, 0, 1, 1, ms(rng), 0, false});
          t.responses.push_back({p, name, position, item++, batch, query, "Q2", "after_query", likert(rng), 0});
        }
        t.responses.push_back({p, name, position, item++, batch, -1, "Q3", "after_batch", likert(rng), 0});
        t.estimates.push_back({p, name, batch, vector3()});
      }
      if (p < 6 || position < 2)
        t.responses.push_back({p, name, position, item + 1, -1, -1, "Q1", "after_condition", likert(rng), 0});
    }
  }
  output_dir out("random");
  const auto s = dpb::study_tool::analyze(t, out.path());
  CHECK(s.completed_conditions == 20);
  CHECK(s.incomplete_conditions == 1);
  CHECK(s.family_size == 2 * 3);
  CHECK_FALSE(s.change_batch_uniform);
  // environment_changed in batch 1 for even participants (11 analysed conditions), 2 for odd (9)
  CHECK(*s.change_batch == Approx((11 * 1 + 9 * 2) / 20.0).epsilon(1e-14));
  // (Q1, Q2, final_cosine) × 3 pairs × (welch, paired)
  REQUIRE(s.tests.size() == 18);
  for (const auto& row : s.tests) {
    CAPTURE(row.measure, row.condition_a, row.condition_b, row.test);
    CHECK(row.p >= 0.0);
    CHECK(row.p <= 1.0);
    if (row.measure == "final_cosine")
      CHECK(std::isnan(row.p_bonferroni));
    else
      CHECK(row.p_bonferroni == std::min(1.0, 6 * row.p));
  }
  CHECK(s.figures.size() == 3);
}

TEST_CASE("analyze: a reference condition, and environment changes at different batches", "[study][tool][analysis]") {
  study_tables t = hand_tables();
  t.events.front().batch = 0;  // one of the eight events a batch earlier
  output_dir out("reference");
  dpb::study_tool::analysis_options options;
  options.reference = "Greedy";
  options.figures = false;
  const auto s = dpb::study_tool::analyze(t, out.path(), options);
  REQUIRE(s.change_batch.has_value());
  CHECK(*s.change_batch == Approx(7.0 / 8.0).epsilon(1e-15));
  CHECK_FALSE(s.change_batch_uniform);
  CHECK(s.figures.empty());
  CHECK_FALSE(fs::exists(out.path() / "figure_q3.png"));
  const auto tests = read_tests(out.path() / "tests.csv");
  REQUIRE(tests.contains("Q1|Greedy|DPB|welch"));
  CHECK(close(number(tests.at("Q1|Greedy|DPB|welch")[8]), -2 * std::sqrt(3.0), 1e-10));
  const std::string report = slurp(out.path() / "REPORT.md");
  CHECK(report.find("not all in the same batch") != std::string::npos);
  CHECK(report.find("Figures were not requested") != std::string::npos);

  options.reference = "Nope";
  CHECK_THROWS_AS(dpb::study_tool::analyze(t, out.path(), options), dpb::invalid_argument);
  options.reference.clear();
  study_tables bad = t;
  bad.responses.front().question = "Q9";  // not in the questionnaire
  CHECK_THROWS_WITH(dpb::study_tool::analyze(bad, out.path(), options), Catch::Contains("\"Q9\""));
  bad = t;
  bad.answers.front().condition = "Other";
  CHECK_THROWS_WITH(dpb::study_tool::analyze(bad, out.path(), options), Catch::Contains("\"Other\""));
  bad = t;
  bad.estimates.back().theta_hat = "1 x";
  CHECK_THROWS_WITH(dpb::study_tool::analyze(bad, out.path(), options), Catch::Contains("theta_hat"));
  bad = t;
  bad.questionnaire[0].id = "final_cosine";
  CHECK_THROWS_AS(dpb::study_tool::analyze(bad, out.path(), options), dpb::invalid_argument);
}

TEST_CASE("analyze: one participant per condition gives n/a tests", "[study][tool][analysis]") {
  study_tables t = hand_tables();
  auto others = [](const auto& row) { return row.participant != 0; };
  std::erase_if(t.participants, others);
  std::erase_if(t.answers, others);
  std::erase_if(t.responses, others);
  std::erase_if(t.events, others);
  std::erase_if(t.estimates, others);
  output_dir out("single");
  const auto s = dpb::study_tool::analyze(t, out.path());
  const auto summary = read_summary(out.path() / "summary.csv");
  REQUIRE(summary.contains("Q1|DPB||"));
  CHECK(summary.at("Q1|DPB||")[0] == 1);
  CHECK(summary.at("Q1|DPB||")[1] == 6);
  CHECK(std::isnan(summary.at("Q1|DPB||")[2]));
  const auto tests = read_tests(out.path() / "tests.csv");
  REQUIRE(tests.contains("Q1|DPB|Greedy|welch"));
  const auto& f = tests.at("Q1|DPB|Greedy|welch");
  CHECK(f[4] == "1");
  CHECK(f[8].empty());
  CHECK(f[10].empty());
  CHECK(f[11].empty());
  CHECK(slurp(out.path() / "REPORT.md").find("n/a") != std::string::npos);
  CHECK(s.figures.size() == 3);
}

TEST_CASE("analyze: no participants gives a report that says so", "[study][tool][analysis]") {
  study_tables t;
  t.study = "empty";
  t.conditions = {"A", "B"};
  t.questionnaire = dpb::study::paper_questionnaire();
  t.batches = 2;
  t.batch_size = 4;
  output_dir out("empty");
  const auto s = dpb::study_tool::analyze(t, out.path());
  CHECK(s.participants == 0);
  CHECK(s.figures.empty());
  CHECK(lines_of(out.path() / "summary.csv").size() == 1);
  // The family's tests (Q1 and Q2 × A vs B, Welch and paired) are listed, each n/a.
  const auto tests = read_tests(out.path() / "tests.csv");
  CHECK(tests.size() == 4);
  CHECK(tests.at("Q1|A|B|welch")[4] == "0");
  CHECK(tests.at("Q1|A|B|welch")[10].empty());
  CHECK(fs::exists(out.path() / "export" / "participants.csv"));
  CHECK(slurp(out.path() / "REPORT.md").find("There is no data") != std::string::npos);
  CHECK_FALSE(fs::exists(out.path() / "figure_q1_q2.png"));
}

TEST_CASE("analyze: gnuplot missing is a clear error", "[study][tool][analysis]") {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  output_dir out("no_gnuplot");
  const fs::path empty = out.path() / "empty_bin";
  fs::create_directories(empty);
  ::setenv("PATH", empty.c_str(), 1);
  std::string message;
  try {
    dpb::study_tool::analyze(hand_tables(), out.path());
  } catch (const dpb::study_tool::analysis_error& e) {
    message = e.what();
  }
  ::setenv("PATH", path.c_str(), 1);
  CHECK(message.find("gnuplot is not on PATH") != std::string::npos);
  CHECK_FALSE(fs::exists(out.path() / "summary.csv"));  // it fails before writing anything
}
