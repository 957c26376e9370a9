#pragma once
/// \file
/// `dpb::mcmc_schedule`: how long a Metropolis chain runs and which of its states are kept.

#include <dpb/core/error.hpp>

#include <Eigen/Core>

#include <string_view>

namespace dpb {

/// One chain of `burn_in + samples · thin` steps; the state after step burn_in + k·thin is kept
/// for k = 1, …, samples. The published experiments used M = 100 samples, burn-in 1000 and
/// thinning 50 (6000 steps per posterior update).
struct mcmc_schedule {
  Eigen::Index samples = 100;  ///< M ≥ 1, the number of kept states
  Eigen::Index burn_in = 1000; ///< ≥ 0, steps discarded before the first kept state
  Eigen::Index thin = 50;      ///< ≥ 1, steps between kept states

  /// The longest chain a schedule may ask for (2⁴⁰ steps, days of work), so `steps()` cannot overflow.
  static constexpr Eigen::Index max_steps = Eigen::Index(1) << 40;

  /// The total number of Metropolis steps.
  Eigen::Index steps() const noexcept { return burn_in + samples * thin; }

  /// Checks the three fields against a saved sampler's (for the samplers' `serialize`).
  template <class Archive>
  void serialize(Archive& ar) const {
    ar.check("samples", samples);
    ar.check("burn_in", burn_in);
    ar.check("thin", thin);
  }

  /// Throws dpb::invalid_argument naming `who` when a field is out of range.
  void validate(std::string_view who) const {
    if (samples < 1) detail::fail(who, "schedule.samples = ", samples, " must be >= 1");
    if (burn_in < 0) detail::fail(who, "schedule.burn_in = ", burn_in, " must be >= 0");
    if (thin < 1) detail::fail(who, "schedule.thin = ", thin, " must be >= 1");
    if (samples > (max_steps - burn_in) / thin)
      detail::fail(who, "schedule.burn_in + samples · thin = ", burn_in, " + ", samples, " · ", thin, " must be <= ",
                   max_steps);
  }
};

}  // namespace dpb
