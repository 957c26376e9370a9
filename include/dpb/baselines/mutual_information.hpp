#pragma once
/// \file
/// `dpb::mutual_information`: the information-gain objective of the Information baseline.

#include <dpb/baselines/acquisition_function.hpp>
#include <dpb/baselines/detail/blocked_margins.hpp>
#include <dpb/baselines/detail/information_kernel.hpp>
#include <dpb/baselines/posterior_samples.hpp>
#include <dpb/core/concepts.hpp>

#include <Eigen/Core>

#include <random>

namespace dpb {

/// The mutual information (bits) between the answer to ψ and w, estimated from M samples with the
/// logistic answer model p_{A,m} = σ(ψᵀw_m), p_{B,m} = 1 − p_{A,m}:
///   I(ψ) = (1/M) Σ_m Σ_{a∈{A,B}} p_{a,m} log₂( M p_{a,m} / Σ_{m'} p_{a,m'} )
///        = log₂ M + (1/M) Σ_{m,a} p_{a,m} log₂ p_{a,m} − (1/M) Σ_a S_a log₂ S_a,  S_a = Σ_m p_{a,m},
/// i.e. H(answer) − H(answer | w) under the empirical posterior. Each margin costs one exp and one
/// division, each candidate one log (per 512 samples). In [0, 1]; a value below 0 by rounding is
/// reported as 0, a candidate with a NaN margin scores NaN.
/// Models `acquisition_function` for every pool.
///
///     dpb::bayesian_learner<dpb::mutual_information> information(dpb::pair_pool::halves(phi), /*seed=*/7);
///     information.tell(batch, labels);                         // a first answered batch
///     std::vector<dpb::query> next = information.ask(10);      // the top 10 by I(ψ)
struct mutual_information {
  template <query_pool Pool>
  scored_candidates score(const Pool& pool, const posterior_samples& post, Eigen::Index /*b*/,
                          std::mt19937_64& /*rng*/) const {
    const Eigen::MatrixXd& x = pool.candidates();
    detail::check_posterior("dpb::mutual_information::score", post, x.rows());
    scored_candidates out;
    out.score.resize(x.cols());
    // With e = e^{−|z|}: the likelier answer has p = 1/(1+e), the other q = e/(1+e), and
    // p log p + q log q = −log(1+e) − |z| q. So Σ_{m,a} p log p = −Σ_m log(1+e_m) − Σ_m |z_m| q_m,
    // and S_A = Σ_m p_{A,m} = M/2 + Σ_m sign(z_m)(1/2 − q_m): one exp and one division per margin,
    // one log per candidate (Σ log(1+e) = log Π(1+e), in chunks of 512 factors). The kernel forms
    // the margins and the three sums per candidate in registers (detail/information_kernel.hpp).
    detail::information_scores(x.rows(), post.w.cols(), post.w.data(), x.data(), x.cols(), out.score.data());
    return out;
  }
};

}  // namespace dpb
