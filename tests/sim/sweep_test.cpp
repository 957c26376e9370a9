#include <dpb/core/pair_pool.hpp>
#include <dpb/core/preference_bandit.hpp>
#include <dpb/core/scaled.hpp>
#include <dpb/sim/experiment.hpp>
#include <dpb/sim/random.hpp>
#include <dpb/sim/results.hpp>
#include <dpb/sim/simulated_user.hpp>
#include <dpb/sim/smooth_scenario.hpp>
#include <dpb/sim/sweep.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

// A fresh scratch directory per test run.
fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("dpb_sweep_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// A small synthetic sweep: a random trajectory set (fixed seed), 2 algorithms (DPB with γ = 0.99
// and with γ = 0.9) × 3 seeds, on a short smooth scenario.
struct synthetic {
  Eigen::MatrixXd phi;
  std::vector<dpb::sim::cell> cells;

  synthetic() {
    std::mt19937_64 rng{7};
    std::normal_distribution<double> z;
    phi.resize(4, 400);
    for (Eigen::Index j = 0; j < phi.cols(); ++j)
      for (Eigen::Index i = 0; i < 4; ++i) phi(i, j) = 0.3 * z(rng);
    for (const char* algorithm : {"DPB", "DPB-0.9"})
      for (std::uint64_t seed = 0; seed < 3; ++seed) cells.push_back({"figureX", "synthetic", algorithm, seed, "T=40 b=5"});
  }

  std::vector<dpb::sim::round_record> run(const dpb::sim::cell& c) const {
    std::mt19937_64 scen_rng(dpb::sim::derive_seed("scenario/" + c.env, c.seed));
    const auto scen = dpb::sim::smooth_scenario::random(4, scen_rng, 3, 10, 20);
    auto pool = dpb::pair_pool::halves(phi);
    const Eigen::MatrixXd candidates = pool.candidates();
    dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::scaled<dpb::theorem1_radius>> learner(
        std::move(pool), dpb::geometric_discount{c.algorithm == "DPB" ? 0.99 : 0.9},
        dpb::scaled<dpb::theorem1_radius>{{}, 0.5});
    dpb::sim::simulated_user<> user(dpb::sim::derive_seed("user/" + c.figure + "/" + c.env, c.seed));
    return dpb::sim::run_experiment(learner, scen, user, phi, candidates, {40, 5});
  }

  std::string rounds_csv(const fs::path& dir) const {
    const auto runs = dpb::sim::collect_cells(dir, cells);
    REQUIRE(runs);
    const fs::path file = dir / "rounds.csv";
    dpb::sim::write_rounds_csv(file, *runs);
    return slurp(file);
  }
};

}  // namespace

TEST_CASE("run_sweep: identical results for 1 and 2 threads, shards, and after a resumed interruption",
          "[sim][sweep]") {
  const synthetic s;
  auto fn = [&](const dpb::sim::cell& c) { return s.run(c); };

  dpb::sim::sweep_options one;
  one.directory = scratch("one");
  one.threads = 1;
  one.progress = false;
  const auto r1 = dpb::sim::run_sweep(std::span<const dpb::sim::cell>(s.cells), fn, one);
  CHECK(r1.computed == 6);
  const std::string reference = s.rounds_csv(one.directory);
  CHECK(first_line(one.directory / "rounds.csv") == "algorithm,seed,round,cosine,simple_regret,cumulative_regret,linear_regret");
  // 6 runs × 40 rounds + the header.
  CHECK(std::count(reference.begin(), reference.end(), '\n') == 6 * 40 + 1);

  auto two = one;
  two.directory = scratch("two");
  two.threads = 2;
  CHECK(dpb::sim::run_sweep(std::span<const dpb::sim::cell>(s.cells), fn, two).computed == 6);
  CHECK(s.rounds_csv(two.directory) == reference);

  // Interrupted after 2 cells, then resumed: the 2 are kept, the other 4 computed.
  auto cut = two;
  cut.directory = scratch("cut");
  cut.max_computed = 2;
  const auto first = dpb::sim::run_sweep(std::span<const dpb::sim::cell>(s.cells), fn, cut);
  CHECK(first.computed == 2);
  CHECK(first.pending == 4);
  CHECK_FALSE(dpb::sim::collect_cells(cut.directory, s.cells));
  cut.max_computed = std::numeric_limits<std::size_t>::max();
  const auto second = dpb::sim::run_sweep(std::span<const dpb::sim::cell>(s.cells), fn, cut);
  CHECK(second.reused == 2);
  CHECK(second.computed == 4);
  CHECK(s.rounds_csv(cut.directory) == reference);

  // Two shards into one directory make up the whole sweep.
  auto shard = one;
  shard.directory = scratch("shard");
  shard.shards = 2;
  shard.shard = 1;
  const auto a = dpb::sim::run_sweep(std::span<const dpb::sim::cell>(s.cells), fn, shard);
  CHECK(a.computed == 3);
  CHECK(a.other_shard == 3);
  shard.shard = 0;
  CHECK(dpb::sim::run_sweep(std::span<const dpb::sim::cell>(s.cells), fn, shard).computed == 3);
  CHECK(s.rounds_csv(shard.directory) == reference);

  // A stop flag that is already set starts nothing.
  std::atomic<bool> stop{true};
  auto stopped = one;
  stopped.directory = scratch("stopped");
  stopped.stop = &stop;
  CHECK(dpb::sim::run_sweep(std::span<const dpb::sim::cell>(s.cells), fn, stopped).pending == 6);

  for (const auto& d : {one.directory, two.directory, cut.directory, shard.directory, stopped.directory})
    fs::remove_all(d);
}

TEST_CASE("load_cell: stale, truncated or corrupt cells are computed again", "[sim][sweep]") {
  const fs::path dir = scratch("stale");
  dpb::sim::cell c{"f", "e", "A", 3, "settings 1"};
  const std::vector<dpb::sim::round_record> records{{1, 0.5, 0.25, 0.125, 0.5}, {2, 0.75, 0.0, 0.25, 1.0}};
  dpb::sim::save_cell(dir, c, records);
  REQUIRE(dpb::sim::load_cell(dir, c) == records);
  CHECK(dpb::sim::cell_file(dir, c) == dir / "f" / "e" / "cells" / "A-seed3.csv");

  auto other = c;
  other.fingerprint = "settings 2";
  std::string why;
  CHECK_FALSE(dpb::sim::load_cell(dir, other, &why));
  CHECK(why == "written with other settings or code");

  // Drop the end line: truncated.
  const fs::path file = dpb::sim::cell_file(dir, c);
  std::string text = slurp(file);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text.substr(0, text.rfind("# end"));
  }
  CHECK_FALSE(dpb::sim::load_cell(dir, c, &why));
  CHECK(why == "truncated (no end line)");
  // A damaged number.
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    std::string bad = text;
    bad.replace(bad.find("0.125"), 5, "0.1x5");
    out << bad;
  }
  CHECK_FALSE(dpb::sim::load_cell(dir, c));
  CHECK_THROWS_AS(dpb::sim::save_cell(dir, dpb::sim::cell{"f", "a/b", "A", 0, ""}, records), dpb::invalid_argument);

  // A sweep over a stale cell recomputes it.
  dpb::sim::sweep_options o;
  o.directory = dir;
  o.threads = 1;
  o.progress = false;
  int calls = 0;
  const std::vector<dpb::sim::cell> cells{c};
  const auto r = dpb::sim::run_sweep(std::span<const dpb::sim::cell>(cells), [&](const dpb::sim::cell&) {
    ++calls;
    return records;
  }, o);
  CHECK(r.computed == 1);
  CHECK(calls == 1);
  CHECK(dpb::sim::load_cell(dir, c) == records);
  fs::remove_all(dir);
}

TEST_CASE("summary.csv: header, statistics against the reference, Bonferroni", "[sim][results]") {
  // Three algorithms, three seeds, two rounds; only the last round counts.
  std::vector<dpb::sim::run_result> runs;
  const double ref_cr[] = {1.0, 2.0, 3.0}, b_cr[] = {2.0, 4.0, 6.5}, c_cr[] = {1.5, 2.0, 3.5};
  for (std::uint64_t s = 0; s < 3; ++s) {
    runs.push_back({"DPB", s, {{1, 0.0, 1.0, 0.0, 0.0}, {2, 0.75, 0.1, ref_cr[s], 2 * ref_cr[s]}}});
    runs.push_back({"B", s, {{1, 0.0, 1.0, 0.0, 0.0}, {2, 0.5, 0.3, b_cr[s], 2 * b_cr[s]}}});
    runs.push_back({"C", s, {{1, 0.0, 1.0, 0.0, 0.0}, {2, 0.7 + 0.1 * s, 0.2, c_cr[s], 2 * c_cr[s]}}});
  }
  const auto rows = dpb::sim::summarize(runs, "DPB");
  REQUIRE(rows.size() == 12);
  const auto& b = rows[7];  // metrics in order cosine, simple_regret, cumulative_regret, linear_regret; algorithms DPB, B, C
  REQUIRE(b.algorithm == "B");
  REQUIRE(b.metric == "cumulative_regret");
  // B: {2, 4, 6.5}: mean 25/6, deviations −13/6, −1/6, 14/6: Σ² = (169 + 1 + 196)/36 = 366/36, s² = 183/36.
  CHECK(b.mean == Approx(25.0 / 6.0).epsilon(1e-14));
  CHECK(b.std_dev == Approx(std::sqrt(183.0 / 36.0)).epsilon(1e-14));
  // Paired differences DPB − B = {−1, −2, −3.5}: mean −13/6, s² = ((7/6)² + (1/6)² + (8/6)²)/2 = 19/12,
  // t = (−13/6) / √(19/36) = −13/√19, ν = 2, p = 1 − |t|/√(t² + 2) exactly for ν = 2.
  const double t = 13.0 / std::sqrt(19.0);
  CHECK(b.p_paired == Approx(1 - t / std::sqrt(t * t + 2)).epsilon(1e-12));
  CHECK(b.p_bonferroni == Approx(std::min(1.0, 2 * b.p_welch)).epsilon(1e-15));  // 2 comparisons
  CHECK(std::isnan(rows[6].p_welch));  // DPB itself
  CHECK(rows[0].std_dev == 0.0);       // DPB's cosine is 0.75 for every seed

  const fs::path dir = scratch("summary");
  dpb::sim::write_summary_csv(dir / "summary.csv", rows);
  CHECK(first_line(dir / "summary.csv") == "algorithm,metric,mean,std,p_welch,p_paired,p_bonferroni");
  const std::string text = slurp(dir / "summary.csv");
  CHECK(text.find("\nDPB,cosine,0.75,0,,,\n") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("format_double: shortest text that reads back exactly", "[sim][results]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  for (int i = 0; i < 1000; ++i) {
    const double x = std::ldexp(static_cast<double>(rng() >> 11), -40) - 4096.0;
    const auto back = dpb::sim::parse_double(dpb::sim::format_double(x));
    REQUIRE(back);
    REQUIRE(*back == x);
  }
  CHECK(dpb::sim::format_double(0.1) == "0.1");
  CHECK(dpb::sim::format_double(std::nan("")).empty());
}

TEST_CASE("save_cell: the documented line layout, byte for byte", "[sim][sweep]") {
  const fs::path dir = scratch("layout");
  const dpb::sim::cell c{"f", "e", "A", 3, "settings 1"};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<dpb::sim::round_record> records{{1, 0.5, 0.25, 0.125, 0.75}, {2, -0.0, 1e-300, 0.1, 2.5}, {3, nan, 2.0, 3.0, nan}};
  dpb::sim::save_cell(dir, c, records);
  // docs/formats/sweep-cells.md: magic, fingerprint, columns, one row per round (shortest
  // round-trip decimals, NaN as an empty field), the end line with the row count and the
  // FNV-1a-64 of every byte before it.
  const std::string body =
      "# dpb sim cell v3\n"
      "# settings 1\n"
      "round,cosine,simple_regret,cumulative_regret,linear_regret\n"
      "1,0.5,0.25,0.125,0.75\n"
      "2,-0,1e-300,0.1,2.5\n"
      "3,,2,3,\n";
  CHECK(slurp(dir / "f" / "e" / "cells" / "A-seed3.csv") ==
        body + "# end 3 fnv1a64 " + dpb::detail::hex_u64(dpb::detail::fnv1a64(body)) + "\n");
  const auto back = dpb::sim::load_cell(dir, c);
  REQUIRE(back);
  REQUIRE(back->size() == 3);
  CHECK(std::signbit((*back)[1].cosine));
  CHECK(std::isnan((*back)[2].cosine));
  CHECK((*back)[0] == records[0]);
  CHECK((*back)[1] == records[1]);
  // No temporary file is left beside the cell.
  CHECK(std::distance(fs::directory_iterator(dir / "f" / "e" / "cells"), fs::directory_iterator()) == 1);

  // A cell file of another format version is not used.
  std::string text = slurp(dpb::sim::cell_file(dir, c));
  text.replace(text.find("v3"), 2, "v4");
  {
    std::ofstream out(dpb::sim::cell_file(dir, c), std::ios::binary | std::ios::trunc);
    out << text;
  }
  std::string why;
  CHECK_FALSE(dpb::sim::load_cell(dir, c, &why));
  CHECK(why == "not a cell file of this version");
  fs::remove_all(dir);
}

TEST_CASE("save_cell: a refusal of the file system is a filesystem_error with the path", "[sim][sweep]") {
  const fs::path dir = scratch("refused");
  {
    std::ofstream blocker(dir / "f", std::ios::binary);  // a regular file where a directory should be
    blocker << 'x';
  }
  const std::vector<dpb::sim::round_record> records{{1, 0.5, 0.25, 0.125, 0.25}};
  try {
    dpb::sim::save_cell(dir, dpb::sim::cell{"f", "e", "A", 0, ""}, records);
    FAIL("no exception");
  } catch (const fs::filesystem_error& e) {
    INFO(e.what());
    CHECK(e.path1() == dir / "f" / "e" / "cells");
    CHECK(e.code() != std::error_code{});
  }
  // A name the file system cannot hold (longer than NAME_MAX): the open of the file fails.
  try {
    dpb::sim::save_cell(dir, dpb::sim::cell{"g", "e", std::string(300, 'a'), 0, ""}, records);
    FAIL("no exception");
  } catch (const fs::filesystem_error& e) {
    INFO(e.what());
    CHECK(e.path1().parent_path() == dir / "g" / "e" / "cells");
    CHECK(e.code() == std::errc::filename_too_long);
  }
  // The sweep passes it on.
  dpb::sim::sweep_options o;
  o.directory = dir;
  o.threads = 1;
  o.progress = false;
  const std::vector<dpb::sim::cell> cells{{"f", "e", "A", 0, ""}};
  CHECK_THROWS_AS(dpb::sim::run_sweep(std::span<const dpb::sim::cell>(cells),
                                      [&](const dpb::sim::cell&) { return records; }, o),
                  fs::filesystem_error);
  fs::remove_all(dir);
}

TEST_CASE("D10: an emptied row or a changed digit in a stored cell is damage, and the cell is computed again",
          "[sim][sweep][reliability]") {
  const fs::path dir = scratch("damage");
  const dpb::sim::cell c{"f", "e", "A", 1, "settings"};
  const std::vector<dpb::sim::round_record> records{{1, 0.5, 0.25, 0.125, 0.25}, {2, 0.75, 0.5, 0.375, 0.75}};
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{{"0.75,0.5,0.375", ",,"},
                                                                                  {"0.375", "0.875"}}) {
    dpb::sim::save_cell(dir, c, records);
    std::string text = slurp(dpb::sim::cell_file(dir, c));
    text.replace(text.find(from), from.size(), to);
    {
      std::ofstream out(dpb::sim::cell_file(dir, c), std::ios::binary | std::ios::trunc);
      out << text;
    }
    std::string why;
    CHECK_FALSE(dpb::sim::load_cell(dir, c, &why));
    CHECK(why == "checksum does not match (damaged)");
    dpb::sim::sweep_options o;
    o.directory = dir;
    o.threads = 1;
    o.progress = false;
    const std::vector<dpb::sim::cell> cells{c};
    const auto r = dpb::sim::run_sweep(std::span<const dpb::sim::cell>(cells),
                                       [&](const dpb::sim::cell&) { return records; }, o);
    CHECK(r.computed == 1);
    CHECK(dpb::sim::load_cell(dir, c) == records);
  }
  fs::remove_all(dir);
}
