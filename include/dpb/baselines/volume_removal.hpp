#pragma once
/// \file
/// `dpb::volume_removal`: the batch-active-learning objective of the Greedy, Medoid and DPP baselines.

#include <dpb/baselines/acquisition_function.hpp>
#include <dpb/baselines/detail/blocked_margins.hpp>
#include <dpb/baselines/detail/volume_kernel.hpp>
#include <dpb/baselines/posterior_samples.hpp>
#include <dpb/core/concepts.hpp>

#include <Eigen/Core>

#include <random>

namespace dpb {

/// The volume a query is expected to remove from the posterior, estimated from samples w_m:
///   vr(ψ) = min( Σ_m (1 − e^{−max(z_m, 0)}), Σ_m (1 − e^{−max(−z_m, 0)}) ),  z_m = ψᵀw_m,
/// largest for a query on which the samples disagree evenly and strongly. Scores every pool
/// candidate (one exp per margin); vr ≥ 0 (a rounding residue below 0 is reported as 0, a
/// candidate with a NaN margin scores NaN). Models `acquisition_function` for every pool.
///
///     dpb::bayesian_learner<dpb::volume_removal, dpb::top_b, dpb::adaptive_metropolis,
///                           dpb::clipped_exponential_likelihood>
///         greedy(dpb::pair_pool::halves(phi), /*seed=*/7);   // = dpb::greedy_learner
///     greedy.tell(batch, labels);
///     dpb::scored_candidates vr = dpb::volume_removal{}.score(greedy.pool(), greedy.posterior(), 10, rng);
struct volume_removal {
  template <query_pool Pool>
  scored_candidates score(const Pool& pool, const posterior_samples& post, Eigen::Index /*b*/,
                          std::mt19937_64& /*rng*/) const {
    const Eigen::MatrixXd& x = pool.candidates();
    detail::check_posterior("dpb::volume_removal::score", post, x.rows());
    scored_candidates out;
    out.score.resize(x.cols());
    // With g = 1 − e^{−|z|} ≥ 0 on the side of z's sign, the two sums are (Σg ± Σ g·sign z)/2,
    // so their minimum is (Σg − |Σ g·sign z|)/2: one exp per margin and no branch. The kernel
    // forms the margins and both sums per candidate in registers (detail/volume_kernel.hpp).
    detail::volume_scores(x.rows(), post.w.cols(), post.w.data(), x.data(), x.cols(), out.score.data());
    return out;
  }
};

}  // namespace dpb
