#include <dpb/dpb.hpp>

#include <Eigen/LU>
#include <catch2/catch.hpp>

#include "../avx2_twin.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <vector>

namespace {

Eigen::VectorXd random_unit(std::mt19937_64& rng, Eigen::Index d) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(d);
  for (auto& x : v) x = normal(rng);
  return v.normalized();
}

/// The quickstart problem: N trajectories uniform on the sphere of radius 1.5 in R⁴, pair i vs
/// i + N/2, so ‖X‖ ≤ D = 3.
Eigen::MatrixXd sphere_features(std::mt19937_64& rng, Eigen::Index n) {
  Eigen::MatrixXd phi(4, n);
  for (Eigen::Index j = 0; j < n; ++j) phi.col(j) = 1.5 * random_unit(rng, 4);
  return phi;
}

std::vector<int> answer(const std::vector<dpb::query>& qs, const Eigen::VectorXd& theta, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coin;
  std::vector<int> labels;
  for (const auto& q : qs) labels.push_back(coin(rng) < dpb::logistic_link::mean(q.x.dot(theta)) ? 1 : 0);
  return labels;
}

using published = dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::scaled<dpb::theorem1_radius>>;

published published_learner(Eigen::MatrixXd phi, double gamma, double D) {
  return published(dpb::pair_pool::halves(std::move(phi)), dpb::geometric_discount{gamma},
                   dpb::scaled<dpb::theorem1_radius>{{}, 0.5},
                   dpb::bandit_options{.lambda = 1.0, .delta = 0.7, .S = 1.0, .D = D, .c_mu = 0.2});
}

}  // namespace

static_assert(dpb::preference_learner<dpb::discounted_bandit>);
static_assert(dpb::preference_learner<published>);

TEST_CASE("bandit: every score equals eq. (4) computed with an explicit inverse", "[core][bandit]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  Eigen::MatrixXd candidates(5, 300);
  for (auto& x : candidates.reshaped()) x = normal(rng);
  dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::theorem1_radius, dpb::fixed_pool> bandit(
      dpb::fixed_pool(candidates), dpb::geometric_discount{0.9});
  const Eigen::VectorXd theta_star = random_unit(rng, 5);
  for (int round = 0; round < 6; ++round) {
    const auto all = bandit.ask(300);  // every candidate, ranked
    const Eigen::MatrixXd v_inv = bandit.design().inverse();  // brute force on purpose
    const double alpha = bandit.alpha();
    for (const auto& q : all) {
      const Eigen::VectorXd x = candidates.col(q.index);
      const double exploit = std::abs(x.dot(bandit.theta_hat()));
      const double explore = alpha * std::sqrt(x.dot(v_inv * x));
      CAPTURE(round, q.index);
      CHECK(q.exploit == Approx(exploit).epsilon(1e-12).margin(1e-14));
      CHECK(q.explore == Approx(explore).epsilon(1e-10));
      CHECK(q.score == Approx(exploit + explore).epsilon(1e-12));
      CHECK(q.x == x);
      CHECK_FALSE(q.pair.has_value());
    }
    auto top = bandit.ask(7);
    bandit.tell(top, answer(top, theta_star, rng));
  }
}

TEST_CASE("bandit: top-b equals a full sort, ties to the lower index", "[core][bandit]") {
  std::mt19937_64 rng{Catch::rngSeed() + 1};
  std::normal_distribution<double> normal;
  Eigen::MatrixXd candidates(3, 400);
  for (auto& x : candidates.reshaped()) x = normal(rng);
  for (Eigen::Index j = 200; j < 400; ++j) candidates.col(j) = candidates.col(j % 7);  // many exact ties
  dpb::preference_bandit<dpb::logistic_link, dpb::no_discount, dpb::constant_radius, dpb::fixed_pool> bandit(
      dpb::fixed_pool(candidates), dpb::no_discount{}, dpb::constant_radius{0.8});
  for (int round = 0; round < 4; ++round) {
    const auto full = bandit.ask(400);
    std::vector<Eigen::Index> order(400);
    std::iota(order.begin(), order.end(), 0);
    std::vector<double> score(400);
    for (const auto& q : full) score[std::size_t(q.index)] = q.score;
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return score[a] > score[b]; });
    for (Eigen::Index b : {1, 2, 10, 57, 400}) {
      const auto top = bandit.ask(b);
      REQUIRE(Eigen::Index(top.size()) == b);
      for (Eigen::Index i = 0; i < b; ++i) CHECK(top[std::size_t(i)].index == order[std::size_t(i)]);
    }
    const auto batch = bandit.ask(5);
    bandit.tell(batch, std::vector<int>{1, 0, 1, 1, 0});
  }
}

TEST_CASE("bandit: learns the quickstart problem with the published settings", "[core][bandit][learning]") {
  // 50 seeds; after 300 answers (30 batches of 10) cos(θ̂, θ*) > 0.9 in at least 95% of them.
  int good = 0;
  double worst = 1.0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    std::mt19937_64 rng{Catch::rngSeed() * 1000 + seed};
    auto bandit = published_learner(sphere_features(rng, 2000), 0.99, 3.0);
    const Eigen::VectorXd theta_star = random_unit(rng, 4);
    for (int t = 0; t < 300; t += 10) {
      const auto qs = bandit.ask(10);
      bandit.tell(qs, answer(qs, theta_star, rng));
    }
    const double cosine = bandit.theta_hat().normalized().dot(theta_star);
    good += cosine > 0.9;
    worst = std::min(worst, cosine);
  }
  INFO("seeds with cosine > 0.9: " << good << "/50, worst cosine " << worst);
  CHECK(good >= 48);
}

TEST_CASE("bandit: a discounted learner recovers from theta* -> -theta*, an undiscounted one does not",
          "[core][bandit][learning]") {
  // 300 answers with θ*, then θ* flips sign; measure cos(θ̂, −θ*) 150 answers after the change.
  int recovered_discounted = 0, recovered_static = 0;
  double mean_discounted = 0, mean_static = 0;
  const int seeds = 20;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937_64 world{Catch::rngSeed() * 1000 + 500 + std::uint64_t(seed)};
    const Eigen::MatrixXd phi = sphere_features(world, 2000);
    const Eigen::VectorXd theta_star = random_unit(world, 4);
    auto run = [&](auto bandit) {
      std::mt19937_64 user{std::uint64_t(seed) + 99};
      for (int t = 0; t < 450; t += 10) {
        const Eigen::VectorXd target = t < 300 ? theta_star : Eigen::VectorXd(-theta_star);
        const auto qs = bandit.ask(10);
        bandit.tell(qs, answer(qs, target, user));
      }
      return bandit.theta_hat().normalized().dot(-theta_star);
    };
    const dpb::bandit_options options{.lambda = 1.0, .delta = 0.7, .S = 1.0, .D = 3.0, .c_mu = 0.2};
    const dpb::scaled<dpb::theorem1_radius> width{{}, 0.5};
    const double discounted = run(published(dpb::pair_pool::halves(phi), dpb::geometric_discount{0.95}, width, options));
    const double undiscounted =
        run(dpb::preference_bandit<dpb::logistic_link, dpb::no_discount, dpb::scaled<dpb::theorem1_radius>>(
            dpb::pair_pool::halves(phi), dpb::no_discount{}, width, options));
    recovered_discounted += discounted > 0.8;
    recovered_static += undiscounted > 0.8;
    mean_discounted += discounted / seeds;
    mean_static += undiscounted / seeds;
  }
  INFO("cos > 0.8 150 answers after the flip: gamma = 0.95 in " << recovered_discounted << "/" << seeds
       << " (mean " << mean_discounted << "), no_discount in " << recovered_static << "/" << seeds << " (mean "
       << mean_static << ")");
  CHECK(recovered_discounted >= 15);  // at least three quarters of the seeds
  CHECK(recovered_static <= 2);
  CHECK(mean_discounted > mean_static + 0.5);
}

TEST_CASE("bandit: a saved and loaded learner continues bit-identically", "[core][bandit][io]") {
  std::mt19937_64 rng{Catch::rngSeed() + 3};
  const Eigen::MatrixXd phi = sphere_features(rng, 400);
  const Eigen::VectorXd theta_star = random_unit(rng, 4);
  using resampling = dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::theorem1_radius,
                                            dpb::resampled_pool>;
  const dpb::bandit_options options{.lambda = 1.0, .delta = 0.1, .S = 1.0, .D = 3.0, .c_mu = 0.05};
  resampling a(dpb::resampled_pool(phi, 100, 11), dpb::geometric_discount{0.9}, {}, options);
  std::mt19937_64 user_a{5};
  for (int t = 0; t < 30; ++t) {  // 120 answers: past the 88 summed one by one (0.9^88 < 1e-4)
    const auto qs = a.ask(4);
    a.tell(qs, answer(qs, theta_star, user_a));
  }
  REQUIRE(a.exact_answers() == 88);
  REQUIRE_FALSE(a.aged_answers().empty());
  std::stringstream state;
  dpb::save(a, state);
  resampling b(dpb::resampled_pool(phi, 100, 999), dpb::geometric_discount{0.9}, {}, options);  // other pool seed
  dpb::load(b, state);
  std::mt19937_64 user_b = user_a;
  for (int t = 0; t < 8; ++t) {
    const auto qa = a.ask(4), qb = b.ask(4);
    for (std::size_t i = 0; i < qa.size(); ++i) {
      CHECK(qa[i].index == qb[i].index);
      CHECK(qa[i].score == qb[i].score);  // bitwise equal
    }
    a.tell(qa, answer(qa, theta_star, user_a));
    b.tell(qb, answer(qb, theta_star, user_b));
    CHECK(a.theta_hat() == b.theta_hat());
    CHECK(a.design() == b.design());
  }
}

TEST_CASE("bandit: truncated, corrupt, other-version and foreign states are rejected", "[core][bandit][io][errors]") {
  std::mt19937_64 rng{Catch::rngSeed() + 4};
  const Eigen::MatrixXd phi = sphere_features(rng, 100);
  dpb::discounted_bandit a(dpb::pair_pool::halves(phi));
  const auto qs = a.ask(3);
  a.tell(qs, std::vector<int>{1, 0, 1});
  std::stringstream saved;
  dpb::save(a, saved);
  const std::string text = saved.str();
  auto load = [&](const std::string& s) {
    dpb::discounted_bandit b(dpb::pair_pool::halves(phi));
    std::istringstream in(s);
    dpb::load(b, in);
  };
  CHECK_NOTHROW(load(text));
  CHECK_THROWS_WITH(load(text.substr(0, text.size() / 2)), Catch::Contains("truncated"));
  std::string corrupt = text;
  corrupt[text.find("theta") + 8] ^= 1;
  CHECK_THROWS_WITH(load(corrupt), Catch::Contains("checksum"));
  CHECK_THROWS_AS(load(corrupt), dpb::format_error);
  // Another version, with a valid checksum: rewrite the header and re-sign the body.
  std::string body = text.substr(0, text.rfind("checksum "));
  const std::string header = "dpb-state " + std::to_string(dpb::io::state_version);
  REQUIRE(body.rfind(header, 0) == 0);
  body.replace(0, header.size(), "dpb-state 9");
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(dpb::detail::fnv1a64(body)));
  CHECK_THROWS_WITH(load(body + "checksum " + sum + "\nend\n"), Catch::Contains("version 9"));
  // A state of a learner with another dimension.
  dpb::discounted_bandit other(dpb::pair_pool::halves(Eigen::MatrixXd::Random(3, 10)));
  std::istringstream in(text);
  CHECK_THROWS_WITH(dpb::load(other, in), Catch::Contains("d = 4") && Catch::Contains("d = 3"));
}

TEST_CASE("bandit: invalid arguments are rejected with the argument's name and value", "[core][bandit][errors]") {
  const Eigen::MatrixXd phi = Eigen::MatrixXd::Random(4, 20);
  auto make = [&](dpb::bandit_options o) { return dpb::discounted_bandit(dpb::pair_pool::halves(phi), {}, {}, o); };
  CHECK_THROWS_WITH(make({.lambda = 0.0}), Catch::Contains("lambda = 0"));
  CHECK_THROWS_WITH(make({.lambda = -1.0}), Catch::Contains("lambda = -1"));
  CHECK_THROWS_WITH(make({.delta = 1.0}), Catch::Contains("delta = 1 must be in (0, 1)"));
  CHECK_THROWS_WITH(make({.delta = 0.0}), Catch::Contains("delta = 0"));
  CHECK_THROWS_WITH(make({.S = 0.0}), Catch::Contains("S = 0"));
  CHECK_THROWS_WITH(make({.D = -2.0}), Catch::Contains("D = -2"));
  CHECK_THROWS_WITH(make({.c_mu = std::nan("")}), Catch::Contains("c_mu = nan"));
  CHECK_THROWS_AS(make({.lambda = std::numeric_limits<double>::infinity()}), std::invalid_argument);
  CHECK_THROWS_WITH(make({.exact_answers = 0}), Catch::Contains("exact_answers = 0 must be >= 1"));
  CHECK_THROWS_WITH((dpb::preference_bandit<dpb::logistic_link, dpb::no_discount>(
                        dpb::pair_pool::halves(phi), {}, {}, {.exact_answers = 100})),
                    Catch::Contains("exact_answers = 100 needs a discount with decay < 1"));
  CHECK(make({}).exact_answers() == 917);  // the first age with 0.99^a < 1e-4: ln(1e-4)/ln(0.99) = 916.4
  CHECK(make({.exact_answers = 10}).exact_answers() == 10);
  CHECK(dpb::preference_bandit<dpb::logistic_link, dpb::no_discount>(dpb::pair_pool::halves(phi)).exact_answers() ==
        std::size_t(std::numeric_limits<Eigen::Index>::max()));

  auto bandit = make({});
  CHECK_THROWS_WITH(bandit.ask(0), Catch::Contains("b = 0 must be in [1, K = 10]"));
  CHECK_THROWS_WITH(bandit.ask(11), Catch::Contains("b = 11 must be in [1, K = 10]"));
  auto qs = bandit.ask(2);
  CHECK_THROWS_WITH(bandit.tell(qs, std::vector<int>{1}), Catch::Contains("labels has 1 entries but queries has 2"));
  CHECK_THROWS_WITH(bandit.tell(qs, std::vector<int>{1, 2}), Catch::Contains("labels[1] = 2 must be 0 or 1"));
  CHECK_THROWS_WITH(bandit.tell(qs, std::vector<int>{-1, 0}), Catch::Contains("labels[0] = -1"));
  auto bad = qs;
  bad[1].x = Eigen::VectorXd::Zero(3);
  CHECK_THROWS_WITH(bandit.tell(bad, std::vector<int>{1, 0}), Catch::Contains("queries[1].x has 3 entries but d = 4"));
  bad[1].x = Eigen::VectorXd::Constant(4, std::nan(""));
  CHECK_THROWS_WITH(bandit.tell(bad, std::vector<int>{1, 0}), Catch::Contains("queries[1].x has a non-finite"));
  CHECK_THROWS_WITH(bandit.tell(std::vector<dpb::query>{}, std::vector<int>{}), Catch::Contains("queries is empty"));
  CHECK(bandit.round() == 0);  // nothing was half-applied
}

namespace {
/// A user-written radius: grows like √(log t), as in many UCB variants.
struct log_radius {
  double alpha(const dpb::radius_inputs& in) const { return std::sqrt(std::log(2.0 + double(in.t))); }
};
/// A user-written discount: keep the last 50 answers, each weighing 1 (a window, written out).
struct last_fifty {
  double weight(std::size_t a) const { return a < 50 ? 1.0 : 0.0; }
  std::size_t effective_memory() const { return 50; }
  double weight_sum(std::size_t t) const { return double(std::min<std::size_t>(t, 50)); }
  double tail_weight() const { return 0.0; }
  std::size_t horizon() const { return 50; }
};
}  // namespace

TEST_CASE("bandit: user-written policies plug in", "[core][bandit]") {
  std::mt19937_64 rng{Catch::rngSeed() + 5};
  const Eigen::MatrixXd phi = sphere_features(rng, 1000);
  const Eigen::VectorXd theta_star = random_unit(rng, 4);
  dpb::preference_bandit<dpb::probit_link, last_fifty, log_radius> bandit(dpb::pair_pool::halves(phi));
  dpb::preference_bandit<dpb::probit_link, dpb::sliding_window, log_radius> window(dpb::pair_pool::halves(phi),
                                                                                   dpb::sliding_window{50});
  std::mt19937_64 u1{1}, u2{1};
  for (int t = 0; t < 200; t += 10) {
    const auto qs = bandit.ask(10);
    const auto qw = window.ask(10);
    for (std::size_t i = 0; i < qs.size(); ++i) REQUIRE(qs[i].index == qw[i].index);
    bandit.tell(qs, answer(qs, theta_star, u1));
    window.tell(qw, answer(qw, theta_star, u2));
  }
  // The same weights through the generic path and the recursive one give the same learner.
  CHECK((bandit.theta_hat() - window.theta_hat()).norm() <= 1e-9);
  CHECK((bandit.design() - window.design()).norm() <= 1e-9 * window.design().norm());
  CHECK(bandit.alpha() == Approx(std::sqrt(std::log(202.0))));
  CHECK(bandit.theta_hat().normalized().dot(theta_star) > 0.5);
}

namespace {
/// sup |μ̈| of the logistic link: μ̈ = μ(1 − μ)(1 − 2μ) peaks at μ = (3 ± √3)/6, where it is √3/18.
constexpr double logistic_curvature_bound = 0.0962250448649376;  // √3 / 18

/// γ^age of n observations, oldest first (the weights of eq. (5) over a whole history).
Eigen::VectorXd geometric_weights(double gamma, Eigen::Index n) {
  Eigen::VectorXd w(n);
  for (Eigen::Index s = 0; s < n; ++s) w(s) = std::pow(gamma, double(n - 1 - s));
  return w;
}
}  // namespace

TEST_CASE("bandit: modelling the answers older than exact_answers moves theta_hat by less than its bound",
          "[core][bandit][property]") {
  // θ̃ (the bandit: answers older than W through their Taylor model at the θ̂ they aged out at)
  // against θ̂, eq. (5) solved over every answer of the history. Both objectives are λ-strongly
  // convex on the ball, so ‖θ̃ − θ̂‖ ≤ ‖e‖/λ with e the model's gradient error at θ̂, and
  // ‖e‖ ≤ ½ sup|μ̈| Σ_modelled w_s (X_sᵀ(θ̂ − θ_s))² ‖X_s‖ ≤ 2 S² sup|μ̈| Σ_modelled w_s ‖X_s‖³
  // (docs/theory.md); plus the two solves' stopping tolerance, 10⁻¹³(1 + Σ w‖X‖)/λ each.
  // θ* flips sign every 60 rounds, so θ̂ travels across the ball and the model is taken far from
  // where it is used. Every round of 40 seeded runs per γ is checked; T stays below the horizon,
  // so the history holds every answer.
  using bandit_type = dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::theorem1_radius,
                                             dpb::fixed_pool>;
  const double lambda = 1.0, S = 1.0;
  double worst_ratio = 0.0, worst_error = 0.0;
  std::size_t checked = 0;
  for (const double gamma : {0.9, 0.95}) {
    for (int run = 0; run < 40; ++run) {
      std::mt19937_64 rng{Catch::rngSeed() + 100 + std::uint64_t(run) + (gamma == 0.9 ? 0u : 1000u)};
      Eigen::MatrixXd pool(4, 200);
      for (Eigen::Index j = 0; j < pool.cols(); ++j) pool.col(j) = 1.5 * random_unit(rng, 4);
      Eigen::VectorXd theta_star = random_unit(rng, 4);
      const dpb::bandit_options options{.lambda = lambda, .delta = 0.1, .S = S, .D = 1.5, .c_mu = 0.05};
      bandit_type bandit(dpb::fixed_pool(pool), dpb::geometric_discount{gamma}, {}, options);
      const dpb::discounted_mle<dpb::logistic_link> exact({}, lambda, S);
      const auto horizon = bandit.discount().horizon();
      const auto window = Eigen::Index(bandit.exact_answers());
      for (int batch = 0; 5 * std::size_t(batch + 1) < horizon && batch < 60; ++batch) {
        if (batch % 12 == 11) theta_star = -theta_star;
        const auto qs = bandit.ask(5);
        bandit.tell(qs, answer(qs, theta_star, rng));
        const auto& h = bandit.history();
        const Eigen::Index n = h.size();
        const Eigen::VectorXd w = geometric_weights(gamma, n);
        const dpb::mle_result full = exact.solve(h.queries(), h.labels(), w, bandit.theta_hat());
        double cubes = 0.0, scale = 1.0;
        for (Eigen::Index s = 0; s < n; ++s) {
          const double norm = h.queries().col(s).norm();
          if (s < n - window) cubes += w(s) * norm * norm * norm;
          scale += w(s) * norm;
        }
        const double bound = 2.0 * S * S * logistic_curvature_bound * cubes / lambda + 2.0 * 1e-13 * scale / lambda;
        const double error = (bandit.theta_hat() - full.theta).norm();
        INFO("gamma " << gamma << ", run " << run << ", round " << bandit.round() << ": |theta~ - theta^| = " << error
                      << ", bound " << bound);
        REQUIRE(error <= bound);
        if (n > window) {
          worst_ratio = std::max(worst_ratio, error / bound);
          worst_error = std::max(worst_error, error);
          ++checked;
        }
      }
    }
  }
  REQUIRE(checked > 1000);  // the model was in use in most rounds
  WARN("rounds with modelled answers: " << checked << ", largest |theta~ - theta^| " << worst_error
                                        << ", largest error / bound " << worst_ratio);
}

TEST_CASE("bandit: with exact_answers at the horizon theta_hat is eq. (5) over the whole history", "[core][bandit]") {
  std::mt19937_64 rng{Catch::rngSeed() + 6};
  const Eigen::MatrixXd phi = sphere_features(rng, 400);
  const Eigen::VectorXd theta_star = random_unit(rng, 4);
  const dpb::geometric_discount discount{0.9};
  dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount> bandit(
      dpb::pair_pool::halves(phi), discount, {}, {.lambda = 1.0, .S = 1.0, .exact_answers = discount.horizon()});
  for (int t = 0; t < 100; ++t) {  // 500 answers, beyond the horizon of 350
    const auto qs = bandit.ask(5);
    bandit.tell(qs, answer(qs, theta_star, rng));
  }
  CHECK(bandit.aged_answers().empty());
  const auto& h = bandit.history();
  REQUIRE(std::size_t(h.size()) == discount.horizon());
  const Eigen::VectorXd w = geometric_weights(0.9, h.size());
  const auto full = dpb::discounted_mle<dpb::logistic_link>({}, 1.0, 1.0).solve(h.queries(), h.labels(), w,
                                                                                Eigen::VectorXd::Zero(4));
  CHECK((bandit.theta_hat() - full.theta).norm() <= 1e-10);
}

TEST_CASE("bandit: the AVX2 twin of eq. (4)'s tile kernel gives the portable kernel's bits", "[core][bandit][dispatch]") {
#ifdef DPB_AVX2_DISPATCH
  if (!dpb::test::avx2_twins_run()) return;
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  // d = 4 (transposed in registers), a generic d, one fixed at compile time; zero candidates
  // (a padded tile) and a negative first coordinate of θ, whose product with 0 is −0.
  for (const Eigen::Index d : {4, 11, 3}) {
    constexpr Eigen::Index tiles = 37;
    Eigen::MatrixXd x(d, tiles * dpb::detail::ucb_lanes);
    for (auto& v : x.reshaped()) v = 2.0 * normal(rng);
    x.rightCols(5).setZero();
    Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(d, d, [&] { return normal(rng); });
    const Eigen::LLT<Eigen::MatrixXd> llt(a * a.transpose() + Eigen::MatrixXd::Identity(d, d));
    const Eigen::MatrixXd l = llt.matrixL();
    std::vector<double> lower, inv_diag;
    for (Eigen::Index i = 0; i < d; ++i) {
      inv_diag.push_back(1.0 / l(i, i));
      for (Eigen::Index k = 0; k < i; ++k) lower.push_back(l(i, k));
    }
    Eigen::VectorXd theta = random_unit(rng, d);
    theta(0) = -std::abs(theta(0));
    // τ = −∞ makes every tile contend, so every lane's e and q is recorded; then τ = the median
    // of the tiles' best scores, so about half the tiles are passed over, recording which contend.
    std::vector<double> best(tiles, -std::numeric_limits<double>::infinity());
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      const double s = std::abs(x.col(j).dot(theta)) + 0.7 * l.triangularView<Eigen::Lower>().solve(x.col(j)).norm();
      best[std::size_t(j / dpb::detail::ucb_lanes)] = std::max(best[std::size_t(j / dpb::detail::ucb_lanes)], s);
    }
    std::nth_element(best.begin(), best.begin() + tiles / 2, best.end());
    for (const double start_tau : {-std::numeric_limits<double>::infinity(), best[tiles / 2]}) {
      auto run = [&](auto&& scan) {
        std::vector<double> seen;
        double tau = start_tau;
        const double guard = scan(x.data(), tau, [&](Eigen::Index t, const double* e, const double* q) {
          seen.push_back(double(t));
          seen.insert(seen.end(), e, e + dpb::detail::ucb_lanes);
          seen.insert(seen.end(), q, q + dpb::detail::ucb_lanes);
          return tau;
        });
        seen.push_back(guard);  // last
        return seen;
      };
      const auto each = [&](auto dim) {
        constexpr int Dim = decltype(dim)::value;
        const auto portable = run([&](const double* p, double& tau, auto&& contend) {
          return dpb::detail::ucb_scan_portable<Dim>(d, p, tiles, lower.data(), inv_diag.data(), theta.data(),
                                                     0.7 * 0.7, tau, contend);
        });
        const auto avx2 = run([&](const double* p, double& tau, auto&& contend) {
          return dpb::detail::ucb_scan_avx2<Dim>(d, p, tiles, lower.data(), inv_diag.data(), theta.data(), 0.7 * 0.7,
                                                 tau, contend);
        });
        CAPTURE(d, Dim, start_tau, portable.size());
        REQUIRE(portable.size() == avx2.size());
        const auto contended = (portable.size() - 1) / (1 + 2 * dpb::detail::ucb_lanes);
        if (std::isinf(start_tau)) REQUIRE(contended == tiles);
        else REQUIRE((contended > 0 && contended < tiles));
        // every contending tile's index, e and q bit for bit; the guard Σ (e + q) only tells
        // finite from not, and its eight lanes are summed in another order
        CHECK(std::memcmp(portable.data(), avx2.data(), (portable.size() - 1) * sizeof(double)) == 0);
        CHECK(std::isfinite(portable.back()));
        CHECK(avx2.back() == Approx(portable.back()).epsilon(1e-12));
      };
      if (d == 4) each(std::integral_constant<int, 4>{});
      if (d == 3) each(std::integral_constant<int, 3>{});
      each(std::integral_constant<int, 0>{});
    }
  }
#else
  dpb::test::no_avx2_dispatch();
#endif
}
