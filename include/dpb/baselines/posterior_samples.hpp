#pragma once
/// \file
/// `dpb::posterior_samples`: what a baseline knows about w when it chooses a batch.

#include <Eigen/Core>

namespace dpb {

/// M samples of w from the posterior (d×M, one per column) and the unnormalised log posterior
/// density of each (after any normalisation the sampler applied), so an acquisition can weigh a
/// sample by p(w_m) (Max Regret does).
///
///     const dpb::posterior_samples& post = learner.posterior();   // empty before the first answer
///     Eigen::VectorXd mean_w = post.w.rowwise().mean();            // the mean of the M samples
///     Eigen::Index m;
///     post.log_density.maxCoeff(&m);                               // w_m: the most probable sample
struct posterior_samples {
  Eigen::MatrixXd w;            ///< d×M
  Eigen::VectorXd log_density;  ///< M, log p(w_m | answers) + const
};

}  // namespace dpb
