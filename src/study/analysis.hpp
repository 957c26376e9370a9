#pragma once
// `dpb-study analyze`: the summaries, tests, figures and report of a study's tables, in the layout
// of the paper's Figures 5 and 6 (§8). docs/study-analysis.md describes every file it writes.

#include "tables.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dpb::study_tool {

struct analysis_options {
  std::string reference;  // the condition every other one is compared with; "" compares all pairs
  bool figures = true;    // draw the PNGs (needs gnuplot)
};

// One row of summary.csv: `measure` in `condition` over the participants who completed it.
// measure is a questionnaire item's id, "response_ms" or "final_cosine"; batch and iteration are
// −1 where they do not apply (an empty cell in the file). n ≥ 1; std is NaN for n = 1.
struct summary_row {
  std::string measure;
  std::string condition;
  std::int64_t batch = -1;
  std::int64_t iteration = -1;
  std::size_t n = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();  // sample standard deviation (n − 1)
};

// One row of tests.csv: `measure` of condition_a against condition_b by `test` ("welch": Welch's
// two-sample t-test over all participants with a value; "paired": the paired t-test over those
// with a value in both, whose means mean_a, mean_b then are). t, df, p are NaN when a sample has
// fewer than 2 values; p_bonferroni is NaN for measures outside the family (final_cosine) too.
struct test_row {
  std::string measure;
  std::string condition_a;
  std::string condition_b;
  std::string test;
  std::size_t n_a = 0;
  std::size_t n_b = 0;
  double mean_a = std::numeric_limits<double>::quiet_NaN();
  double mean_b = std::numeric_limits<double>::quiet_NaN();
  double t = std::numeric_limits<double>::quiet_NaN();
  double df = std::numeric_limits<double>::quiet_NaN();
  double p = std::numeric_limits<double>::quiet_NaN();
  double p_bonferroni = std::numeric_limits<double>::quiet_NaN();
};

// What analyze found and wrote.
struct analysis_summary {
  std::size_t participants = 0;          // enrolled
  std::size_t finished = 0;              // with status "finished"
  std::size_t completed_conditions = 0;  // (participant, condition) pairs completed: the data analysed
  std::size_t incomplete_conditions = 0; // pairs with some record but not completed: left out
  std::vector<summary_row> summary;      // summary.csv, in its order
  std::vector<test_row> tests;           // tests.csv, in its order
  std::size_t family_size = 0;           // the Bonferroni m of each test kind: family items × pairs
  // The batch (from 0) the dashed line of figure_q3 marks: the environment_changed events' batch,
  // or their mean when they differ (`change_batch_uniform` false); empty without such events.
  std::optional<double> change_batch;
  bool change_batch_uniform = true;
  std::vector<std::filesystem::path> figures;  // the PNGs written
  std::vector<std::string> skipped;            // a sentence for each figure not drawn, and why
};

// gnuplot missing, or failing on a figure's script (the message names the script and quotes
// gnuplot's output).
class analysis_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Analyses `tables` into `out_dir` (created if missing): export/ (write_csv), summary.csv,
// tests.csv, the figures (figure_q1_q2, figure_q3, figure_response_time: .png with the .dat data
// and .gp script beside) and REPORT.md. Only the conditions a participant completed (every query
// answered and every item responded to as often as the schedule asks) enter the analysis.
// Throws dpb::invalid_argument for a reference that is not a condition, an item id that is
// "response_ms" or "final_cosine", or records that do not fit the tables' design (an unknown
// condition or item, a θ of the wrong size); analysis_error when gnuplot is missing or fails.
analysis_summary analyze(const study_tables& tables, const std::filesystem::path& out_dir,
                         const analysis_options& options = {});

}  // namespace dpb::study_tool
