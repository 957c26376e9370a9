// Sweep files: the settings a sweep may set, reading and checking a file, the grid's points, and
// what a finished sweep writes (docs/sweeps.md).

#include "sweep_file.hpp"

#include "report.hpp"

#include "../gnuplot.hpp"

#include <dpb/core/error.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/io/detail/file.hpp>
#include <dpb/sim/results.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

namespace reproduce {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keeps the file's order: the grid's order is the points' order

/// Which cells a setting changes, so that points differing only in settings a cell does not
/// depend on share that cell (a baseline's cells do not depend on γ).
enum class reach { all, dpb, baselines, max_regret, abrupt, tosser, avoiding, tables, experiment };

/// A point being built: the settings and the experiment's parts.
struct draft {
  settings s;
  std::string figure, scenario, env, algorithm;
};

/// A setting of a sweep file: its name, what it allows (for the messages), which cells it
/// changes, whether its values are numbers (a figure can draw a metric against it), and how it
/// sets a draft — false for a value it does not allow.
struct rule {
  std::string_view name;
  std::string_view allowed;
  reach changes;
  bool numeric;
  bool (*apply)(draft&, const json&);
};

std::optional<double> real(const json& v) {
  if (!v.is_number()) return std::nullopt;
  const double x = v.get<double>();
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}

std::optional<long long> integer(const json& v, long long least) {
  if (!v.is_number_integer()) return std::nullopt;
  const long long x = v.get<long long>();
  return x >= least ? std::optional<long long>(x) : std::nullopt;
}

bool in_unit(const json& v, double& out) {  // (0, 1)
  const auto x = real(v);
  if (!x || !(*x > 0.0 && *x < 1.0)) return false;
  out = *x;
  return true;
}

bool positive(const json& v, double& out) {
  const auto x = real(v);
  if (!x || !(*x > 0.0)) return false;
  out = *x;
  return true;
}

template <class T>
bool count(const json& v, long long least, T& out) {
  const auto x = integer(v, least);
  if (!x) return false;
  out = static_cast<T>(*x);
  return true;
}

/// `v` is one of `names` (a string); sets `out` to it.
bool one_of(const json& v, std::initializer_list<std::string_view> names, std::string& out) {
  if (!v.is_string()) return false;
  const std::string x = v.get<std::string>();
  if (std::find(names.begin(), names.end(), x) == names.end()) return false;
  out = x;
  return true;
}

/// `v` is one of the strings `names`; sets `flag` to whether it is `on`.
bool choice(const json& v, std::string_view off, std::string_view on, bool& flag) {
  std::string x;
  if (!one_of(v, {off, on}, x)) return false;
  flag = x == on;
  return true;
}

bool listed(const json& v, const std::vector<std::string>& names, std::string& out) {
  if (!v.is_string() || std::find(names.begin(), names.end(), v.get<std::string>()) == names.end()) return false;
  out = v.get<std::string>();
  return true;
}

/// Every setting a sweep file may set, in the order they are applied (the profile first, as its
/// points are defaults the others override).
const std::array rules{
    rule{"profile", "paper or official", reach::all, false,
         [](draft& d, const json& v) {
           bool official = false;
           if (!choice(v, "paper", "official", official)) return false;
           d.s.fid = {official, official, official, official, official, official};
           return true;
         }},
    rule{"figure", "2, 3 or 4 (or \"figure2\", ...)", reach::experiment, false,
         [](draft& d, const json& v) {
           std::string f = v.is_number_integer() ? std::to_string(v.get<long long>()) : v.is_string() ? v.get<std::string>() : "";
           if (!f.starts_with("figure")) f = "figure" + f;
           if (f != "figure2" && f != "figure3" && f != "figure4") return false;
           d.figure = f;
           return true;
         }},
    rule{"scenario", "smooth, abrupt or static", reach::experiment, false,
         [](draft& d, const json& v) { return one_of(v, {"smooth", "abrupt", "static"}, d.scenario); }},
    rule{"env", "an environment of this build", reach::experiment, false,
         [](draft& d, const json& v) { return listed(v, available_envs(), d.env); }},
    rule{"algorithm", "an algorithm of this build", reach::experiment, false,
         [](draft& d, const json& v) { return listed(v, available_algorithms(), d.algorithm); }},
    rule{"gamma", "a number in (0, 1)", reach::dpb, true, [](draft& d, const json& v) { return in_unit(v, d.s.dpb.gamma); }},
    // Before alpha_scale: a design radius runs at full width unless alpha_scale says otherwise.
    rule{"radius", "theorem1, design or constant", reach::dpb, false,
         [](draft& d, const json& v) {
           if (!one_of(v, {"theorem1", "design", "constant"}, d.s.radius)) return false;
           if (d.s.radius == "design") d.s.dpb.alpha_scale = 1.0;
           return true;
         }},
    rule{"alpha_scale", "a number > 0", reach::dpb, true,
         [](draft& d, const json& v) { return positive(v, d.s.dpb.alpha_scale); }},
    rule{"alpha", "a number >= 0 (the width of radius constant)", reach::dpb, true,
         [](draft& d, const json& v) {
           const auto x = real(v);
           if (!x || !(*x >= 0.0)) return false;
           d.s.alpha = *x;
           return true;
         }},
    rule{"lambda", "a number > 0", reach::dpb, true, [](draft& d, const json& v) { return positive(v, d.s.dpb.lambda); }},
    rule{"delta", "a number in (0, 1)", reach::dpb, true, [](draft& d, const json& v) { return in_unit(v, d.s.dpb.delta); }},
    rule{"S", "a number > 0", reach::dpb, true, [](draft& d, const json& v) { return positive(v, d.s.dpb.S); }},
    rule{"D", "a number > 0", reach::dpb, true, [](draft& d, const json& v) { return positive(v, d.s.dpb.D); }},
    rule{"c_mu", "a number > 0", reach::dpb, true, [](draft& d, const json& v) { return positive(v, d.s.dpb.c_mu); }},
    rule{"constants", "published or pool (D = the pool's largest ‖X‖, c_mu = mu'(S D))", reach::dpb, false,
         [](draft& d, const json& v) { return choice(v, "published", "pool", d.s.pool_constants); }},
    rule{"first_batch", "eq4 or random", reach::dpb, false,
         [](draft& d, const json& v) { return choice(v, "eq4", "random", d.s.fid.random_first_batch); }},
    rule{"normalise_theta", "true or false", reach::dpb, false,
         [](draft& d, const json& v) {
           if (!v.is_boolean()) return false;
           d.s.fid.normalise_theta = v.get<bool>();
           return true;
         }},
    rule{"batch", "an integer >= 1", reach::all, true, [](draft& d, const json& v) { return count(v, 1, d.s.batch); }},
    rule{"rounds", "an integer >= 0 (0: the scenario's length)", reach::all, true,
         [](draft& d, const json& v) { return count(v, 0, d.s.rounds); }},
    rule{"schedule_scale", "a number > 0", reach::all, true,
         [](draft& d, const json& v) { return positive(v, d.s.schedule_scale); }},
    rule{"pool_seed", "an integer >= 0", reach::all, true, [](draft& d, const json& v) { return count(v, 0, d.s.pool_seed); }},
    rule{"trajectories", "an even integer >= 2", reach::all, true,
         [](draft& d, const json& v) {
           Eigen::Index n = 0;
           if (!count(v, 2, n) || n % 2 != 0) return false;
           d.s.driver_trajectories = d.s.tosser_trajectories = d.s.avoiding_trajectories = n;
           return true;
         }},
    rule{"samples", "an integer >= 1", reach::baselines, true, [](draft& d, const json& v) { return count(v, 1, d.s.samples); }},
    rule{"burn_in", "an integer >= 0", reach::baselines, true, [](draft& d, const json& v) { return count(v, 0, d.s.burn_in); }},
    rule{"thin", "an integer >= 1", reach::baselines, true, [](draft& d, const json& v) { return count(v, 1, d.s.thin); }},
    rule{"max_regret", "regret or ratio", reach::max_regret, false,
         [](draft& d, const json& v) { return choice(v, "regret", "ratio", d.s.fid.published_max_regret); }},
    rule{"abrupt", "paper or official", reach::abrupt, false,
         [](draft& d, const json& v) { return choice(v, "paper", "official", d.s.fid.official_abrupt); }},
    rule{"tosser_model", "dpb or published", reach::tosser, false,
         [](draft& d, const json& v) { return choice(v, "dpb", "published", d.s.fid.published_tosser); }},
    rule{"avoiding_model", "point or arm", reach::avoiding, false,
         [](draft& d, const json& v) { return one_of(v, {"point", "arm"}, d.s.avoiding_model); }},
    rule{"avoiding_scene", "standard or wine_glass", reach::avoiding, false,
         [](draft& d, const json& v) { return one_of(v, {"standard", "wine_glass"}, d.s.avoiding_scene); }},
    rule{"regret", "eq6 or linear (the m_CR of the tables and figures)", reach::tables, false,
         [](draft& d, const json& v) { return choice(v, "eq6", "linear", d.s.fid.linear_regret); }},
};

std::string setting_names() {
  std::string names;
  for (const rule& r : rules) names += (names.empty() ? "" : ", ") + std::string(r.name);
  return names;
}

const rule* find_rule(std::string_view name) {
  for (const rule& r : rules)
    if (r.name == name) return &r;
  return nullptr;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : ", ") + x;
  return out;
}

/// A value as the outputs write it: numbers as their shortest decimal, strings as they are.
std::string value_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  return dpb::detail::shortest_decimal(v.get<double>());
}

/// Whether a cell of `algorithm` on `e` depends on a setting that changes `r`.
bool depends(reach r, const std::string& algorithm, const experiment& e) {
  switch (r) {
    case reach::all: return true;
    case reach::dpb: return algorithm == "DPB";
    case reach::baselines: return algorithm != "DPB";
    case reach::max_regret: return algorithm == "MaxRegret";
    case reach::abrupt: return e.scenario == "abrupt";
    case reach::tosser: return e.env == "tosser";
    case reach::avoiding: return e.env == "avoiding";
    case reach::tables:
    case reach::experiment: return false;
  }
  return true;
}

/// The product of `values` (one list per swept setting), the last varying fastest.
std::vector<std::vector<const json*>> product(const std::vector<std::vector<json>>& values) {
  std::vector<std::vector<const json*>> out{{}};
  for (const auto& list : values) {
    std::vector<std::vector<const json*>> next;
    for (const auto& prefix : out)
      for (const json& v : list) {
        next.push_back(prefix);
        next.back().push_back(&v);
      }
    out = std::move(next);
  }
  return out;
}

/// The name of a point's directory under points/ and its group: the experiment, then each swept
/// setting's value.
std::string point_key(const sweep_point& p) {
  std::string key = p.e.scenario + "-" + p.e.env;
  for (const auto& v : p.swept) key += "+" + v.name + "=" + v.text;
  return key;
}

}  // namespace

sweep read_sweep(const fs::path& file, const settings& base) {
  const std::string where = "reproduce: sweep file " + file.string();
  std::ifstream in(file);
  if (!in) throw dpb::invalid_argument(where + " cannot be read");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw dpb::invalid_argument(where + " is not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw dpb::invalid_argument(where + " must hold a JSON object (docs/sweeps.md)");
  constexpr std::array top{"name", "description", "base", "seeds", "reference", "fixed", "grid"};
  for (const auto& [key, value] : j.items())
    if (std::find(top.begin(), top.end(), key) == top.end())
      throw dpb::invalid_argument(where + ": unknown key \"" + key +
                                  "\"; allowed: name, description, base, seeds, reference, fixed, grid");

  sweep w;
  w.file = file;
  w.name = file.stem().string();
  if (j.contains("name")) {
    const json& n = j["name"];
    const std::string name = n.is_string() ? n.get<std::string>() : "";
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") !=
                            std::string::npos)
      throw dpb::invalid_argument(where + ": name = " + n.dump() + " must be letters, digits, '.', '_' or '-'");
    w.name = name;
  }
  settings s0 = base;
  w.base = "paper";
  if (j.contains("base")) {
    if (!one_of(j["base"], {"paper", "quick"}, w.base))
      throw dpb::invalid_argument(where + ": base = " + j["base"].dump() + " is not allowed; allowed: paper, quick");
    if (w.base == "quick") apply_quick(s0);
  }

  // The settings: each checked on its own, so the message names it and what it allows.
  auto check = [&](const std::string& context, const std::string& name, const json& v) {
    const rule* r = find_rule(name);
    if (r == nullptr)
      throw dpb::invalid_argument(where + ": unknown setting " + context + name + "; allowed: " + setting_names());
    draft d{s0, "", "", "", ""};
    if (v.is_array() || v.is_object() || !r->apply(d, v)) {
      std::string allowed(r->allowed);
      if (name == "env") allowed = join(available_envs());
      if (name == "algorithm") allowed = join(available_algorithms());
      throw dpb::invalid_argument(where + ": " + context + name + " = " + v.dump() + " is not allowed; allowed: " + allowed);
    }
  };
  std::map<std::string, json> fixed;
  if (j.contains("fixed")) {
    if (!j["fixed"].is_object()) throw dpb::invalid_argument(where + ": fixed must be an object of settings");
    for (const auto& [name, v] : j["fixed"].items()) {
      check("fixed.", name, v);
      fixed[name] = v;
      w.fixed.push_back({name, value_text(v)});
    }
  }
  if (!j.contains("grid") || !j["grid"].is_object() || j["grid"].empty())
    throw dpb::invalid_argument(where + ": grid is empty; a sweep needs at least one setting with a list of values "
                                        "(allowed settings: " + setting_names() + ")");
  std::vector<std::vector<json>> values;
  for (const auto& [name, list] : j["grid"].items()) {
    if (!find_rule(name))
      throw dpb::invalid_argument(where + ": unknown setting grid." + name + "; allowed: " + setting_names());
    if (fixed.count(name)) throw dpb::invalid_argument(where + ": " + name + " is both in grid and in fixed");
    if (name == "regret")
      throw dpb::invalid_argument(where + ": regret cannot be swept: it only chooses the m_CR of the report and the "
                                          "figures (cells.csv and summary.csv hold both); set it in fixed");
    if (!list.is_array() || list.empty())
      throw dpb::invalid_argument(where + ": grid." + name + " = " + list.dump() + " must be a non-empty list of values");
    std::set<std::string> seen;
    std::vector<std::string> texts;
    for (const json& v : list) {
      check("grid.", name, v);
      if (!seen.insert(value_text(v)).second)
        throw dpb::invalid_argument(where + ": grid." + name + " lists " + v.dump() + " twice");
      texts.push_back(value_text(v));
    }
    w.grid.push_back(name);
    w.grid_values.push_back(join(texts));
    values.emplace_back(list.begin(), list.end());
  }
  {  // The report's m_CR: as the fixed settings choose (a swept profile does not change it).
    draft d{s0, "", "", "", ""};
    for (const rule& r : rules)
      if (const auto f = fixed.find(std::string(r.name)); f != fixed.end()) r.apply(d, f->second);
    w.linear_regret = d.s.fid.linear_regret;
  }
  const auto given = [&](const std::string& name) {
    return fixed.count(name) > 0 || std::find(w.grid.begin(), w.grid.end(), name) != w.grid.end();
  };
  if (given("figure") && (given("scenario") || given("env")))
    throw dpb::invalid_argument(where + ": figure cannot be combined with scenario or env: give either figure "
                                        "(2, 3, 4: the paper's experiments) or scenario and env");
  if (!given("figure") && !given("scenario"))
    throw dpb::invalid_argument(where + ": no experiment; set figure (2, 3, 4) or scenario (smooth, abrupt, static) "
                                        "with env, in fixed or grid");
  if (given("scenario") && !given("env"))
    throw dpb::invalid_argument(where + ": scenario needs env; allowed: " + join(available_envs()));
  bool constant = fixed.count("radius") > 0 && fixed.at("radius") == json("constant");
  for (std::size_t i = 0; i < w.grid.size(); ++i)
    if (w.grid[i] == "radius")
      for (const json& v : values[i]) constant = constant || v == json("constant");
  if (constant && !given("alpha"))
    throw dpb::invalid_argument(where + ": radius constant needs alpha (its width in every round), in fixed or grid");

  // Seeds: a count n (seeds 0 … n−1) or a list.
  for (unsigned k = 0; k < s0.seeds; ++k) w.seeds.push_back(k);
  if (j.contains("seeds")) {
    const json& v = j["seeds"];
    w.seeds.clear();
    if (const auto n = integer(v, 1); n && *n <= 100000) {
      for (long long k = 0; k < *n; ++k) w.seeds.push_back(static_cast<std::uint64_t>(k));
    } else if (v.is_array() && !v.empty()) {
      std::set<long long> seen;
      for (const json& x : v) {
        const auto k = integer(x, 0);
        if (!k || !seen.insert(*k).second)
          throw dpb::invalid_argument(where + ": seeds = " + v.dump() + " is not allowed; allowed: a count >= 1 or a "
                                              "list of distinct integers >= 0");
        w.seeds.push_back(static_cast<std::uint64_t>(*k));
      }
    } else {
      throw dpb::invalid_argument(where + ": seeds = " + v.dump() + " is not allowed; allowed: a count >= 1 or a list "
                                          "of distinct integers >= 0");
    }
  }

  // The points: every combination of the grid, each experiment it names, each algorithm.
  std::vector<std::string> algorithms_all = available_algorithms();
  for (const auto& combination : product(values)) {
    std::map<std::string, const json*> chosen;
    for (const auto& [name, v] : fixed) chosen[name] = &v;
    for (std::size_t g = 0; g < w.grid.size(); ++g) chosen[w.grid[g]] = combination[g];
    draft d{s0, "", "", "", ""};
    for (const rule& r : rules)
      if (const auto c = chosen.find(std::string(r.name)); c != chosen.end()) r.apply(d, *c->second);
    std::vector<setting_value> swept;
    for (std::size_t g = 0; g < w.grid.size(); ++g)
      if (find_rule(w.grid[g])->changes != reach::experiment) swept.push_back({w.grid[g], value_text(*combination[g])});
    const std::vector<experiment> experiments = !d.figure.empty()
                                                    ? figure_experiments(d.figure)
                                                    : std::vector<experiment>{{figure_of_scenario(d.scenario), d.env, d.scenario}};
    const std::vector<std::string> algorithms = d.algorithm.empty() ? algorithms_all : std::vector<std::string>{d.algorithm};
    for (const experiment& e : experiments) {
      const auto built = available_envs();
      if (std::find(built.begin(), built.end(), e.env) == built.end()) {
        std::cerr << "reproduce: sweep " << w.name << ": skipping " << e.figure << "/" << e.env << ": this build has no "
                  << e.env << " environment\n";
        continue;
      }
      for (const std::string& a : algorithms) {
        w.points.push_back({d.s, e, a, swept});
        if (std::find(w.algorithms.begin(), w.algorithms.end(), a) == w.algorithms.end()) w.algorithms.push_back(a);
      }
    }
  }
  if (w.points.empty()) throw dpb::invalid_argument(where + ": no point of the grid can run in this build");

  w.reference = std::find(w.algorithms.begin(), w.algorithms.end(), "DPB") != w.algorithms.end() ? "DPB" : w.algorithms.front();
  if (j.contains("reference")) {
    if (!listed(j["reference"], w.algorithms, w.reference))
      throw dpb::invalid_argument(where + ": reference = " + j["reference"].dump() +
                                  " is not allowed; allowed: an algorithm of the sweep (" + join(w.algorithms) + ")");
  }
  return w;
}

namespace {

/// What the plan's functions share: the sweep and where each point's cells are.
struct sweep_state {
  sweep w;
  fs::path out;
  fs::path cell_dir;
  std::vector<dpb::sim::cell> cells;
  std::vector<std::size_t> cell_point;               // the point that computes each cell
  std::vector<std::string> point_set;                // each point's trajectory set
  std::vector<std::vector<std::size_t>> point_cells; // each point's cell of each seed
};

/// The columns that name a row of cells.csv and summary.csv: scenario, env, the swept settings.
std::string label_header(const sweep& w) {
  std::string h = "scenario,env";
  for (const std::string& g : w.grid)
    if (find_rule(g)->changes != reach::experiment) h += "," + g;
  return h;
}

std::string labels(const sweep_point& p) {
  std::string l = p.e.scenario + "," + p.e.env;
  for (const auto& v : p.swept) l += "," + v.text;
  return l;
}

/// figures/<figure>.png: every metric at the last round against numeric setting `x` (mean ± 0.5
/// std over seeds) on experiment `e`, one line per algorithm and values of the other settings.
void plot_against(const sweep_state& st, std::size_t x, const experiment& e, const std::string& figure,
                  const std::vector<std::vector<dpb::sim::summary_row>>& summaries,
                  const std::vector<std::vector<std::size_t>>& groups, bool plots) {
  const sweep& w = st.w;
  const std::string& name = w.grid[x];
  // lines: (the other settings' values, algorithm) → (x, rows of that algorithm)
  std::map<std::string, std::vector<std::pair<double, std::vector<const dpb::sim::summary_row*>>>> lines;
  std::vector<std::string> order;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (w.points[groups[g].front()].e.env != e.env || w.points[groups[g].front()].e.scenario != e.scenario) continue;
    for (std::size_t i : groups[g]) {
      // A line per algorithm and values of the other settings it depends on: a baseline's line
      // against γ is one flat line, not one per DPB setting.
      const sweep_point& p = w.points[i];
      std::string others;
      double at = 0.0;
      for (const auto& v : p.swept)
        if (v.name == name)
          at = std::stod(v.text);
        else if (depends(find_rule(v.name)->changes, p.algorithm, p.e))
          others += (others.empty() ? "" : " ") + v.name + "=" + v.text;
      const std::string line = p.algorithm + (others.empty() ? "" : " (" + others + ")");
      if (!lines.count(line)) order.push_back(line);
      auto& points = lines[line];
      if (std::any_of(points.begin(), points.end(), [&](const auto& q) { return q.first == at; })) continue;
      std::vector<const dpb::sim::summary_row*> rows;
      for (const auto& r : summaries[g])
        if (r.algorithm == p.algorithm) rows.push_back(&r);
      points.push_back({at, rows});
    }
  }
  const fs::path dir = st.out / "figures";
  const fs::path data = dir / (figure + ".dat");
  std::ostringstream d;
  d << "# " << name << " then the mean and std of each metric at the last round (cosine, simple_regret, "
       "cumulative_regret, linear_regret); one block per line\n";
  for (const std::string& line : order) {
    auto& points = lines[line];
    std::stable_sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    d << "# " << line << '\n';
    for (const auto& [at, rows] : points) {
      d << dpb::sim::format_double(at);
      for (const auto* r : rows) d << ' ' << dpb::sim::format_double(r->mean) << ' ' << dpb::sim::format_double(r->std_dev);
      d << '\n';
    }
    d << "\n\n";
  }
  dpb::io::detail::replace_file(data, d.str(), "reproduce: sweep figure data");
  if (!plots) return;
  using dpb_examples::gnuplot_quote;
  const bool linear = w.linear_regret;
  const std::array<const char*, 3> title{"m_CS (cosine similarity)", "m_SR (simple regret)",
                                         linear ? "m_CR (cumulative linear regret)" : "m_CR (cumulative regret)"};
  const std::array<int, 3> column{0, 1, linear ? 3 : 2};
  fs::path script = dir / (figure + ".gp");
  {
    std::ofstream gp(script);
    // Three panels side by side, the key to their right in screen coordinates.
    gp << "set terminal pngcairo noenhanced size 1800,460 font 'Sans,10'\n"
       << "set output " << gnuplot_quote(fs::absolute(dir / (figure + ".png")).string()) << "\n"
       << "set key noenhanced\nset grid\nset xlabel " << gnuplot_quote(name) << "\nset offsets graph 0.05, graph 0.05, 0, 0\n"
       << "set multiplot title " << gnuplot_quote("sweep " + w.name + ", " + e.env + " (" + e.scenario + "): last round, mean ± 0.5 std over " +
                                                  std::to_string(w.seeds.size()) + " seeds") << "\n";
    for (std::size_t m = 0; m < 3; ++m) {
      gp << "set size 0.24, 0.92\nset origin " << 0.24 * static_cast<double>(m) << ", 0\nset title " << gnuplot_quote(title[m])
         << "\n" << (m == 2 ? "set key at screen 0.73, screen 0.9 left top\n" : "unset key\n") << "plot ";
      const int mean = 2 + 2 * column[m], sd = mean + 1;
      for (std::size_t l = 0; l < order.size(); ++l)
        gp << (l ? ", \\\n     " : "") << gnuplot_quote(fs::absolute(data).string()) << " index " << l << " using 1:" << mean
           << ":(0.5*$" << sd << ") with yerrorlines lw 1.5 pt 7 ps 0.6 lc " << l % 8 + 1 << " dt " << l / 8 % 5 + 1
           << " title " << gnuplot_quote(order[l]);
      gp << "\n";
    }
    gp << "unset multiplot\n";
  }
  if (const int rc = dpb_examples::run_gnuplot(script); rc != 0)
    std::cerr << "reproduce: gnuplot failed on " << script.string() << " (exit " << rc << ")\n";
}

bool write_sweep(const sweep_state& st, double seconds) {
  const sweep& w = st.w;
  // Every cell read once; nothing is written while one is missing.
  std::vector<std::vector<dpb::sim::round_record>> records;
  std::size_t missing = 0;
  for (const auto& c : st.cells) {
    auto r = dpb::sim::load_cell(st.cell_dir, c);
    missing += r ? 0 : 1;
    records.push_back(r ? std::move(*r) : std::vector<dpb::sim::round_record>{});
  }
  if (missing > 0) {
    std::cerr << "sweep " << w.name << ": " << missing << " of " << st.cells.size()
              << " cells not stored yet; the results are written once every cell is\n";
    return false;
  }
  // The groups: the points that differ only in the algorithm, in the order of the first.
  std::map<std::string, std::size_t> group_of;
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> group_first;
  for (std::size_t i = 0; i < w.points.size(); ++i) {
    const auto [it, added] = group_of.emplace(point_key(w.points[i]), groups.size());
    if (added) {
      groups.emplace_back();
      group_first.push_back(i);
    }
    groups[it->second].push_back(i);
  }
  std::ostringstream cells_csv, summary_csv;
  cells_csv << label_header(w) << ",algorithm,seed,cosine,simple_regret,cumulative_regret,linear_regret\n";
  summary_csv << label_header(w) << ",algorithm,metric,mean,std,p_welch,p_paired,p_bonferroni\n";
  std::vector<std::vector<dpb::sim::summary_row>> summaries;
  std::vector<std::vector<dpb::sim::curve>> all_curves;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<dpb::sim::run_result> runs;
    std::vector<std::string> algorithms;
    for (std::size_t i : groups[g]) {
      algorithms.push_back(w.points[i].algorithm);
      for (std::size_t k = 0; k < w.seeds.size(); ++k) {
        const std::size_t cell = st.point_cells[i][k];
        const dpb::sim::cell& c = st.cells[cell];
        runs.push_back({w.points[i].algorithm, c.seed, records[cell]});
        const dpb::sim::round_record& last = runs.back().records.back();
        cells_csv << labels(w.points[i]) << ',' << w.points[i].algorithm << ',' << c.seed << ','
                  << dpb::sim::format_double(last.cosine) << ',' << dpb::sim::format_double(last.simple_regret) << ','
                  << dpb::sim::format_double(last.cumulative_regret) << ','
                  << dpb::sim::format_double(last.linear_regret) << '\n';
      }
    }
    const fs::path dir = st.out / "points" / point_key(w.points[group_first[g]]);
    dpb::sim::write_rounds_csv(dir / "rounds.csv", runs);
    summaries.push_back(dpb::sim::summarize(runs, w.reference));
    dpb::sim::write_summary_csv(dir / "summary.csv", summaries.back());
    all_curves.push_back(dpb::sim::curves(runs, algorithms));
    write_curves(dir / "curves.dat", all_curves.back());
    for (const auto& r : summaries.back())
      summary_csv << labels(w.points[group_first[g]]) << ',' << r.algorithm << ',' << r.metric << ','
                  << dpb::sim::format_double(r.mean) << ',' << dpb::sim::format_double(r.std_dev) << ','
                  << dpb::sim::format_double(r.p_welch) << ',' << dpb::sim::format_double(r.p_paired) << ','
                  << dpb::sim::format_double(r.p_bonferroni) << '\n';
  }
  dpb::io::detail::replace_file(st.out / "cells.csv", cells_csv.str(), "reproduce: sweep cells.csv");
  dpb::io::detail::replace_file(st.out / "summary.csv", summary_csv.str(), "reproduce: sweep summary.csv");

  // Figures: each metric against each numeric setting with two or more values, one figure per
  // experiment.
  std::vector<experiment> experiments;
  for (const sweep_point& p : w.points)
    if (std::none_of(experiments.begin(), experiments.end(),
                     [&](const experiment& e) { return e.env == p.e.env && e.scenario == p.e.scenario; }))
      experiments.push_back(p.e);
  std::vector<std::string> figures;
  for (std::size_t x = 0; x < w.grid.size(); ++x) {
    const rule* r = find_rule(w.grid[x]);
    if (!r->numeric || w.grid_values[x].find(',') == std::string::npos) continue;
    for (const experiment& e : experiments) {
      const std::string figure = w.grid[x] + (experiments.size() > 1 ? "-" + e.scenario + "-" + e.env : "");
      plot_against(st, x, e, figure, summaries, groups, w.points.front().s.plots);
      figures.push_back(figure);
    }
  }

  // The sweep file beside its results, and REPORT.md.
  keep_copy(w.file, st.out / (w.name + ".json"));
  const bool linear = w.linear_regret;
  std::ostringstream md;
  md << "# Sweep " << w.name << "\n\n"
     << w.points.size() << " points × " << w.seeds.size() << " seeds: " << st.cells.size()
     << " cells (a baseline's cell is shared by the points that differ only in DPB's settings). Base settings: `"
     << w.base << "`; the p-values compare each algorithm with " << w.reference
     << " at the same point (Welch, paired over seeds, Bonferroni over the algorithms). Wall time of this run: "
     << num(seconds, 1) << " s.\n\n## Grid\n\n| setting | values |\n|---|---|\n";
  for (std::size_t g = 0; g < w.grid.size(); ++g) md << "| " << w.grid[g] << " | " << w.grid_values[g] << " |\n";
  if (!w.fixed.empty()) {
    md << "\n## Fixed\n\n| setting | value |\n|---|---|\n";
    for (const auto& f : w.fixed) md << "| " << f.name << " | " << f.text << " |\n";
  }
  md << "\nSeeds: ";
  for (std::size_t k = 0; k < w.seeds.size(); ++k) md << (k ? ", " : "") << w.seeds[k];
  md << ".\n\n## Last round\n\nMean ± std over seeds; p: Bonferroni-corrected Welch p-value against " << w.reference
     << " on " << (linear ? "the linear m_CR" : "m_CR") << ".\n\n| point | algorithm | m_CS | m_SR | m_CR | p (m_CR) |\n|---|---|---|---|---|---|\n";
  const std::string cr = linear ? "linear_regret" : "cumulative_regret";
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const std::string key = point_key(w.points[group_first[g]]);
    for (std::size_t i : groups[g]) {
      md << "| " << key << " | " << w.points[i].algorithm;
      double p = std::nan("");
      for (const std::string metric : {"cosine", "simple_regret", cr.c_str()})
        for (const auto& r : summaries[g])
          if (r.algorithm == w.points[i].algorithm && r.metric == metric) {
            md << " | " << num(r.mean) << " ± " << num(r.std_dev);
            if (metric == cr) p = r.p_bonferroni;
          }
      md << " | " << (std::isnan(p) ? std::string("–") : num(p, 4)) << " |\n";
    }
  }
  if (!figures.empty()) {
    md << "\n## Figures\n\n";
    for (const auto& f : figures) md << "![" << f << "](figures/" << f << ".png)\n\n";
  }
  md << "\nFiles: `cells.csv` (one row per cell: the swept settings, algorithm, seed, the last round's metrics), "
        "`summary.csv` (one row per point, algorithm and metric), `points/<point>/` (rounds.csv, summary.csv, "
        "curves.dat as the reproduction writes them), `figures/`, `cells/` (the stored cells), `" << w.name << ".json` (the sweep file).\n";
  dpb::io::detail::replace_file(st.out / "REPORT.md", md.str(), "reproduce: sweep REPORT.md");
  std::cout << "wrote " << (st.out / "REPORT.md").string() << " (" << groups.size() << " points, " << st.cells.size()
            << " cells)\n";
  return true;
}

}  // namespace

plan sweep_plan(const sweep& w, const fs::path& out) {
  auto st = std::make_shared<sweep_state>();
  st->w = w;
  st->out = out;
  st->cell_dir = out / "cells";
  plan p;
  p.name = w.name;
  p.cell_dir = st->cell_dir;
  std::map<std::string, std::size_t> set_index;
  std::map<fs::path, std::size_t> cell_of_file;
  for (std::size_t i = 0; i < w.points.size(); ++i) {
    const sweep_point& pt = w.points[i];
    const std::string set = environment_set_name(pt.e.env, pt.s);
    if (set_index.emplace(set, p.pools.size()).second) p.pools.push_back({pt.e.env, pt.s, set});
    st->point_set.push_back(set);
    // The cell's file names the algorithm and the swept settings it depends on; points that differ
    // in others share it.
    std::string name = pt.algorithm;
    for (const auto& v : pt.swept)
      if (depends(find_rule(v.name)->changes, pt.algorithm, pt.e)) name += "+" + v.name + "=" + v.text;
    st->point_cells.emplace_back();
    for (std::uint64_t seed : w.seeds) {
      dpb::sim::cell c{pt.e.scenario, pt.e.env, name, seed, cell_fingerprint(pt.s, pt.algorithm, set, pt.e.scenario)};
      const auto [it, added] = cell_of_file.emplace(dpb::sim::cell_file(st->cell_dir, c), st->cells.size());
      if (added) {
        st->cells.push_back(c);
        st->cell_point.push_back(i);
      } else if (st->cells[it->second].fingerprint != c.fingerprint) {
        throw std::logic_error("reproduce: sweep points share the cell " + it->first.string() +
                               " with different fingerprints");
      }
      st->point_cells.back().push_back(it->second);
    }
  }
  p.cells = st->cells;
  p.run = [st](std::size_t k, const pool_set& pools) {
    const sweep_point& pt = st->w.points[st->cell_point[k]];
    const std::uint64_t seed = st->cells[k].seed;
    const scenario_instance sc = make_scenario(pt.e, seed, pt.s);
    return run_algorithm(pt.algorithm, {sc, pools.at(st->point_set[st->cell_point[k]]),
                                        learner_seed(pt.e, pt.algorithm, seed), user_seed(pt.e, seed), pt.s});
  };
  p.write = [st](double seconds) { return write_sweep(*st, seconds); };
  return p;
}

}  // namespace reproduce
