#pragma once
/// \file
/// The reproduction's CSV files (rounds.csv, summary.csv), the last-round statistics of a set of
/// runs (mean ± std, Welch and paired t-tests against a reference algorithm, Bonferroni) and the
/// per-round curves over seeds that the figures draw.

#include <dpb/core/error.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/io/detail/file.hpp>
#include <dpb/io/sweep_cells.hpp>
#include <dpb/sim/experiment.hpp>
#include <dpb/stats/bonferroni.hpp>
#include <dpb/stats/descriptive.hpp>
#include <dpb/stats/t_test.hpp>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace dpb::sim {

/// The header of results/<figure>/<env>/rounds.csv, one row per (algorithm, seed, round).
inline constexpr std::string_view rounds_csv_header = "algorithm,seed,round,cosine,simple_regret,cumulative_regret,linear_regret";

/// The header of results/<figure>/<env>/summary.csv, one row per (algorithm, metric).
inline constexpr std::string_view summary_csv_header = "algorithm,metric,mean,std,p_welch,p_paired,p_bonferroni";

/// The metrics by their column names in rounds.csv: m_CS, m_SR, m_CR with the regret of eq. (6),
/// and m_CR with the linear regret (`round_record::linear_regret`).
inline constexpr std::array<std::string_view, 4> metric_names = {"cosine", "simple_regret", "cumulative_regret",
                                                                 "linear_regret"};

/// The value of metric `m` (0: cosine, 1: simple_regret, 2: cumulative_regret, 3: linear_regret)
/// of a record.
inline double metric_value(const round_record& r, std::size_t m) {
  switch (m) {
    case 0: return r.cosine;
    case 1: return r.simple_regret;
    case 2: return r.cumulative_regret;
    case 3: return r.linear_regret;
    default: dpb::detail::fail("dpb::sim::metric_value", "m = ", m, " must be 0, 1, 2 or 3");
  }
}

/// The shortest decimal that reads back as exactly `x` (dpb::detail::shortest_decimal), so a CSV
/// round-trips bit for bit; NaN is written as an empty field. The number format of the cell files.
inline std::string format_double(double x) { return dpb::io::detail::cell_number(x); }

/// Reads a double written by `format_double` (an empty field is NaN); nullopt if it is not one.
inline std::optional<double> parse_double(std::string_view s) { return dpb::io::detail::parse_cell_number(s); }

/// One algorithm's run for one seed.
struct run_result {
  std::string algorithm;
  std::uint64_t seed = 0;
  std::vector<round_record> records;
};

/// Writes rounds.csv: the header, then every record of every run in the order given; atomically,
/// and std::filesystem::filesystem_error (path and errno inside) when the file system refuses.
inline void write_rounds_csv(const std::filesystem::path& file, const std::vector<run_result>& runs) {
  std::ostringstream out;
  out << rounds_csv_header << '\n';
  for (const run_result& run : runs)
    for (const round_record& r : run.records)
      out << run.algorithm << ',' << run.seed << ',' << r.round << ',' << format_double(r.cosine) << ','
          << format_double(r.simple_regret) << ',' << format_double(r.cumulative_regret) << ','
          << format_double(r.linear_regret) << '\n';
  dpb::io::detail::replace_file(file, out.str(), "dpb::sim::write_rounds_csv");
}

/// One row of summary.csv: the last-round `metric` of `algorithm` over its seeds, and the
/// comparison with the reference algorithm (NaN for the reference itself, or when a test is
/// undefined: fewer than two seeds).
struct summary_row {
  std::string algorithm;
  std::string metric;
  double mean = 0.0;
  double std_dev = 0.0;  ///< sample standard deviation (divisor n − 1)
  double p_welch = std::numeric_limits<double>::quiet_NaN();
  double p_paired = std::numeric_limits<double>::quiet_NaN();
  double p_bonferroni = std::numeric_limits<double>::quiet_NaN();  ///< the Welch p, Bonferroni-adjusted
};

/// The summary of `runs` at their last round, algorithms in order of first appearance, metrics in
/// `metric_names` order. For every algorithm but `reference`: Welch's t-test over seeds, the
/// paired t-test over the seeds both ran (matched by seed), and the Welch p-value Bonferroni-
/// corrected for the family of all comparisons with the reference on that metric (m = the number
/// of other algorithms). Requires every run of one length ≥ 1 and `reference` among the runs
/// when there is more than one algorithm.
inline std::vector<summary_row> summarize(const std::vector<run_result>& runs, std::string_view reference) {
  constexpr std::string_view who = "dpb::sim::summarize";
  std::vector<std::string> order;
  std::map<std::string, std::map<std::uint64_t, std::array<double, metric_names.size()>>> last;
  for (const run_result& run : runs) {
    if (run.records.empty()) dpb::detail::fail(who, run.algorithm, " seed ", run.seed, " has no rounds");
    if (run.records.size() != runs.front().records.size())
      dpb::detail::fail(who, run.algorithm, " seed ", run.seed, " has ", run.records.size(), " rounds but ",
                   runs.front().algorithm, " has ", runs.front().records.size());
    if (!last.contains(run.algorithm)) order.push_back(run.algorithm);
    auto& v = last[run.algorithm][run.seed];
    for (std::size_t m = 0; m < metric_names.size(); ++m) v[m] = metric_value(run.records.back(), m);
  }
  if (order.size() > 1 && !last.contains(std::string(reference)))
    dpb::detail::fail(who, "reference = ", reference, " is not among the runs");
  const std::size_t family = order.size() - 1;

  auto values = [&](const std::string& algorithm, std::size_t m) {
    std::vector<double> v;
    for (const auto& [seed, x] : last.at(algorithm)) v.push_back(x[m]);
    return v;
  };
  std::vector<summary_row> rows;
  for (std::size_t m = 0; m < metric_names.size(); ++m) {
    for (const std::string& algorithm : order) {
      const std::vector<double> x = values(algorithm, m);
      summary_row row{algorithm, std::string(metric_names[m]), stats::mean(x),
                      x.size() >= 2 ? stats::sample_std(x) : std::numeric_limits<double>::quiet_NaN()};
      if (algorithm != reference) {
        const std::vector<double> y = values(std::string(reference), m);
        if (x.size() >= 2 && y.size() >= 2) {
          row.p_welch = stats::welch_t_test(y, x).p;
          row.p_bonferroni = stats::bonferroni(row.p_welch, family);
        }
        std::vector<double> a, b;  // seeds both ran
        for (const auto& [seed, v] : last.at(algorithm))
          if (auto it = last.at(std::string(reference)).find(seed); it != last.at(std::string(reference)).end()) {
            a.push_back(it->second[m]);
            b.push_back(v[m]);
          }
        if (a.size() >= 2) row.p_paired = stats::paired_t_test(a, b).p;
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

/// Mean and sample standard deviation (divisor n − 1; 0 for a single value) over seeds of one
/// metric at one round. The figures draw mean ± 0.5·std_dev.
struct band {
  double mean = 0.0;
  double std_dev = 0.0;
};

/// One round of an algorithm's curves: the band of each metric over its seeds.
struct round_bands {
  band cosine;
  band simple_regret;
  band cumulative_regret;
  band linear_regret;
};

/// The members of `round_bands` in `metric_names` order, e.g. `bands.*metric_bands[m]`.
inline constexpr std::array<band round_bands::*, 4> metric_bands = {
    &round_bands::cosine, &round_bands::simple_regret, &round_bands::cumulative_regret, &round_bands::linear_regret};

/// One algorithm's curves over rounds 1, …, T: `rounds[t - 1]` holds round t.
struct curve {
  std::string algorithm;
  std::vector<round_bands> rounds;
};

/// The curves of `runs` for each of `algorithms` that has runs, in the order of `algorithms`; at
/// each round the values of the algorithm's runs in the order they come in `runs`. Requires the
/// runs of one algorithm to have one length.
inline std::vector<curve> curves(const std::vector<run_result>& runs, const std::vector<std::string>& algorithms) {
  std::vector<curve> out;
  for (const std::string& algorithm : algorithms) {
    std::vector<const run_result*> mine;
    for (const run_result& r : runs)
      if (r.algorithm == algorithm) mine.push_back(&r);
    if (mine.empty()) continue;
    const std::size_t t = mine.front()->records.size();
    for (const run_result* r : mine)
      if (r->records.size() != t)
        dpb::detail::fail("dpb::sim::curves", algorithm, " seed ", r->seed, " has ", r->records.size(),
                          " rounds but seed ", mine.front()->seed, " has ", t);
    curve c{algorithm, std::vector<round_bands>(t)};
    std::vector<double> v;
    for (std::size_t i = 0; i < t; ++i)
      for (std::size_t m = 0; m < metric_bands.size(); ++m) {
        v.clear();
        for (const run_result* r : mine) v.push_back(metric_value(r->records[i], m));
        c.rounds[i].*metric_bands[m] = {stats::mean(v), v.size() >= 2 ? stats::sample_std(v) : 0.0};
      }
    out.push_back(std::move(c));
  }
  return out;
}

/// Writes summary.csv: the header, then the rows in order; atomically, and
/// std::filesystem::filesystem_error when the file system refuses.
inline void write_summary_csv(const std::filesystem::path& file, const std::vector<summary_row>& rows) {
  std::ostringstream out;
  out << summary_csv_header << '\n';
  for (const summary_row& r : rows)
    out << r.algorithm << ',' << r.metric << ',' << format_double(r.mean) << ',' << format_double(r.std_dev) << ','
        << format_double(r.p_welch) << ',' << format_double(r.p_paired) << ',' << format_double(r.p_bonferroni)
        << '\n';
  dpb::io::detail::replace_file(file, out.str(), "dpb::sim::write_summary_csv");
}

}  // namespace dpb::sim
