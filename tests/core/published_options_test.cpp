// The two behaviours of the published experiment code that preference_bandit offers as options:
// a random first batch (bandit_options::first_batch_seed) and θ̂ rescaled to unit norm
// (bandit_options::normalise_theta).

#include <dpb/baselines/paper_dpb.hpp>
#include <dpb/dpb.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

Eigen::MatrixXd features(std::uint64_t seed, Eigen::Index n = 400) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd phi(4, n);
  for (auto& x : phi.reshaped()) x = 0.4 * normal(rng);
  return phi;
}

std::vector<int> labels(const std::vector<dpb::query>& qs, std::mt19937_64& rng) {
  const Eigen::Vector4d theta = Eigen::Vector4d(0.6, -0.5, 0.4, 0.3).normalized();
  std::uniform_real_distribution<double> coin;
  std::vector<int> out;
  for (const auto& q : qs) out.push_back(coin(rng) < dpb::logistic_link::mean(q.x.dot(theta)) ? 1 : 0);
  return out;
}

dpb::paper_dpb learner(const dpb::pair_pool& pool, std::optional<std::uint64_t> first_batch_seed, bool normalise,
                       double S = 1.0) {
  dpb::paper_dpb_settings s;
  s.S = S;
  s.first_batch_seed = first_batch_seed;
  s.normalise_theta = normalise;
  return dpb::make_paper_dpb(pool, s);
}

std::string saved(const dpb::paper_dpb& l) {
  std::ostringstream out;
  dpb::save(l, out);
  return out.str();
}

}  // namespace

TEST_CASE("bandit options: the first batch is b distinct random candidates from the seed", "[core][bandit][published]") {
  const dpb::pair_pool pool = dpb::pair_pool::halves(features(1));
  auto l = learner(pool, 42, false);
  const auto first = l.ask(10);
  REQUIRE(first.size() == 10);
  // The same draw as the baselines' first batch: random_subset over K from std::mt19937_64(seed).
  std::mt19937_64 rng(42);
  const std::vector<Eigen::Index> expected = dpb::detail::random_subset(pool.size(), 10, rng);
  std::set<Eigen::Index> distinct;
  for (std::size_t i = 0; i < first.size(); ++i) {
    CHECK(first[i].index == expected[i]);
    CHECK(first[i].score == 0.0);
    CHECK(first[i].x == pool.candidates().col(first[i].index));
    CHECK(first[i].pair == pool.pair(first[i].index));
    distinct.insert(first[i].index);
  }
  CHECK(distinct.size() == 10);
  // Asking again before any answer gives the same batch; another seed another one; eq. (4) ranks
  // every batch after the first answers (its scores are positive).
  const auto again = l.ask(10);
  for (std::size_t i = 0; i < again.size(); ++i) CHECK(again[i].index == first[i].index);
  auto other = learner(pool, 43, false);
  std::vector<Eigen::Index> a, b;
  for (const auto& q : first) a.push_back(q.index);
  for (const auto& q : other.ask(10)) b.push_back(q.index);
  CHECK(a != b);
  // Without the option the first batch is eq. (4) at θ̂ = 0: the largest ‖X‖_{V⁻¹}, all scores > 0.
  auto plain = learner(pool, std::nullopt, false);
  for (const auto& q : plain.ask(10)) CHECK(q.score > 0.0);
  std::mt19937_64 answers(5);
  l.tell(first, labels(first, answers));
  for (const auto& q : l.ask(10)) CHECK(q.score > 0.0);
}

TEST_CASE("bandit options: normalise_theta gives the unit vector of eq. (5)'s solution and ranks with it",
          "[core][bandit][published]") {
  const dpb::pair_pool pool = dpb::pair_pool::halves(features(2));
  // S = 3, so that θ̂ is not held on the unit sphere by the constraint of eq. (5).
  auto unit = learner(pool, std::nullopt, true, 3.0);
  auto plain = learner(pool, std::nullopt, false, 3.0);
  CHECK(unit.theta_hat().norm() == 0.0);  // nothing to rescale before the first answer
  std::mt19937_64 rng(9);
  for (int batch = 0; batch < 8; ++batch) {
    // The same queries and labels for both, so that their solves of eq. (5) agree.
    const auto qs = plain.ask(10);
    const auto ls = labels(qs, rng);
    plain.tell(qs, ls);
    unit.tell(qs, ls);
    INFO("batch " << batch);
    CHECK(unit.theta_hat().norm() == Approx(1.0).epsilon(1e-15));
    CHECK((unit.theta_hat() - plain.theta_hat().normalized()).norm() < 1e-9);
    CHECK(std::abs(plain.theta_hat().norm() - 1.0) > 1e-3);  // so the rescaling changes θ̂
  }
  // eq. (4) ranks with the unit vector: exploit = |Xᵀθ̂| with ‖θ̂‖ = 1.
  for (const auto& q : unit.ask(10)) {
    CHECK(q.exploit == Approx(std::abs(q.x.dot(unit.theta_hat()))).epsilon(1e-14));
    CHECK(q.score == q.exploit + q.explore);
  }
  // The two learners rank differently: the exploit term weighs 1/‖θ̂‖ more.
  std::vector<Eigen::Index> a, b;
  for (const auto& q : unit.ask(20)) a.push_back(q.index);
  for (const auto& q : plain.ask(20)) b.push_back(q.index);
  CHECK(a != b);
}

TEST_CASE("bandit options: saved only when set, checked on load, continued bit-identically",
          "[core][bandit][published][io]") {
  const dpb::pair_pool pool = dpb::pair_pool::halves(features(3));
  std::mt19937_64 rng(4);
  auto official = learner(pool, 7, true);
  for (int k = 0; k < 3; ++k) {
    const auto qs = official.ask(5);
    official.tell(qs, labels(qs, rng));
  }
  const std::string state = saved(official);
  CHECK(state.find("\nfirst_batch_seed 7\n") != std::string::npos);
  CHECK(state.find("\nnormalise_theta 1\n") != std::string::npos);
  // A learner without the options writes neither field: its state is what it was before they existed.
  const std::string plain_state = saved(learner(pool, std::nullopt, false));
  CHECK(plain_state.find("first_batch_seed") == std::string::npos);
  CHECK(plain_state.find("normalise_theta") == std::string::npos);

  auto copy = learner(pool, 7, true);
  std::istringstream in(state);
  dpb::load(copy, in);
  CHECK(copy.theta_hat() == official.theta_hat());
  for (int k = 0; k < 3; ++k) {
    const auto a = official.ask(5), b = copy.ask(5);
    for (std::size_t i = 0; i < a.size(); ++i) REQUIRE(a[i].index == b[i].index);
    const auto ls = labels(a, rng);
    official.tell(a, ls);
    copy.tell(b, ls);
    REQUIRE(copy.theta_hat() == official.theta_hat());
  }

  // A state of other options is refused by name, and the learner is unchanged.
  auto plain = learner(pool, std::nullopt, false);
  std::istringstream other(state);
  CHECK_THROWS_AS(dpb::load(plain, other), dpb::invalid_argument);
  std::istringstream other2(state);
  CHECK_THROWS_WITH(dpb::load(plain, other2),
                    Catch::Matchers::Contains("the state has first_batch_seed = 7 but this learner has first_batch_seed = unset"));
  CHECK(saved(plain) == plain_state);
  auto seeded = learner(pool, 7, false);
  std::istringstream other3(state);
  CHECK_THROWS_WITH(dpb::load(seeded, other3),
                    Catch::Matchers::Contains("normalise_theta = 1 but this learner has normalise_theta = unset"));
  auto unseeded = learner(pool, std::nullopt, true);
  std::istringstream other4(plain_state);
  CHECK_THROWS_WITH(dpb::load(unseeded, other4),
                    Catch::Matchers::Contains("normalise_theta = unset but this learner has normalise_theta = 1"));
}

TEST_CASE("bandit options: a tell that throws leaves the unit estimate as it was", "[core][bandit][published][errors]") {
  const dpb::pair_pool pool = dpb::pair_pool::halves(features(5));
  auto l = learner(pool, 1, true);
  std::mt19937_64 rng(6);
  const auto qs = l.ask(5);
  l.tell(qs, labels(qs, rng));
  const Eigen::VectorXd before = l.theta_hat();
  const std::string state = saved(l);
  auto bad = l.ask(3);
  bad[1].x(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(l.tell(bad, std::vector<int>{1, 0, 1}), dpb::invalid_argument);
  CHECK(l.theta_hat() == before);
  CHECK(saved(l) == state);
}
