#pragma once
/// \file
/// `dpb::random_walk_metropolis`: Metropolis with a fixed isotropic Gaussian proposal.

#include <dpb/baselines/detail/chain.hpp>
#include <dpb/baselines/detail/random.hpp>
#include <dpb/baselines/mcmc_schedule.hpp>
#include <dpb/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

namespace dpb {

/// Random-walk Metropolis: from w, propose w' = w + s·ε with ε ~ N(0, I) and accept with
/// probability min(1, p(w')/p(w)). One chain per call, started at w = 0, run and thinned as the
/// `mcmc_schedule` says. The published Information and Max Regret baselines used step s = 0.1,
/// M = 100, burn-in 1000, thinning 50, samples not normalised — the defaults here.
/// Models `posterior_sampler`.
class random_walk_metropolis {
 public:
  /// The published settings.
  random_walk_metropolis() : random_walk_metropolis(mcmc_schedule{}) {}
  /// Requires a valid schedule and a finite step > 0.
  explicit random_walk_metropolis(mcmc_schedule schedule, double step = 0.1, bool normalise = false)
      : schedule_(schedule), step_(step), normalise_(normalise) {
    schedule_.validate(who);
    if (!(step > 0.0) || !std::isfinite(step)) detail::fail(who, "step = ", step, " must be finite and > 0");
  }

  /// M samples (d×M) of the density exp(log_density), see the class comment. Throws
  /// dpb::numerical_error when the log density is NaN anywhere the chain looks, or not finite at
  /// the start w = 0.
  template <class F>
  Eigen::MatrixXd sample(F& log_density, Eigen::Index d, std::mt19937_64& rng) {
    Eigen::VectorXd noise(std::max<Eigen::Index>(d, 0));  // run_metropolis_chain rejects d < 1
    auto propose = [&](Eigen::Index, const Eigen::VectorXd& w, Eigen::VectorXd& proposal) {
      detail::fill_standard_normal(noise, rng);
      proposal = w + step_ * noise;
    };
    detail::chain_result chain = detail::run_metropolis_chain(who, log_density, d, schedule_, normalise_, rng,
                                                              propose, [](const Eigen::VectorXd&) {});
    acceptance_ = chain.acceptance_rate;
    return std::move(chain.samples);
  }

  const mcmc_schedule& schedule() const noexcept { return schedule_; }
  double step() const noexcept { return step_; }
  bool normalise() const noexcept { return normalise_; }
  /// The fraction of proposals accepted in the last call to `sample` (0 before the first).
  double acceptance_rate() const noexcept { return acceptance_; }

  /// Its settings (which a loading learner's sampler must share) and the last acceptance rate,
  /// for `dpb::save` / `dpb::load` of the learner that holds it.
  template <class Archive>
  void serialize(Archive& ar) {
    schedule_.serialize(ar);
    ar.check("step", step_);
    ar.check("normalise", normalise_);
    ar.value("acceptance_rate", acceptance_);
  }

 private:
  static constexpr const char* who = "dpb::random_walk_metropolis";
  mcmc_schedule schedule_;
  double step_;
  bool normalise_;
  double acceptance_ = 0.0;
};

}  // namespace dpb
