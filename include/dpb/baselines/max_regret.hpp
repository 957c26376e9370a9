#pragma once
/// \file
/// `dpb::max_regret`: the Max Regret baseline's queries (Wilde, Kulić, Smith 2020), between the
/// optimal trajectories of two posterior samples.

#include <dpb/baselines/acquisition_function.hpp>
#include <dpb/baselines/detail/blocked_margins.hpp>
#include <dpb/baselines/detail/reward_extremes.hpp>
#include <dpb/baselines/detail/random.hpp>
#include <dpb/baselines/posterior_samples.hpp>
#include <dpb/baselines/trajectory_pool.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/query.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace dpb {

/// How `max_regret` turns the reward lost by taking another sample's optimum into a ratio.
enum class regret_scale {
  /// ρ(m, m′) = (r_m(ξ_m) − r_m(ξ_{m′})) / (r_m(ξ_m) − min_ξ r_m(ξ)): rewards are measured from the
  /// sample's worst trajectory, so the ratio is defined for every sample, in [0, 1], and
  /// unchanged when w_m is scaled or a constant is added to every reward. The default.
  reward_range,
  /// ρ(m, m′) = 1 − r_m(ξ_{m′}) / r_m(ξ_m), Wilde et al.'s ratio, defined only when the sample's own
  /// optimum has reward r_m(ξ_m) > 0; samples with r_m(ξ_m) ≤ 0 take part in no pair.
  own_optimum,
  /// ρ(m, m′) = r_m(ξ_{m′}) / r_m(ξ_m), the plain ratio, so the objective is the published experiment
  /// code's p(w_m) p(w_{m′}) (R(m, m′) + R(m′, m)); defined when r_m(ξ_m) ≠ 0, and a sample with
  /// r_m(ξ_m) = 0 takes part in no pair. It is largest for pairs whose optima are nearly as good
  /// for the other sample (the least informative ones, docs/baselines.md); for comparison with
  /// that code only.
  published_ratio,
};

/// Max Regret. For each posterior sample w_m its optimal trajectory ξ_m = argmax_ξ w_mᵀΦ(ξ) over
/// the pool's trajectory set Φ (ties to the lower index); for every pair of samples m < m′ with
/// ξ_m ≠ ξ_{m′} the objective
///   p(w_m) p(w_{m′}) (ρ(m, m′) + ρ(m′, m)),
/// p the posterior density relative to the most probable sample and ρ(m, m′) ≥ 0 the relative
/// regret of sample m when given the other's optimum (see `regret_scale`). One candidate per
/// distinct pair of trajectories {ξ_m, ξ_{m′}} with its best objective, shown as A = the lower
/// trajectory index, B = the higher; these queries are built off the pool (index
/// `query::off_pool`, pair set). When fewer than b distinct pairs exist (the samples agree on few
/// optima), random pool candidates of score 0 fill the list.
///
/// Maximising the regret (not the plain ratio r_m(ξ_{m′}) / r_m(ξ_m), which is largest when the
/// other's optimum is nearly as good) is what makes the pair informative; docs/baselines.md has
/// the choice of scale and the handling of non-positive rewards. Models `acquisition_function`
/// for a `trajectory_pool`.
///
///     dpb::bayesian_learner<dpb::max_regret, dpb::top_b, dpb::random_walk_metropolis, dpb::logistic_likelihood>
///         regret(dpb::pair_pool::halves(phi), /*seed=*/7, dpb::max_regret{dpb::regret_scale::own_optimum});
///     regret.tell(batch, labels);
///     for (const dpb::query& q : regret.ask(10))   // pairs {ξ_m, ξ_m′} of the samples' optima
///       show(q.pair->a, q.pair->b);                // mostly off-pool: q.index = query::off_pool
class max_regret {
 public:
  /// The default scale, `regret_scale::reward_range`.
  max_regret() = default;
  explicit max_regret(regret_scale scale) : scale_(scale) {}

  regret_scale scale() const noexcept { return scale_; }

  template <trajectory_pool Pool>
  scored_candidates score(const Pool& pool, const posterior_samples& post, Eigen::Index b,
                          std::mt19937_64& rng) const {
    constexpr const char* who = "dpb::max_regret::score";
    const Eigen::MatrixXd& phi = pool.features();
    detail::check_posterior(who, post, phi.rows());
    const Eigen::MatrixXd& w = post.w;
    const Eigen::Index m_count = w.cols();

    // Each sample's best and worst reward over Φ, in one pass over the trajectories
    // (detail/reward_extremes.hpp): ties stay with the lower trajectory index.
    std::vector<detail::reward_extreme> extremes;
    detail::reward_extremes(phi.rows(), m_count, w.data(), phi.data(), phi.cols(), extremes);
    std::vector<Eigen::Index> best(static_cast<std::size_t>(m_count), 0);
    Eigen::VectorXd top(m_count), bottom(m_count);
    bool nan = false;
    for (Eigen::Index m = 0; m < m_count; ++m) {
      const auto& e = extremes[static_cast<std::size_t>(m)];
      top(m) = e.top;
      bottom(m) = e.bottom;
      best[static_cast<std::size_t>(m)] = e.best;
      nan |= e.nan;
    }
    if (nan || !top.allFinite() || !bottom.allFinite())
      throw numerical_error(detail::message(who, "a reward w_mᵀΦ(ξ) is not finite"));

    // r_m(ξ_{m′}) for every pair: Q = Wᵀ Φ_best.
    Eigen::MatrixXd phi_best(phi.rows(), m_count);
    for (Eigen::Index m = 0; m < m_count; ++m) phi_best.col(m) = phi.col(best[static_cast<std::size_t>(m)]);
    const Eigen::MatrixXd q = w.transpose() * phi_best;

    // The scale of each sample's regret; 0 marks a sample that takes part in no pair.
    Eigen::VectorXd scale(m_count);
    std::vector<bool> usable(static_cast<std::size_t>(m_count), true);
    for (Eigen::Index m = 0; m < m_count; ++m) {
      if (scale_ == regret_scale::reward_range) {
        scale(m) = top(m) - bottom(m);  // 0 when every trajectory ties: then no regret at all
      } else {
        scale(m) = top(m);
        usable[static_cast<std::size_t>(m)] = scale_ == regret_scale::own_optimum ? top(m) > 0.0 : top(m) != 0.0;
      }
    }
    const auto rho = [&](Eigen::Index m, Eigen::Index other) {
      if (scale_ == regret_scale::published_ratio) return q(m, other) / scale(m);
      return scale(m) > 0.0 ? (top(m) - q(m, other)) / scale(m) : 0.0;
    };

    const double peak = post.log_density.maxCoeff();
    if (!std::isfinite(peak))
      throw numerical_error(detail::message(who, "the largest sample log density is ", peak));
    const Eigen::VectorXd p = (post.log_density.array() - peak).exp().matrix();

    std::map<std::pair<Eigen::Index, Eigen::Index>, double> pairs;
    for (Eigen::Index m = 0; m < m_count; ++m) {
      if (!usable[static_cast<std::size_t>(m)]) continue;
      for (Eigen::Index n = m + 1; n < m_count; ++n) {
        const Eigen::Index a = best[static_cast<std::size_t>(m)], c = best[static_cast<std::size_t>(n)];
        if (a == c || !usable[static_cast<std::size_t>(n)]) continue;
        const double objective = p(m) * p(n) * (rho(m, n) + rho(n, m));
        const auto key = std::minmax(a, c);
        auto [it, fresh] = pairs.try_emplace({key.first, key.second}, objective);
        if (!fresh) it->second = std::max(it->second, objective);
      }
    }

    scored_candidates out;
    const auto count = static_cast<Eigen::Index>(pairs.size());
    const Eigen::Index fill = std::max<Eigen::Index>(0, b - count);
    out.score.resize(count + fill);
    out.x.resize(phi.rows(), count + fill);
    out.index.reserve(static_cast<std::size_t>(count + fill));
    out.pair.reserve(static_cast<std::size_t>(count + fill));
    Eigen::Index j = 0;
    for (const auto& [key, objective] : pairs) {
      out.score(j) = objective;
      out.x.col(j) = phi.col(key.first) - phi.col(key.second);
      out.index.push_back(query::off_pool);
      out.pair.push_back(trajectory_pair{key.first, key.second});
      ++j;
    }
    if (fill > 0) {
      // Pool candidates in random order, skipping pairs already offered.
      const std::vector<Eigen::Index> order = detail::random_subset(pool.size(), pool.size(), rng);
      for (Eigen::Index k : order) {
        if (j == count + fill) break;
        const auto pr = pool.pair(k);
        if (pr && pairs.contains(std::minmax(pr->a, pr->b))) continue;
        out.score(j) = 0.0;
        out.x.col(j) = pool.candidates().col(k);
        out.index.push_back(k);
        out.pair.push_back(pr);
        ++j;
      }
      if (j < count + fill)
        throw numerical_error(detail::message(who, "only ", j, " distinct queries exist but b = ", b));
    }
    return out;
  }

 private:
  regret_scale scale_ = regret_scale::reward_range;
};

}  // namespace dpb
