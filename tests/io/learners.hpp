#pragma once
// The seven learners of the save/load tests, each built the same way from a seed, and a person
// whose answers depend only on the query (so two processes give the same answers).

#include <dpb/baselines/paper_baselines.hpp>
#include <dpb/dpb.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace dpb_test {

/// Φ: 4 × 600 standard normal features from `seed`, paired as the paper's pools are.
inline Eigen::MatrixXd features(std::uint64_t seed) {
  std::mt19937_64 rng{seed};
  Eigen::MatrixXd phi(4, 600);
  for (auto& v : phi.reshaped()) v = dpb::detail::standard_normal(rng);
  return phi;
}

/// Label 1 when Xᵀθ* > 0.1·sin(1000 x₀), a deterministic but not separable rule.
inline std::vector<int> answers(const std::vector<dpb::query>& batch) {
  const Eigen::Vector4d theta_star(0.5, -0.5, 0.5, 0.5);
  std::vector<int> labels;
  for (const auto& q : batch) labels.push_back(q.x.dot(theta_star) > 0.1 * std::sin(1000.0 * q.x(0)) ? 1 : 0);
  return labels;
}

/// The published MCMC settings, shortened so the tests stay quick.
inline dpb::mcmc_schedule short_chain() { return {.samples = 20, .burn_in = 200, .thin = 5}; }

template <class Learner>
Learner make(const Eigen::MatrixXd& phi, std::uint64_t seed);

template <>
inline dpb::discounted_bandit make(const Eigen::MatrixXd& phi, std::uint64_t) {
  // γ = 0.9 ages answers after 88: the model of aged answers is part of the saved state.
  return dpb::discounted_bandit(dpb::pair_pool::halves(phi), dpb::geometric_discount{0.9}, {},
                                {.lambda = 1.0, .delta = 0.1, .S = 1.0, .D = 4.0, .c_mu = 0.05});
}

template <class Learner>
  requires requires { typename Learner::sampler_type; }
Learner make(const Eigen::MatrixXd& phi, std::uint64_t seed) {
  using sampler = typename Learner::sampler_type;
  return Learner(dpb::pair_pool::halves(phi), seed, {}, {}, sampler(short_chain()));
}

}  // namespace dpb_test
