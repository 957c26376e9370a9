// Regression tests of the defects a reliability review found (D1–D9, D11 of issue 12): each input
// below was accepted, crashed, allocated without bound or left a learner changed before.

#include "learners.hpp"

#include <dpb/io/learner_state.hpp>

#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace {

using dpb_test::answers;
using dpb_test::make;
using dpb_test::body_of;
using dpb_test::load_text;
using dpb_test::saved;
using dpb_test::signed_state;
using dpb_test::with_field;

long peak_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

dpb::discounted_bandit told_bandit(int batches) {
  auto bandit = make<dpb::discounted_bandit>(dpb_test::features(1), 0);
  for (int t = 0; t < batches; ++t) {
    const auto batch = bandit.ask(5);
    bandit.tell(batch, answers(batch));
  }
  return bandit;
}

/// A logistic link whose mean throws once armed: a `tell` that fails inside eq. (5).
struct failing_link : dpb::logistic_link {
  static inline bool armed = false;
  static double mean(double x) {
    if (armed) throw dpb::numerical_error("failing_link: armed");
    return dpb::logistic_link::mean(x);
  }
};

/// A random-walk sampler that throws, once told to, after its chain has advanced the generator.
struct failing_sampler : dpb::random_walk_metropolis {
  failing_sampler() : dpb::random_walk_metropolis(dpb_test::short_chain()) {}
  bool fail = false;
  template <class F>
  Eigen::MatrixXd sample(F& f, Eigen::Index d, std::mt19937_64& rng) {
    Eigen::MatrixXd w = dpb::random_walk_metropolis::sample(f, d, rng);  // advances the generator
    if (fail) throw dpb::numerical_error("failing_sampler");
    return w;
  }
};

/// The top-b rule, except that once armed it draws from the generator and then throws.
struct failing_batch_rule : dpb::top_b {
  static inline bool armed = false;
  std::vector<Eigen::Index> select(const Eigen::MatrixXd& x, const Eigen::VectorXd& score, Eigen::Index b,
                                   std::mt19937_64& rng) const {
    if (armed) {
      (void)rng();
      throw dpb::numerical_error("failing_batch_rule: armed");
    }
    return dpb::top_b::select(x, score, b, rng);
  }
};

}  // namespace

TEST_CASE("an ask that fails after drawing leaves the baseline's generator and resampled pool as they were",
          "[baselines][errors][reliability]") {
  using learner_type = dpb::bayesian_learner<dpb::random_acquisition, failing_batch_rule, dpb::random_walk_metropolis,
                                             dpb::logistic_likelihood, dpb::resampled_pool>;
  learner_type learner(dpb::resampled_pool(dpb_test::features(1), 50, 9), 4, {}, {},
                       dpb::random_walk_metropolis(dpb_test::short_chain()));
  const auto first = learner.ask(5);
  learner.tell(first, answers(first));
  const std::string before = saved(learner);
  failing_batch_rule::armed = true;
  CHECK_THROWS_AS(learner.ask(5), dpb::numerical_error);
  failing_batch_rule::armed = false;
  CHECK(saved(learner) == before);
  learner_type twin = learner;
  CHECK(learner.ask(5)[0].index == twin.ask(5)[0].index);
}

TEST_CASE("D1: a state claiming a huge length is refused before anything is allocated", "[io][errors][reliability]") {
  const std::string state = saved(make<dpb::greedy_learner>(dpb_test::features(1), 1));
  auto target = make<dpb::greedy_learner>(dpb_test::features(1), 2);
  const long before = peak_kib();
  for (const char* n : {"1000000000000", "1000000000"}) {
    CHECK_THROWS_AS(load_text(target, with_field(state, "generator", n)), dpb::format_error);
    CHECK_THROWS_AS(load_text(target, with_field(state, "theta", std::string(n) + " 0x0p+0")), dpb::format_error);
    CHECK_THROWS_AS(load_text(target, with_field(state, "samples", std::string(n) + " " + n)), dpb::format_error);
  }
  CHECK(peak_kib() - before < 64 * 1024);  // 10⁹ doubles would be 7.6 GiB
}

TEST_CASE("D2/D3: values a learner cannot hold are refused and the learner is unchanged", "[io][errors][reliability]") {
  const std::string state = saved(told_bandit(30));
  auto target = told_bandit(2);
  const std::string before = saved(target);
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"theta", "4 nan nan nan nan"},
                                                        {"multiplier", "nan"},
                                                        {"multiplier", "-0x1p-3"},
                                                        {"round", "-1"},
                                                        {"round", "18446744073709551615x"},
                                                        {"design", "4 4 nan 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"},
                                                        {"aged_scale", "-0x1p+0"},
                                                        {"exact_answers", "0x1p+0"}}) {
    INFO(key << " = " << value);
    CHECK_THROWS_AS(load_text(target, with_field(state, key, value)), dpb::format_error);
    CHECK(saved(target) == before);
  }
  // Labels 3 and 0.5 under a valid checksum.
  for (const char* label : {"0x1.8p+1", "0x1p-1"}) {
    std::string s = state;
    const auto at = s.find(' ', s.find(' ', s.find("\nanswers.labels ") + 1) + 1) + 1;
    s.replace(at, s.find_first_of(" \n", at) - at, label);
    CHECK_THROWS_AS(load_text(target, signed_state(body_of(s))), dpb::format_error);
    CHECK(saved(target) == before);
  }
  CHECK(target.round() == 10);
}

TEST_CASE("D4: a query far beyond the pool's scale is refused and cannot poison V_t", "[core][errors][reliability]") {
  auto bandit = told_bandit(3);
  const std::string before = saved(bandit);
  auto batch = bandit.ask(2);
  for (double entry : {3e8, 1e200}) {
    batch[1].x = Eigen::Vector4d::Constant(entry);
    CHECK_THROWS_WITH(bandit.tell(batch, std::vector<int>{1, 0}), Catch::Contains("queries[1].x has norm"));
    CHECK(saved(bandit) == before);
  }
  auto greedy = make<dpb::greedy_learner>(dpb_test::features(1), 3);
  const std::string greedy_before = saved(greedy);
  CHECK_THROWS_AS(greedy.tell(batch, std::vector<int>{1, 0}), dpb::invalid_argument);
  CHECK(saved(greedy) == greedy_before);
  // After the refusals both learners go on as if nothing had happened.
  const auto next = bandit.ask(5);
  CHECK_NOTHROW(bandit.tell(next, answers(next)));
  const auto first = greedy.ask(5);
  CHECK_NOTHROW(greedy.tell(first, answers(first)));
}

TEST_CASE("D5: a tell that fails inside eq. (5) leaves the bandit exactly as it was", "[core][errors][reliability]") {
  dpb::preference_bandit<failing_link> bandit(dpb::pair_pool::halves(dpb_test::features(1)),
                                              dpb::geometric_discount{0.9}, {}, {.D = 4.0, .c_mu = 0.05});
  for (int t = 0; t < 30; ++t) {  // past the 88 exact answers, so the aged model is in play
    const auto batch = bandit.ask(4);
    bandit.tell(batch, answers(batch));
  }
  const std::string before = saved(bandit);
  const auto batch = bandit.ask(4);
  failing_link::armed = true;
  CHECK_THROWS_AS(bandit.tell(batch, answers(batch)), dpb::numerical_error);
  failing_link::armed = false;
  CHECK(saved(bandit) == before);
  CHECK(bandit.round() == 120);
  // It continues as an identical learner that never saw the failed call.
  dpb::preference_bandit<failing_link> twin(dpb::pair_pool::halves(dpb_test::features(1)),
                                            dpb::geometric_discount{0.9}, {}, {.D = 4.0, .c_mu = 0.05});
  load_text(twin, before);
  for (int t = 0; t < 3; ++t) {
    const auto a = bandit.ask(4), b = twin.ask(4);
    bandit.tell(a, answers(a));
    twin.tell(b, answers(b));
    CHECK(bandit.theta_hat() == twin.theta_hat());
  }
}

TEST_CASE("D5: a baseline whose sampler fails keeps its answers and its generator", "[baselines][errors][reliability]") {
  dpb::bayesian_learner<dpb::mutual_information, dpb::top_b, failing_sampler> learner(
      dpb::pair_pool::halves(dpb_test::features(1)), 5);
  for (int t = 0; t < 3; ++t) {
    const auto batch = learner.ask(5);
    learner.tell(batch, answers(batch));
  }
  const auto batch = learner.ask(5);
  auto twin = learner;
  const_cast<failing_sampler&>(learner.sampler()).fail = true;
  CHECK_THROWS_AS(learner.tell(batch, answers(batch)), dpb::numerical_error);
  const_cast<failing_sampler&>(learner.sampler()).fail = false;
  CHECK(learner.round() == twin.round());
  learner.tell(batch, answers(batch));
  twin.tell(batch, answers(batch));
  CHECK(learner.theta_hat() == twin.theta_hat());  // the same generator state, the same draws
  CHECK(learner.ask(5)[0].index == twin.ask(5)[0].index);
}

TEST_CASE("D6/D7: options outside the range where the arithmetic is finite are refused", "[core][errors][reliability]") {
  const auto pool = dpb::pair_pool::halves(dpb_test::features(1));
  auto make_with = [&](dpb::bandit_options o) { return dpb::discounted_bandit(pool, {}, {}, o); };
  CHECK_THROWS_WITH(make_with({.c_mu = 100.0}), Catch::Contains("c_mu = 100") && Catch::Contains("largest slope"));
  CHECK_NOTHROW(make_with({.c_mu = 0.25}));
  CHECK_THROWS_WITH(make_with({.lambda = 1e-310}), Catch::Contains("lambda = 9.99") && Catch::Contains("subnormal"));
  CHECK_THROWS_WITH(make_with({.delta = 5e-324}), Catch::Contains("delta = 4.9406564584124654e-324"));
  struct infinite_radius {
    double alpha(const dpb::radius_inputs&) const { return std::numeric_limits<double>::infinity(); }
  };
  CHECK_THROWS_WITH((dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, infinite_radius>(pool)),
                    Catch::Contains("the radius at round 1 is inf"));
  // A radius that turns non-finite later is named as the cause in ask, not the pool.
  struct late_radius {
    double alpha(const dpb::radius_inputs& in) const {
      return in.t > 3 && in.t < 1000 ? std::numeric_limits<double>::infinity() : 1.0;
    }
  };
  dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, late_radius> bandit(pool);
  const auto batch = bandit.ask(5);
  bandit.tell(batch, answers(batch));
  CHECK_THROWS_WITH(bandit.ask(5), Catch::Contains("alpha_t = inf"));
}

TEST_CASE("D8: an MCMC schedule whose step count overflows is refused", "[baselines][errors][reliability]") {
  CHECK_THROWS_WITH(dpb::random_walk_metropolis(dpb::mcmc_schedule{.samples = Eigen::Index(1) << 62, .thin = 4}),
                    Catch::Contains("must be <="));
  CHECK_THROWS_AS(dpb::adaptive_metropolis(dpb::mcmc_schedule{.samples = 1, .burn_in = Eigen::Index(1) << 62}),
                  dpb::invalid_argument);
  CHECK_NOTHROW(dpb::random_walk_metropolis(dpb::mcmc_schedule{.samples = 1 << 20, .thin = 1 << 19}));
}

TEST_CASE("D9: a corrupt pair index of a resampled pool is a format error", "[core][errors][reliability]") {
  dpb::resampled_pool pool(dpb_test::features(1), 20, 3);
  std::ostringstream out;
  pool.save_state(out);
  std::string text = out.str();
  const auto pairs = text.rfind('\n', text.size() - 2) + 1;  // the last line: the count, then the pairs
  text.replace(text.find(' ', pairs) + 1, text.find(' ', text.find(' ', pairs) + 1) - text.find(' ', pairs) - 1,
               "600");  // trajectory 600 of 600
  std::istringstream in(text);
  CHECK_THROWS_AS(pool.load_state(in), dpb::format_error);
}

TEST_CASE("D11: variations of the checksum, end and version lines are refused", "[io][errors][reliability]") {
  const std::string state = saved(told_bandit(1));
  auto target = told_bandit(1);
  const std::string body = body_of(state);
  const std::string sum = dpb::detail::hex_u64(dpb::detail::fnv1a64(body));
  std::string upper = sum;
  for (char& c : upper) c = char(std::toupper(c));
  CHECK_THROWS_AS(load_text(target, body + "checksum " + upper + "\nend\n"), dpb::format_error);
  CHECK_THROWS_AS(load_text(target, body + "checksum " + sum + "\n\nend\n"), dpb::format_error);
  CHECK_THROWS_AS(load_text(target, body + "checksum " + sum + "\nxyz\nend\n"), dpb::format_error);
  const std::string tail = body.substr(std::string("dpb-state 3").size());
  CHECK_THROWS_WITH(load_text(target, signed_state("dpb-state 03" + tail)), Catch::Contains("version 03"));
  CHECK_THROWS_WITH(load_text(target, signed_state("dpb-state 3.0" + tail)), Catch::Contains("version 3.0"));
  CHECK_NOTHROW(load_text(target, state));
}
