#pragma once
/// \file
/// `dpb::thompson_sampling`: DPB's exploitation term scored under one posterior sample.

#include <dpb/baselines/acquisition_function.hpp>
#include <dpb/baselines/detail/blocked_margins.hpp>
#include <dpb/baselines/detail/random.hpp>
#include <dpb/baselines/posterior_samples.hpp>
#include <dpb/core/concepts.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace dpb {

/// Posterior sampling: draws one of the M samples, w̃, uniformly and scores each pool candidate by
/// |ψᵀw̃| — the pairs whose reward difference is largest under a plausible w. This is the
/// Thompson-sampling counterpart of DPB's exploitation term |Xᵀθ̂| of eq. (4): exploration comes
/// from the randomness of w̃ instead of a confidence width. Not one of the paper's baselines.
/// Models `acquisition_function` for every pool.
///
///     // with DPB's memory γ = 0.99, to compare against DPB on a drifting θ*
///     dpb::bayesian_learner<dpb::thompson_sampling, dpb::top_b, dpb::random_walk_metropolis,
///                           dpb::logistic_likelihood, dpb::pair_pool, dpb::geometric_discount>
///         thompson(dpb::pair_pool::halves(phi), /*seed=*/7, {}, {}, {}, {}, dpb::geometric_discount{0.99});
struct thompson_sampling {
  template <query_pool Pool>
  scored_candidates score(const Pool& pool, const posterior_samples& post, Eigen::Index /*b*/,
                          std::mt19937_64& rng) const {
    const Eigen::MatrixXd& x = pool.candidates();
    detail::check_posterior("dpb::thompson_sampling::score", post, x.rows());
    const auto m = static_cast<Eigen::Index>(detail::uniform_index(rng, static_cast<std::uint64_t>(post.w.cols())));
    scored_candidates out;
    out.score.noalias() = (x.transpose() * post.w.col(m)).cwiseAbs();
    return out;
  }
};

}  // namespace dpb
