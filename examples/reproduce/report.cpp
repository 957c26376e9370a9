// REPORT.md: the settings, a table per experiment, and the paper's claims against our numbers.

#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace reproduce {

namespace {
/// DPB's D and c_μ as the report's settings table names them.
std::string constants_text(const settings& s) {
  if (s.pool_constants) return ", D = the pool's largest ‖X‖, c_μ = μ̇(S·D) (--pool-constants)";
  std::ostringstream c;
  c << ", D = " << s.dpb.D << ", c_μ = " << s.dpb.c_mu;
  return c.str();
}

/// DPB's width as the report's settings table names it.
std::string width_text(const settings& s) {
  std::ostringstream w;
  if (s.radius == "constant") w << "α = " << s.alpha << " in every round (constant)";
  else if (s.radius == "design") w << s.dpb.alpha_scale << "·α★_t (dpb::design_radius, valid at every batch of a run)";
  else w << s.dpb.alpha_scale << "·α_t (Theorem 1)";
  return w.str();
}
}  // namespace

std::string num(double v, int digits) {
  if (std::isnan(v)) return "–";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

namespace {

/// A metric of `dpb::sim::round_bands`, e.g. &round_bands::cosine.
using metric_member = dpb::sim::band dpb::sim::round_bands::*;

std::string pvalue(double p) {
  if (std::isnan(p)) return "–";
  std::ostringstream s;
  if (p < 1e-4)
    s << std::scientific << std::setprecision(1) << p;
  else
    s << std::fixed << std::setprecision(4) << p;
  return s.str();
}

const dpb::sim::summary_row* find_row(const experiment_result& r, const std::string& algorithm, const std::string& metric) {
  for (const auto& row : r.summary)
    if (row.algorithm == algorithm && row.metric == metric) return &row;
  return nullptr;
}

/// The mean over rounds of a metric's mean curve (the area under it / T): how well an algorithm
/// tracks θ*_t over the whole run, not only at its end.
double average_over_rounds(const dpb::sim::curve& c, metric_member metric) {
  double sum = 0.0;
  for (const auto& r : c.rounds) sum += (r.*metric).mean;
  return c.rounds.empty() ? std::nan("") : sum / static_cast<double>(c.rounds.size());
}

/// Mean of a metric's mean curve over the `window` rounds after each change point.
double average_after_changes(const dpb::sim::curve& c, metric_member metric, const std::vector<std::size_t>& changes,
                             std::size_t window) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t cp : changes)
    for (std::size_t t = cp; t < std::min(cp + window, c.rounds.size()); ++t) {
      sum += (c.rounds[t].*metric).mean;
      ++n;
    }
  return n ? sum / static_cast<double>(n) : std::nan("");
}

/// First round from which the mean m_CS stays ≥ level, or 0 if it never does.
std::size_t rounds_to_reach(const dpb::sim::curve& c, double level) {
  for (std::size_t i = c.rounds.size(); i-- > 0;)
    if (c.rounds[i].cosine.mean < level) return i + 1 < c.rounds.size() ? i + 2 : 0;
  return 1;
}

const dpb::sim::curve* find_curve(const experiment_result& r, const std::string& algorithm) {
  for (const auto& c : r.curves)
    if (c.algorithm == algorithm) return &c;
  return nullptr;
}

/// Whether a (Bonferroni-corrected) p-value is below 0.05, in words.
std::string significance(double p) {
  if (std::isnan(p)) return "no test";
  return p < 0.05 ? "significant at 0.05" : "not significant at 0.05";
}

/// The baseline with the best last-round mean of a metric (highest cosine, lowest regrets).
std::string best_baseline(const experiment_result& r, const std::string& metric) {
  std::string best;
  double value = 0.0;
  for (const auto& row : r.summary) {
    if (row.metric != metric || row.algorithm == "DPB") continue;
    const bool better = metric == "cosine" ? row.mean > value : row.mean < value;
    if (best.empty() || better) {
      best = row.algorithm;
      value = row.mean;
    }
  }
  return best;
}

}  // namespace

void write_report(const std::filesystem::path& file, const settings& s, const std::vector<experiment_result>& results,
                  const std::map<std::string, bool>& plotted, double seconds) {
  std::ofstream md(file);
  const std::string cr_metric = regret_metric(s.fid);  // the column shown as m_CR
  md << "# Reproduction of the simulation results (§7, Figures 2–4)\n\n"
     << "Kim, Lee, Kim, Lee, *Time-Varying Preference Bandits for Robot Behavior Personalization*, "
        "Appl. Sci. 2024. Written by `examples/reproduce/`; docs/reproduction.md explains the set-up.\n\n";
  md << "Wall time of the run that wrote this report: " << num(seconds, 1) << " s";
  md << (s.quick ? " (**--quick smoke configuration: small pools, short schedules, few seeds — not the paper's "
                   "settings; the numbers below say nothing about the paper's claims**)"
                 : "")
     << ".\n\n";

  md << "## Settings\n\n| setting | value |\n|---|---|\n"
     << "| seeds | " << s.seeds << " (0 … " << s.seeds - 1 << ") |\n"
     << "| batch b | " << s.batch << " |\n"
     << "| rounds | " << (s.rounds ? std::to_string(s.rounds) : std::string("each scenario's own")) << " |\n"
     << "| scenario schedules | " << (s.schedule_scale == 1.0 ? std::string("the paper's") : "scaled by " + num(s.schedule_scale, 2))
     << " |\n"
     << "| DPB | γ = " << s.dpb.gamma << ", λ = " << s.dpb.lambda << ", δ = " << s.dpb.delta << ", S = " << s.dpb.S
     << constants_text(s) << ", width "
     << width_text(s) << " |\n"
     << "| baselines | M = " << s.samples << " posterior samples, burn-in " << s.burn_in << ", thinning " << s.thin
     << " |\n"
     << "| pools | Driver " << s.driver_trajectories << ", Tosser " << s.tosser_trajectories << ", Avoiding "
     << s.avoiding_trajectories << " trajectories (pair i = i vs i + N/2), set seed " << s.pool_seed << " |\n"
     << "| Avoiding | " << (s.avoiding_model == "arm" ? "the A0912 arm, planned in joint space" : "the end effector alone (the point model)")
     << ", scene " << s.avoiding_scene << " (docs/env/avoiding.md) |\n"
     << "| simulated person | answers A with probability μ(Xᵀθ*_t), logistic μ |\n"
     << "| code | source hash " << source_hash() << " (examples/reproduce_source_hash.cmake) |\n"
     << "| profile | " << profile_name(s.fid) << ": DPB's first batch "
     << (s.fid.random_first_batch ? "random" : "by eq. (4)") << "; θ̂ " << (s.fid.normalise_theta ? "rescaled to unit norm" : "as eq. (5) gives it")
     << "; m_CR " << (s.fid.linear_regret ? "of the linear regret |X*ᵀθ*| − |Xᵀθ*|" : "of eq. (6)") << "; Figure 3 "
     << (s.fid.official_abrupt ? "the published schedule" : "the paper's jumps") << "; Max Regret "
     << (s.fid.published_max_regret ? "R(m,n) + R(n,m)" : "the regret 1 − R") << "; Tosser "
     << (s.fid.published_tosser ? "the published model" : "dpb's model") << " (docs/reproduction.md, \"Paper, published code and dpb\") |\n\n";

  // At a glance: DPB and the best baseline of each metric at the last round.
  md << "## At a glance (last round, mean over seeds)\n\n"
     << "| experiment | DPB m_CS | best baseline m_CS | DPB m_SR | best baseline m_SR | DPB m_CR | best baseline m_CR |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    md << "| " << r.e.figure << " " << r.title << " (" << r.e.scenario << ")";
    for (const std::string& metric : {std::string("cosine"), std::string("simple_regret"), cr_metric}) {
      const auto* d = find_row(r, "DPB", metric);
      const std::string b = best_baseline(r, metric);
      const auto* br = b.empty() ? nullptr : find_row(r, b, metric);
      const int digits = metric == cr_metric ? 2 : 3;
      md << " | " << (d ? num(d->mean, digits) : std::string("–")) << " | "
         << (br ? b + " " + num(br->mean, digits) + " (p_B = " + pvalue(br->p_bonferroni) + ")" : std::string("–"));
    }
    md << " |\n";
  }
  md << "\nHigher m_CS and lower m_SR, m_CR are better; p_B is the Bonferroni-corrected Welch p-value of DPB "
        "against that baseline.\n\n";

  std::string figure;
  for (const auto& r : results) {
    if (r.e.figure != figure) {
      figure = r.e.figure;
      const char* what = r.e.scenario == "smooth" ? "smooth preference changes (§7.1)"
                         : r.e.scenario == "abrupt" ? "abrupt preference changes (§7.2)"
                                                    : "static preferences (§7.3)";
      md << "## " << figure << ": " << what << "\n\n";
      if (plotted.count(figure) && plotted.at(figure))
        md << "![" << figure << "](" << figure << ".png)\n\n"
           << "Columns m_CS, m_SR, m_CR against rounds; mean ± 0.5 std over seeds; dashed lines at the changes "
              "of θ*.\n\n";
    }
    md << "### " << r.title << "\n\n";
    if (!r.mean_jumps.empty()) {
      md << "Realised ‖Δθ*‖ at the " << r.change_points.size() << " change points (mean over seeds): ";
      double all = 0.0;
      for (std::size_t k = 0; k < r.mean_jumps.size(); ++k) {
        md << (k ? ", " : "") << num(r.mean_jumps[k]);
        all += r.mean_jumps[k];
      }
      md << "; average " << num(all / static_cast<double>(r.mean_jumps.size())) << ".\n\n";
    }
    md << "Round " << (r.curves.empty() ? 0 : r.curves.front().rounds.size())
       << " (the last), mean ± std over seeds; p_B: DPB against the algorithm, Welch's test Bonferroni-corrected "
          "over the "
       << (r.curves.size() > 1 ? r.curves.size() - 1 : 0)
       << " comparisons; paired: the paired t-test over seeds. Data: `" << r.e.figure << "/" << r.e.env
       << "/summary.csv`, `rounds.csv`.\n\n"
       << "| algorithm | m_CS | m_SR | m_CR | p_B m_CS | p_B m_SR | p_B m_CR | paired p m_CR | m_CS averaged over rounds |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : r.curves) {
      const auto* cs = find_row(r, c.algorithm, "cosine");
      const auto* sr = find_row(r, c.algorithm, "simple_regret");
      const auto* cr = find_row(r, c.algorithm, cr_metric);
      md << "| " << c.algorithm << " | " << num(cs->mean) << " ± " << num(cs->std_dev) << " | " << num(sr->mean)
         << " ± " << num(sr->std_dev) << " | " << num(cr->mean, 2) << " ± " << num(cr->std_dev, 2) << " | "
         << pvalue(cs->p_bonferroni) << " | " << pvalue(sr->p_bonferroni) << " | " << pvalue(cr->p_bonferroni)
         << " | " << pvalue(cr->p_paired) << " | " << num(average_over_rounds(c, &dpb::sim::round_bands::cosine))
         << " |\n";
    }
    md << "\n";
  }

  // The paper's claims, checked against these numbers.
  md << "## The paper's claims against ours\n\n";
  if (s.quick)
    md << "*This is a --quick smoke run; the verdicts below apply to its toy settings only.*\n\n";
  auto has = [&](const experiment_result& r, const std::string& a) { return find_curve(r, a) != nullptr; };
  for (const auto& r : results) {
    if (!has(r, "DPB") || r.curves.size() < 2) continue;
    const std::string where = r.e.figure + " (" + r.title + ", " + r.e.scenario + ")";
    const auto* dpb_cr = find_row(r, "DPB", cr_metric);
    const std::string bcr = best_baseline(r, cr_metric);
    const auto* b_cr = find_row(r, bcr, cr_metric);
    if (r.e.scenario != "static") {
      const bool lowest = dpb_cr->mean < b_cr->mean;
      md << "- **" << where << " — \"DPB has the lowest m_CR\"**: " << (lowest ? "agrees" : "does not agree")
         << ". DPB " << num(dpb_cr->mean, 2) << " ± " << num(dpb_cr->std_dev, 2) << ", best baseline " << bcr
         << " " << num(b_cr->mean, 2) << " ± " << num(b_cr->std_dev, 2) << " (Bonferroni p = "
         << pvalue(b_cr->p_bonferroni) << ", " << significance(b_cr->p_bonferroni) << ").\n";
      // Adaptation after the changes: mean m_CS and m_SR over the rounds following each change.
      const dpb::sim::curve* dc = find_curve(r, "DPB");
      const std::size_t window = r.e.scenario == "abrupt" ? scaled_rounds(s, 100) : scaled_rounds(s, 30);
      double best_cs = -2.0, best_sr = 1e300;
      std::string who_cs, who_sr;
      for (const auto& c : r.curves) {
        if (c.algorithm == "DPB") continue;
        const double cs = average_after_changes(c, &dpb::sim::round_bands::cosine, r.change_points, window);
        const double sr = average_after_changes(c, &dpb::sim::round_bands::simple_regret, r.change_points, window);
        if (cs > best_cs) best_cs = cs, who_cs = c.algorithm;
        if (sr < best_sr) best_sr = sr, who_sr = c.algorithm;
      }
      const double dcs = average_after_changes(*dc, &dpb::sim::round_bands::cosine, r.change_points, window);
      const double dsr = average_after_changes(*dc, &dpb::sim::round_bands::simple_regret, r.change_points, window);
      md << "- **" << where << " — \"DPB adapts faster after changes (m_CS, m_SR)\"**: mean over the " << window
         << " rounds after each change: m_CS DPB " << num(dcs) << " vs best baseline " << who_cs << " "
         << num(best_cs) << " (" << (dcs > best_cs ? "agrees" : "does not agree") << "); m_SR DPB " << num(dsr)
         << " vs " << who_sr << " " << num(best_sr) << " (" << (dsr < best_sr ? "agrees" : "does not agree")
         << ").\n";
    } else {
      md << "- **" << where << " — \"DPB converges about as fast as Information, faster than the others\"**: ";
      std::vector<std::pair<double, std::string>> ranking;  // mean m_CS over all rounds, best first
      for (const auto& c : r.curves)
        ranking.emplace_back(-average_over_rounds(c, &dpb::sim::round_bands::cosine), c.algorithm);
      std::sort(ranking.begin(), ranking.end());
      std::size_t dpb_rank = 0;
      while (dpb_rank < ranking.size() && ranking[dpb_rank].second != "DPB") ++dpb_rank;
      bool only_information_ahead = true;
      for (std::size_t k = 0; k < dpb_rank; ++k) only_information_ahead &= ranking[k].second == "Information";
      md << (only_information_ahead ? "agrees" : "does not fully agree") << ". Mean m_CS over all rounds, best first:";
      for (std::size_t k = 0; k < ranking.size(); ++k)
        md << (k ? "," : "") << " " << ranking[k].second << " " << num(-ranking[k].first);
      md << ". Rounds until the mean m_CS stays at or above 0.8 / 0.9:";
      for (const auto& c : r.curves) {
        const std::size_t t8 = rounds_to_reach(c, 0.8), t9 = rounds_to_reach(c, 0.9);
        md << " " << c.algorithm << " " << (t8 ? std::to_string(t8) : "never") << " / "
           << (t9 ? std::to_string(t9) : "never") << (&c == &r.curves.back() ? "" : ",");
      }
      md << ".\n";
      md << "- **" << where << " — \"DPB minimises m_CR in the static case too\"**: DPB " << num(dpb_cr->mean, 2)
         << ", best baseline " << bcr << " " << num(b_cr->mean, 2) << " ("
         << (dpb_cr->mean < b_cr->mean ? "agrees" : "does not agree") << "; Bonferroni p = "
         << pvalue(b_cr->p_bonferroni) << ", " << significance(b_cr->p_bonferroni) << ").\n";
    }
  }
  // §7.2/§7.3: Max Regret adapts poorly to changes but is reasonable when θ* is static.
  {
    std::ostringstream line;
    bool any = false;
    for (const auto& r : results)
      if (const auto* mr = find_row(r, "MaxRegret", "cosine"); mr != nullptr) {
        const auto* d = find_row(r, "DPB", "cosine");
        line << (any ? "; " : "") << r.e.figure << " " << r.title << " (" << r.e.scenario << ") MaxRegret "
             << num(mr->mean) << (d ? " vs DPB " + num(d->mean) : std::string());
        any = true;
      }
    if (any)
      md << "- **\"Max Regret struggles when preferences change but is reasonable when they are static\"**: "
            "last-round m_CS "
         << line.str() << ".\n";
  }
  // How much of the above is more than noise: the last-round tests of DPB against the best baseline.
  {
    std::size_t tests = 0, significant = 0;
    for (const auto& r : results)
      for (const std::string metric : {"cosine", "simple_regret"}) {
        const std::string b = best_baseline(r, metric);
        const auto* row = b.empty() ? nullptr : find_row(r, b, metric);
        if (row == nullptr || std::isnan(row->p_bonferroni)) continue;
        ++tests;
        significant += row->p_bonferroni < 0.05;
      }
    if (tests > 0)
      md << "\nThe adaptation comparisons above are of means over seeds, without a test. At the last round, "
         << significant << " of " << tests
         << " differences in m_CS or m_SR between DPB and the best baseline are significant at 0.05 after the "
            "Bonferroni correction (p_B in the tables); the m_CR differences are tested in the first line of "
            "each experiment.\n";
  }
  md << "\nThe paper reports the smooth scenario's average ‖Δθ*‖ as 0.087 (Driver), 0.094 (Tosser) and 0.184 "
        "(Avoiding); it does not say how its θ₁*, θ₂* were drawn (\"within a proper range\"). We draw both "
        "uniformly on the unit sphere, which gives the deviations printed above for every environment alike.\n";
}

}  // namespace reproduce
