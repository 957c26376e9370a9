#pragma once
/// \file
/// `dpb::adaptive_metropolis`: Metropolis whose Gaussian proposal learns the chain's covariance
/// (Haario, Saksman, Tamminen 2001).

#include <dpb/baselines/detail/chain.hpp>
#include <dpb/baselines/detail/random.hpp>
#include <dpb/baselines/mcmc_schedule.hpp>
#include <dpb/core/error.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <random>
#include <utility>

namespace dpb {

/// Adaptive Metropolis: from w, propose w' ~ N(w, C) and accept with probability
/// min(1, p(w')/p(w)). For the first `delay` steps C = initial_variance · I; from then on, every
/// `interval` steps, C = s_d (Σ̂ + εI) with Σ̂ the sample covariance of every state of the chain
/// so far (the start included), s_d = 2.38²/d and ε = 1e-10 (Haario et al.'s regulariser). One
/// chain per call, started at w = 0, run and thinned as the `mcmc_schedule` says; with
/// `normalise` the kept samples are scaled to unit norm (a sample exactly 0 stays 0).
///
/// The published Greedy, Medoid, DPP and Random baselines used it with initial covariance I/10000,
/// M = 100, burn-in 1000, thinning 50 and normalised samples; delay 1000 and interval 200 are the
/// defaults of the PyMC 2 sampler they called. Those are the defaults here. With a proposal of
/// standard deviation 0.01 the first 1000 steps stay within ~0.3 of the origin; the adaptation
/// then mixes the chain within ~100 steps, so the first kept samples of a published chain are
/// slightly too short (their direction, all that normalisation keeps, is already right); see
/// docs/baselines.md.
/// Models `posterior_sampler`.
class adaptive_metropolis {
 public:
  /// The published settings.
  adaptive_metropolis() : adaptive_metropolis(mcmc_schedule{}) {}
  /// Requires a valid schedule, a finite initial_variance > 0, delay ≥ 0 and interval ≥ 1.
  explicit adaptive_metropolis(mcmc_schedule schedule, double initial_variance = 1e-4,
                               Eigen::Index delay = 1000, Eigen::Index interval = 200, bool normalise = true)
      : schedule_(schedule), initial_variance_(initial_variance), delay_(delay), interval_(interval),
        normalise_(normalise) {
    schedule_.validate(who);
    if (!(initial_variance > 0.0) || !std::isfinite(initial_variance))
      detail::fail(who, "initial_variance = ", initial_variance, " must be finite and > 0");
    if (delay < 0) detail::fail(who, "delay = ", delay, " must be >= 0");
    if (interval < 1) detail::fail(who, "interval = ", interval, " must be >= 1");
  }

  /// M samples (d×M) of the density exp(log_density), see the class comment. Throws
  /// dpb::numerical_error when the log density is NaN anywhere the chain looks, or not finite at
  /// the start w = 0. A covariance update whose factorisation fails keeps the previous proposal.
  template <class F>
  Eigen::MatrixXd sample(F& log_density, Eigen::Index d, std::mt19937_64& rng) {
    if (d < 1) detail::fail(who, "d = ", d, " must be >= 1");
    // Proposal factor C = LLᵀ and the running mean / scatter of the chain (Welford), which
    // starts with its first state w = 0.
    Eigen::VectorXd noise(d), mean = Eigen::VectorXd::Zero(d), delta(d);
    Eigen::MatrixXd factor = std::sqrt(initial_variance_) * Eigen::MatrixXd::Identity(d, d);
    Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(d, d);
    Eigen::Index count = 1;
    const double scale = 2.38 * 2.38 / static_cast<double>(d);
    Eigen::LLT<Eigen::MatrixXd> llt(d);

    auto propose = [&](Eigen::Index t, const Eigen::VectorXd& w, Eigen::VectorXd& proposal) {
      if (t - 1 >= delay_ && (t - 1 - delay_) % interval_ == 0 && count > 1) {
        Eigen::MatrixXd c = scatter / static_cast<double>(count - 1);
        c.diagonal().array() += epsilon;
        c *= scale;
        llt.compute(c);
        if (llt.info() == Eigen::Success && llt.matrixL().toDenseMatrix().allFinite())
          factor = llt.matrixL().toDenseMatrix();
      }
      detail::fill_standard_normal(noise, rng);
      proposal.noalias() = factor.triangularView<Eigen::Lower>() * noise;
      proposal += w;
    };
    auto visit = [&](const Eigen::VectorXd& w) {
      ++count;
      delta = w - mean;
      mean += delta / static_cast<double>(count);
      scatter.noalias() += delta * (w - mean).transpose();
    };
    detail::chain_result chain =
        detail::run_metropolis_chain(who, log_density, d, schedule_, normalise_, rng, propose, visit);
    acceptance_ = chain.acceptance_rate;
    return std::move(chain.samples);
  }

  const mcmc_schedule& schedule() const noexcept { return schedule_; }
  double initial_variance() const noexcept { return initial_variance_; }
  Eigen::Index delay() const noexcept { return delay_; }
  Eigen::Index interval() const noexcept { return interval_; }
  bool normalise() const noexcept { return normalise_; }
  /// The fraction of proposals accepted in the last call to `sample` (0 before the first).
  double acceptance_rate() const noexcept { return acceptance_; }

  /// Its settings (which a loading learner's sampler must share) and the last acceptance rate,
  /// for `dpb::save` / `dpb::load` of the learner that holds it.
  template <class Archive>
  void serialize(Archive& ar) {
    schedule_.serialize(ar);
    ar.check("initial_variance", initial_variance_);
    ar.check("delay", delay_);
    ar.check("interval", interval_);
    ar.check("normalise", normalise_);
    ar.value("acceptance_rate", acceptance_);
  }

  /// Haario et al.'s ε, added to the diagonal of Σ̂ so C stays positive definite.
  static constexpr double epsilon = 1e-10;

 private:
  static constexpr const char* who = "dpb::adaptive_metropolis";
  mcmc_schedule schedule_;
  double initial_variance_;
  Eigen::Index delay_;
  Eigen::Index interval_;
  bool normalise_;
  double acceptance_ = 0.0;
};

}  // namespace dpb
