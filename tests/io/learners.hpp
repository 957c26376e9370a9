#pragma once
// The seven learners of the save/load tests, each built the same way from a seed, and a person
// whose answers depend only on the query (so two processes give the same answers).

#include <dpb/baselines/paper_baselines.hpp>
#include <dpb/dpb.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <sstream>
#include <stdexcept>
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

/// The saved state of `learner` as text.
template <class Learner>
std::string saved(const Learner& learner) {
  std::ostringstream out;
  dpb::save(learner, out);
  return out.str();
}

/// Loads the state `text` into `learner`.
template <class Learner>
void load_text(Learner& learner, const std::string& text) {
  std::istringstream in(text);
  dpb::load(learner, in);
}

/// Everything of a state before its checksum line.
inline std::string body_of(const std::string& text) { return text.substr(0, text.rfind("checksum ")); }

/// `body` closed with its correct checksum and end lines.
inline std::string signed_state(const std::string& body) {
  return body + "checksum " + dpb::detail::hex_u64(dpb::detail::fnv1a64(body)) + "\nend\n";
}

/// `text` with its checksum line recomputed, so a change in the body is read, not refused.
inline std::string resigned(const std::string& text) { return signed_state(body_of(text)); }

/// `text` with the value of field `key` (the whole rest of its line) replaced, re-signed.
inline std::string with_field(const std::string& text, const std::string& key, const std::string& value) {
  const auto at = text.find("\n" + key + " ");
  if (at == std::string::npos) throw std::logic_error("with_field: the state has no field " + key);
  const auto begin = at + key.size() + 2, end = text.find('\n', begin);
  return resigned(text.substr(0, begin) + value + text.substr(end));
}

}  // namespace dpb_test
