#pragma once
/// \file
/// Shared pieces of the property tests: synthetic piecewise-constant drift (Assumptions 1–2),
/// the index set 𝒯(γ) of Definition 2, label draws from the link, exact binomial
/// (Clopper–Pearson) bounds, quantiles, log–log fits and a bootstrap over seeds.
/// Every function takes its generator explicitly, so a test is reproducible from its seed.

#include <dpb/dpb.hpp>

#include <boost/math/distributions/binomial.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace dpb_property {

/// The seed of run `i` of a test whose base seed is `base` (splitmix64 of base + i), so runs are
/// independent streams and a test's runs are fixed by one documented number.
inline std::uint64_t run_seed(std::uint64_t base, std::uint64_t i) {
  std::uint64_t z = base + 0x9E3779B97F4A7C15ull * (i + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// The bandit's options from a test configuration with fields lambda, delta, S and D (c_μ is the
/// link's default μ̇(S·D)).
template <class Config>
dpb::bandit_options options_of(const Config& c) {
  return {.lambda = c.lambda, .delta = c.delta, .S = c.S, .D = c.D};
}

/// A unit vector uniformly distributed on the sphere of ℝ^d.
inline Eigen::VectorXd random_direction(Eigen::Index d, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(d);
  do {
    for (Eigen::Index i = 0; i < d; ++i) v(i) = normal(rng);
  } while (v.norm() < 1e-12);
  return v / v.norm();
}

/// K candidate query vectors (d×K): uniform directions, norms uniform in [D/2, D], and the
/// first column of norm exactly D, so max ‖X‖ = D (Assumption 1 holds with equality).
inline Eigen::MatrixXd random_pool(Eigen::Index d, Eigen::Index k, double D, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> norm(0.5 * D, D);
  Eigen::MatrixXd x(d, k);
  for (Eigen::Index j = 0; j < k; ++j) x.col(j) = (j == 0 ? D : norm(rng)) * random_direction(d, rng);
  return x;
}

/// θ*_t for t = 1..T, piecewise constant with `changes` = B_T change points (Assumption 2) at
/// the evenly spaced rounds τ_k = ⌊k T / (B_T + 1)⌋ + 1, each segment a fresh uniform direction
/// scaled to ‖θ*‖ = S (the boundary of Assumption 1, where c_μ is attained).
struct drift_schedule {
  std::vector<std::size_t> change_rounds;  ///< τ_1 < τ_2 < …: θ*_τ ≠ θ*_{τ−1}
  std::vector<Eigen::VectorXd> thetas;     ///< the B_T + 1 parameters, in order

  /// θ*_t (t ≥ 1).
  const Eigen::VectorXd& at(std::size_t t) const {
    std::size_t k = 0;
    while (k < change_rounds.size() && change_rounds[k] <= t) ++k;
    return thetas[k];
  }
  std::size_t changes() const noexcept { return change_rounds.size(); }

  /// t ∈ 𝒯(γ) of Definition 2: θ*_s = θ*_t for every s ∈ (t − N, t), s ≥ 1. Equivalently no
  /// change point τ with t − N + 1 < τ ≤ t.
  bool in_index_set(std::size_t t, std::size_t n) const {
    for (std::size_t tau : change_rounds)
      if (tau <= t && tau + n > t + 1) return false;
    return true;
  }

  /// Round t is "good" for the regret argument of Theorem 2 (Appendix B): the choice at t uses
  /// θ̂_{t−1}, so θ* must be constant on [t − N, t]; no change point τ with t − N < τ ≤ t.
  bool regret_good(std::size_t t, std::size_t n) const {
    for (std::size_t tau : change_rounds)
      if (tau <= t && tau + n > t) return false;
    return true;
  }
};

inline drift_schedule make_drift(Eigen::Index d, std::size_t T, std::size_t changes, double S, std::mt19937_64& rng) {
  drift_schedule out;
  for (std::size_t k = 1; k <= changes; ++k) out.change_rounds.push_back(k * T / (changes + 1) + 1);
  for (std::size_t k = 0; k <= changes; ++k) out.thetas.push_back(S * random_direction(d, rng));
  return out;
}

/// A random drift for the drift-bias lemmas: S, D uniform in [0.5, 2.5], t uniform in
/// (N, 5N] rounds, X_s uniform directions with norms uniform in [0, D], θ*_s anywhere in the ball,
/// changing with probability 0.1 per round but constant over the last N rounds (t ∈ 𝒯(γ)).
struct random_drift {
  double S, D;
  std::size_t n, t;                  ///< N(γ) and the number of rounds
  Eigen::MatrixXd x;                 ///< d × t, oldest first
  std::vector<Eigen::VectorXd> theta;  ///< θ*_s, s = 0 … t − 1

  static random_drift draw(double gamma, Eigen::Index d, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    random_drift r;
    r.S = 0.5 + 2.0 * unit(rng);
    r.D = 0.5 + 2.0 * unit(rng);
    r.n = dpb::geometric_discount(gamma).effective_memory();
    r.t = r.n + 1 + std::size_t(unit(rng) * 4.0 * double(r.n));
    r.x.resize(d, Eigen::Index(r.t));
    for (Eigen::Index s = 0; s < r.x.cols(); ++s) r.x.col(s) = r.D * unit(rng) * random_direction(d, rng);
    r.theta.resize(r.t);
    Eigen::VectorXd current = r.S * std::sqrt(unit(rng)) * random_direction(d, rng);
    for (std::size_t s = 0; s < r.t; ++s) {
      if (s + r.n < r.t && unit(rng) < 0.1) current = r.S * std::sqrt(unit(rng)) * random_direction(d, rng);
      r.theta[s] = current;  // constant over the last N rounds
    }
    return r;
  }
};

/// A label of the preference model: 1 ("A preferred") with probability μ(xᵀθ), eq. (3).
template <class Link>
int draw_label(const Link& link, const Eigen::VectorXd& x, const Eigen::VectorXd& theta, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return u(rng) < link.mean(x.dot(theta)) ? 1 : 0;
}

/// A query built outside the pool from a vector, as `tell` accepts it.
inline dpb::query off_pool_query(const Eigen::VectorXd& x) {
  dpb::query q;
  q.index = dpb::query::off_pool;
  q.x = x;
  return q;
}

/// ‖v‖_M for symmetric positive definite M, by its Cholesky factor (no inverse).
inline double m_norm(const Eigen::MatrixXd& m, const Eigen::VectorXd& v) { return std::sqrt(v.dot(m * v)); }
/// ‖v‖_{M⁻¹} by a Cholesky solve.
inline double inv_norm(const Eigen::LLT<Eigen::MatrixXd>& llt, const Eigen::VectorXd& v) {
  return llt.matrixL().solve(v).norm();
}

/// ln det(M / λ) of a symmetric positive definite M.
inline double log_det_over(const Eigen::MatrixXd& m, double lambda) {
  const Eigen::LLT<Eigen::MatrixXd> llt(m);
  return 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum() - double(m.rows()) * std::log(lambda);
}

/// Ṽ_t = Σ_{a<t} γ^{2a} X_{t−a}X_{t−a}ᵀ + λI: the design matrix with squared weights that the
/// self-normalised bound for a discounted sum needs (proofs/theorem1.md, Lemma A2). Kept here,
/// not in the library, because only the proofs use it.
class squared_weight_design {
 public:
  squared_weight_design(Eigen::Index d, double lambda, double gamma)
      : lambda_(lambda), g2_(gamma * gamma), v_(lambda * Eigen::MatrixXd::Identity(d, d)) {}
  void add(const Eigen::VectorXd& x) {
    v_ *= g2_;
    v_.diagonal().array() += (1.0 - g2_) * lambda_;
    v_.noalias() += x * x.transpose();
  }
  const Eigen::MatrixXd& matrix() const noexcept { return v_; }
  /// ln det(Ṽ_t / λ) from the Cholesky factor.
  double log_det_over_lambda() const { return log_det_over(v_, lambda_); }

 private:
  double lambda_, g2_;
  Eigen::MatrixXd v_;
};

/// Exact (Clopper–Pearson) one-sided bounds on a binomial probability from k successes in n
/// trials, each at confidence 1 − beta (Boost.Math).
struct binomial_bounds {
  double lower;  ///< P(true p < lower) ≤ beta
  double upper;  ///< P(true p > upper) ≤ beta
};
inline binomial_bounds clopper_pearson(std::size_t k, std::size_t n, double beta) {
  using boost::math::binomial_distribution;
  return {binomial_distribution<>::find_lower_bound_on_p(double(n), double(k), beta),
          binomial_distribution<>::find_upper_bound_on_p(double(n), double(k), beta)};
}

/// The q-quantile (0 ≤ q ≤ 1) of v by linear interpolation between order statistics.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) throw std::invalid_argument("quantile of an empty sample");
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - double(lo)) * (v[hi] - v[lo]);
}

inline double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

/// Least-squares slope of log y against log x.
inline double loglog_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += std::log(x[i]), my += std::log(y[i]);
  mx /= double(n), my /= double(n);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = std::log(x[i]) - mx;
    sxy += dx * (std::log(y[i]) - my);
    sxx += dx * dx;
  }
  return sxy / sxx;
}

/// Percentile bootstrap of the log–log slope of the mean over seeds: `values[i][s]` is the
/// measurement at grid point i for seed s; seeds are resampled with replacement (the same seeds
/// at every grid point, as the runs of one seed share nothing but the seed index). Returns the
/// (lo, hi) quantiles of the resampled slopes.
inline std::pair<double, double> bootstrap_slope(const std::vector<double>& x,
                                                 const std::vector<std::vector<double>>& values, double lo_q,
                                                 double hi_q, std::size_t resamples, std::mt19937_64& rng) {
  const std::size_t seeds = values.front().size();
  std::uniform_int_distribution<std::size_t> pick(0, seeds - 1);
  std::vector<double> slopes;
  slopes.reserve(resamples);
  std::vector<std::size_t> idx(seeds);
  for (std::size_t r = 0; r < resamples; ++r) {
    for (auto& i : idx) i = pick(rng);
    std::vector<double> y(x.size(), 0.0);
    for (std::size_t g = 0; g < x.size(); ++g) {
      for (std::size_t i : idx) y[g] += values[g][i];
      y[g] /= double(seeds);
    }
    slopes.push_back(loglog_slope(x, y));
  }
  return {quantile(slopes, lo_q), quantile(slopes, hi_q)};
}

}  // namespace dpb_property
