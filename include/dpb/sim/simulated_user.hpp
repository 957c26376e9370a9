#pragma once
/// \file
/// `dpb::sim::simulated_user`: a person who answers by the preference model of eq. (3).

#include <dpb/core/concepts.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/logistic_link.hpp>
#include <dpb/sim/random.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace dpb::sim {

/// Answers A (label 1) with probability μ(Xᵀθ*_t), eq. (3), else B (label 0), drawing from its
/// own std::mt19937_64 seeded with `seed`, so a seed reproduces every answer. Models `user_model`.
template <link_function Link = logistic_link>
class simulated_user {
 public:
  explicit simulated_user(std::uint64_t seed, Link link = {}) : rng_(seed), link_(link) {}

  /// Requires x and theta of equal size.
  int answer(const Eigen::VectorXd& x, const Eigen::VectorXd& theta) {
    if (x.size() != theta.size())
      dpb::detail::fail("dpb::sim::simulated_user::answer", "x has size ", x.size(), " but theta has ", theta.size());
    return uniform01(rng_) < link_.mean(x.dot(theta)) ? 1 : 0;
  }

  const Link& link() const noexcept { return link_; }

 private:
  std::mt19937_64 rng_;
  Link link_;
};

}  // namespace dpb::sim
