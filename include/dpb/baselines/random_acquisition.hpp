#pragma once
/// \file
/// `dpb::random_acquisition`: the Random baseline's scores.

#include <dpb/baselines/acquisition_function.hpp>
#include <dpb/baselines/detail/random.hpp>
#include <dpb/baselines/posterior_samples.hpp>
#include <dpb/core/concepts.hpp>

#include <Eigen/Core>

#include <random>

namespace dpb {

/// Independent uniform scores in [0, 1) for every pool candidate, ignoring the posterior. With
/// `top_b` the batch is b distinct candidates, uniformly random (the b largest of i.i.d. keys are
/// a uniformly random b-subset; ties have probability ~K²·2⁻⁵³).
/// Models `acquisition_function` for every pool.
///
///     dpb::bayesian_learner<dpb::random_acquisition, dpb::top_b, dpb::adaptive_metropolis,
///                           dpb::clipped_exponential_likelihood>
///         random(dpb::pair_pool::halves(phi), /*seed=*/7);   // = dpb::random_learner
///     std::vector<dpb::query> batch = random.ask(10);       // 10 distinct candidates, uniformly at random
struct random_acquisition {
  template <query_pool Pool>
  scored_candidates score(const Pool& pool, const posterior_samples& /*post*/, Eigen::Index /*b*/,
                          std::mt19937_64& rng) const {
    scored_candidates out;
    out.score.resize(pool.size());
    for (Eigen::Index j = 0; j < out.score.size(); ++j) out.score(j) = detail::uniform01(rng);
    return out;
  }
};

}  // namespace dpb
