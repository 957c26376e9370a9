#pragma once
/// \file
/// The baselines of the paper (§6) and the policies they are composed from. Needs only Eigen and
/// Boost.Math, like the core.

#include <dpb/baselines/acquisition_function.hpp>
#include <dpb/baselines/adaptive_metropolis.hpp>
#include <dpb/baselines/batch_rule.hpp>
#include <dpb/baselines/bayesian_learner.hpp>
#include <dpb/baselines/clipped_exponential_likelihood.hpp>
#include <dpb/baselines/greedy_k_dpp.hpp>
#include <dpb/baselines/k_medoids.hpp>
#include <dpb/baselines/logistic_likelihood.hpp>
#include <dpb/baselines/max_regret.hpp>
#include <dpb/baselines/mcmc_schedule.hpp>
#include <dpb/baselines/mutual_information.hpp>
#include <dpb/baselines/paper_baselines.hpp>
#include <dpb/baselines/paper_dpb.hpp>
#include <dpb/baselines/posterior_sampler.hpp>
#include <dpb/baselines/posterior_samples.hpp>
#include <dpb/baselines/preference_likelihood.hpp>
#include <dpb/baselines/random_acquisition.hpp>
#include <dpb/baselines/random_walk_metropolis.hpp>
#include <dpb/baselines/thompson_sampling.hpp>
#include <dpb/baselines/top_b.hpp>
#include <dpb/baselines/trajectory_pool.hpp>
#include <dpb/baselines/volume_removal.hpp>
