// `dpb-study analyze` (analysis.hpp): per-participant values of every measure, their summaries,
// the t-tests with the Bonferroni correction, the figures of §8 (Figures 5 and 6) and REPORT.md.

#include "analysis.hpp"

#include "../../examples/gnuplot.hpp"

#include <dpb/core/error.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/io/detail/file.hpp>
#include <dpb/sim/metrics.hpp>
#include <dpb/stats/bonferroni.hpp>
#include <dpb/stats/descriptive.hpp>
#include <dpb/stats/t_test.hpp>

#include <Eigen/Core>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <compare>
#include <functional>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <utility>

namespace dpb::study_tool {

namespace {

namespace fs = std::filesystem;
using dpb::study::moment;

constexpr std::string_view who = "dpb::study_tool::analyze";
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

/// What a measure is: a questionnaire item (by when it is asked), the response time of each
/// query, or the final cosine of a simulated participant.
enum class measure_kind { after_condition, after_query, after_batch, response_time, final_cosine };

struct measure {
  std::string name;
  measure_kind kind;
  const dpb::study::likert_item* item = nullptr;  // items only
};

/// A cell of the analysis: one measure in one condition, overall (batch = iteration = −1), at a
/// batch, or at an iteration (with its batch).
struct cell_key {
  std::size_t measure = 0;
  std::size_t condition = 0;
  std::int64_t batch = -1;
  std::int64_t iteration = -1;
  auto operator<=>(const cell_key&) const = default;
};

/// One value per participant (by number): the mean of the participant's records in the cell.
using participant_values = std::map<std::int64_t, double>;

/// Everything analyze derives from the tables before writing.
struct analysis_data {
  std::vector<measure> measures;  // after_condition, after_query, after_batch items, response_ms, final_cosine
  std::map<cell_key, participant_values> cells;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (a, b) condition indices
  std::vector<std::int64_t> change_batches;  // environment_changed events' batches (analysed conditions)
  std::size_t events_outside_batches = 0;    // environment_changed events with batch −1
  std::size_t simulated = 0;
};

std::size_t index_of(const std::vector<std::string>& names, const std::string& name, std::string_view what) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) dpb::detail::fail(who, what, " \"", name, "\" is not one of the study's conditions");
  return static_cast<std::size_t>(it - names.begin());
}

/// The numbers of a θ written as numbers joined by ' '.
Eigen::VectorXd parse_theta(const std::string& text, std::string_view what) {
  std::vector<double> values;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == ' ') {
      ++i;
      continue;
    }
    const std::size_t end = std::min(text.find(' ', i), text.size());
    double x = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data() + i, text.data() + end, x);
    if (ec != std::errc{} || ptr != text.data() + end || !std::isfinite(x))
      dpb::detail::fail(who, what, " = \"", text, "\" is not a list of finite numbers");
    values.push_back(x);
    i = end;
  }
  if (values.empty()) dpb::detail::fail(who, what, " is empty");
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

/// The measures in the order of summary.csv: the items asked at the end of a condition, after
/// each query and after each batch (questionnaire order within each), then response_ms and
/// final_cosine.
std::vector<measure> measures_of(const study_tables& tables) {
  std::vector<measure> out;
  for (const moment when : {moment::after_condition, moment::after_query, moment::after_batch})
    for (const auto& q : tables.questionnaire)
      if (q.when == when) {
        if (q.id == "response_ms" || q.id == "final_cosine")
          dpb::detail::fail(who, "item id \"", q.id, "\" is the name of a measure of its own; rename the item");
        out.push_back({q.id,
                       when == moment::after_condition ? measure_kind::after_condition
                       : when == moment::after_query   ? measure_kind::after_query
                                                       : measure_kind::after_batch,
                       &q});
      }
  out.push_back({"response_ms", measure_kind::response_time});
  out.push_back({"final_cosine", measure_kind::final_cosine});
  return out;
}

bool in_family(const measure& m) {
  return m.kind == measure_kind::after_condition || m.kind == measure_kind::after_query;
}

/// How often the schedule asks `item` in one condition.
std::size_t expected_responses(const dpb::study::likert_item& item, std::int64_t batches, std::int64_t b) {
  switch (item.when) {
    case moment::after_query: return static_cast<std::size_t>(batches * b);
    case moment::after_batch: return static_cast<std::size_t>(batches);
    case moment::after_condition: return 1;
  }
  return 1;
}

analysis_data collect(const study_tables& tables, const analysis_options& options, analysis_summary& summary) {
  analysis_data data;
  data.measures = measures_of(tables);
  const std::size_t conditions = tables.conditions.size();
  std::map<std::string, std::size_t> measure_index;
  for (std::size_t m = 0; m < data.measures.size(); ++m) measure_index[data.measures[m].name] = m;

  std::map<std::int64_t, const participant_row*> people;
  for (const participant_row& p : tables.participants) {
    if (!people.emplace(p.participant, &p).second)
      dpb::detail::fail(who, "participant ", p.participant, " appears twice in the participants table");
    summary.finished += p.status == "finished";
    data.simulated += p.simulated;
  }
  summary.participants = people.size();
  auto known = [&](std::int64_t participant, std::string_view table) {
    if (!people.contains(participant))
      dpb::detail::fail(who, table, " has a row of participant ", participant, " who is not enrolled");
  };

  // Which (participant, condition) pairs are complete: every query answered, every item responded
  // to as often as the schedule asks.
  using pc = std::pair<std::int64_t, std::size_t>;
  std::map<pc, std::set<std::int64_t>> answered;
  std::map<pc, std::map<std::string, std::size_t>> responded;
  for (const answer_row& a : tables.answers) {
    known(a.participant, "answers");
    answered[{a.participant, index_of(tables.conditions, a.condition, "an answer's condition")}].insert(a.iteration);
  }
  for (const response_row& r : tables.responses) {
    known(r.participant, "responses");
    const std::size_t c = index_of(tables.conditions, r.condition, "a response's condition");
    const auto it = measure_index.find(r.question);
    if (it == measure_index.end() || data.measures[it->second].item == nullptr)
      dpb::detail::fail(who, "participant ", r.participant, " responded to item \"", r.question,
                        "\", which is not in the questionnaire");
    if (r.when != dpb::study::name_of(data.measures[it->second].item->when))
      dpb::detail::fail(who, "participant ", r.participant, ": a response to \"", r.question, "\" says it was asked ",
                        r.when, " but the questionnaire asks it ", dpb::study::name_of(data.measures[it->second].item->when));
    ++responded[{r.participant, c}][r.question];
  }
  std::set<pc> complete;
  for (const auto& [participant, row] : people)
    for (std::size_t c = 0; c < conditions; ++c) {
      const pc key{participant, c};
      const auto a = answered.find(key);
      const auto r = responded.find(key);
      if (a == answered.end() && r == responded.end()) continue;
      bool done = a != answered.end() && a->second.size() == static_cast<std::size_t>(tables.batches * tables.batch_size);
      for (const auto& q : tables.questionnaire) {
        const std::size_t given = r == responded.end() || !r->second.contains(q.id) ? 0 : r->second.at(q.id);
        done = done && given == expected_responses(q, tables.batches, tables.batch_size);
      }
      if (done)
        complete.insert(key);
      else
        ++summary.incomplete_conditions;
    }
  summary.completed_conditions = complete.size();

  std::map<cell_key, std::map<std::int64_t, std::vector<double>>> raw;
  for (const response_row& r : tables.responses) {
    const std::size_t c = index_of(tables.conditions, r.condition, "a response's condition");
    if (!complete.contains({r.participant, c})) continue;
    const std::size_t m = measure_index.at(r.question);
    const double v = static_cast<double>(r.value);
    switch (data.measures[m].kind) {
      case measure_kind::after_condition: raw[{m, c, -1, -1}][r.participant].push_back(v); break;
      case measure_kind::after_query:
        raw[{m, c, -1, -1}][r.participant].push_back(v);
        raw[{m, c, r.batch, -1}][r.participant].push_back(v);
        break;
      case measure_kind::after_batch: raw[{m, c, r.batch, -1}][r.participant].push_back(v); break;
      default: break;
    }
  }
  const std::size_t response_time = measure_index.at("response_ms"), final_cosine = measure_index.at("final_cosine");
  for (const answer_row& a : tables.answers) {
    const std::size_t c = index_of(tables.conditions, a.condition, "an answer's condition");
    if (!complete.contains({a.participant, c})) continue;
    if (!std::isfinite(a.response_ms) || a.response_ms < 0)
      dpb::detail::fail(who, "participant ", a.participant, ", condition \"", a.condition, "\", iteration ",
                        a.iteration, ": response_ms = ", a.response_ms, " must be finite and >= 0");
    raw[{response_time, c, a.batch, a.iteration}][a.participant].push_back(a.response_ms);
  }
  // The final cosine: the condition's last θ̂ against the participant's last θ*.
  std::map<pc, const estimate_row*> last_estimate;
  for (const estimate_row& e : tables.estimates) {
    known(e.participant, "estimates");
    const pc key{e.participant, index_of(tables.conditions, e.condition, "an estimate's condition")};
    auto& last = last_estimate[key];
    if (last == nullptr || e.batch > last->batch) last = &e;
  }
  for (const auto& [key, e] : last_estimate) {
    const participant_row& p = *people.at(key.first);
    if (!p.simulated || !complete.contains(key)) continue;
    const std::string label = "participant " + std::to_string(p.participant);
    const Eigen::VectorXd theta_hat = parse_theta(e->theta_hat, label + "'s theta_hat");
    const Eigen::VectorXd theta_star = p.change_batch >= 0 ? parse_theta(p.theta_after, label + "'s theta_after")
                                                           : parse_theta(p.theta_before, label + "'s theta_before");
    if (theta_hat.size() != theta_star.size())
      dpb::detail::fail(who, label, ": theta_hat has ", theta_hat.size(), " numbers but theta* has ", theta_star.size());
    raw[{final_cosine, key.second, -1, -1}][p.participant].push_back(dpb::sim::cosine_similarity(theta_hat, theta_star));
  }
  for (const event_row& e : tables.events) {
    if (e.kind != "environment_changed" || e.condition.empty()) continue;
    known(e.participant, "events");
    if (!complete.contains({e.participant, index_of(tables.conditions, e.condition, "an event's condition")})) continue;
    if (e.batch >= 0)
      data.change_batches.push_back(e.batch);
    else
      ++data.events_outside_batches;
  }

  for (const auto& [key, by_participant] : raw) {
    participant_values& values = data.cells[key];
    for (const auto& [participant, v] : by_participant) values[participant] = dpb::stats::mean(v);
  }

  if (!options.reference.empty()) {
    const std::size_t r = index_of(tables.conditions, options.reference, "reference");
    for (std::size_t c = 0; c < conditions; ++c)
      if (c != r) data.pairs.emplace_back(r, c);
  } else {
    for (std::size_t a = 0; a < conditions; ++a)
      for (std::size_t b = a + 1; b < conditions; ++b) data.pairs.emplace_back(a, b);
  }
  return data;
}

std::vector<double> values_of(const participant_values& v) {
  std::vector<double> out;
  for (const auto& [participant, x] : v) out.push_back(x);
  return out;
}

double mean_or_nan(const std::vector<double>& x) { return x.empty() ? not_a_number : dpb::stats::mean(x); }

std::vector<summary_row> summarize(const study_tables& tables, const analysis_data& data) {
  std::vector<summary_row> rows;
  for (const auto& [key, v] : data.cells) {
    const std::vector<double> x = values_of(v);
    rows.push_back({data.measures[key.measure].name, tables.conditions[key.condition], key.batch, key.iteration,
                    x.size(), dpb::stats::mean(x), x.size() >= 2 ? dpb::stats::sample_std(x) : not_a_number});
  }
  return rows;
}

std::vector<test_row> run_tests(const study_tables& tables, const analysis_data& data, std::size_t family_size) {
  static const participant_values none;
  auto overall = [&](std::size_t m, std::size_t c) -> const participant_values& {
    const auto it = data.cells.find({m, c, -1, -1});
    return it == data.cells.end() ? none : it->second;
  };
  std::vector<test_row> rows;
  for (std::size_t m = 0; m < data.measures.size(); ++m) {
    const measure& me = data.measures[m];
    if (!in_family(me) && me.kind != measure_kind::final_cosine) continue;
    if (me.kind == measure_kind::final_cosine) {
      bool any = false;
      for (std::size_t c = 0; c < tables.conditions.size(); ++c) any = any || !overall(m, c).empty();
      if (!any) continue;
    }
    for (const auto& [a, b] : data.pairs) {
      const participant_values &va = overall(m, a), &vb = overall(m, b);
      auto adjust = [&](test_row& row) {
        if (in_family(me) && !std::isnan(row.p)) row.p_bonferroni = dpb::stats::bonferroni(row.p, family_size);
      };
      test_row welch{me.name, tables.conditions[a], tables.conditions[b], "welch", va.size(), vb.size()};
      const std::vector<double> xa = values_of(va), xb = values_of(vb);
      welch.mean_a = mean_or_nan(xa);
      welch.mean_b = mean_or_nan(xb);
      if (xa.size() >= 2 && xb.size() >= 2) {
        const dpb::stats::t_test_result r = dpb::stats::welch_t_test(xa, xb);
        welch.t = r.t, welch.df = r.df, welch.p = r.p;
      }
      adjust(welch);
      rows.push_back(welch);

      std::vector<double> pa, pb;
      for (const auto& [participant, x] : va)
        if (const auto it = vb.find(participant); it != vb.end()) {
          pa.push_back(x);
          pb.push_back(it->second);
        }
      test_row paired{me.name, tables.conditions[a], tables.conditions[b], "paired", pa.size(), pb.size()};
      paired.mean_a = mean_or_nan(pa);
      paired.mean_b = mean_or_nan(pb);
      if (pa.size() >= 2) {
        const dpb::stats::t_test_result r = dpb::stats::paired_t_test(pa, pb);
        paired.t = r.t, paired.df = r.df, paired.p = r.p;
      }
      adjust(paired);
      rows.push_back(paired);
    }
  }
  return rows;
}

// --- Files -------------------------------------------------------------------------------------

/// A number as a CSV cell: the shortest exact decimal, empty for NaN.
std::string cell(double x) { return std::isnan(x) ? std::string() : dpb::detail::shortest_decimal(x); }
/// A batch or iteration as a CSV cell: empty for −1.
std::string cell(std::int64_t i) { return i < 0 ? std::string() : std::to_string(i); }

/// summary.csv: `measure,condition,batch,iteration,n,mean,std`, one row per cell with n ≥ 1, ordered
/// by measure (after_condition items, after_query items, after_batch items in questionnaire order,
/// then response_ms, final_cosine), condition (the study's order), batch, iteration:
///   Q1,DPB,,,4,6,0.816…                  an after_condition item: one value per participant
///   Q2,DPB,,,4,6,0.577…                  an after_query item overall: per participant the mean of its queries
///   Q2,DPB,0,,4,6,0.912…                 … and per batch (from 0): the mean of the batch's queries
///   Q3,DPB,1,,4,6,0.816…                 an after_batch item per batch
///   response_ms,DPB,1,2,4,2700,1290.9…   per iteration (= batch·b + query), its batch beside
///   final_cosine,DPB,,,2,0.9,0.141…      simulated participants: cos(last θ̂, last θ*)
/// (rows of the hand-computed study of tests/study/tool/analysis_test.cpp)
/// Empty cells: batch/iteration that do not apply, std of a single value.
void write_summary_csv(const fs::path& file, const std::vector<summary_row>& rows) {
  std::string text = "measure,condition,batch,iteration,n,mean,std\n";
  for (const summary_row& r : rows)
    text += csv_field(r.measure) + ',' + csv_field(r.condition) + ',' + cell(r.batch) + ',' + cell(r.iteration) + ',' +
            std::to_string(r.n) + ',' + cell(r.mean) + ',' + cell(r.std) + '\n';
  dpb::io::detail::replace_file(file, text, who);
}

void write_tests_csv(const fs::path& file, const std::vector<test_row>& rows) {
  std::string text = "measure,condition_a,condition_b,test,n_a,n_b,mean_a,mean_b,t,df,p,p_bonferroni\n";
  for (const test_row& r : rows)
    text += csv_field(r.measure) + ',' + csv_field(r.condition_a) + ',' + csv_field(r.condition_b) + ',' + r.test +
            ',' + std::to_string(r.n_a) + ',' + std::to_string(r.n_b) + ',' + cell(r.mean_a) + ',' + cell(r.mean_b) +
            ',' + cell(r.t) + ',' + cell(r.df) + ',' + cell(r.p) + ',' + cell(r.p_bonferroni) + '\n';
  dpb::io::detail::replace_file(file, text, who);
}

// --- Figures -----------------------------------------------------------------------------------

constexpr std::array<const char*, 8> colours{"#d62728", "#1f77b4", "#2ca02c", "#9467bd",
                                             "#ff7f0e", "#8c564b", "#7f7f7f", "#17becf"};

/// `s` in single quotes for the shell.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool gnuplot_on_path() {
  const char* path = std::getenv("PATH");
  std::string_view rest = path ? path : "";
  while (true) {
    const std::size_t colon = rest.find(':');
    const std::string dir(rest.substr(0, colon));
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return true;
    if (colon == std::string_view::npos) return false;
    rest.remove_prefix(colon + 1);
  }
}

/// Runs gnuplot on `script` (its output into <script>.log, removed when empty) and checks that it
/// exited 0 and wrote `png`.
void run_gnuplot(const fs::path& script, const fs::path& png) {
  fs::path log = script;
  log += ".log";
  std::error_code ignored;
  fs::remove(png, ignored);
  // In the figure's directory, so the script names its files relatively and can be rerun there.
  const std::string command = "cd " + shell_quote(fs::absolute(script).parent_path().string()) + " && gnuplot " +
                              shell_quote(script.filename().string()) + " >" + shell_quote(log.filename().string()) +
                              " 2>&1";
  const int status = std::system(command.c_str());
  const bool exited_0 = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::string output;
  if (fs::exists(log)) output = dpb::io::detail::read_file(log, who);
  if (!exited_0 || !fs::exists(png) || fs::file_size(png) == 0) {
    std::ostringstream message;
    message << who << ": gnuplot failed on " << script.string() << " ("
            << (status != -1 && WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status)) : std::string("no exit"))
            << (exited_0 ? ", but wrote no " + png.filename().string() : std::string()) << "): "
            << output.substr(0, 2000);
    throw analysis_error(message.str());
  }
  if (output.empty()) fs::remove(log, ignored);
}

/// The lines every figure's script starts with.
std::string script_head(const fs::path& png, int width, int height) {
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size " << width << "," << height << " font 'Sans,10'\n"
     << "set output " << dpb_examples::gnuplot_quote(png.filename().string()) << "\n"
     << "set key noenhanced\nset grid ytics\n";
  return gp.str();
}

/// A number for a .dat file (NaN as gnuplot reads it).
std::string dat(double x) { return std::isnan(x) ? std::string("NaN") : dpb::detail::shortest_decimal(x); }

/// A std column of a .dat file as gnuplot uses it: 0 where it is NaN (n = 1).
std::string std_column(int column) {
  return "($" + std::to_string(column) + "==$" + std::to_string(column) + "?$" + std::to_string(column) + ":0)";
}

std::string format_fixed(double v, int digits) {
  if (std::isnan(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string format_p(double p) {
  if (std::isnan(p)) return "n/a";
  std::ostringstream s;
  if (p < 1e-4)
    s << std::scientific << std::setprecision(1) << p;
  else
    s << std::fixed << std::setprecision(4) << p;
  return s.str();
}

struct figure_context {
  const study_tables& tables;
  const analysis_data& data;
  const std::vector<test_row>& tests;
  const fs::path& out;
  analysis_summary& summary;
};

const participant_values* find_cell(const analysis_data& data, const cell_key& key) {
  const auto it = data.cells.find(key);
  return it == data.cells.end() ? nullptr : &it->second;
}

std::pair<double, double> mean_std(const participant_values& v) {
  const std::vector<double> x = values_of(v);
  return {dpb::stats::mean(x), x.size() >= 2 ? dpb::stats::sample_std(x) : not_a_number};
}

/// Figure 5b / 6a: a bar per condition for each item asked at the end of a condition or after a
/// query, mean ± std over participants, the Welch p-values (Bonferroni-adjusted) above.
void figure_q1_q2(const figure_context& f) {
  std::vector<std::size_t> items;
  for (std::size_t m = 0; m < f.data.measures.size(); ++m) {
    if (!in_family(f.data.measures[m])) continue;
    bool any = false;
    for (std::size_t c = 0; c < f.tables.conditions.size(); ++c) any = any || find_cell(f.data, {m, c, -1, -1});
    if (any) items.push_back(m);
  }
  if (items.empty()) {
    f.summary.skipped.push_back("figure_q1_q2 was not drawn: no item asked at the end of a condition or after a "
                                "query has data.");
    return;
  }
  const std::size_t conditions = f.tables.conditions.size();
  const fs::path png = f.out / "figure_q1_q2.png", dat_file = f.out / "figure_q1_q2.dat", script = f.out / "figure_q1_q2.gp";
  std::ostringstream d, labels;
  d << "# x item";
  for (const auto& c : f.tables.conditions) d << " mean[" << c << "] std[" << c << "]";
  d << "\n# mean ± std over participants (overall values: Q1-type one per participant, Q2-type the mean of its "
       "queries)\n";
  double ymax = 0.0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::size_t m = items[i];
    std::string id = f.data.measures[m].name;
    std::replace(id.begin(), id.end(), '"', '\'');
    d << i << " \"" << id << '"';
    double top = 0.0;
    for (std::size_t c = 0; c < conditions; ++c) {
      const participant_values* v = find_cell(f.data, {m, c, -1, -1});
      const auto [mean, sd] = v ? mean_std(*v) : std::pair{not_a_number, not_a_number};
      d << ' ' << dat(mean) << ' ' << dat(sd);
      if (!std::isnan(mean)) top = std::max(top, mean + (std::isnan(sd) ? 0.0 : sd));
    }
    d << '\n';
    ymax = std::max(ymax, static_cast<double>(f.data.measures[m].item->points));
    std::size_t line = 0;
    for (const test_row& t : f.tests) {
      if (t.measure != f.data.measures[m].name || t.test != "welch") continue;
      const double y = top + 0.4 + 0.45 * static_cast<double>(line++);
      labels << "set label " << dpb_examples::gnuplot_quote(t.condition_a + " vs " + t.condition_b + ": p = " +
                                                            format_p(t.p_bonferroni))
             << " at " << i << "," << dpb::detail::shortest_decimal(y) << " center\n";
      ymax = std::max(ymax, y + 0.4);
    }
  }
  dpb::io::detail::replace_file(dat_file, d.str(), who);
  const int width = std::max(640, 160 + static_cast<int>(items.size() * conditions) * 90);
  std::ostringstream gp;
  gp << script_head(png, width, 520) << "set title 'mean ± std over participants; p: Welch, Bonferroni-adjusted'\n"
     << "set style data histogram\nset style histogram errorbars gap 1 lw 1\n"
     << "set style fill solid 0.7 border -1\nset boxwidth 0.9\nset key top right\n"
     << "set ylabel 'rating'\nset yrange [0:" << dpb::detail::shortest_decimal(std::ceil(ymax + 0.5)) << "]\n"
     << "set xrange [-0.6:" << items.size() - 1 << ".6]\n"
     << labels.str() << "plot ";
  const std::string file = dpb_examples::gnuplot_quote(dat_file.filename().string());
  for (std::size_t c = 0; c < conditions; ++c) {
    const int mean = 3 + 2 * static_cast<int>(c);
    gp << (c ? ", \\\n     '' " : file + " ") << "using " << mean << ":" << std_column(mean + 1)
       << (c ? std::string() : std::string(":xtic(2)")) << " title " << dpb_examples::gnuplot_quote(f.tables.conditions[c])
       << " lc rgb '" << colours[c % colours.size()] << "'";
  }
  gp << "\n";
  dpb::io::detail::replace_file(script, gp.str(), who);
  run_gnuplot(script, png);
  f.summary.figures.push_back(png);
}

/// Where the figures' dashed line goes, in batches from 0 (the mean when the events differ).
std::optional<double> change_line(const analysis_data& data) {
  if (data.change_batches.empty()) return std::nullopt;
  std::vector<double> b(data.change_batches.begin(), data.change_batches.end());
  return dpb::stats::mean(b);
}

/// The dashed vertical line at x (a gnuplot command), if there is an environment change.
std::string change_arrow(std::optional<double> x) {
  if (!x) return "unset arrow\n";
  return "set arrow from " + dpb::detail::shortest_decimal(*x) + ", graph 0 to " + dpb::detail::shortest_decimal(*x) +
         ", graph 1 nohead dt 2 lw 1.5 lc rgb '#555555'\n";
}

/// Figure 5c: each after_batch item per batch, a line per condition with mean ± std error bars,
/// the dashed line just before the batch the environment changed in.
void figure_q3(const figure_context& f) {
  const std::size_t conditions = f.tables.conditions.size();
  const fs::path png = f.out / "figure_q3.png", dat_file = f.out / "figure_q3.dat", script = f.out / "figure_q3.gp";
  const std::optional<double> change = change_line(f.data);
  std::ostringstream d, panels;
  d << "# one block per (item, condition): x (batch from 1) batch mean std n\n";
  if (change)
    d << "# environment_changed at batch (from 0) " << dat(*change)
      << (f.summary.change_batch_uniform ? "" : " (the mean of the events' batches)") << "; dashed line at x = "
      << dat(*change + 0.5) << "\n";
  std::size_t block = 0, drawn = 0;
  for (std::size_t m = 0; m < f.data.measures.size(); ++m) {
    const measure& me = f.data.measures[m];
    if (me.kind != measure_kind::after_batch) continue;
    std::ostringstream plot;
    std::size_t lines = 0;
    for (std::size_t c = 0; c < conditions; ++c) {
      std::ostringstream rows;
      for (std::int64_t b = 0; b < f.tables.batches; ++b)
        if (const participant_values* v = find_cell(f.data, {m, c, b, -1})) {
          const auto [mean, sd] = mean_std(*v);
          rows << b + 1 << ' ' << b << ' ' << dat(mean) << ' ' << dat(sd) << ' ' << v->size() << '\n';
        }
      if (rows.str().empty()) continue;
      d << "# " << me.name << " " << f.tables.conditions[c] << "\n" << rows.str() << "\n\n";
      const double offset = (static_cast<double>(c) - 0.5 * static_cast<double>(conditions - 1)) * 0.04;
      plot << (lines++ ? ", \\\n     " : "plot ") << dpb_examples::gnuplot_quote(dat_file.filename().string())
           << " index " << block++ << " using ($1" << (offset < 0 ? "" : "+") << dpb::detail::shortest_decimal(offset)
           << "):3:" << std_column(4)
           << " with yerrorlines lw 2 pt 7 lc rgb '" << colours[c % colours.size()] << "' title "
           << dpb_examples::gnuplot_quote(f.tables.conditions[c]);
    }
    if (lines == 0) continue;
    ++drawn;
    panels << "set title " << dpb_examples::gnuplot_quote(me.name + ": " + me.item->text) << "\n"
           << "set yrange [0:" << me.item->points + 1 << "]\n"
           << plot.str() << "\n";
  }
  if (drawn == 0) {
    f.summary.skipped.push_back("figure_q3 was not drawn: no item asked after each batch has data.");
    return;
  }
  dpb::io::detail::replace_file(dat_file, d.str(), who);
  std::ostringstream gp;
  gp << script_head(png, 820 * static_cast<int>(drawn), 460) << "set multiplot layout 1," << drawn << "\n"
     << "set xlabel 'batch'\nset ylabel 'rating (mean ± std)'\nset xtics 1\nset key outside right top\n"
     << "set xrange [0.5:" << f.tables.batches << ".5]\n"
     << change_arrow(change ? std::optional<double>(*change + 0.5) : std::nullopt) << panels.str()
     << "unset multiplot\n";
  dpb::io::detail::replace_file(script, gp.str(), who);
  run_gnuplot(script, png);
  f.summary.figures.push_back(png);
}

/// Figure 6c: the response time per iteration, a line per condition with a mean ± std band.
void figure_response_time(const figure_context& f) {
  const std::size_t conditions = f.tables.conditions.size();
  const std::size_t m = std::size_t(std::find_if(f.data.measures.begin(), f.data.measures.end(),
                                                 [](const measure& x) { return x.kind == measure_kind::response_time; }) -
                                    f.data.measures.begin());
  const fs::path png = f.out / "figure_response_time.png", dat_file = f.out / "figure_response_time.dat",
                 script = f.out / "figure_response_time.gp";
  std::ostringstream d, bands, lines;
  d << "# one block per condition: x (iteration from 1) iteration batch mean std n; response time in ms\n";
  std::size_t block = 0;
  const std::string file = dpb_examples::gnuplot_quote(dat_file.filename().string());
  for (std::size_t c = 0; c < conditions; ++c) {
    std::ostringstream rows;
    for (const auto& [key, v] : f.data.cells) {
      if (key.measure != m || key.condition != c) continue;
      const auto [mean, sd] = mean_std(v);
      rows << key.iteration + 1 << ' ' << key.iteration << ' ' << key.batch << ' ' << dat(mean) << ' ' << dat(sd) << ' '
           << v.size() << '\n';
    }
    if (rows.str().empty()) continue;
    d << "# " << f.tables.conditions[c] << "\n" << rows.str() << "\n\n";
    const std::string colour = colours[c % colours.size()];
    bands << (block ? ", \\\n     " : "plot ") << file << " index " << block << " using 1:($4-" << std_column(5)
          << "):($4+" << std_column(5) << ") with filledcurves lc rgb '" << colour << "' notitle";
    lines << ", \\\n     " << file << " index " << block << " using 1:4 with linespoints lw 2 pt 7 ps 0.6 lc rgb '"
          << colour << "' title " << dpb_examples::gnuplot_quote(f.tables.conditions[c]);
    ++block;
  }
  if (block == 0) {
    f.summary.skipped.push_back("figure_response_time was not drawn: no answered query in a completed condition.");
    return;
  }
  dpb::io::detail::replace_file(dat_file, d.str(), who);
  const std::optional<double> change = change_line(f.data);
  std::ostringstream gp;
  gp << script_head(png, 760, 440) << "set title 'response time, mean ± std over participants'\n"
     << "set xlabel 'iteration'\nset ylabel 'response time (ms)'\nset key top right\n"
     << "set style fill transparent solid 0.15 noborder\n"
     << "set xrange [0.5:" << f.tables.batches * f.tables.batch_size << ".5]\n"
     << (f.tables.batches * f.tables.batch_size <= 15 ? "set xtics 1\n" : "")
     << change_arrow(change ? std::optional<double>(*change * static_cast<double>(f.tables.batch_size) + 0.5)
                            : std::nullopt)
     << bands.str() << lines.str() << "\n";
  dpb::io::detail::replace_file(script, gp.str(), who);
  run_gnuplot(script, png);
  f.summary.figures.push_back(png);
}

// --- REPORT.md ---------------------------------------------------------------------------------

/// Decimals for a measure's means in the report.
int digits_of(const measure& m) {
  return m.kind == measure_kind::response_time ? 0 : m.kind == measure_kind::final_cosine ? 3 : 2;
}

std::string mean_pm_std(const participant_values* v, int digits) {
  if (v == nullptr) return "–";
  const auto [mean, sd] = mean_std(*v);
  return format_fixed(mean, digits) + " ± " + format_fixed(sd, digits) + " (" + std::to_string(v->size()) + ")";
}

/// `text` for a Markdown table cell.
std::string md(std::string text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c == '\n' || c == '\r' ? ' ' : c;
  }
  return out;
}

std::string what_of(const measure& m) {
  switch (m.kind) {
    case measure_kind::after_condition: return "asked at the end of each condition; one value per participant";
    case measure_kind::after_query:
      return "asked after each query; per participant the mean over the condition's queries (overall) or over "
             "the batch's queries";
    case measure_kind::after_batch: return "asked after each batch";
    case measure_kind::response_time: return "response time per iteration, ms";
    case measure_kind::final_cosine:
      return "simulated participants: cosine of the condition's last θ̂ with the participant's last θ*";
  }
  return "";
}

void write_report(const fs::path& file, const study_tables& tables, const analysis_data& data,
                  const analysis_summary& s, const analysis_options& options, bool figures_asked) {
  std::ostringstream r;
  r << "# Study analysis: " << tables.study << "\n\n"
    << "Written by `dpb-study analyze` (docs/study-analysis.md describes every file). The raw tables are in "
       "`export/`, the numbers below in `summary.csv` and `tests.csv`.\n\n";
  if (s.participants == 0) {
    r << "There is no data to analyse: no participant is enrolled.\n";
    dpb::io::detail::replace_file(file, r.str(), who);
    return;
  }
  std::vector<std::pair<std::string, std::size_t>> orders;
  for (const participant_row& p : tables.participants) {
    auto it = std::find_if(orders.begin(), orders.end(), [&](const auto& o) { return o.first == p.order; });
    if (it == orders.end())
      orders.emplace_back(p.order, 1);
    else
      ++it->second;
  }
  r << "## Participants and design\n\n"
    << "- Participants: " << s.participants << " enrolled, " << s.finished << " finished";
  if (data.simulated) r << ", " << data.simulated << " simulated";
  r << ".\n- Conditions, in the study's order:";
  for (std::size_t c = 0; c < tables.conditions.size(); ++c) r << (c ? ", " : " ") << "`" << tables.conditions[c] << "`";
  r << "; each " << tables.batches << " batches of " << tables.batch_size << " queries (" << tables.batches * tables.batch_size
    << " iterations).\n- Orders met:";
  for (std::size_t i = 0; i < orders.size(); ++i)
    r << (i ? "; " : " ") << "`" << orders[i].first << "` " << orders[i].second
      << (orders[i].second == 1 ? " participant" : " participants");
  r << ".\n- Analysed: " << s.completed_conditions << " completed (participant, condition) pair"
    << (s.completed_conditions == 1 ? "" : "s") << "; " << s.incomplete_conditions << " begun but not completed "
    << (s.incomplete_conditions == 1 ? "is" : "are")
    << " left out (a participant's condition enters once every query is answered and every item responded to).\n\n";
  r << "Questionnaire:\n\n| item | asked | points | text |\n|---|---|---|---|\n";
  for (const auto& q : tables.questionnaire)
    r << "| " << md(q.id) << " | " << dpb::study::name_of(q.when) << " | " << q.points << " | " << md(q.text) << " |\n";
  r << "\n";
  if (s.completed_conditions == 0) {
    r << "There is no data to analyse yet: no participant has completed a condition.\n";
    dpb::io::detail::replace_file(file, r.str(), who);
    return;
  }

  // Summaries.
  const std::size_t conditions = tables.conditions.size();
  r << "## Summaries\n\nMean ± std over participants (n in parentheses); – where no participant has a value, "
       "n/a for the std of a single value. Batches and iterations are counted from 1 here and in the figures, "
       "from 0 in the CSV files.\n\n";
  for (std::size_t m = 0; m < data.measures.size(); ++m) {
    const measure& me = data.measures[m];
    bool any = false;
    for (const auto& [key, v] : data.cells) any = any || key.measure == m;
    if (!any) continue;
    const int digits = digits_of(me);
    r << "### " << md(me.name) << (me.item ? ": " + md(me.item->text) : std::string()) << "\n\n" << what_of(me) << ".\n\n";
    if (me.kind == measure_kind::after_condition || me.kind == measure_kind::final_cosine) {
      r << "| condition | mean ± std (n) |\n|---|---|\n";
      for (std::size_t c = 0; c < conditions; ++c)
        r << "| " << md(tables.conditions[c]) << " | " << mean_pm_std(find_cell(data, {m, c, -1, -1}), digits) << " |\n";
    } else if (me.kind == measure_kind::after_query || me.kind == measure_kind::after_batch) {
      const bool overall = me.kind == measure_kind::after_query;
      r << "| condition |" << (overall ? " overall |" : "");
      for (std::int64_t b = 0; b < tables.batches; ++b) r << " batch " << b + 1 << " |";
      r << "\n|---|" << (overall ? "---|" : "");
      for (std::int64_t b = 0; b < tables.batches; ++b) r << "---|";
      r << "\n";
      for (std::size_t c = 0; c < conditions; ++c) {
        r << "| " << md(tables.conditions[c]) << " |";
        if (overall) r << ' ' << mean_pm_std(find_cell(data, {m, c, -1, -1}), digits) << " |";
        for (std::int64_t b = 0; b < tables.batches; ++b)
          r << ' ' << mean_pm_std(find_cell(data, {m, c, b, -1}), digits) << " |";
        r << "\n";
      }
    } else {
      r << "| iteration |";
      for (const auto& c : tables.conditions) r << ' ' << md(c) << " |";
      r << "\n|---|";
      for (std::size_t c = 0; c < conditions; ++c) r << "---|";
      r << "\n";
      for (std::int64_t i = 0; i < tables.batches * tables.batch_size; ++i) {
        r << "| " << i + 1 << " |";
        for (std::size_t c = 0; c < conditions; ++c)
          r << ' ' << mean_pm_std(find_cell(data, {m, c, i / std::max<std::int64_t>(1, tables.batch_size), i}), digits)
            << " |";
        r << "\n";
      }
    }
    r << "\n";
  }

  // Tests.
  r << "## Tests\n\n";
  if (s.tests.empty()) {
    r << "No tests: " << (data.pairs.empty() ? "the study has fewer than two conditions" : "no measure to test")
      << ".\n\n";
  } else {
    r << "Each condition pair" << (options.reference.empty() ? "" : " (every condition against `" + options.reference + "`)")
      << ", on the participants' overall values: `welch`, Welch's two-sample t-test (the paper's \"two-sample "
         "t-test\") over every participant with a value; `paired`, the paired t-test over those with a value in "
         "both conditions (the within-subject test; its means are over those participants). Two-sided. "
         "p (Bonferroni) = min(1, m·p) with m = "
      << s.family_size << " (the items asked at the end of a condition or after a query × the condition pairs), "
                          "per test kind; final_cosine is reported but not in that family. n/a: a sample has fewer "
                          "than 2 values.\n\n"
      << "| measure | A | B | test | n_A | n_B | mean A | mean B | t | df | p | p (Bonferroni) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const test_row& t : s.tests) {
      const auto& me = *std::find_if(data.measures.begin(), data.measures.end(), [&](const measure& x) { return x.name == t.measure; });
      const int digits = digits_of(me);
      r << "| " << md(t.measure) << " | " << md(t.condition_a) << " | " << md(t.condition_b) << " | " << t.test << " | "
        << t.n_a << " | " << t.n_b << " | " << format_fixed(t.mean_a, digits) << " | " << format_fixed(t.mean_b, digits)
        << " | " << format_fixed(t.t, 3) << " | " << format_fixed(t.df, 2) << " | " << format_p(t.p) << " | "
        << (in_family(me) ? format_p(t.p_bonferroni) : std::string("–")) << " |\n";
    }
    r << "\n";
  }

  // Figures.
  r << "## Figures\n\n";
  if (!figures_asked) r << "Figures were not requested.\n\n";
  for (const fs::path& png : s.figures) {
    const std::string name = png.stem().string();
    r << "![" << name << "](" << png.filename().string() << ")\n\n";
    if (name == "figure_q1_q2")
      r << "Items asked at the end of a condition or after a query (Figures 5b and 6a): mean ± std over "
           "participants; above the bars the Welch p-values, Bonferroni-adjusted. Data: `figure_q1_q2.dat`.\n\n";
    else if (name == "figure_q3")
      r << "Items asked after each batch (Figure 5c), mean ± std over participants per batch"
        << (s.change_batch ? "; the dashed line marks the start of the batch in which the environment changed"
                           : std::string())
        << ". Data: `figure_q3.dat`.\n\n";
    else
      r << "Response time per iteration (Figure 6c): mean (line) ± std (band) over participants"
        << (s.change_batch ? "; the dashed line as in figure_q3" : std::string()) << ". Data: `figure_response_time.dat`.\n\n";
  }
  for (const std::string& skipped : s.skipped) r << skipped << "\n\n";
  if (s.change_batch) {
    r << "The experimenter recorded `environment_changed` " << data.change_batches.size() << " times in the analysed "
      << "conditions, ";
    if (s.change_batch_uniform)
      r << "always in batch " << format_fixed(*s.change_batch + 1, 0) << "; the dashed lines mark the start of that "
        << "batch.\n\n";
    else {
      const auto [lo, hi] = std::minmax_element(data.change_batches.begin(), data.change_batches.end());
      r << "in batches " << *lo + 1 << " to " << *hi + 1 << " (not all in the same batch); the dashed lines are "
        << "drawn at their mean instead, batch " << format_fixed(*s.change_batch + 1, 2)
        << " (x = " << format_fixed(*s.change_batch + 0.5, 2) << " in figure_q3, where batch k starts at x = k − 0.5)."
        << "\n\n";
    }
  }
  if (data.events_outside_batches)
    r << data.events_outside_batches
      << " `environment_changed` events were recorded outside a batch (at a condition's start or end) and are "
         "not drawn.\n\n";

  // What the numbers say.
  r << "## What the numbers say\n\n";
  bool any_family = false;
  for (const measure& me : data.measures) {
    if (!in_family(me)) continue;
    for (const auto& [a, b] : data.pairs) {
      const test_row *welch = nullptr, *paired = nullptr;
      for (const test_row& t : s.tests)
        if (t.measure == me.name && t.condition_a == tables.conditions[a] && t.condition_b == tables.conditions[b])
          (t.test == "welch" ? welch : paired) = &t;
      if (welch == nullptr || paired == nullptr) continue;
      any_family = true;
      const int digits = digits_of(me);
      r << "- " << md(tables.conditions[a]) << " vs " << md(tables.conditions[b]) << " on " << md(me.name) << ": mean "
        << format_fixed(welch->mean_a, digits) << " vs " << format_fixed(welch->mean_b, digits) << " (n = " << welch->n_a
        << ", " << welch->n_b << "), Welch p = " << format_p(welch->p) << " (Bonferroni " << format_p(welch->p_bonferroni)
        << "); paired over " << paired->n_a << " participants p = " << format_p(paired->p) << " (Bonferroni "
        << format_p(paired->p_bonferroni) << ").";
      if (!std::isnan(welch->p_bonferroni) && !std::isnan(paired->p_bonferroni)) {
        const bool w = welch->p_bonferroni < 0.05, p = paired->p_bonferroni < 0.05;
        r << (w && p   ? " Both adjusted p-values are below 0.05."
              : w      ? " The adjusted Welch p is below 0.05, the adjusted paired p is not."
              : p      ? " The adjusted paired p is below 0.05, the adjusted Welch p is not."
                       : " Neither adjusted p-value is below 0.05.");
      } else {
        r << " Not every test could be computed (fewer than 2 values).";
      }
      r << "\n";
    }
  }
  if (!any_family) r << "- No comparison of items asked at the end of a condition or after a query.\n";
  bool q1 = false, q2 = false;
  for (const measure& me : data.measures) {
    q1 = q1 || (me.name == "Q1" && me.kind == measure_kind::after_condition);
    q2 = q2 || (me.name == "Q2" && me.kind == measure_kind::after_query);
  }
  if (q1 && q2)
    r << "\nIn the paper (§8.1.6–8.1.8) Q1 bears on H1 (the learner adapts faster to time-varying preferences) and Q2 "
         "on H2 (its queries are easier to answer), each by a two-sample t-test with a Bonferroni correction; the "
         "lines above give those numbers for this study and nothing more.\n";
  dpb::io::detail::replace_file(file, r.str(), who);
}

}  // namespace

analysis_summary analyze(const study_tables& tables, const std::filesystem::path& out_dir,
                         const analysis_options& options) {
  analysis_summary summary;
  const analysis_data data = collect(tables, options, summary);
  if (options.figures && summary.completed_conditions > 0 && !gnuplot_on_path())
    throw analysis_error(std::string(who) +
                         ": gnuplot is not on PATH; install it (Debian: gnuplot-nox) or analyse without figures");
  summary.summary = summarize(tables, data);
  std::size_t family = 0;
  for (const measure& m : data.measures) family += in_family(m);
  summary.family_size = family * data.pairs.size();
  summary.tests = run_tests(tables, data, summary.family_size);
  summary.change_batch = change_line(data);
  summary.change_batch_uniform =
      std::adjacent_find(data.change_batches.begin(), data.change_batches.end(), std::not_equal_to<>()) ==
      data.change_batches.end();

  write_csv(tables, out_dir / "export");
  write_summary_csv(out_dir / "summary.csv", summary.summary);
  write_tests_csv(out_dir / "tests.csv", summary.tests);
  if (options.figures) {
    if (summary.completed_conditions == 0) {
      summary.skipped.push_back("No figure was drawn: there is no data.");
    } else {
      const figure_context f{tables, data, summary.tests, out_dir, summary};
      figure_q1_q2(f);
      figure_q3(f);
      figure_response_time(f);
    }
  }
  write_report(out_dir / "REPORT.md", tables, data, summary, options, options.figures);
  return summary;
}

}  // namespace dpb::study_tool
